#include "stap_nn/squashed_gaussian.hpp"

#include <cmath>
#include <string>

#include "stap_core/errors.hpp"

namespace stap::nn {

namespace {
template <typename Scalar>
Scalar softplus(Scalar x) {
  return x > Scalar(0) ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
}
}  // namespace

template <typename Scalar>
SquashedGaussian<Scalar>::SquashedGaussian(double log_std_min, double log_std_max)
    : log_std_min_(log_std_min), log_std_max_(log_std_max) {
  if (!(log_std_max > log_std_min)) throw InvalidArgumentError("SquashedGaussian: log_std_max must exceed log_std_min");
}

template <typename Scalar>
void SquashedGaussian<Scalar>::forward(const ConstRowMatrixRef<Scalar>& raw, const ConstRowMatrixRef<Scalar>& noise) {
  const Eigen::Index batch = raw.rows(), dims = noise.cols();
  if (raw.cols() != 2 * dims || noise.rows() != batch) {
    throw InvalidArgumentError("SquashedGaussian: raw is " + std::to_string(raw.rows()) + "x" +
                               std::to_string(raw.cols()) + ", noise " + std::to_string(noise.rows()) + "x" +
                               std::to_string(noise.cols()) + " (need B x 2A and B x A)");
  }
  noise_ = noise;
  tanh_rho_.resize(batch, dims);
  log_stds_.resize(batch, dims);
  stds_.resize(batch, dims);
  actions_.resize(batch, dims);
  log_probs_.resize(batch, 1);
  const Scalar lo = static_cast<Scalar>(log_std_min_);
  const Scalar half_range = static_cast<Scalar>(0.5 * (log_std_max_ - log_std_min_));
  const Scalar log2 = static_cast<Scalar>(0.69314718055994530942);
  const Scalar half_log_2pi = static_cast<Scalar>(0.91893853320467274178);
  for (Eigen::Index b = 0; b < batch; ++b) {
    Scalar logp = 0;
    for (Eigen::Index i = 0; i < dims; ++i) {
      const Scalar mu = raw(b, i);
      const Scalar t = std::tanh(raw(b, dims + i));
      const Scalar ls = lo + half_range * (t + Scalar(1));
      const Scalar sd = std::exp(ls);
      const Scalar e = noise(b, i);
      const Scalar u = mu + sd * e;
      tanh_rho_(b, i) = t;
      log_stds_(b, i) = ls;
      stds_(b, i) = sd;
      actions_(b, i) = std::tanh(u);
      const Scalar log_det = Scalar(2) * (log2 - u - softplus(Scalar(-2) * u));
      logp += Scalar(-0.5) * e * e - ls - half_log_2pi - log_det;
    }
    log_probs_(b, 0) = logp;
  }
}

template <typename Scalar>
void SquashedGaussian<Scalar>::backward(const ConstRowMatrixRef<Scalar>& d_actions,
                                        const ConstRowMatrixRef<Scalar>& d_log_probs) {
  const Eigen::Index batch = actions_.rows(), dims = actions_.cols();
  if (d_actions.rows() != batch || d_actions.cols() != dims || d_log_probs.rows() != batch || d_log_probs.cols() != 1) {
    throw InvalidArgumentError("SquashedGaussian: gradient shapes do not match the last forward");
  }
  raw_gradient_.resize(batch, 2 * dims);
  const Scalar half_range = static_cast<Scalar>(0.5 * (log_std_max_ - log_std_min_));
  for (Eigen::Index b = 0; b < batch; ++b) {
    const Scalar g_logp = d_log_probs(b, 0);
    for (Eigen::Index i = 0; i < dims; ++i) {
      const Scalar a = actions_(b, i);
      // ∂logπ/∂u = 2 tanh(u) (from −log(1 − tanh² u)); ∂a/∂u = 1 − a².
      const Scalar g_u = d_actions(b, i) * (Scalar(1) - a * a) + g_logp * Scalar(2) * a;
      // u = μ + σε: ∂u/∂μ = 1, ∂u/∂log σ = σε; logπ also has −log σ directly.
      const Scalar g_ls = g_u * stds_(b, i) * noise_(b, i) - g_logp;
      const Scalar t = tanh_rho_(b, i);
      raw_gradient_(b, i) = g_u;
      raw_gradient_(b, dims + i) = g_ls * half_range * (Scalar(1) - t * t);
    }
  }
}

template <typename Scalar>
void SquashedGaussian<Scalar>::deterministic_actions(const ConstRowMatrixRef<Scalar>& raw, Matrix& out) {
  const Eigen::Index dims = raw.cols() / 2;
  out = raw.leftCols(dims).array().tanh().matrix();
}

template class SquashedGaussian<float>;
template class SquashedGaussian<double>;

}  // namespace stap::nn
