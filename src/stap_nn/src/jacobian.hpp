#pragma once

// Internal: per-sample parameter Jacobians of a scalar-output MLP, J[r, :] = ∂y(x_r)/∂θ[first:], laid out
// like Mlp::parameters() (per layer: W [out, in] row-major, then b). Layer l contributes δ_l ⊗ x_l and δ_l,
// with δ_last = 1 and δ_{l−1} = (δ_l · W_l) ⊙ 1[x_l > 0] (ReLU hidden layers).

#include "stap_nn/mlp.hpp"

namespace stap::nn::detail {

/// Buffers for rows ≤ max_rows; after reserve() jacobian_rows does not allocate.
struct JacobianWorkspace {
  MlpWorkspaceF forward;
  MatrixF delta[2];
  VectorF scratch;
  void reserve(const MlpArchitecture& architecture, Eigen::Index max_rows);
};

/// First layer and first parameter of J when it covers the last `layers` layers (0: all).
int jacobian_first_layer(const MlpArchitecture& architecture, int layers);

/// Writes rows × (num_parameters − first_parameter(first_layer)) into J (leading dimension ldj).
/// Precondition: a ReLU/identity MLP with one output; rows ≤ the reserved count.
void jacobian_rows(const MlpF& net, const ConstRowMatrixRef<float>& inputs, int first_layer, JacobianWorkspace& ws,
                   float* J, Eigen::Index ldj);

}  // namespace stap::nn::detail
