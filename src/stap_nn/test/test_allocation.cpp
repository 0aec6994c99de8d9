// The hot path does not allocate: after a warm-up call, forward and backward of the reference-sized networks
// (any batch up to the reserved one, with and without the thread pool) make no heap allocation at all. This
// executable counts allocations with malloc_counter.hpp.

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "stap_nn/mlp.hpp"
#include "stap_nn/random.hpp"

// After every header: its definitions of malloc and friends must follow the system declarations.
#include "malloc_counter.hpp"

namespace stap::nn {
namespace {

MatrixF random_input(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  MatrixF m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<float>(uniform(rng, -0.5, 0.5));
  return m;
}

TEST(HotPath, ForwardAndBackwardDoNotAllocate) {
  Rng rng(0);
  MlpArchitecture critic;
  critic.input_size = 100;
  critic.hidden_sizes = {256, 256};
  critic.output_size = 1;
  MlpArchitecture actor = critic;
  actor.input_size = 96;
  actor.output_size = 8;
  ThreadPool pool(2);
  for (const MlpArchitecture& a : {critic, actor}) {
    MlpF net(a);
    net.initialize_orthogonal(rng);
    MlpWorkspaceF ws;
    ws.reserve(a, 4096, 2);
    for (Eigen::Index batch : {1, 2, 64, 256, 1024, 4096}) {
      const MatrixF x = random_input(batch, a.input_size, rng);
      const MatrixF g = random_input(batch, a.output_size, rng);
      for (ThreadPool* p : {static_cast<ThreadPool*>(nullptr), &pool}) {
        // One warm-up round (lazy statics such as Eigen's cache-size query), then count.
        net.forward(x, ws, p);
        net.backward(g, ws, BackwardOptions{true, true}, p);
        const long before = stap_test::allocations();
        for (int rep = 0; rep < 3; ++rep) {
          net.forward(x, ws, p);
          net.backward(g, ws, BackwardOptions{true, true}, p);
          net.input_gradient(g, ws, p);
        }
        EXPECT_EQ(stap_test::allocations() - before, 0)
            << a.to_string() << " batch " << batch << (p ? " with 2 threads" : " inline");
      }
    }
  }
}

TEST(HotPath, CounterSeesAllocations) {
  const long before = stap_test::allocations();
  MatrixF big(512, 512);
  big.setZero();
  EXPECT_GT(stap_test::allocations() - before, 0);
}

}  // namespace
}  // namespace stap::nn
