#include "stap_nn/adam.hpp"

#include <cmath>
#include <string>

#include "stap_core/errors.hpp"

namespace stap::nn {

template <typename Scalar>
Adam<Scalar>::Adam(Eigen::Index num_parameters, AdamOptions options)
    : options_(options), m_(Vector::Zero(num_parameters)), v_(Vector::Zero(num_parameters)) {}

template <typename Scalar>
void Adam<Scalar>::step(Eigen::Ref<Vector> parameters, const Eigen::Ref<const Vector>& gradients) {
  if (parameters.size() != m_.size() || gradients.size() != m_.size()) {
    throw InvalidArgumentError("Adam: " + std::to_string(parameters.size()) + " parameters and " +
                               std::to_string(gradients.size()) + " gradients for an optimiser of " +
                               std::to_string(m_.size()));
  }
  ++steps_;
  const double b1 = options_.beta1, b2 = options_.beta2;
  const double correction1 = 1.0 - std::pow(b1, static_cast<double>(steps_));
  const double correction2 = 1.0 - std::pow(b2, static_cast<double>(steps_));
  const Scalar step_size = static_cast<Scalar>(options_.learning_rate / correction1);
  const Scalar inv_sqrt_c2 = static_cast<Scalar>(1.0 / std::sqrt(correction2));
  const Scalar eps = static_cast<Scalar>(options_.epsilon);
  const Scalar sb1 = static_cast<Scalar>(b1), sb2 = static_cast<Scalar>(b2);
  m_.array() = sb1 * m_.array() + (Scalar(1) - sb1) * gradients.array();
  v_.array() = sb2 * v_.array() + (Scalar(1) - sb2) * gradients.array().square();
  parameters.array() -= step_size * m_.array() / (v_.array().sqrt() * inv_sqrt_c2 + eps);
}

template <typename Scalar>
void Adam<Scalar>::set_state(std::int64_t steps, const Vector& first_moment, const Vector& second_moment) {
  if (steps < 0 || first_moment.size() != m_.size() || second_moment.size() != v_.size()) {
    throw InvalidArgumentError("Adam: saved state does not match the optimiser (" + std::to_string(m_.size()) +
                               " parameters)");
  }
  steps_ = steps;
  m_ = first_moment;
  v_ = second_moment;
}

template <typename Scalar>
double clip_by_global_norm(const std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>*>& gradients, double max_norm) {
  double sum = 0;
  for (auto* g : gradients) sum += g->template cast<double>().squaredNorm();
  const double norm = std::sqrt(sum);
  if (max_norm > 0) {
    const double factor = max_norm / (norm + 1e-6);
    if (factor < 1) {
      for (auto* g : gradients) *g *= static_cast<Scalar>(factor);
    }
  }
  return norm;
}

template class Adam<float>;
template class Adam<double>;
template double clip_by_global_norm<float>(const std::vector<Eigen::Matrix<float, Eigen::Dynamic, 1>*>&, double);
template double clip_by_global_norm<double>(const std::vector<Eigen::Matrix<double, Eigen::Dynamic, 1>*>&, double);

}  // namespace stap::nn
