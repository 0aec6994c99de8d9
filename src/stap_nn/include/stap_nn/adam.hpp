#pragma once

/// @file
/// Adam with bias correction (Kingma & Ba; the update of torch.optim.Adam without weight decay or amsgrad),
/// and gradient clipping by global norm (torch.nn.utils.clip_grad_norm_).

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace stap::nn {

struct AdamOptions {
  double learning_rate = 1e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

template <typename Scalar>
class Adam {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  Adam() = default;
  Adam(Eigen::Index num_parameters, AdamOptions options);

  /// One update: t ← t + 1; m ← β₁m + (1−β₁)g; v ← β₂v + (1−β₂)g²;
  /// θ ← θ − lr/(1−β₁ᵗ) · m / (√v / √(1−β₂ᵗ) + ε).
  /// @throws stap::InvalidArgumentError if the sizes differ from the optimiser's.
  void step(Eigen::Ref<Vector> parameters, const Eigen::Ref<const Vector>& gradients);

  const AdamOptions& options() const { return options_; }
  void set_learning_rate(double lr) { options_.learning_rate = lr; }
  std::int64_t steps() const { return steps_; }
  const Vector& first_moment() const { return m_; }
  const Vector& second_moment() const { return v_; }
  /// Restores a saved state. @throws stap::InvalidArgumentError on a size mismatch or negative step count.
  void set_state(std::int64_t steps, const Vector& first_moment, const Vector& second_moment);

 private:
  AdamOptions options_;
  std::int64_t steps_ = 0;
  Vector m_;
  Vector v_;
};

/// Scales the gradients so that their joint L2 norm is at most `max_norm` (as torch: factor
/// max_norm / (norm + 1e-6) when that is < 1). Returns the norm before clipping. max_norm ≤ 0 only measures.
template <typename Scalar>
double clip_by_global_norm(const std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>*>& gradients, double max_norm);

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace stap::nn
