#pragma once
// The small least-squares fits of stap_perception (a box's silhouette, the camera with the resting objects):
// iteratively reweighted Gauss-Newton with Levenberg damping and a forward-difference Jacobian.
#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace stap::perception::detail {

struct LevenbergMarquardtOptions {
  int iterations = 25;
  int attempts = 6;           ///< damping increases per iteration before giving up
  double lambda = 1e-3;       ///< initial damping (relative to the diagonal)
  double min_lambda = 1e-6;
  double diagonal_floor = 1e-9;
};

/// Minimises cost(r(p)) from `p`. residuals(p, r) fills r; weight(r_i) is the IRLS weight of one residual
/// (1 for plain least squares); converged(old_cost, new_cost, step) ends the fit after an accepted step.
/// Returns the parameters; `cost` and `r` are the final cost and residuals.
template <class Residuals, class Cost, class Weight, class Converged>
Eigen::VectorXd levenberg_marquardt(const Residuals& residuals, const Cost& cost_of, const Weight& weight,
                                    const Converged& converged, Eigen::VectorXd p, const Eigen::VectorXd& steps,
                                    const LevenbergMarquardtOptions& options, double& cost, Eigen::VectorXd& r) {
  const Eigen::Index n = p.size();
  Eigen::VectorXd r2;
  residuals(p, r);
  cost = cost_of(r);
  double lambda = options.lambda;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    Eigen::MatrixXd j(r.size(), n);
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::VectorXd q = p;
      q[k] += steps[k];
      residuals(q, r2);
      j.col(k) = (r2 - r) / steps[k];
    }
    Eigen::VectorXd w(r.size());
    for (Eigen::Index i = 0; i < r.size(); ++i) w[i] = weight(r[i]);
    const Eigen::MatrixXd h = j.transpose() * w.asDiagonal() * j;
    const Eigen::VectorXd g = j.transpose() * (w.array() * r.array()).matrix();
    bool improved = false;
    for (int attempt = 0; attempt < options.attempts && !improved; ++attempt) {
      Eigen::MatrixXd damped = h;
      damped.diagonal() += lambda * (h.diagonal().array() + options.diagonal_floor).matrix();
      const Eigen::VectorXd delta = -damped.ldlt().solve(g);
      const Eigen::VectorXd q = p + delta;
      residuals(q, r2);
      const double c2 = cost_of(r2);
      if (c2 < cost) {
        improved = true;
        const bool done = converged(cost, c2, delta);
        p = q;
        r = r2;
        cost = c2;
        lambda = std::max(options.min_lambda, lambda * 0.3);
        if (done) return p;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  return p;
}

}  // namespace stap::perception::detail
