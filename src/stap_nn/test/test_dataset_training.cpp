// The dataset pipeline's training (issue 13 §3) on tiny synthetic shards: the schedule helpers, the split and
// the batches, the critic and actor learning the fixture's separable rule, bit-identical resumption after a
// kill, and the result loading through nn::SkillLibrary with the heads' spread as its uncertainty.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "dataset_fixture.hpp"
#include "stap_core/errors.hpp"
#include "stap_nn/dataset_actor.hpp"
#include "stap_nn/dataset_critic.hpp"
#include "stap_nn/dynamics_trainer.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/skill_dataset.hpp"
#include "stap_nn/skill_evaluation.hpp"
#include "stap_nn/skill_library.hpp"
#include "stap_nn/training_budget.hpp"

namespace stap::nn {
namespace {

using test::TempDir;

TEST(TrainingBudget, CosineScheduleByHand) {
  EXPECT_DOUBLE_EQ(cosine_learning_rate(1.0, 0.1, 10, 110, 0), 0.1);
  EXPECT_DOUBLE_EQ(cosine_learning_rate(1.0, 0.1, 10, 110, 9), 1.0);
  EXPECT_DOUBLE_EQ(cosine_learning_rate(1.0, 0.1, 10, 110, 10), 1.0);
  EXPECT_NEAR(cosine_learning_rate(1.0, 0.1, 10, 110, 60), 0.1 + 0.9 * 0.5, 1e-12);
  EXPECT_NEAR(cosine_learning_rate(1.0, 0.1, 10, 110, 110), 0.1, 1e-12);
  EXPECT_NEAR(cosine_learning_rate(1.0, 0.1, 10, 110, 500), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(cosine_learning_rate(2.0, 0.0, 10, 0, 50), 2.0);  // not planned yet: the base rate
}

TEST(TrainingBudget, PlanFitsStepsAndEvaluationsIntoTheBudget) {
  // 100 s left, 0.01 s a step plus 1 s per 100-step evaluation: 0.02 s a step → 5000 more steps.
  EXPECT_EQ(plan_steps(110, 10, 300, 0.01, 1.0, 100, 0), 300 + 5000);
  EXPECT_EQ(plan_steps(110, 10, 300, 0.01, 1.0, 100, 2000), 2000);
  EXPECT_EQ(plan_steps(5, 10, 300, 0.01, 1.0, 100, 0), 300);  // over budget: stop where it is
  EXPECT_EQ(plan_steps(0, 10, 300, 0.01, 1.0, 100, 777), 777);  // no budget: the cap
}

TEST(SkillDataset, SplitByScenesIsDeterministicAndKeepsScenesTogether) {
  std::vector<DatasetShard> shards(1);
  shards[0].info = test::synthetic_info("pick");
  shards[0].samples = test::synthetic_samples(4000, 5);
  // A second execution of every 10th scene: both must fall on one side.
  for (std::size_t i = 0; i < 4000; i += 10) shards[0].samples.push_back(shards[0].samples[i]);
  const SkillDataset d = skill_dataset_from_shards(shards, true);
  const DatasetSplit a = split_by_scene(d, 0.2, kSplitSalt), b = split_by_scene(d, 0.2, kSplitSalt);
  EXPECT_EQ(a.train, b.train);
  EXPECT_EQ(a.validation, b.validation);
  EXPECT_EQ(a.train.size() + a.validation.size(), 4400u);
  EXPECT_NEAR(double(a.validation.size()) / 4400.0, 0.2, 0.03);
  std::set<std::uint64_t> validation_scenes;
  for (auto i : a.validation) validation_scenes.insert(d.scene_seeds[static_cast<std::size_t>(i)]);
  for (auto i : a.train) EXPECT_EQ(validation_scenes.count(d.scene_seeds[static_cast<std::size_t>(i)]), 0u);
  EXPECT_THROW(split_by_scene(d, 1.0, kSplitSalt), InvalidArgumentError);
}

TEST(SkillDataset, CriticBatchesShuffleOnlyTheOtherObjects) {
  std::vector<DatasetShard> shards(1);
  shards[0].info = test::synthetic_info("pick");
  shards[0].samples = test::synthetic_samples(50, 6);
  const SkillDataset d = skill_dataset_from_shards(shards, false);
  std::vector<Eigen::Index> all(50);
  for (Eigen::Index i = 0; i < 50; ++i) all[static_cast<std::size_t>(i)] = i;
  Rng rng(3);
  MatrixF inputs, rewards;
  encode_critic_batch(d, all, 0, 50, &rng, inputs, rewards);
  bool some_moved = false;
  for (Eigen::Index i = 0; i < 50; ++i) {
    const int objects = d.num_object_rows[static_cast<std::size_t>(i)];
    // End effector and the two arguments in place; the action appended; the label copied.
    EXPECT_EQ(inputs.row(i).head(36), d.states.row(i).head(36));
    EXPECT_EQ(inputs.row(i).tail(4), d.actions.row(i));
    EXPECT_EQ(rewards(i, 0), d.rewards(i));
    // The other rows are a permutation of the original ones.
    std::multiset<float> before, after;
    for (int r = 3; r <= objects; ++r) {
      before.insert(d.states(i, r * 12));
      after.insert(inputs(i, r * 12));
      some_moved |= d.states(i, r * 12) != inputs(i, r * 12);
    }
    EXPECT_EQ(before, after);
  }
  EXPECT_TRUE(some_moved);
  EXPECT_THROW(successful_transitions(d), InvalidArgumentError);  // loaded without next states
}

TEST(SkillDataset, LoadsShardsInIndexOrderAndNamesADamagedOne) {
  TempDir dir;
  const auto stems = test::write_synthetic_dataset(dir.path(), "pick", 3, 40, 9);
  const SkillDataset d = load_skill_dataset(dir.path(), "pick", true);
  EXPECT_EQ(d.size(), 120);
  EXPECT_EQ(d.shards, stems);
  const auto second = test::synthetic_samples(40, derive_seed(9, 11, 1));
  EXPECT_EQ(d.states.row(40), second[0].transition.state);
  EXPECT_EQ(load_skill_dataset(dir.path(), "pick", false, 50).size(), 50);
  const ReplayBuffer successes = successful_transitions(d);
  EXPECT_EQ(static_cast<Eigen::Index>(successes.size()), d.successes());
  std::string bytes = read_file(stems[1] + ".safetensors");
  bytes[bytes.size() / 2] ^= 1;
  write_file_atomically(stems[1] + ".safetensors", bytes);
  try {
    load_skill_dataset(dir.path(), "pick", true);
    ADD_FAILURE() << "no error";
  } catch (const FileFormatError& e) {
    EXPECT_NE(std::string(e.what()).find(stems[1]), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_skill_dataset(dir.file("none"), "pick", true), FileFormatError);
}

DatasetCriticConfig tiny_critic(std::vector<int> hidden = {32, 32}) {
  DatasetCriticConfig c;
  c.hidden_sizes = std::move(hidden);
  c.batch_size = 128;
  c.learning_rate = 3e-3;
  c.warmup_steps = 20;
  c.time_budget_s = 0;
  c.max_steps = 1200;
  c.eval_every = 200;
  c.checkpoint_every = 200;
  c.patience = 0;
  c.num_threads = 1;
  return c;
}

SkillDataset synthetic_dataset(std::size_t n, std::uint64_t seed) {
  std::vector<DatasetShard> shards(1);
  shards[0].info = test::synthetic_info("pick");
  shards[0].samples = test::synthetic_samples(n, seed);
  return skill_dataset_from_shards(shards, true);
}

// One trained critic and actor shared by the tests that need them (training is the slow part).
class TrainedOnRule : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    data_ = new SkillDataset(synthetic_dataset(6000, 21));
    CriticTrainerOptions o;
    o.output_directory = dir_->file("critic");
    DatasetCriticTrainer critic(tiny_critic(), *data_, o);
    critic.train();
    critic_history_ = new std::vector<CriticEvaluationRecord>(critic.history());
    heads_ = new std::vector<MlpF>(load_dataset_critic(critic.model_stem(), data_->environment));
  }
  static void TearDownTestSuite() {
    delete heads_;
    delete critic_history_;
    delete data_;
    delete dir_;
  }
  static inline TempDir* dir_ = nullptr;
  static inline SkillDataset* data_ = nullptr;
  static inline std::vector<CriticEvaluationRecord>* critic_history_ = nullptr;
  static inline std::vector<MlpF>* heads_ = nullptr;
};

TEST_F(TrainedOnRule, CriticLearnsTheRuleWellAboveChance) {
  const auto& h = *critic_history_;
  ASSERT_GE(h.size(), 2u);
  EXPECT_EQ(h.front().step, 0);
  EXPECT_EQ(h.back().step, 1200);
  EXPECT_GT(h.back().validation_auroc, 0.97);
  EXPECT_LT(h.back().validation_ece, 0.1);
  EXPECT_LT(h.back().validation_loss, h.front().validation_loss);
  EXPECT_EQ(heads_->size(), 8u);
  // The CSV has a header and one row per evaluation.
  const std::string csv = read_file(dir_->file("critic/critic.csv"));
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), h.size() + 1);
  // The manifest records the deviations from the reference and the stop reason.
  const ModelManifest m = read_manifest(dir_->file("critic/critic"));
  EXPECT_EQ(m.kind, kDatasetCriticKind);
  EXPECT_TRUE(m.training.contains("deviations"));
  EXPECT_EQ(m.training.at("stop_reason"), "planned steps reached");
  EXPECT_NEAR(m.metrics.at("validation").at("validation_auroc").get<double>(), h.back().validation_auroc, 0.05);
}

TEST_F(TrainedOnRule, CriticHeadsPredictOnFreshData) {
  const SkillDataset fresh = synthetic_dataset(2000, 99);
  std::vector<Eigen::Index> all(2000);
  for (Eigen::Index i = 0; i < 2000; ++i) all[static_cast<std::size_t>(i)] = i;
  MatrixF inputs, rewards;
  Rng rng(1);
  encode_critic_batch(fresh, all, 0, all.size(), &rng, inputs, rewards);
  std::vector<double> q, spread, y;
  critic_heads_predict(*heads_, inputs, q, spread);
  for (Eigen::Index i = 0; i < rewards.rows(); ++i) y.push_back(rewards(i, 0));
  EXPECT_GT(auroc(q, y), 0.97);
  for (double s : spread) EXPECT_GE(s, 0.0);
}

DatasetActorConfig tiny_actor() {
  DatasetActorConfig c;
  c.hidden_sizes = {32, 32};
  c.learning_rate = 3e-3;
  c.temperature_learning_rate = 3e-3;
  c.time_budget_s = 0;
  c.max_steps = 800;
  c.eval_every = 200;
  c.checkpoint_every = 200;
  c.num_threads = 1;
  return c;
}

TEST_F(TrainedOnRule, ActorLearnsActionsTheRuleAccepts) {
  ActorTrainerOptions o;
  o.output_directory = dir_->file("actor");
  // The library expects 256-wide networks; this test checks learning only, so it reads the agent directly.
  DatasetActorTrainer actor(tiny_actor(), *data_, *heads_, o);
  const double before = actor.validation_q();
  actor.train();
  ASSERT_TRUE(actor.finished());
  EXPECT_GT(actor.validation_q(), before);
  EXPECT_GT(actor.validation_q(), 0.85);
  // The deterministic actions satisfy the true rule on the validation states.
  MatrixF actions;
  actor.agent().act(actor.validation_states(), true, nullptr, actions);
  int ok = 0;
  for (Eigen::Index i = 0; i < actions.rows(); ++i) {
    ok += test::synthetic_success(actor.validation_states().row(i), actions.row(i));
  }
  EXPECT_GT(double(ok) / double(actions.rows()), 0.9);
  EXPECT_TRUE(std::filesystem::exists(dir_->file("actor/sac.safetensors")));
  EXPECT_TRUE(std::filesystem::exists(dir_->file("actor/actor.csv")));
  // The critic was frozen.
  for (int h = 0; h < 8; ++h) EXPECT_EQ(actor.agent().critic(h).parameters(), (*heads_)[static_cast<std::size_t>(h)].parameters());
}

TEST_F(TrainedOnRule, ActorResumesBitIdentically) {
  DatasetActorConfig c = tiny_actor();
  c.max_steps = 100;
  c.eval_every = 30;
  c.checkpoint_every = 30;
  ActorTrainerOptions a, b;
  a.output_directory = dir_->file("actor_a");
  b.output_directory = dir_->file("actor_b");
  DatasetActorTrainer(c, *data_, *heads_, a).train();
  {
    DatasetActorTrainer killed(c, *data_, *heads_, b);
    killed.train(75);  // "killed" at 75: the checkpoint at 60 is what survives
  }
  DatasetActorTrainer resumed(c, *data_, *heads_, b);
  ASSERT_TRUE(resumed.resume());
  EXPECT_EQ(resumed.step(), 60);
  resumed.train();
  EXPECT_EQ(read_file(dir_->file("actor_a/sac.safetensors")), read_file(dir_->file("actor_b/sac.safetensors")));
}

TEST(DatasetCritic, ResumesBitIdenticallyAfterAKill) {
  TempDir dir;
  const SkillDataset data = synthetic_dataset(1500, 4);
  DatasetCriticConfig c = tiny_critic({16, 16});
  c.max_steps = 100;
  c.eval_every = 20;
  c.checkpoint_every = 40;
  c.patience = 3;
  CriticTrainerOptions a, b;
  a.output_directory = dir.file("a");
  b.output_directory = dir.file("b");
  DatasetCriticTrainer whole(c, data, a);
  whole.train();
  {
    DatasetCriticTrainer killed(c, data, b);
    killed.train(70);  // the checkpoint at 40 survives
  }
  DatasetCriticTrainer resumed(c, data, b);
  ASSERT_TRUE(resumed.resume());
  EXPECT_EQ(resumed.step(), 40);
  resumed.train();
  EXPECT_EQ(resumed.stop_reason(), whole.stop_reason());
  EXPECT_EQ(resumed.step(), whole.step());
  EXPECT_EQ(read_file(dir.file("a/critic.safetensors")), read_file(dir.file("b/critic.safetensors")));
  ASSERT_EQ(resumed.history().size(), whole.history().size());
  for (std::size_t i = 0; i < whole.history().size(); ++i) {
    EXPECT_EQ(resumed.history()[i].validation_loss, whole.history()[i].validation_loss);
  }
  // Another config cannot resume that run.
  DatasetCriticConfig other = c;
  other.batch_size = 64;
  DatasetCriticTrainer refused(other, data, b);
  EXPECT_THROW(refused.resume(), FailedPreconditionError);
}

TEST(DatasetCritic, EarlyStoppingKeepsTheBestValidationModel) {
  TempDir dir;
  const SkillDataset data = synthetic_dataset(800, 8);
  DatasetCriticConfig c = tiny_critic({16, 16});
  c.learning_rate = 0.3;  // diverges after a few steps, so validation stops improving
  c.max_epochs = 1000;
  c.max_steps = 2000;
  c.eval_every = 10;
  c.patience = 2;
  CriticTrainerOptions o;
  o.output_directory = dir.path();
  DatasetCriticTrainer t(c, data, o);
  t.train();
  EXPECT_NE(t.stop_reason().find("early stopping"), std::string::npos) << t.stop_reason();
  EXPECT_LT(t.step(), 2000);
  double best = 1e300;
  for (const auto& r : t.history()) best = std::min(best, r.validation_loss);
  const ModelManifest m = read_manifest(dir.file("critic"));
  EXPECT_DOUBLE_EQ(m.metrics.at("validation").at("validation_loss").get<double>(), best);
}

TEST(DatasetCritic, RefusesASplitWithoutValidationScenes) {
  const SkillDataset data = synthetic_dataset(3, 2);
  DatasetCriticConfig c = tiny_critic();
  c.validation_fraction = 0.0;
  CriticTrainerOptions o;
  o.output_directory = "/nonexistent";
  EXPECT_THROW(DatasetCriticTrainer(c, data, o), InvalidArgumentError);
}

TEST(DatasetLibrary, LoadsThroughTheSkillLibraryWithTheHeadsAsUncertainty) {
  TempDir dir;
  const SkillDataset data = synthetic_dataset(600, 12);
  DatasetCriticConfig c = tiny_critic({256, 256});
  c.max_steps = 4;
  c.eval_every = 2;
  CriticTrainerOptions co;
  co.output_directory = dir.file("run/critic");
  DatasetCriticTrainer critic(c, data, co);
  critic.train();
  const auto heads = load_dataset_critic(critic.model_stem(), data.environment);
  DatasetActorConfig ac = tiny_actor();
  ac.hidden_sizes = {256, 256};
  ac.max_steps = 4;
  ac.eval_every = 2;
  ActorTrainerOptions ao;
  ao.output_directory = dir.file("library/pick");
  DatasetActorTrainer(ac, data, heads, ao).train();
  DynamicsConfig dc;
  dc.training.train_steps = 4;
  dc.training.eval_every = 2;
  dc.training.checkpoint_every = 2;
  DynamicsTrainingOptions dyn;
  dyn.output_directory = dir.file("library/pick");
  train_dynamics(dc, successful_transitions(data), data.environment, dyn);

  SkillLibraryOptions options;
  options.skills = {"pick"};
  options.uncertainty = LibraryUncertainty::kCriticHeads;
  const auto library = SkillLibrary::load(dir.file("library"), options);
  const LibrarySkill& pick = library->skill("pick");
  EXPECT_EQ(pick.rollout.critics.size(), 8u);
  ASSERT_NE(pick.rollout.uncertainty, nullptr);
  // Without an ensemble file, asking for the ensemble gives the heads too.
  options.uncertainty = LibraryUncertainty::kEnsemble;
  EXPECT_EQ(SkillLibrary::load(dir.file("library"), options)->skill("pick").rollout.critics.size(), 8u);
}

}  // namespace
}  // namespace stap::nn
