#pragma once

// What `stap_train skill` runs: the SAC config, the simulated training environment and the held-out test.
// One YAML file may set any part (sections sac:, environment:, test:); unset keys keep the defaults below.

#include <string>

#include "stap_core/config.hpp"
#include "stap_nn/sac.hpp"
#include "stap_nn/skill_evaluation.hpp"
#include "stap_sim/skill_environment.hpp"

namespace stap::apps {

struct SkillTrainingConfig {
  nn::SacConfig sac = cpu_sac_defaults();
  sim::SkillEnvironmentConfig environment;
  nn::SkillEvaluationConfig test;

  template <class Archive>
  void serialize(Archive& a) {
    a.field("sac", sac, "SAC hyper-parameters and schedule");
    a.field("environment", environment, "the simulated training environment");
    a.field("test", test, "held-out evaluation written into the model manifest");
  }

  /// The reference SAC (nn::SacConfig's defaults) resized for the 2-core machine's ≤ 3 h budget for the four
  /// skills; the manifest lists every difference from the reference as a deviation.
  static nn::SacConfig cpu_sac_defaults() {
    nn::SacConfig c;
    c.batch_size = 256;           // reference 1024: a 4x cheaper update (~150/s on one core vs ~40/s)
    c.train_steps = 100000;       // reference 200000; the reference's chosen checkpoints: 100k-200k
    c.eval_every = 5000;          // reference 1000 x 100 episodes
    c.eval_episodes = 200;
    c.checkpoint_every = 10000;   // reference 50000: a killed run loses at most ~2 minutes
    c.log_every = 500;
    c.num_threads = 2;
    return c;
  }
};

}  // namespace stap::apps
