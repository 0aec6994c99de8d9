#pragma once

/// @file
/// Multi-layer perceptrons on row-major batches (batch × features), with hand-written backward passes.
///
/// Layout (PyTorch's nn.Linear): layer l has weight W_l [out, in] (row-major) and bias b_l [out], and computes
/// y = act(x · W_lᵀ + b_l). All parameters live in one contiguous vector (layer 0 weight, layer 0 bias,
/// layer 1 weight, …) and so do the gradients, which makes Adam, clipping and checkpoints one loop each.
///
/// Forward and backward go through one code path for training and inference. They split the batch into
/// chunks whose boundaries depend on the batch size only (plan_batch_chunks), run the chunks on a ThreadPool
/// (optional), and sum per-chunk parameter gradients in chunk order: the result is bit-identical whatever
/// the number of threads. All memory lives in an MlpWorkspace that grows on demand and is reused, so
/// steady-state calls do not allocate.
///
/// The scalar is a template parameter: float is what the project runs; double exists so that the gradient
/// checks of the tests can use tight tolerances on exactly the same code.

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "stap_nn/thread_pool.hpp"

namespace stap::nn {

template <typename Scalar>
using RowMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Any row-major matrix, block or map with unit inner stride binds without a copy.
template <typename Scalar>
using ConstRowMatrixRef = Eigen::Ref<const RowMatrix<Scalar>, 0, Eigen::OuterStride<>>;
template <typename Scalar>
using ColVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
using MatrixF = RowMatrix<float>;
using VectorF = ColVector<float>;

enum class Activation { kIdentity, kRelu, kTanh };
/// "identity", "relu", "tanh".
std::string to_string(Activation activation);
/// @throws stap::InvalidArgumentError for another name.
Activation parse_activation(const std::string& name);

/// Sizes and activations of an MLP: input → hidden… → output.
struct MlpArchitecture {
  int input_size = 0;
  std::vector<int> hidden_sizes;
  int output_size = 0;
  Activation hidden_activation = Activation::kRelu;
  Activation output_activation = Activation::kIdentity;

  int num_layers() const { return static_cast<int>(hidden_sizes.size()) + 1; }
  int layer_inputs(int layer) const;
  int layer_outputs(int layer) const;
  Activation layer_activation(int layer) const;
  Eigen::Index num_parameters() const;
  Eigen::Index weight_offset(int layer) const;  ///< index of W_l[0, 0] in the parameter vector
  Eigen::Index bias_offset(int layer) const;    ///< index of b_l[0]
  /// Multiply-adds of one forward pass of one sample.
  double macs_per_sample() const;
  /// "100-256-256-1 relu/identity".
  std::string to_string() const;
  /// @throws stap::InvalidArgumentError for a non-positive size.
  void validate() const;
  bool operator==(const MlpArchitecture& o) const;
  bool operator!=(const MlpArchitecture& o) const { return !(*this == o); }
};

/// The batch partition every forward/backward uses: chunks of at least kMinChunkRows rows (fewer only for a
/// smaller batch), at most kMaxChunks of them. Depends on the batch size only.
struct BatchChunks {
  static constexpr Eigen::Index kMinChunkRows = 128;
  static constexpr int kMaxChunks = 16;
  Eigen::Index batch = 0;
  Eigen::Index rows_per_chunk = 0;
  int count = 0;
  Eigen::Index begin(int chunk) const { return chunk * rows_per_chunk; }
  Eigen::Index rows(int chunk) const {
    const Eigen::Index left = batch - begin(chunk);
    return left < rows_per_chunk ? left : rows_per_chunk;
  }
};
BatchChunks plan_batch_chunks(Eigen::Index batch);

template <typename Scalar>
class Mlp;

/// Activations, gradients and scratch memory of one network's forward/backward. One workspace per
/// concurrent use (e.g. the two critics of SAC each have their own). Not thread-safe.
template <typename Scalar>
class MlpWorkspace {
 public:
  using Matrix = RowMatrix<Scalar>;
  /// The first rows of a row-major matrix (a contiguous panel).
  using ConstRows = Eigen::Block<const Matrix, Eigen::Dynamic, Eigen::Dynamic, true>;

  /// Allocates everything for batches up to `max_batch` with up to `num_workers` threads. forward() calls it
  /// when it needs more; calling it first keeps every later call allocation-free.
  void reserve(const MlpArchitecture& architecture, Eigen::Index max_batch, int num_workers = 1);

  Eigen::Index batch() const { return batch_; }
  /// The last forward's result, batch × output_size.
  ConstRows output() const { return activations_.back().topRows(batch_); }
  /// Layer l's output (after its activation) of the last forward, batch × layer_outputs(l).
  ConstRows activation(int layer) const { return activations_[layer].topRows(batch_); }
  /// ∂loss/∂input of the last backward that asked for it, batch × input_size.
  ConstRows input_gradient() const { return input_gradient_.topRows(batch_); }

 private:
  friend class Mlp<Scalar>;
  MlpArchitecture architecture_;
  Eigen::Index capacity_ = 0;
  int workers_ = 0;
  Eigen::Index batch_ = 0;
  bool has_forward_ = false;
  Matrix input_;
  std::vector<Matrix> activations_;
  Matrix gradient_[2];
  Matrix input_gradient_;
  Matrix partial_gradients_;  // one row per chunk: that chunk's parameter gradient
  std::vector<ColVector<Scalar>> scratch_;  // GEMM packing buffers, one per worker
  Eigen::Index scratch_size_ = 0;
};

/// What backward computes.
struct BackwardOptions {
  bool parameter_gradients = true;  ///< overwrite the network's gradients() with ∂loss/∂θ
  bool input_gradient = false;      ///< write ∂loss/∂input into the workspace's input_gradient()
};

template <typename Scalar>
class Mlp {
 public:
  using Matrix = RowMatrix<Scalar>;
  using Vector = ColVector<Scalar>;
  using WeightMap = Eigen::Map<Matrix>;
  using ConstWeightMap = Eigen::Map<const Matrix>;
  using BiasMap = Eigen::Map<Eigen::Matrix<Scalar, 1, Eigen::Dynamic>>;
  using ConstBiasMap = Eigen::Map<const Eigen::Matrix<Scalar, 1, Eigen::Dynamic>>;

  Mlp() = default;
  /// Zero parameters. @throws stap::InvalidArgumentError for an invalid architecture.
  explicit Mlp(MlpArchitecture architecture);

  const MlpArchitecture& architecture() const { return architecture_; }
  int num_layers() const { return architecture_.num_layers(); }
  Eigen::Index num_parameters() const { return parameters_.size(); }

  Vector& parameters() { return parameters_; }
  const Vector& parameters() const { return parameters_; }
  Vector& gradients() { return gradients_; }
  const Vector& gradients() const { return gradients_; }

  /// Views into parameters(): W_l [out, in] and b_l [out].
  WeightMap weight(int layer);
  ConstWeightMap weight(int layer) const;
  BiasMap bias(int layer);
  ConstBiasMap bias(int layer) const;
  WeightMap weight_gradient(int layer);
  BiasMap bias_gradient(int layer);

  /// As torch.nn.init.orthogonal_(W, gain) for every weight (the QR of a standard normal matrix, signs fixed
  /// by R's diagonal), biases zero. Deterministic for a generator state.
  void initialize_orthogonal(std::mt19937_64& rng, double gain = 1.0);

  /// Computes the network on `input` (batch × input_size, batch ≥ 1); the result is workspace.output().
  /// The workspace keeps a copy of the input and every activation for backward().
  /// @throws stap::InvalidArgumentError if the input width is wrong or the batch is empty.
  void forward(const ConstRowMatrixRef<Scalar>& input, MlpWorkspace<Scalar>& workspace,
               ThreadPool* pool = nullptr) const;

  /// Back-propagates ∂loss/∂output (batch × output_size, the batch of the last forward through `workspace`).
  /// @throws stap::InvalidArgumentError on a shape mismatch; stap::FailedPreconditionError without a forward.
  void backward(const ConstRowMatrixRef<Scalar>& output_gradient, MlpWorkspace<Scalar>& workspace,
                const BackwardOptions& options = {}, ThreadPool* pool = nullptr);

  /// backward() for the input gradient only (the parameters' gradients are left alone): usable on a const
  /// network, e.g. ∂Q/∂a for the actor's loss.
  void input_gradient(const ConstRowMatrixRef<Scalar>& output_gradient, MlpWorkspace<Scalar>& workspace,
                      ThreadPool* pool = nullptr) const;

  /// Convenience for tools and tests (allocates): forward on a fresh workspace.
  Matrix predict(const ConstRowMatrixRef<Scalar>& input) const;

  /// The same network in another scalar type (gradients zero).
  template <typename Other>
  Mlp<Other> cast() const {
    Mlp<Other> out(architecture_);
    out.parameters() = parameters_.template cast<Other>();
    return out;
  }

 private:
  void backward_impl(const ConstRowMatrixRef<Scalar>& output_gradient, MlpWorkspace<Scalar>& workspace,
                     Scalar* parameter_gradients, bool input_gradient, ThreadPool* pool) const;

  MlpArchitecture architecture_;
  Vector parameters_;
  Vector gradients_;
};

using MlpF = Mlp<float>;
using MlpWorkspaceF = MlpWorkspace<float>;

extern template class Mlp<float>;
extern template class Mlp<double>;
extern template class MlpWorkspace<float>;
extern template class MlpWorkspace<double>;

}  // namespace stap::nn
