// skill_server's services in-process: the rollout equals the library's reference rollout on the converted
// scene, the policy rollout and PolicyAction agree, bad input is rejected naming the field, and a library
// whose manifest does not match is refused with the reason, and the uncertainty model is chosen by name.

#include <gtest/gtest.h>

#include <cmath>

#include "library_fixture.hpp"
#include "skill_server/conversions.hpp"
#include "skill_server/skill_service.hpp"
#include "stap_core/errors.hpp"
#include "stap_core/normalization.hpp"
#include "stap_nn/file_io.hpp"

namespace skill_server {
namespace {

namespace msg = stap::msg;

SkillServerConfig config_for(const std::string& name) {
  SkillServerConfig c;
  c.library_directory = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(c.library_directory);
  test::write_library(c.library_directory);
  c.max_batch = 5000;
  return c;
}

TEST(SkillService, RolloutEqualsTheReferenceComputation) {
  SkillService service(config_for("lib_rollout"));
  const msg::RolloutRequest request = test::rollout_request(300, 3);
  const msg::RolloutReply reply = service.rollout(request);
  ASSERT_EQ(reply.log_success().size(), 300u);
  ASSERT_EQ(reply.q_mean().size(), 600u);
  ASSERT_EQ(reply.best().size(), 3u);
  ASSERT_EQ(reply.best_states().size(), 9u);

  // The same problem by hand: scene rows normalised, pick(hook=3, table=1), pull(red_box=2, hook=3).
  auto library = stap::nn::SkillLibrary::load(config_for("lib_rollout_ref").library_directory);
  const Scene scene = scene_from_message(request.initial_state(), "s");
  stap::nn::RolloutProblem p;
  const auto n = stap::normalize(scene.observation, stap::NormalizationTable::head(), 4);
  p.initial_state = Eigen::Map<const stap::StateVector>(n.data());
  p.num_object_rows = 3;
  p.steps = {{&library->skill("pick").rollout, {3, 1}}, {&library->skill("pull").rollout, {2, 3}}};
  stap::nn::RolloutResult ref;
  stap::nn::reference_rollout(p, 300, request.actions().data(), ref);
  for (int b = 0; b < 300; ++b) EXPECT_NEAR(reply.log_success()[b], ref.log_success(b), 2e-4) << b;
  const int best = static_cast<int>(reply.best()[0]);
  for (int b = 0; b < 300; ++b) EXPECT_LE(reply.log_success()[b], reply.log_success()[best]);
  // The first predicted state is the initial one, in physical units, names kept.
  EXPECT_NEAR(reply.best_states()[0].objects()[1].position().x(), 0.5, 1e-6);
  EXPECT_EQ(reply.best_states()[2].objects()[2].name(), "hook");
}

TEST(SkillService, PolicyRolloutAndPolicyActionAgree) {
  SkillService service(config_for("lib_policy"));
  msg::RolloutRequest request = test::rollout_request(4, 1);
  request.action_source(msg::ROLLOUT_ACTIONS_POLICY);
  request.actions({});
  const msg::RolloutReply reply = service.rollout(request);
  ASSERT_EQ(reply.actions().size(), 2u * 4 * 4);
  msg::PolicyActionRequest pa;
  pa.state(test::scene());
  pa.call(test::call("pick", {"hook", "table"}));
  const msg::PolicyActionReply action = service.policy_action(pa);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(action.action()[i], reply.actions()[i], 1e-5);
  EXPECT_NEAR(action.q_value(), reply.q_mean()[0], 1e-5);
  const msg::SkillLibraryInfo info = service.info();
  ASSERT_EQ(info.skills().size(), 4u);
  EXPECT_EQ(info.skills()[3].name(), "push");
  EXPECT_EQ(info.skills()[3].argument_types().size(), 3u);
}

TEST(SkillService, RejectsBadInputNamingTheField) {
  SkillService service(config_for("lib_bad"));
  auto expect_bad = [&](const msg::RolloutRequest& r, const std::string& text) {
    try {
      service.rollout(r);
      ADD_FAILURE() << "accepted; expected an error about " << text;
    } catch (const stap::InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  msg::RolloutRequest r = test::rollout_request(10);
  r.skeleton()[1].skill("fly");
  expect_bad(r, "unknown skill 'fly'");
  r = test::rollout_request(10);
  r.skeleton()[0].arguments({"hook"});
  expect_bad(r, "pick takes 2 arguments, got 1");
  r = test::rollout_request(10);
  r.skeleton()[1].arguments({"red_box", "spoon"});
  expect_bad(r, "no object 'spoon'");
  r = test::rollout_request(10);
  r.initial_state().objects()[1].position().y(std::nan(""));
  expect_bad(r, "initial_state.objects[1].position is not finite");
  r = test::rollout_request(10);
  r.actions()[7] = std::nanf("");
  expect_bad(r, "actions[7]");
  r = test::rollout_request(10);
  r.actions().pop_back();
  expect_bad(r, "actions has 79 values");
  r = test::rollout_request(10);
  r.batch(6000);
  expect_bad(r, "batch 6000 is outside 1..5000");
  r = test::rollout_request(10, 11);
  expect_bad(r, "top_k 11");
  r = test::rollout_request(10);
  r.uncertainty(true);
  expect_bad(r, "no uncertainty model");
  msg::PolicyActionRequest pa;
  pa.state(test::scene());
  pa.call(test::call("push", {"red_box"}));
  EXPECT_THROW(service.policy_action(pa), stap::InvalidArgumentError);
  // Still serving.
  EXPECT_EQ(service.rollout(test::rollout_request(10)).log_success().size(), 10u);
}

TEST(SkillService, RefusesAMismatchedLibraryWithTheReason) {
  SkillServerConfig c;
  c.library_directory = ::testing::TempDir() + "/lib_mismatch";
  std::filesystem::remove_all(c.library_directory);
  test::write_library(c.library_directory, stap::NormalizationTable::paper_era());
  try {
    SkillService service(c);
    ADD_FAILURE() << "loaded a mismatched library";
  } catch (const stap::nn::ModelMismatchError& e) {
    EXPECT_NE(std::string(e.what()).find("normali"), std::string::npos) << e.what();
  }
  c.library_directory = ::testing::TempDir() + "/no_such_library";
  EXPECT_ANY_THROW(SkillService{c});
}

// The uncertainty model is chosen by name: an unknown one is a ConfigError listing the four; scod on a
// library without calibration subsets says how to draw them.
TEST(SkillService, UncertaintyIsChosenByName) {
  SkillServerConfig c;
  try {
    stap::config::load_config(YAML::Load("uncertainty: scod_ensemble"), c);
    ADD_FAILURE() << "an unknown uncertainty model was accepted";
  } catch (const stap::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("critic_heads"), std::string::npos) << e.what();
  }
  stap::config::load_config(YAML::Load("uncertainty: scod"), c);
  EXPECT_EQ(c.uncertainty, "scod");
  SkillServerConfig scod = config_for("lib_no_calibration");
  scod.uncertainty = "scod";
  scod.scod_cache = ::testing::TempDir() + "/scod_cache";
  try {
    SkillService service(scod);
    ADD_FAILURE() << "SCOD loaded without a calibration subset";
  } catch (const stap::nn::FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("--method scod"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace skill_server
