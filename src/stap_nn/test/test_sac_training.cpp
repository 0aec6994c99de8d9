// SAC end to end on the toy contextual bandit: it learns the known optimum, Q calibrates, and a run killed
// between checkpoints resumes to exactly the numbers of an uninterrupted run.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include "stap_nn/file_io.hpp"
#include "stap_nn/sac.hpp"
#include "stap_nn/skill_evaluation.hpp"
#include "stap_nn/toy_environment.hpp"

namespace stap::nn {
namespace {

class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = (std::filesystem::temp_directory_path() / ("stap_sac_" + tag + "_" + std::to_string(::getpid()))).string();
    std::filesystem::remove_all(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Small networks and batches so that the test runs in seconds; the algorithm is the full one.
SacConfig bandit_config() {
  SacConfig c;
  c.actor_hidden_sizes = {64, 64};
  c.critic_hidden_sizes = {64, 64};
  c.batch_size = 128;
  c.actor_learning_rate = 1e-3;
  c.critic_learning_rate = 1e-3;
  c.temperature_learning_rate = 1e-3;
  c.replay_capacity = 20000;
  c.warmup_episodes = 1000;
  c.train_steps = 8000;
  c.eval_every = 2000;
  c.eval_episodes = 200;
  c.checkpoint_every = 4000;
  c.log_every = 500;
  c.seed = 1;
  return c;
}

TEST(SacTraining, LearnsTheContextualBanditOptimum) {
  TempDir dir("bandit");
  ToyBanditEnvironment env;
  SacTrainerOptions options;
  options.output_directory = dir.path();
  int progress_calls = 0;
  options.on_progress = [&](const TrainingProgress& p) {
    ++progress_calls;
    EXPECT_GE(p.eta_seconds, 0.0);
  };
  // The held-out test of stap_train: deterministic success and Q calibration on planner-like actions.
  SkillEvaluationConfig test_config;
  test_config.episodes = 200;
  options.final_metrics = [&](SacAgent& agent) {
    ToyBanditEnvironment test_env;
    return evaluate_skill(agent, test_env, test_config, 1).to_json();
  };
  options.training_notes["note"] = "bandit";
  SacTrainer trainer(bandit_config(), env, options);
  EXPECT_FALSE(trainer.resume());
  trainer.train();
  ASSERT_EQ(trainer.step(), 8000);
  EXPECT_EQ(trainer.episodes(), 9000);
  EXPECT_GT(progress_calls, 10);

  const EvaluationRecord& last = trainer.evaluations().back();
  EXPECT_GE(last.success_rate, 0.95) << "deterministic policy success on the evaluation episodes";
  EXPECT_LT(last.calibration_error, 0.15) << "mean Q vs success rate";
  EXPECT_LT(last.brier, 0.05) << "mean (Q - reward)^2";
  // It learned: the first evaluation was far worse.
  EXPECT_LT(trainer.evaluations().front().success_rate, last.success_rate);

  // The deterministic policy sits on the optimum, and Q is ≈ 1 there and ≈ 0 far from it.
  SacAgent& agent = trainer.agent();
  ToyBanditEnvironment probe;
  double worst = 0, mean_error = 0, q_at_optimum = 0, q_far = 0;
  const int n = 200;
  MatrixF state(1, kStateDimension), best(1, kActionDimension), far(1, kActionDimension), q;
  for (int j = 0; j < n; ++j) {
    const SkillObservation obs = probe.reset(1000000 + j);
    const ActionVector a = agent.act(obs.policy_state, true, nullptr);
    const ActionVector opt = probe.optimal_action(obs.dynamics_state);
    const double error = (a - opt).cwiseAbs().maxCoeff();
    worst = std::max(worst, error);
    mean_error += error / n;
    state.row(0) = obs.policy_state;
    for (int i = 0; i < kActionDimension; ++i) best(0, i) = far(0, i) = opt[i];
    agent.q_values(state, best, q);
    q_at_optimum += q(0, 0) / n;
    // Half a unit off in one component: outside the tolerance.
    far(0, 0) = opt[0] > 0 ? opt[0] - 0.5f : opt[0] + 0.5f;
    agent.q_values(state, far, q);
    q_far += q(0, 0) / n;
  }
  EXPECT_LT(worst, 0.2) << "largest |tanh(mu(s)) - f(s)| over 200 contexts (the tolerance is 0.2)";
  EXPECT_LT(mean_error, 0.08);
  EXPECT_GT(q_at_optimum, 0.8);
  EXPECT_LT(q_far, 0.2);
  EXPECT_GT(q_at_optimum - q_far, 0.6);

  // The run left its files: logs, model, replay buffer; the model loads and acts the same.
  for (const char* f : {"train.csv", "eval.csv", "model.safetensors", "model.json", "replay.safetensors",
                        "checkpoint.safetensors"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() + "/" + f)) << f;
  }
  SacAgent loaded(bandit_config(), 999);
  const ModelManifest manifest = load_sac_model(trainer.model_stem(), env.info(), loaded);
  EXPECT_EQ(manifest.skill, "toy_bandit");
  EXPECT_EQ(manifest.training.at("steps").get<std::int64_t>(), 8000);
  EXPECT_EQ(manifest.metrics.at("evaluation").at("success_rate").get<double>(), last.success_rate);
  EXPECT_EQ(manifest.training.at("note").get<std::string>(), "bandit");
  const Json& test = manifest.metrics.at("test");
  EXPECT_EQ(test.at("episodes").get<std::int64_t>(), 200);
  EXPECT_GE(test.at("success_rate").get<double>(), 0.95);
  const Json& planner_like = test.at("planner_like");
  EXPECT_LT(planner_like.at("success_rate").get<double>(), 0.5) << "noisy actions fail often";
  EXPECT_GT(planner_like.at("auroc").get<double>(), 0.85);
  EXPECT_LT(planner_like.at("ece").get<double>(), 0.1);
  EXPECT_TRUE(loaded.actor().parameters() == agent.actor().parameters());
  const ReplayBuffer replay = ReplayBuffer::load(dir.path() + "/replay.safetensors");
  EXPECT_TRUE(replay == trainer.replay_buffer());
  EXPECT_EQ(replay.size(), 9000u);
}

SacConfig resume_config() {
  SacConfig c;
  c.actor_hidden_sizes = {16, 16};
  c.critic_hidden_sizes = {16, 16};
  c.batch_size = 32;
  c.replay_capacity = 150;  // the ring wraps before the kill
  c.warmup_episodes = 50;
  c.train_steps = 200;
  c.eval_every = 30;
  c.eval_episodes = 20;
  c.checkpoint_every = 60;
  c.log_every = 7;  // log rows straddle checkpoints: the partial averages must survive too
  c.seed = 5;
  return c;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> lines;
  std::string text = read_file(path), line;
  for (char ch : text) {
    if (ch == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line += ch;
    }
  }
  return lines;
}

TEST(SacTraining, ResumesAfterAKillWithTheSameNumbers) {
  ToyBanditEnvironment env;
  // The uninterrupted run.
  TempDir straight_dir("straight");
  SacTrainerOptions straight_options;
  straight_options.output_directory = straight_dir.path();
  SacTrainer straight(resume_config(), env, straight_options);
  straight.train();

  // The same run, killed (SIGKILL, in a child process) at step 150: the last checkpoint is at step 120.
  TempDir killed_dir("killed");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    SacTrainerOptions o;
    o.output_directory = killed_dir.path();
    o.save_replay_buffer = false;
    o.after_step = [](std::int64_t step) {
      if (step == 150) ::kill(::getpid(), SIGKILL);
    };
    ToyBanditEnvironment child_env;
    SacTrainer t(resume_config(), child_env, o);
    t.train();
    ::_exit(3);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
  // A torn temporary of a checkpoint being written when the process died is left over; it must not matter.
  write_file_atomically(killed_dir.path() + "/checkpoint.safetensors.tmp.12345", "half a checkpoint");
  // The logs of the dead process ran ahead of its checkpoint.
  EXPECT_GT(read_lines(killed_dir.path() + "/train.csv").size(), 120u / 7 + 1);

  SacTrainerOptions resume_options;
  resume_options.output_directory = killed_dir.path();
  SacTrainer resumed(resume_config(), env, resume_options);
  ASSERT_TRUE(resumed.resume());
  EXPECT_EQ(resumed.step(), 120);
  EXPECT_EQ(resumed.episodes(), 170);
  // Resuming rewrote the logs back to the checkpoint.
  EXPECT_EQ(read_lines(killed_dir.path() + "/train.csv").size(), 1u + 120 / 7);
  resumed.train();

  EXPECT_EQ(resumed.step(), straight.step());
  ASSERT_EQ(resumed.evaluations().size(), straight.evaluations().size());
  for (std::size_t i = 0; i < straight.evaluations().size(); ++i) {
    EXPECT_TRUE(resumed.evaluations()[i] == straight.evaluations()[i]) << "evaluation " << i;
  }
  ASSERT_EQ(resumed.training_log().size(), straight.training_log().size());
  for (std::size_t i = 0; i < straight.training_log().size(); ++i) {
    EXPECT_TRUE(resumed.training_log()[i] == straight.training_log()[i]) << "training row " << i;
  }
  EXPECT_TRUE(resumed.agent().actor().parameters() == straight.agent().actor().parameters());
  EXPECT_TRUE(resumed.agent().critic(1).parameters() == straight.agent().critic(1).parameters());
  EXPECT_EQ(resumed.agent().log_temperature(), straight.agent().log_temperature());
  EXPECT_TRUE(resumed.replay_buffer() == straight.replay_buffer());
  EXPECT_EQ(read_file(killed_dir.path() + "/train.csv"), read_file(straight_dir.path() + "/train.csv"));
  EXPECT_EQ(read_file(killed_dir.path() + "/eval.csv"), read_file(straight_dir.path() + "/eval.csv"));
  EXPECT_EQ(read_file(killed_dir.path() + "/model.safetensors"), read_file(straight_dir.path() + "/model.safetensors"));

  // Resuming a finished run changes nothing.
  SacTrainer again(resume_config(), env, resume_options);
  ASSERT_TRUE(again.resume());
  again.train();
  EXPECT_EQ(again.evaluations().size(), straight.evaluations().size());
  EXPECT_TRUE(again.agent().actor().parameters() == straight.agent().actor().parameters());
}

TEST(SacTraining, ResumeRefusesADifferentRun) {
  TempDir dir("refuse");
  ToyBanditEnvironment env;
  SacTrainerOptions o;
  o.output_directory = dir.path();
  SacConfig c = resume_config();
  c.train_steps = 10;
  c.warmup_episodes = 40;
  {
    SacTrainer t(c, env, o);
    t.train();
  }
  SacConfig other = c;
  other.batch_size = 16;
  other.critic_learning_rate = 3e-4;
  SacTrainer t(other, env, o);
  try {
    t.resume();
    FAIL();
  } catch (const FailedPreconditionError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'batch_size' is 32 in the checkpoint, 16 now"), std::string::npos) << what;
    EXPECT_NE(what.find("'critic_learning_rate'"), std::string::npos) << what;
  }
  // A longer run of the same configuration may continue.
  SacConfig longer = c;
  longer.train_steps = 20;
  longer.num_threads = 2;
  SacTrainer more(longer, env, o);
  EXPECT_TRUE(more.resume());
  more.train();
  EXPECT_EQ(more.step(), 20);
  // Another environment is refused.
  struct OtherPreset : ToyBanditEnvironment {
    SkillEnvironmentInfo info() const override {
      SkillEnvironmentInfo i = ToyBanditEnvironment::info();
      i.simulator_preset = "paper_era";
      return i;
    }
  } other_env;
  SacTrainer elsewhere(longer, other_env, o);
  try {
    elsewhere.resume();
    FAIL();
  } catch (const FailedPreconditionError& e) {
    EXPECT_NE(std::string(e.what()).find("environment simulator_preset is \"\" in the checkpoint, \"paper_era\" now"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace stap::nn
