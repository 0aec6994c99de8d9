#pragma once

// Internal: C += op(A) · op(B) on row-major storage through Eigen's GEMM kernels, with the packing buffers
// supplied by the caller so that the hot path never allocates (Eigen's public product API allocates its
// packing buffers on every call once they exceed EIGEN_STACK_ALLOCATION_LIMIT). Vector-shaped products go
// through Eigen's public API, which dispatches them to GEMV without allocating.
//
// This uses Eigen::internal (general_matrix_matrix_product, level3_blocking, computeProductBlockingSizes),
// checked against Eigen 3.4, the version Debian 12 ships. Other versions take the public-API fallback.

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <type_traits>

#ifndef STAP_NN_EIGEN_INTERNAL_GEMM  // -DSTAP_NN_EIGEN_INTERNAL_GEMM=0 forces the public API
#if EIGEN_VERSION_AT_LEAST(3, 4, 0) && !EIGEN_VERSION_AT_LEAST(3, 5, 0)
#define STAP_NN_EIGEN_INTERNAL_GEMM 1
#else
#define STAP_NN_EIGEN_INTERNAL_GEMM 0
#endif
#endif

namespace stap::nn::detail {

using Index = Eigen::Index;

/// Scalars needed for the packing buffers of one m×n×k product (rounded to whole cache lines).
template <typename Scalar>
Index gemm_scratch_size(Index m, Index n, Index k) {
#if STAP_NN_EIGEN_INTERNAL_GEMM
  // The row-major product runs as the column-major product of the transposes: rows ↔ cols.
  Index kc = k, mc = n, nc = m;
  Eigen::internal::computeProductBlockingSizes<Scalar, Scalar, 1, Index>(kc, mc, nc, Index(1));
  const Index per_line = 64 / static_cast<Index>(sizeof(Scalar));
  const Index a = (kc * mc + per_line - 1) / per_line * per_line;
  const Index b = (kc * nc + per_line - 1) / per_line * per_line;
  return a + b + per_line;
#else
  (void)m; (void)n; (void)k;
  return 0;
#endif
}

#if STAP_NN_EIGEN_INTERNAL_GEMM
template <typename Scalar>
class ScratchBlocking : public Eigen::internal::level3_blocking<Scalar, Scalar> {
 public:
  /// Uses `scratch` (aligned to 64 bytes, `capacity` scalars) if it is big enough; else leaves the buffers
  /// null so that Eigen allocates them (never the case when the caller sized scratch by gemm_scratch_size).
  ScratchBlocking(Index m, Index n, Index k, Scalar* scratch, Index capacity) {
    Index kc = k, mc = n, nc = m;
    Eigen::internal::computeProductBlockingSizes<Scalar, Scalar, 1, Index>(kc, mc, nc, Index(1));
    this->m_kc = kc;
    this->m_mc = mc;
    this->m_nc = nc;
    const Index per_line = 64 / static_cast<Index>(sizeof(Scalar));
    const Index a = (kc * mc + per_line - 1) / per_line * per_line;
    if (scratch != nullptr && a + kc * nc <= capacity) {
      this->m_blockA = scratch;
      this->m_blockB = scratch + a;
    }
  }
};
#endif

/// C[m×n] += op(A)[m×k] · op(B)[k×n]; every matrix row-major with the given leading dimension (row stride).
/// op(A) = A (A stored m×k) or Aᵀ (A stored k×m), likewise B.
template <bool TransA, bool TransB, typename Scalar>
void gemm_add(Index m, Index n, Index k, const Scalar* A, Index lda, const Scalar* B, Index ldb, Scalar* C, Index ldc,
              Scalar* scratch, Index scratch_capacity) {
  if (m == 0 || n == 0 || k == 0) return;
  using RowM = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using ColM = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
  using AType = std::conditional_t<TransA, ColM, RowM>;
  using BType = std::conditional_t<TransB, ColM, RowM>;
  using Stride = Eigen::OuterStride<>;
#if STAP_NN_EIGEN_INTERNAL_GEMM
  if (m > 1 && n > 1) {
    ScratchBlocking<Scalar> blocking(m, n, k, scratch, scratch_capacity);
    Eigen::internal::general_matrix_matrix_product<Index, Scalar, TransA ? Eigen::ColMajor : Eigen::RowMajor, false,
                                                   Scalar, TransB ? Eigen::ColMajor : Eigen::RowMajor, false,
                                                   Eigen::RowMajor, 1>::run(m, n, k, A, lda, B, ldb, C, 1, ldc,
                                                                            Scalar(1), blocking, nullptr);
    return;
  }
#else
  (void)scratch; (void)scratch_capacity;
#endif
  Eigen::Map<const AType, 0, Stride> a(A, m, k, Stride(lda));
  Eigen::Map<const BType, 0, Stride> b(B, k, n, Stride(ldb));
  Eigen::Map<RowM, 0, Stride> c(C, m, n, Stride(ldc));
  c.noalias() += a * b;
}

}  // namespace stap::nn::detail
