#include "stap_nn/mlp.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <sstream>

#include "gemm.hpp"
#include "stap_core/errors.hpp"
#include "stap_nn/random.hpp"

namespace stap::nn {

using Eigen::Index;

std::string to_string(Activation activation) {
  switch (activation) {
    case Activation::kIdentity: return "identity";
    case Activation::kRelu: return "relu";
    case Activation::kTanh: return "tanh";
  }
  return "?";
}

Activation parse_activation(const std::string& name) {
  if (name == "identity") return Activation::kIdentity;
  if (name == "relu") return Activation::kRelu;
  if (name == "tanh") return Activation::kTanh;
  throw InvalidArgumentError("unknown activation '" + name + "' (known: identity, relu, tanh)");
}

// ---- architecture ----------------------------------------------------------------------------------------------

int MlpArchitecture::layer_inputs(int layer) const {
  return layer == 0 ? input_size : hidden_sizes[static_cast<std::size_t>(layer - 1)];
}

int MlpArchitecture::layer_outputs(int layer) const {
  return layer == num_layers() - 1 ? output_size : hidden_sizes[static_cast<std::size_t>(layer)];
}

Activation MlpArchitecture::layer_activation(int layer) const {
  return layer == num_layers() - 1 ? output_activation : hidden_activation;
}

Index MlpArchitecture::num_parameters() const {
  Index n = 0;
  for (int l = 0; l < num_layers(); ++l) n += Index(layer_outputs(l)) * (layer_inputs(l) + 1);
  return n;
}

Index MlpArchitecture::weight_offset(int layer) const {
  Index n = 0;
  for (int l = 0; l < layer; ++l) n += Index(layer_outputs(l)) * (layer_inputs(l) + 1);
  return n;
}

Index MlpArchitecture::bias_offset(int layer) const {
  return weight_offset(layer) + Index(layer_outputs(layer)) * layer_inputs(layer);
}

double MlpArchitecture::macs_per_sample() const {
  double n = 0;
  for (int l = 0; l < num_layers(); ++l) n += double(layer_outputs(l)) * layer_inputs(l);
  return n;
}

std::string MlpArchitecture::to_string() const {
  std::ostringstream out;
  out << input_size;
  for (int h : hidden_sizes) out << "-" << h;
  out << "-" << output_size << " " << nn::to_string(hidden_activation) << "/" << nn::to_string(output_activation);
  return out.str();
}

void MlpArchitecture::validate() const {
  if (input_size <= 0 || output_size <= 0) {
    throw InvalidArgumentError("MLP " + to_string() + ": input and output sizes must be positive");
  }
  for (int h : hidden_sizes) {
    if (h <= 0) throw InvalidArgumentError("MLP " + to_string() + ": hidden sizes must be positive");
  }
}

bool MlpArchitecture::operator==(const MlpArchitecture& o) const {
  return input_size == o.input_size && hidden_sizes == o.hidden_sizes && output_size == o.output_size &&
         hidden_activation == o.hidden_activation && output_activation == o.output_activation;
}

BatchChunks plan_batch_chunks(Index batch) {
  BatchChunks c;
  c.batch = batch;
  if (batch <= 0) return c;
  Index count = (batch + BatchChunks::kMinChunkRows - 1) / BatchChunks::kMinChunkRows;
  count = std::min<Index>(count, BatchChunks::kMaxChunks);
  c.rows_per_chunk = (batch + count - 1) / count;
  c.count = static_cast<int>((batch + c.rows_per_chunk - 1) / c.rows_per_chunk);
  return c;
}

namespace {

// The largest chunk any batch ≤ capacity can produce.
Index max_chunk_rows(Index capacity) {
  const Index small = std::min(capacity, BatchChunks::kMinChunkRows);
  const Index large = (capacity + BatchChunks::kMaxChunks - 1) / BatchChunks::kMaxChunks;
  return std::max(small, large);
}

template <typename Scalar>
Index scratch_needed(const MlpArchitecture& a, Index rows) {
  Index need = 0;
  // Upper bound over every chunk size ≤ rows: the blocking never exceeds the problem's own dimensions.
  for (int l = 0; l < a.num_layers(); ++l) {
    const Index in = a.layer_inputs(l), out = a.layer_outputs(l);
    for (Index r : {rows, std::min<Index>(rows, BatchChunks::kMinChunkRows)}) {
      need = std::max(need, detail::gemm_scratch_size<Scalar>(r, out, in));   // forward
      need = std::max(need, detail::gemm_scratch_size<Scalar>(r, in, out));   // input gradient
      need = std::max(need, detail::gemm_scratch_size<Scalar>(out, in, r));   // weight gradient
    }
    // Any smaller problem packs at most k·(m + n) scalars.
    need = std::max(need, in * (rows + out) + 64);
    need = std::max(need, out * (rows + in) + 64);
    need = std::max(need, rows * (out + in) + 64);
  }
  return need;
}

template <typename Derived>
void apply_activation(Eigen::MatrixBase<Derived>& y, Activation activation) {
  using Scalar = typename Derived::Scalar;
  switch (activation) {
    case Activation::kIdentity: break;
    case Activation::kRelu: y = y.cwiseMax(Scalar(0)); break;
    case Activation::kTanh: y = y.array().tanh().matrix(); break;
  }
}

// g ← g ⊙ act'(z), written through the activation's output y = act(z).
template <typename G, typename Y>
void multiply_activation_derivative(Eigen::MatrixBase<G>& g, const Eigen::MatrixBase<Y>& y, Activation activation) {
  using Scalar = typename G::Scalar;
  switch (activation) {
    case Activation::kIdentity: break;
    case Activation::kRelu: g.array() = (y.array() > Scalar(0)).select(g.array(), Scalar(0)); break;
    case Activation::kTanh: g = (g.array() * (Scalar(1) - y.array().square())).matrix(); break;
  }
}

}  // namespace

// ---- workspace -------------------------------------------------------------------------------------------------

template <typename Scalar>
void MlpWorkspace<Scalar>::reserve(const MlpArchitecture& architecture, Index max_batch, int num_workers) {
  num_workers = std::max(num_workers, 1);
  const bool same_arch = architecture == architecture_ && !activations_.empty();
  if (same_arch && max_batch <= capacity_ && num_workers <= workers_) return;
  architecture.validate();
  const Index capacity = same_arch ? std::max(capacity_, max_batch) : max_batch;
  const int workers = same_arch ? std::max(workers_, num_workers) : num_workers;
  const int layers = architecture.num_layers();
  int widest = architecture.input_size;
  for (int l = 0; l < layers; ++l) widest = std::max(widest, architecture.layer_outputs(l));

  input_.resize(capacity, architecture.input_size);
  activations_.resize(static_cast<std::size_t>(layers));
  for (int l = 0; l < layers; ++l) activations_[static_cast<std::size_t>(l)].resize(capacity, architecture.layer_outputs(l));
  gradient_[0].resize(capacity, widest);
  gradient_[1].resize(capacity, widest);
  input_gradient_.resize(capacity, architecture.input_size);
  // The chunk count never decreases with the batch, so the capacity's count bounds every later batch.
  const int max_chunks = plan_batch_chunks(capacity).count;
  partial_gradients_.resize(max_chunks > 1 ? max_chunks : 0, architecture.num_parameters());
  scratch_size_ = scratch_needed<Scalar>(architecture, max_chunk_rows(capacity));
  scratch_.assign(static_cast<std::size_t>(workers), ColVector<Scalar>(scratch_size_));
  architecture_ = architecture;
  capacity_ = capacity;
  workers_ = workers;
  batch_ = 0;
  has_forward_ = false;
}

// ---- network ---------------------------------------------------------------------------------------------------

template <typename Scalar>
Mlp<Scalar>::Mlp(MlpArchitecture architecture) : architecture_(std::move(architecture)) {
  architecture_.validate();
  parameters_ = Vector::Zero(architecture_.num_parameters());
  gradients_ = Vector::Zero(architecture_.num_parameters());
}

template <typename Scalar>
typename Mlp<Scalar>::WeightMap Mlp<Scalar>::weight(int l) {
  return WeightMap(parameters_.data() + architecture_.weight_offset(l), architecture_.layer_outputs(l),
                   architecture_.layer_inputs(l));
}
template <typename Scalar>
typename Mlp<Scalar>::ConstWeightMap Mlp<Scalar>::weight(int l) const {
  return ConstWeightMap(parameters_.data() + architecture_.weight_offset(l), architecture_.layer_outputs(l),
                        architecture_.layer_inputs(l));
}
template <typename Scalar>
typename Mlp<Scalar>::BiasMap Mlp<Scalar>::bias(int l) {
  return BiasMap(parameters_.data() + architecture_.bias_offset(l), architecture_.layer_outputs(l));
}
template <typename Scalar>
typename Mlp<Scalar>::ConstBiasMap Mlp<Scalar>::bias(int l) const {
  return ConstBiasMap(parameters_.data() + architecture_.bias_offset(l), architecture_.layer_outputs(l));
}
template <typename Scalar>
typename Mlp<Scalar>::WeightMap Mlp<Scalar>::weight_gradient(int l) {
  return WeightMap(gradients_.data() + architecture_.weight_offset(l), architecture_.layer_outputs(l),
                   architecture_.layer_inputs(l));
}
template <typename Scalar>
typename Mlp<Scalar>::BiasMap Mlp<Scalar>::bias_gradient(int l) {
  return BiasMap(gradients_.data() + architecture_.bias_offset(l), architecture_.layer_outputs(l));
}

template <typename Scalar>
void Mlp<Scalar>::initialize_orthogonal(std::mt19937_64& rng, double gain) {
  for (int l = 0; l < num_layers(); ++l) {
    const Index rows = architecture_.layer_outputs(l), cols = architecture_.layer_inputs(l);
    // Like torch: QR of the tall orientation, Q's columns signed by R's diagonal, transposed back if wide.
    const bool wide = rows < cols;
    const Index r = wide ? cols : rows, c = wide ? rows : cols;
    Eigen::MatrixXd g(r, c);
    for (Index i = 0; i < r; ++i) {
      for (Index j = 0; j < c; ++j) g(i, j) = standard_normal(rng);
    }
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
    Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(r, c);
    for (Index j = 0; j < c; ++j) {
      if (qr.matrixQR()(j, j) < 0) q.col(j) = -q.col(j);
    }
    if (wide) q.transposeInPlace();
    weight(l) = (gain * q).template cast<Scalar>();
    bias(l).setZero();
  }
}

template <typename Scalar>
void Mlp<Scalar>::forward(const ConstRowMatrixRef<Scalar>& input, MlpWorkspace<Scalar>& ws, ThreadPool* pool) const {
  const Index batch = input.rows();
  if (input.cols() != architecture_.input_size) {
    throw InvalidArgumentError("MLP " + architecture_.to_string() + ": input has " + std::to_string(input.cols()) +
                               " columns, expected " + std::to_string(architecture_.input_size));
  }
  if (batch <= 0) throw InvalidArgumentError("MLP " + architecture_.to_string() + ": empty batch");
  ws.reserve(architecture_, batch, pool ? pool->size() : 1);
  ws.batch_ = batch;
  const BatchChunks chunks = plan_batch_chunks(batch);
  const int layers = num_layers();

  auto run_chunk = [&](int chunk, int worker) {
    const Index r0 = chunks.begin(chunk), n = chunks.rows(chunk);
    Scalar* scratch = ws.scratch_[static_cast<std::size_t>(worker)].data();
    ws.input_.middleRows(r0, n) = input.middleRows(r0, n);
    const Scalar* x = ws.input_.data() + r0 * ws.input_.cols();
    Index ldx = ws.input_.cols();
    for (int l = 0; l < layers; ++l) {
      const Index in = architecture_.layer_inputs(l), out = architecture_.layer_outputs(l);
      Matrix& act = ws.activations_[static_cast<std::size_t>(l)];
      auto y = act.middleRows(r0, n);
      y.rowwise() = bias(l);
      // y += x · Wᵀ  (W is stored [out, in], so op(B) = Wᵀ)
      detail::gemm_add<false, true, Scalar>(n, out, in, x, ldx, parameters_.data() + architecture_.weight_offset(l),
                                            in, y.data(), out, scratch, ws.scratch_size_);
      apply_activation(y, architecture_.layer_activation(l));
      x = y.data();
      ldx = out;
    }
  };
  if (pool && chunks.count > 1) {
    pool->run(chunks.count, run_chunk);
  } else {
    for (int c = 0; c < chunks.count; ++c) run_chunk(c, 0);
  }
  ws.has_forward_ = true;
}

template <typename Scalar>
void Mlp<Scalar>::backward_impl(const ConstRowMatrixRef<Scalar>& dy, MlpWorkspace<Scalar>& ws, Scalar* grads,
                                bool want_input_gradient, ThreadPool* pool) const {
  if (!ws.has_forward_ || ws.architecture_ != architecture_) {
    throw FailedPreconditionError("MLP " + architecture_.to_string() + ": backward without a forward");
  }
  const Index batch = ws.batch_;
  if (dy.rows() != batch || dy.cols() != architecture_.output_size) {
    throw InvalidArgumentError("MLP " + architecture_.to_string() + ": output gradient is " +
                               std::to_string(dy.rows()) + "x" + std::to_string(dy.cols()) + ", expected " +
                               std::to_string(batch) + "x" + std::to_string(architecture_.output_size));
  }
  const BatchChunks chunks = plan_batch_chunks(batch);
  const int layers = num_layers();
  const Index num_params = architecture_.num_parameters();
  const bool direct = chunks.count == 1;  // one chunk writes straight into the gradient vector

  auto run_chunk = [&](int chunk, int worker) {
    const Index r0 = chunks.begin(chunk), n = chunks.rows(chunk);
    Scalar* scratch = ws.scratch_[static_cast<std::size_t>(worker)].data();
    Scalar* g_out = grads ? (direct ? grads : ws.partial_gradients_.row(chunk).data()) : nullptr;
    int cur = 0;
    {
      const Index out = architecture_.output_size;
      auto g = ws.gradient_[0].block(r0, 0, n, out);
      g = dy.middleRows(r0, n);
      auto y = ws.activations_.back().middleRows(r0, n);
      multiply_activation_derivative(g, y, architecture_.output_activation);
    }
    for (int l = layers - 1; l >= 0; --l) {
      const Index in = architecture_.layer_inputs(l), out = architecture_.layer_outputs(l);
      const Index ldg = ws.gradient_[cur].cols();
      const Scalar* g = ws.gradient_[cur].data() + r0 * ldg;
      const Matrix& x_mat = l == 0 ? ws.input_ : ws.activations_[static_cast<std::size_t>(l - 1)];
      const Scalar* x = x_mat.data() + r0 * x_mat.cols();
      if (g_out) {
        // dW = Gᵀ · X  (G: n×out, X: n×in), db = Σ_rows G
        Scalar* dw = g_out + architecture_.weight_offset(l);
        Eigen::Map<Matrix>(dw, out, in).setZero();
        detail::gemm_add<true, false, Scalar>(out, in, n, g, ldg, x, x_mat.cols(), dw, in, scratch, ws.scratch_size_);
        Eigen::Map<Eigen::Matrix<Scalar, 1, Eigen::Dynamic>>(g_out + architecture_.bias_offset(l), out) =
            ws.gradient_[cur].block(r0, 0, n, out).colwise().sum();
      }
      if (l > 0 || want_input_gradient) {
        Matrix& h_mat = l > 0 ? ws.gradient_[1 - cur] : ws.input_gradient_;
        auto h = h_mat.block(r0, 0, n, in);
        h.setZero();
        // H = G · W  (W stored [out, in])
        detail::gemm_add<false, false, Scalar>(n, in, out, g, ldg, parameters_.data() + architecture_.weight_offset(l),
                                               in, h_mat.data() + r0 * h_mat.cols(), h_mat.cols(), scratch,
                                               ws.scratch_size_);
        if (l > 0) {
          auto y = ws.activations_[static_cast<std::size_t>(l - 1)].middleRows(r0, n);
          multiply_activation_derivative(h, y, architecture_.hidden_activation);
        }
        cur = 1 - cur;
      }
    }
  };
  if (pool && chunks.count > 1) {
    pool->run(chunks.count, run_chunk);
  } else {
    for (int c = 0; c < chunks.count; ++c) run_chunk(c, 0);
  }

  if (grads && !direct) {
    // Sum the chunks' gradients in chunk order (the same bits whatever the thread count).
    const int segments = pool ? pool->size() : 1;
    const Index per = (num_params + segments - 1) / segments;
    auto reduce = [&](int s, int /*worker*/) {
      const Index b = s * per, len = std::min(per, num_params - b);
      if (len <= 0) return;
      Eigen::Map<ColVector<Scalar>> out(grads + b, len);
      out = ws.partial_gradients_.row(0).segment(b, len).transpose();
      for (int c = 1; c < chunks.count; ++c) out += ws.partial_gradients_.row(c).segment(b, len).transpose();
    };
    if (pool && segments > 1) {
      pool->run(segments, reduce);
    } else {
      reduce(0, 0);
    }
  }
}

template <typename Scalar>
void Mlp<Scalar>::backward(const ConstRowMatrixRef<Scalar>& dy, MlpWorkspace<Scalar>& ws,
                           const BackwardOptions& options, ThreadPool* pool) {
  backward_impl(dy, ws, options.parameter_gradients ? gradients_.data() : nullptr, options.input_gradient, pool);
}

template <typename Scalar>
void Mlp<Scalar>::input_gradient(const ConstRowMatrixRef<Scalar>& dy, MlpWorkspace<Scalar>& ws,
                                 ThreadPool* pool) const {
  backward_impl(dy, ws, nullptr, true, pool);
}

template <typename Scalar>
typename Mlp<Scalar>::Matrix Mlp<Scalar>::predict(const ConstRowMatrixRef<Scalar>& input) const {
  MlpWorkspace<Scalar> ws;
  forward(input, ws);
  return ws.output();
}

template class Mlp<float>;
template class Mlp<double>;
template class MlpWorkspace<float>;
template class MlpWorkspace<double>;

}  // namespace stap::nn
