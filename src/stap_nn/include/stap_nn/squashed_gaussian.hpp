#pragma once

/// @file
/// The tanh-squashed diagonal Gaussian policy head of the reference actor (DiagonalGaussianMLPActor):
/// the network outputs 2A numbers per state, μ (A) and ρ (A); log σ = lo + (hi − lo)(tanh ρ + 1)/2 maps ρ
/// into [lo, hi] = [−5, 2]; u = μ + σ·ε with ε ~ N(0, I) (reparameterised); a = tanh(u); and
///   log π(a|s) = Σᵢ [ −εᵢ²/2 − log σᵢ − log(2π)/2 − log(1 − tanh² uᵢ) ],
/// with log(1 − tanh² u) = 2(log 2 − u − softplus(−2u)) (finite even where tanh u rounds to ±1).
/// The deterministic action is tanh(μ) (ε = 0).

#include <Eigen/Core>

#include "stap_nn/mlp.hpp"

namespace stap::nn {

template <typename Scalar>
class SquashedGaussian {
 public:
  using Matrix = RowMatrix<Scalar>;

  explicit SquashedGaussian(double log_std_min = -5.0, double log_std_max = 2.0);

  double log_std_min() const { return log_std_min_; }
  double log_std_max() const { return log_std_max_; }

  /// raw: B × 2A network outputs (μ, then ρ); noise: B × A (zeros give the deterministic action).
  /// Results: actions() B × A and log_probs() B × 1. Keeps what backward() needs.
  /// @throws stap::InvalidArgumentError on a shape mismatch.
  void forward(const ConstRowMatrixRef<Scalar>& raw, const ConstRowMatrixRef<Scalar>& noise);
  const Matrix& actions() const { return actions_; }
  const Matrix& log_probs() const { return log_probs_; }
  /// log σ of the last forward, B × A.
  const Matrix& log_stds() const { return log_stds_; }

  /// Given ∂L/∂a (B × A) and ∂L/∂log π (B × 1) at the last forward, computes ∂L/∂raw (B × 2A).
  void backward(const ConstRowMatrixRef<Scalar>& action_gradient, const ConstRowMatrixRef<Scalar>& log_prob_gradient);
  const Matrix& raw_gradient() const { return raw_gradient_; }

  /// tanh(μ) of each row of raw (B × 2A) into `out` (B × A), without touching the saved state.
  static void deterministic_actions(const ConstRowMatrixRef<Scalar>& raw, Matrix& out);

 private:
  double log_std_min_;
  double log_std_max_;
  Matrix noise_, tanh_rho_, log_stds_, stds_, actions_, log_probs_, raw_gradient_;
};

extern template class SquashedGaussian<float>;
extern template class SquashedGaussian<double>;

}  // namespace stap::nn
