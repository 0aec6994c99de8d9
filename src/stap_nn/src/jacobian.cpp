#include "jacobian.hpp"

#include <algorithm>

#include "gemm.hpp"
#include "stap_core/errors.hpp"

namespace stap::nn::detail {

using Eigen::Index;

void JacobianWorkspace::reserve(const MlpArchitecture& a, Index max_rows) {
  forward.reserve(a, max_rows, 1);
  Index widest = a.input_size, need = 0;
  for (int l = 0; l < a.num_layers(); ++l) {
    widest = std::max<Index>(widest, a.layer_outputs(l));
    const Index in = a.layer_inputs(l), out = a.layer_outputs(l);
    need = std::max({need, gemm_scratch_size<float>(max_rows, in, out), out * (max_rows + in) + 64});
  }
  for (MatrixF& d : delta) {
    if (d.rows() < max_rows || d.cols() < widest) d.resize(max_rows, widest);
  }
  if (scratch.size() < need) scratch.resize(need);
}

int jacobian_first_layer(const MlpArchitecture& a, int layers) {
  if (layers < 0 || layers > a.num_layers()) {
    throw InvalidArgumentError("Jacobian over " + std::to_string(layers) + " layers of MLP " + a.to_string());
  }
  return layers == 0 ? 0 : a.num_layers() - layers;
}

void jacobian_rows(const MlpF& net, const ConstRowMatrixRef<float>& inputs, int first_layer, JacobianWorkspace& ws,
                   float* J, Index ldj) {
  const MlpArchitecture& a = net.architecture();
  const Index rows = inputs.rows();
  const Index first = a.weight_offset(first_layer);
  net.forward(inputs, ws.forward, nullptr);
  int cur = 0;
  MatrixF* delta = &ws.delta[cur];
  delta->topRows(rows).col(0).setOnes();
  for (int l = a.num_layers() - 1; l >= first_layer; --l) {
    const Index in = a.layer_inputs(l), out = a.layer_outputs(l);
    const float* x = l == 0 ? inputs.data() : ws.forward.activation(l - 1).data();
    const Index ldx = l == 0 ? inputs.outerStride() : in;
    const Index w0 = a.weight_offset(l) - first, b0 = a.bias_offset(l) - first;
    for (Index r = 0; r < rows; ++r) {
      const float* d = delta->data() + r * delta->cols();
      const float* xr = x + r * ldx;
      float* jr = J + r * ldj;
      for (Index o = 0; o < out; ++o) {
        float* jw = jr + w0 + o * in;
        for (Index i = 0; i < in; ++i) jw[i] = d[o] * xr[i];
        jr[b0 + o] = d[o];
      }
    }
    if (l == first_layer) break;
    // δ_{l−1} = (δ_l · W_l) ⊙ 1[x_l > 0], x_l being layer l−1's ReLU output.
    MatrixF* prev = &ws.delta[1 - cur];
    for (Index r = 0; r < rows; ++r) std::fill_n(prev->data() + r * prev->cols(), in, 0.0f);
    const float* W = net.parameters().data() + a.weight_offset(l);
    gemm_add<false, false>(rows, in, out, delta->data(), delta->cols(), W, in, prev->data(), prev->cols(),
                           ws.scratch.data(), ws.scratch.size());
    for (Index r = 0; r < rows; ++r) {
      float* p = prev->data() + r * prev->cols();
      const float* xr = x + r * ldx;
      for (Index i = 0; i < in; ++i) p[i] = xr[i] > 0.0f ? p[i] : 0.0f;
    }
    cur = 1 - cur;
    delta = prev;
  }
}

}  // namespace stap::nn::detail
