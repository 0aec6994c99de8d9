#pragma once

/// @file
/// SCOD (Sharma et al., "Sketching Curvature for Efficient Out-of-Distribution Detection"; reference §5.3)
/// on a skill's critics.
///
/// For each Q-head h, the Gauss-Newton matrix G_h = Σ_i J_iᵀ J_i of the head's parameter Jacobian
/// J_i = ∂Q_h(x_i)/∂θ over the calibration data is sketched: its top K = 50 eigenpairs (U, λ) come from a
/// randomised range finder with sketch size T = 6K + 4 = 304. The reference's SinglePassPCA reads the data
/// once; here two passes (range, then the T × T core, Halko et al. 2011) give the same factors more
/// accurately. The posterior predictive variance of a new input is the reference's
///   σ²(x) = prior · (‖J‖² − Σ_k D_k (u_kᵀ J)²),   D_k = λ_k / (1/prior + λ_k),   prior = 1,
/// and the skill's value is the min over the heads, so Q's std is that of the head attaining the min.
///
/// Cost: one Jacobian-times-U product per sample, P·K multiply-adds (P = 91 905 for 100-256-256-1, i.e.
/// about 15 rollout steps' worth). `jacobian_layers` < all restricts J to the last layers (documented
/// deviation, off by default).
///
/// Storage: the factors are 4.6 M floats per head, too many for the shipped library's 50 MB; they are
/// regenerated deterministically (seeded sketch, seeded data draw) and cached (ScodCache), never shipped.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stap_core/config.hpp"
#include "stap_nn/mlp.hpp"
#include "stap_nn/rollout.hpp"

namespace stap::nn {

struct ScodConfig {
  int num_eigs = 50;                  ///< K
  int sketch_size = 304;              ///< T (the reference's 6K + 4)
  double prior_scale = 1.0;
  int jacobian_layers = 0;            ///< last layers in J; 0: all (the reference)
  std::int64_t num_samples = 10000;   ///< calibration inputs (the reference reads 64 × 10 000)
  int batch_size = 64;
  std::int64_t seed = 0;

  template <class Archive>
  void serialize(Archive& a) {
    using config::Range;
    a.field("num_eigs", num_eigs, "eigenvectors kept (K)", Range(1, 4096));
    a.field("sketch_size", sketch_size, "sketch columns (T ≥ K)", Range(1, 16384));
    a.field("prior_scale", prior_scale, "prior variance scale", Range(1e-9, 1e9));
    a.field("jacobian_layers", jacobian_layers, "last layers in the Jacobian (0: all)", Range(0, 64));
    a.field("num_samples", num_samples, "calibration inputs", Range(1, 1e9));
    a.field("batch_size", batch_size, "inputs per sketch update", Range(1, 65536));
    a.field("seed", seed, "seed of the random sketch", Range(0, 9.2e18));
  }
};

/// One head's factors: U [P × K] (columns u_k) and λ [K], for the parameters from `first_parameter` on.
struct ScodFactors {
  Eigen::Index first_parameter = 0;
  MatrixF basis;       ///< P × K
  VectorF eigenvalues; ///< K, descending
};

/// Fits one head's factors on `inputs` (N × input_size). Deterministic for (network, inputs, config).
/// `progress(done, total)` is called after every batch of either pass.
/// @throws stap::InvalidArgumentError for K > T, T > P or an output size other than 1.
ScodFactors fit_scod(const MlpF& head, const MatrixF& inputs, const ScodConfig& config, ThreadPool* pool = nullptr,
                     const std::function<void(std::int64_t, std::int64_t)>& progress = {});

/// The SCOD uncertainty of a skill's critics (not owned; they must outlive it).
class ScodCritic : public QUncertainty {
 public:
  /// @throws stap::InvalidArgumentError unless there is one factor set per head, each fitting its head.
  ScodCritic(std::vector<const MlpF*> heads, std::vector<ScodFactors> factors, double prior_scale);
  ~ScodCritic() override;

  int input_size() const override;
  void reserve(Eigen::Index max_rows, int num_workers) override;
  /// mean = clamp(min_h Q_h, 0, 1); std = σ of the head attaining the min.
  void evaluate(const ConstRowMatrixRef<float>& inputs, float* mean, float* std, int worker) override;

  const std::vector<ScodFactors>& factors() const { return factors_; }

 private:
  struct Workspace;
  std::vector<const MlpF*> heads_;
  std::vector<ScodFactors> factors_;
  std::vector<VectorF> shrink_;  // D_k per head
  double prior_;
  std::vector<std::unique_ptr<Workspace>> workspaces_;
};

/// Saves/loads factors (float32 safetensors) keyed by `key` (e.g. the critic weights' checksum and the
/// config): load returns false when the file is missing or was made for another key.
void save_scod_factors(const std::string& path, const std::string& key, const std::vector<ScodFactors>& factors);
bool load_scod_factors(const std::string& path, const std::string& key, std::vector<ScodFactors>& factors);

}  // namespace stap::nn
