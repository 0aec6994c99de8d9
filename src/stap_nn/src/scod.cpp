#include "stap_nn/scod.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gemm.hpp"
#include "jacobian.hpp"
#include "stap_core/errors.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/safetensors.hpp"

namespace stap::nn {

using Eigen::Index;

namespace {

constexpr Index kJacobianRows = 32;  // rows of J materialised at once (32 × 92k floats ≈ 12 MB)

void check_head(const MlpF& head) {
  const MlpArchitecture& a = head.architecture();
  if (a.output_size != 1 || a.hidden_activation != Activation::kRelu || a.output_activation != Activation::kIdentity) {
    throw InvalidArgumentError("SCOD needs a relu/identity MLP with one output, got " + a.to_string());
  }
}

// Runs fn(task) for two tasks on the pool (or inline): the work split never depends on the thread count.
template <class F>
void two_tasks(ThreadPool* pool, F&& fn) {
  if (pool) {
    pool->run(2, [&](int task, int) { fn(task); });
  } else {
    fn(0);
    fn(1);
  }
}

}  // namespace

ScodFactors fit_scod(const MlpF& head, const MatrixF& inputs, const ScodConfig& config, ThreadPool* pool,
                     const std::function<void(std::int64_t, std::int64_t)>& progress) {
  check_head(head);
  const MlpArchitecture& a = head.architecture();
  const int first_layer = detail::jacobian_first_layer(a, config.jacobian_layers);
  const Index first = a.weight_offset(first_layer);
  const Index P = head.num_parameters() - first, T = config.sketch_size, K = config.num_eigs;
  if (K > T || T > P) {
    throw InvalidArgumentError("SCOD: need num_eigs ≤ sketch_size ≤ parameters, got " + std::to_string(K) + ", " +
                               std::to_string(T) + ", " + std::to_string(P));
  }
  if (inputs.cols() != a.input_size || inputs.rows() < 1) throw InvalidArgumentError("SCOD: bad calibration inputs");
  const Index N = std::min<Index>(inputs.rows(), config.num_samples), B = config.batch_size;
  const Index batches = (N + B - 1) / B;

  Rng rng(static_cast<std::uint64_t>(config.seed));
  MatrixF omega(P, T);
  for (Index i = 0; i < omega.size(); ++i) omega.data()[i] = static_cast<float>(standard_normal(rng));

  detail::JacobianWorkspace ws[2];
  for (auto& w : ws) w.reserve(a, B);
  MatrixF J(B, P), Z(B, T);
  VectorF scratch[2];
  const Index half = T / 2;
  auto columns = [&](int task) { return task == 0 ? std::pair<Index, Index>{0, half} : std::pair<Index, Index>{half, T - half}; };
  auto batch_jacobian = [&](Index b) {
    const Index r0 = b * B, rows = std::min(B, N - r0), split = rows / 2;
    two_tasks(pool, [&](int task) {
      const Index begin = task == 0 ? 0 : split, n = task == 0 ? split : rows - split;
      if (n > 0) {
        detail::jacobian_rows(head, inputs.middleRows(r0 + begin, n), first_layer, ws[task], J.data() + begin * P, P);
      }
    });
    return rows;
  };
  for (auto& s : scratch) s.resize(std::max(detail::gemm_scratch_size<float>(P, T, B), B * (P + T) + 64));
  // Z[:, task's columns] = J · M[:, task's columns] for the batch's rows.
  auto project = [&](Index rows, const MatrixF& M, int task) {
    const auto [c0, nc] = columns(task);
    for (Index r = 0; r < rows; ++r) std::fill_n(Z.data() + r * T + c0, nc, 0.0f);
    detail::gemm_add<false, false>(rows, nc, P, J.data(), P, M.data() + c0, T, Z.data() + c0, T,
                                   scratch[task].data(), scratch[task].size());
  };

  // Pass 1: the range of G = JᵀJ, Y = G·Ω accumulated batch by batch (each task owns half of the columns).
  MatrixF Y = MatrixF::Zero(P, T);
  for (Index b = 0; b < batches; ++b) {
    const Index rows = batch_jacobian(b);
    two_tasks(pool, [&](int task) {
      const auto [c0, nc] = columns(task);
      project(rows, omega, task);
      detail::gemm_add<true, false>(P, nc, rows, J.data(), P, Z.data() + c0, T, Y.data() + c0, T,
                                    scratch[task].data(), scratch[task].size());
    });
    if (progress) progress(b + 1, 2 * batches);
  }
  omega.resize(0, 0);
  Eigen::MatrixXf Yc = Y;  // column-major for the QR
  Y.resize(0, 0);
  Eigen::HouseholderQR<Eigen::MatrixXf> qr(Yc);
  const MatrixF Q = qr.householderQ() * Eigen::MatrixXf::Identity(P, T);  // thin Q, row-major
  Yc.resize(0, 0);

  // Pass 2: the core C = (JQ)ᵀ(JQ), in double.
  Eigen::MatrixXd core = Eigen::MatrixXd::Zero(T, T);
  for (Index b = 0; b < batches; ++b) {
    const Index rows = batch_jacobian(b);
    two_tasks(pool, [&](int task) { project(rows, Q, task); });
    const Eigen::MatrixXd w = Z.topRows(rows).cast<double>();
    core.noalias() += w.transpose() * w;
    if (progress) progress(batches + b + 1, 2 * batches);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(core);
  ScodFactors f;
  f.first_parameter = first;
  f.eigenvalues.resize(K);
  Eigen::MatrixXf V(T, K);
  for (Index k = 0; k < K; ++k) {  // descending
    f.eigenvalues(k) = static_cast<float>(std::max(0.0, eig.eigenvalues()(T - 1 - k)));
    V.col(k) = eig.eigenvectors().col(T - 1 - k).cast<float>();
  }
  f.basis = Q * V;
  return f;
}

// ---- evaluation -------------------------------------------------------------------------------------------------

struct ScodCritic::Workspace {
  std::vector<MlpWorkspaceF> forward;  // per head, the chunk's Q
  detail::JacobianWorkspace jacobian;
  MatrixF inputs;                      // the rows whose min is head h, compacted
  MatrixF J, projection;
  std::vector<int> argmin, rows;
  VectorF scratch;
};

ScodCritic::ScodCritic(std::vector<const MlpF*> heads, std::vector<ScodFactors> factors, double prior_scale)
    : heads_(std::move(heads)), factors_(std::move(factors)), prior_(prior_scale) {
  if (heads_.empty() || heads_.size() != factors_.size()) throw InvalidArgumentError("SCOD: one factor set per head");
  for (std::size_t h = 0; h < heads_.size(); ++h) {
    check_head(*heads_[h]);
    const ScodFactors& f = factors_[h];
    if (heads_[h]->architecture().input_size != heads_[0]->architecture().input_size ||
        f.basis.rows() != heads_[h]->num_parameters() - f.first_parameter || f.basis.cols() != f.eigenvalues.size()) {
      throw InvalidArgumentError("SCOD: factors of head " + std::to_string(h) + " do not fit its network");
    }
    // D_k = λ_k / (1/prior + λ_k)
    shrink_.push_back((f.eigenvalues.array() / (float(1.0 / prior_) + f.eigenvalues.array())).matrix());
  }
}

ScodCritic::~ScodCritic() = default;

int ScodCritic::input_size() const { return heads_[0]->architecture().input_size; }

void ScodCritic::reserve(Index max_rows, int num_workers) {
  while (static_cast<int>(workspaces_.size()) < num_workers) workspaces_.push_back(std::make_unique<Workspace>());
  Index widest_p = 1, widest_k = 1, need = 0;
  for (std::size_t h = 0; h < heads_.size(); ++h) {
    widest_p = std::max(widest_p, factors_[h].basis.rows());
    widest_k = std::max(widest_k, factors_[h].basis.cols());
  }
  need = std::max(detail::gemm_scratch_size<float>(kJacobianRows, widest_k, widest_p),
                  widest_p * (kJacobianRows + widest_k) + 64);
  for (auto& w : workspaces_) {
    w->forward.resize(heads_.size());
    for (std::size_t h = 0; h < heads_.size(); ++h) w->forward[h].reserve(heads_[h]->architecture(), max_rows, 1);
    for (const MlpF* head : heads_) w->jacobian.reserve(head->architecture(), kJacobianRows);
    if (w->inputs.rows() < kJacobianRows) w->inputs.resize(kJacobianRows, input_size());
    if (w->J.rows() < kJacobianRows || w->J.cols() < widest_p) w->J.resize(kJacobianRows, widest_p);
    if (w->projection.rows() < kJacobianRows || w->projection.cols() < widest_k) {
      w->projection.resize(kJacobianRows, widest_k);
    }
    w->argmin.reserve(static_cast<std::size_t>(max_rows));
    w->rows.reserve(kJacobianRows);
    if (w->scratch.size() < need) w->scratch.resize(need);
  }
}

void ScodCritic::evaluate(const ConstRowMatrixRef<float>& inputs, float* mean, float* std, int worker) {
  Workspace& w = *workspaces_[static_cast<std::size_t>(worker)];
  const Index n = inputs.rows();
  w.argmin.assign(static_cast<std::size_t>(n), 0);
  for (std::size_t h = 0; h < heads_.size(); ++h) heads_[h]->forward(inputs, w.forward[h], nullptr);
  for (Index r = 0; r < n; ++r) {
    float q = w.forward[0].output()(r, 0);
    for (std::size_t h = 1; h < heads_.size(); ++h) {
      if (w.forward[h].output()(r, 0) < q) {
        q = w.forward[h].output()(r, 0);
        w.argmin[static_cast<std::size_t>(r)] = static_cast<int>(h);
      }
    }
    mean[r] = std::clamp(q, 0.0f, 1.0f);
  }
  for (std::size_t h = 0; h < heads_.size(); ++h) {
    const MlpF& head = *heads_[h];
    const ScodFactors& f = factors_[h];
    const int first_layer = [&] {
      int l = 0;
      while (head.architecture().weight_offset(l) != f.first_parameter) ++l;
      return l;
    }();
    const Index P = f.basis.rows(), K = f.basis.cols();
    Index r = 0;
    while (r < n) {
      // Up to kJacobianRows rows whose min is this head.
      w.rows.clear();
      for (; r < n && static_cast<Index>(w.rows.size()) < kJacobianRows; ++r) {
        if (w.argmin[static_cast<std::size_t>(r)] != static_cast<int>(h)) continue;
        w.inputs.row(static_cast<Index>(w.rows.size())) = inputs.row(r);
        w.rows.push_back(static_cast<int>(r));
      }
      const Index m = static_cast<Index>(w.rows.size());
      if (m == 0) continue;
      detail::jacobian_rows(head, w.inputs.topRows(m), first_layer, w.jacobian, w.J.data(), w.J.cols());
      for (Index i = 0; i < m; ++i) std::fill_n(w.projection.data() + i * w.projection.cols(), K, 0.0f);
      detail::gemm_add<false, false>(m, K, P, w.J.data(), w.J.cols(), f.basis.data(), K, w.projection.data(),
                                     w.projection.cols(), w.scratch.data(), w.scratch.size());
      for (Index i = 0; i < m; ++i) {
        const double norm = w.J.row(i).head(P).squaredNorm();
        const double explained = (w.projection.row(i).head(K).array().square() * shrink_[h].transpose().array()).sum();
        std[w.rows[static_cast<std::size_t>(i)]] = static_cast<float>(std::sqrt(std::max(0.0, prior_ * (norm - explained))));
      }
    }
  }
}

// ---- cache ------------------------------------------------------------------------------------------------------

void save_scod_factors(const std::string& path, const std::string& key, const std::vector<ScodFactors>& factors) {
  std::vector<TensorView> tensors;
  std::map<std::string, std::string> meta{{"format", "stap.scod_factors"}, {"key", key}};
  for (std::size_t h = 0; h < factors.size(); ++h) {
    const ScodFactors& f = factors[h];
    const std::string p = "head." + std::to_string(h);
    tensors.push_back({p + ".basis", DType::kF32, {f.basis.rows(), f.basis.cols()}, f.basis.data()});
    tensors.push_back({p + ".eigenvalues", DType::kF32, {f.eigenvalues.size()}, f.eigenvalues.data()});
    meta[p + ".first_parameter"] = std::to_string(f.first_parameter);
  }
  meta["heads"] = std::to_string(factors.size());
  write_safetensors(path, tensors, meta);
}

bool load_scod_factors(const std::string& path, const std::string& key, std::vector<ScodFactors>& factors) {
  if (!std::filesystem::exists(path)) return false;
  const SafetensorsFile file = SafetensorsFile::read(path);
  if (!file.metadata().count("key") || file.metadata("key") != key) return false;
  const int heads = std::stoi(file.metadata("heads"));
  factors.assign(static_cast<std::size_t>(heads), {});
  for (int h = 0; h < heads; ++h) {
    const std::string p = "head." + std::to_string(h);
    ScodFactors& f = factors[static_cast<std::size_t>(h)];
    const auto& shape = file.entry(p + ".basis").shape;
    f.basis.resize(shape.at(0), shape.at(1));
    f.eigenvalues.resize(shape.at(1));
    file.copy_to(p + ".basis", DType::kF32, shape, f.basis.data());
    file.copy_to(p + ".eigenvalues", DType::kF32, {shape.at(1)}, f.eigenvalues.data());
    f.first_parameter = std::stoll(file.metadata(p + ".first_parameter"));
  }
  return true;
}

}  // namespace stap::nn
