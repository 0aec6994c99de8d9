// The action-vector boundary shared by every environment and task simulator.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "stap_core/errors.hpp"
#include "stap_sim/action_vector.hpp"

namespace stap::sim {
namespace {

TEST(ActionVector, CheckedActionKeepsEveryComponentInRange) {
  ActionVector v;
  v << -1.0f, 0.25f, 0.0f, 1.0f;
  const Action a = checked_action(v);
  for (int i = 0; i < kActionDimension; ++i) EXPECT_FLOAT_EQ(static_cast<float>(a[static_cast<std::size_t>(i)]), v[i]);
  EXPECT_EQ(to_action_vector(a), v);
}

TEST(ActionVector, CheckedActionNamesTheBadComponentAndTheContext) {
  const float bad[] = {1.0001f, -2.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()};
  for (const float b : bad) {
    ActionVector v = ActionVector::Zero();
    v[2] = b;
    try {
      checked_action(v, "pick(hook, table)");
      FAIL() << "accepted " << b;
    } catch (const InvalidArgumentError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("pick(hook, table): action[2] = ", 0), 0u) << e.what();
    }
  }
}

TEST(ActionVector, FailureTextIsEmptyOnSuccessAndNamesTheReason) {
  PrimitiveResult ok;
  EXPECT_EQ(failure_text(ok), "");
  PrimitiveResult failed;
  failed.failure = FailureReason::kNotHolding;
  EXPECT_EQ(failure_text(failed), to_string(FailureReason::kNotHolding));
  failed.message = "hook";
  EXPECT_EQ(failure_text(failed), std::string(to_string(FailureReason::kNotHolding)) + ": hook");
}

}  // namespace
}  // namespace stap::sim
