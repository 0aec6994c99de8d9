#include <gtest/gtest.h>

#include <memory>

#include "stap_core/environment.hpp"
#include "stap_core/errors.hpp"

namespace stap {
namespace {

// A minimal implementation: the interface is usable through a base pointer, and its defaults are sane.
class Constant : public SkillEnvironment {
 public:
  SkillEnvironmentInfo info() const override {
    SkillEnvironmentInfo i;
    i.skill = "constant";
    return i;
  }
  SkillObservation reset(std::uint64_t seed) override {
    SkillObservation o;
    o.dynamics_state[12] = static_cast<float>(seed % 7) / 10.0f;
    o.policy_state = o.dynamics_state;
    o.num_object_rows = 1;
    o.num_argument_rows = 1;
    active_ = true;
    return o;
  }
  ActionVector sample_heuristic_action() override { return ActionVector::Constant(0.5f); }
  SkillStepResult step(const ActionVector& a) override {
    if (!active_) throw FailedPreconditionError("step without reset");
    active_ = false;
    SkillStepResult r;
    r.reward = a[0] > 0 ? 1.0f : 0.0f;
    return r;
  }

 private:
  bool active_ = false;
};

TEST(SkillEnvironment, InterfaceAndDefaults) {
  std::unique_ptr<SkillEnvironment> env = std::make_unique<Constant>();
  EXPECT_EQ(kActionDimension, 4);
  const SkillEnvironmentInfo info = env->info();
  EXPECT_EQ(info.state_layout, kStateLayoutId);
  EXPECT_EQ(info.normalization.low, NormalizationTable::head().low);
  const SkillObservation o = env->reset(3);
  EXPECT_FLOAT_EQ(o.policy_state[12], 0.3f);
  EXPECT_EQ(env->step(env->sample_heuristic_action()).reward, 1.0f);
  EXPECT_THROW(env->step(ActionVector::Zero()), FailedPreconditionError);
  const SkillStepResult empty;
  EXPECT_TRUE(empty.failure.empty());
  EXPECT_TRUE(empty.next_dynamics_state.isZero());
}

}  // namespace
}  // namespace stap
