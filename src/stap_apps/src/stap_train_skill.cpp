// `stap_train skill NAME`: trains one skill's policy and Q-functions with SAC on its training distribution.
//
// The run directory (--out, default out/train/<skill>) holds the atomic checkpoint, train.csv, eval.csv,
// curves.png, config.yaml and, at the end, model.{safetensors,json} and replay.safetensors. Running the same
// command again continues from the last checkpoint (a finished run is re-tested and re-installed only). At
// the end the model is tested on episodes never used in training and installed, with the test figures and
// the training wall time in its manifest, as <models>/<skill>/sac.{safetensors,json} (+ the curves and logs).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "learning_curves.hpp"
#include "progress_bar.hpp"
#include "skill_training_config.hpp"
#include "stap_core/errors.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/json_config.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"
#include "stap_train_commands.hpp"

namespace stap::apps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* kUsage = R"(usage: stap_train skill NAME [options]

Trains the policy and Q-functions of skill NAME (pick, place, pull, push) with SAC on its training
distribution (config/tasks/train_NAME.yaml). Re-running the same command resumes from the last checkpoint.

options:
  --config FILE         YAML with sections sac:, environment:, test: (keys as in `--describe`)
  --out DIR             run directory (default out/train/NAME)
  --models DIR          install the tested model into DIR/NAME/ (default models); --no-install skips it
  --steps N             sac.train_steps
  --warmup N            sac.warmup_episodes (heuristic-action episodes before training)
  --batch N             sac.batch_size
  --seed N              sac.seed
  --threads N           sac.num_threads (results do not depend on it)
  --eval-every N        sac.eval_every        --eval-episodes N   sac.eval_episodes
  --checkpoint-every N  sac.checkpoint_every  --test-episodes N   test.episodes
  --set KEY=VALUE       any key, e.g. --set sac.actor_learning_rate=3e-4 (repeatable)
  --describe            print every key with its value and meaning, then exit
  --quiet               no progress display
)";

std::string yaml_text(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

// Every SAC key that differs from the reference defaults (nn::SacConfig{}), except bookkeeping keys.
nn::Json deviations_from_reference(const nn::SacConfig& used) {
  const nn::Json reference = nn::config_to_json(nn::SacConfig{});
  const nn::Json current = nn::config_to_json(used);
  nn::Json out = nn::Json::object();
  for (const auto& [key, value] : current.items()) {
    if (key == "num_threads" || key == "log_every" || key == "seed") continue;
    const auto ref = reference.find(key);
    if (ref == reference.end() || *ref != value) {
      nn::Json d = nn::Json::object();
      d["reference"] = ref != reference.end() ? *ref : nn::Json();
      d["used"] = value;
      out[key] = d;
    }
  }
  return out;
}

// Training wall time summed over every process that worked on the run (resumes included).
class WallClock {
 public:
  explicit WallClock(std::string path) : path_(std::move(path)), start_(Clock::now()) {
    std::ifstream in(path_);
    if (in) in >> before_;
  }
  double total() const { return before_ + std::chrono::duration<double>(Clock::now() - start_).count(); }
  void save() const { nn::write_file_atomically(path_, std::to_string(total()) + "\n"); }

 private:
  std::string path_;
  Clock::time_point start_;
  double before_ = 0;
};

struct Options {
  std::string skill;
  SkillTrainingConfig config;
  std::string out;
  std::string models = "models";
  bool install = true;
  bool describe = false;
  bool quiet = false;
};

Options parse(const std::vector<std::string>& args) {
  Options o;
  if (args.empty() || args[0].empty() || args[0][0] == '-') throw UsageError("the skill NAME comes first");
  o.skill = args[0];
  std::string config_file;
  std::vector<std::pair<std::string, std::string>> sets;
  auto set_count = [&](const std::string& key, std::size_t& i) {
    const std::string& option = args[i];
    sets.emplace_back(key, std::to_string(parse_count(option, option_value(args, i))));
  };
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--config") {
      config_file = option_value(args, i);
    } else if (a == "--out") {
      o.out = option_value(args, i);
    } else if (a == "--models") {
      o.models = option_value(args, i);
    } else if (a == "--no-install") {
      o.install = false;
    } else if (a == "--steps") {
      set_count("sac.train_steps", i);
    } else if (a == "--warmup") {
      set_count("sac.warmup_episodes", i);
    } else if (a == "--batch") {
      set_count("sac.batch_size", i);
    } else if (a == "--seed") {
      set_count("sac.seed", i);
    } else if (a == "--threads") {
      set_count("sac.num_threads", i);
    } else if (a == "--eval-every") {
      set_count("sac.eval_every", i);
    } else if (a == "--eval-episodes") {
      set_count("sac.eval_episodes", i);
    } else if (a == "--checkpoint-every") {
      set_count("sac.checkpoint_every", i);
    } else if (a == "--test-episodes") {
      set_count("test.episodes", i);
    } else if (a == "--set") {
      const std::string& kv = option_value(args, i);
      const std::size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--set: expected KEY=VALUE, got '" + kv + "'");
      sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (a == "--describe") {
      o.describe = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else {
      throw UsageError("unknown option '" + a + "'");
    }
  }
  if (!config_file.empty()) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(config_file);
    } catch (const YAML::Exception& e) {
      throw ConfigError("", config_file + ": " + e.what());
    }
    config::load_config(root, o.config);  // overlays the defaults
  }
  for (const auto& [key, value] : sets) o.config = config::set_config_key(o.config, key, YAML::Load(value));
  o.config.environment.skill = o.skill;
  o.config = config::set_config_key(o.config, "environment.skill", YAML::Node(o.skill));  // validates the name
  o.config.sac.validate();
  if (o.out.empty()) o.out = "out/train/" + o.skill;
  return o;
}

// A resumed run must keep the environment and the test of the run it continues (the trainer checks sac:).
void check_same_run(const std::string& path, const SkillTrainingConfig& config) {
  if (!fs::exists(path)) return;
  SkillTrainingConfig saved;
  saved = config::load_config_file<SkillTrainingConfig>(path);
  for (const char* section : {"environment", "test"}) {
    const std::string before = yaml_text(config::get_config_key(saved, section));
    const std::string now = yaml_text(config::get_config_key(config, section));
    if (before != now) {
      throw FailedPreconditionError("cannot resume the run in " + fs::path(path).parent_path().string() + ": its " +
                                    section + " config differs (" + path + " has\n" + before + "\nnow\n" + now +
                                    ")\nuse another --out or the same options");
    }
  }
}

std::string status_text(const nn::TrainingProgress& p) {
  char buf[160] = "";
  int n = 0;
  if (p.last_record) {
    n = std::snprintf(buf, sizeof(buf), "collect %.2f  Q %.2f  loss %.3f  alpha %.3g", p.last_record->collect_success_rate,
                      p.last_record->q_mean, p.last_record->critic_loss, p.last_record->temperature);
  }
  if (p.last_evaluation && n >= 0 && n < static_cast<int>(sizeof(buf))) {
    std::snprintf(buf + n, sizeof(buf) - static_cast<std::size_t>(n), "  | eval %.2f (Q %.2f) @%lld",
                  p.last_evaluation->success_rate, p.last_evaluation->mean_q,
                  static_cast<long long>(p.last_evaluation->step));
  }
  return buf;
}

void install(const Options& o, nn::SacTrainer& trainer, double wall_seconds) {
  const fs::path dir = fs::path(o.models) / o.skill;
  fs::create_directories(dir);
  nn::ModelManifest manifest = nn::read_manifest(trainer.model_stem());
  manifest.training["wall_seconds"] = wall_seconds;
  nn::save_model((dir / "sac").string(), manifest, trainer.agent().named_networks());
  for (const char* f : {"curves.png", "train.csv", "eval.csv", "config.yaml"}) {
    const fs::path from = fs::path(o.out) / f;
    if (fs::exists(from)) nn::write_file_atomically((dir / f).string(), nn::read_file(from.string()));
  }
}

void print_summary(const Options& o, const nn::ModelManifest& m, double wall_seconds) {
  std::printf("skill %s: %lld steps, %lld episodes, %s wall time\n", o.skill.c_str(),
              static_cast<long long>(nn::json_int(m.training.at("steps"))),
              static_cast<long long>(nn::json_int(m.training.at("episodes"))), format_duration(wall_seconds).c_str());
  if (m.metrics.contains("test")) {
    const nn::Json& t = m.metrics.at("test");
    const nn::Json& p = t.at("planner_like");
    std::printf("test (%lld held-out episodes): deterministic success %.3f; planner-like actions (sigma %.2f): "
                "success %.3f, mean Q %.3f, ECE %.3f, AUROC %.3f, Brier %.3f\n",
                static_cast<long long>(nn::json_int(t.at("episodes"))), nn::json_double(t.at("success_rate")),
                nn::json_double(t.at("planner_noise")), nn::json_double(p.at("success_rate")),
                nn::json_double(p.at("mean_q")), nn::json_double(p.at("ece")), nn::json_double(p.at("auroc")),
                nn::json_double(p.at("brier")));
  }
}

int run(const Options& o) {
  if (o.describe) {
    for (const auto& f : config::describe_config(o.config)) {
      std::cout << f.key << " = " << f.value << "    # " << f.doc << (f.constraint.empty() ? "" : " " + f.constraint)
                << "\n";
    }
    return 0;
  }
  fs::create_directories(o.out);
  const std::string config_path = (fs::path(o.out) / "config.yaml").string();
  check_same_run(config_path, o.config);

  sim::SimulatedSkillEnvironment environment(o.config.environment);
  WallClock wall((fs::path(o.out) / "wall_seconds").string());
  ProgressBar bar;
  std::size_t plotted_evaluations = static_cast<std::size_t>(-1);
  nn::SacTrainer* trainer_ptr = nullptr;
  const std::string curves = (fs::path(o.out) / "curves.png").string();
  auto plot = [&] {
    write_learning_curves(curves, "stap_train skill " + o.skill, trainer_ptr->training_log(),
                          trainer_ptr->evaluations());
  };

  nn::SacTrainerOptions options;
  options.output_directory = o.out;
  options.on_progress = [&](const nn::TrainingProgress& p) {
    const bool warmup = p.phase == "warmup";
    if (!o.quiet) {
      bar.update(p.phase, warmup ? p.episodes : p.step, warmup ? o.config.sac.warmup_episodes : p.total_steps,
                 p.steps_per_second, status_text(p), p.phase == "done");
    }
    if (trainer_ptr != nullptr && trainer_ptr->evaluations().size() != plotted_evaluations) {
      plotted_evaluations = trainer_ptr->evaluations().size();
      plot();
    }
    wall.save();
  };
  options.final_metrics = [&](nn::SacAgent& agent) {
    if (!o.quiet) {
      bar.finish();
      std::fprintf(stderr, "testing on 2 x %d held-out episodes ...\n", o.config.test.episodes);
    }
    return nn::evaluate_skill(agent, environment, o.config.test, static_cast<std::uint64_t>(o.config.sac.seed))
        .to_json();
  };
  options.training_notes["environment"] = nn::config_to_json(o.config.environment);
  options.training_notes["test"] = nn::config_to_json(o.config.test);
  options.training_notes["deviations_from_reference"] = deviations_from_reference(o.config.sac);

  nn::SacTrainer trainer(o.config.sac, environment, options);
  trainer_ptr = &trainer;
  if (trainer.resume()) {
    std::fprintf(stderr, "resuming %s at step %lld (%lld episodes)\n", o.out.c_str(),
                 static_cast<long long>(trainer.step()), static_cast<long long>(trainer.episodes()));
  }
  nn::write_file_atomically(config_path, yaml_text(config::to_yaml(o.config)) + "\n");
  trainer.train();
  if (!o.quiet) bar.finish();
  plot();
  const double wall_seconds = wall.total();
  wall.save();
  const nn::ModelManifest manifest = nn::read_manifest(trainer.model_stem());
  if (o.install) install(o, trainer, wall_seconds);
  print_summary(o, manifest, wall_seconds);
  const sim::SkillEnvironmentTiming& t = environment.timing();
  std::printf("this process: %ld episodes, %.1f ms/reset, %.1f ms/step\n", t.steps,
              t.resets ? 1e3 * t.reset_seconds / t.resets : 0.0, t.steps ? 1e3 * t.step_seconds / t.steps : 0.0);
  return 0;
}

}  // namespace

int skill_command(const std::vector<std::string>& args) {
  return run_guarded("stap_train skill", kUsage, args, [&] { return run(parse(args)); });
}

}  // namespace stap::apps
