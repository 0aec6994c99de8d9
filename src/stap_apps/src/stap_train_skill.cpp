// `stap_train skill NAME`: trains one skill's policy and Q-functions with SAC on its training distribution.
//
// The run directory (--out, default out/train/<skill>) holds the atomic checkpoint, train.csv, eval.csv,
// curves.png, config.yaml and, at the end, model.{safetensors,json} and replay.safetensors. Running the same
// command again continues from the last checkpoint (a finished run is re-tested and re-installed only). At
// the end the model is tested on episodes never used in training and installed, with the test figures and
// the training wall time in its manifest, as <models>/<skill>/sac.{safetensors,json} (+ the curves and logs).

#include <chrono>
#include <deque>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "stap_cli/cli.hpp"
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

constexpr const char* kAbout = R"(Trains the policy and Q-functions of skill NAME (pick, place, pull, push) with SAC on its training
distribution (config/tasks/train_NAME.yaml). Re-running the same command resumes from the last checkpoint.
Options given on the command line win over --config FILE, which wins over the defaults (--describe lists them).)";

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

// A command-line shortcut for one config key (--steps for sac.train_steps, ...): applied only when given.
struct Shortcut {
  std::string key;
  long value = 0;
  cli::Option option;
};

struct Options {
  std::string skill;
  SkillTrainingConfig config;
  std::string config_file;
  std::vector<std::string> sets;  // KEY=VALUE
  std::deque<Shortcut> shortcuts;  // stable addresses: the options write into them
  std::string out;
  std::string models = "models";
  bool no_install = false;
  bool describe = false;
  bool quiet = false;
};

// The config of the run: the defaults, then --config FILE, then the shortcuts and --set given.
void resolve(Options& o) {
  if (!o.config_file.empty()) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(o.config_file);
    } catch (const YAML::Exception& e) {
      throw ConfigError("", o.config_file + ": " + e.what());
    }
    config::load_config(root, o.config);  // overlays the defaults
  }
  for (const Shortcut& s : o.shortcuts) {
    if (s.option.given()) o.config = config::set_config_key(o.config, s.key, YAML::Node(s.value));
  }
  for (const std::string& kv : o.sets) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw cli::UsageError("--set: expected KEY=VALUE, got '" + kv + "'");
    o.config = config::set_config_key(o.config, kv.substr(0, eq), YAML::Load(kv.substr(eq + 1)));
  }
  o.config.environment.skill = o.skill;
  o.config = config::set_config_key(o.config, "environment.skill", YAML::Node(o.skill));  // validates the name
  o.config.sac.validate();
  if (o.out.empty()) o.out = "out/train/" + o.skill;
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
  if (!o.no_install) install(o, trainer, wall_seconds);
  print_summary(o, manifest, wall_seconds);
  const sim::SkillEnvironmentTiming& t = environment.timing();
  std::printf("this process: %ld episodes, %.1f ms/reset, %.1f ms/step\n", t.steps,
              t.resets ? 1e3 * t.reset_seconds / t.resets : 0.0, t.steps ? 1e3 * t.step_seconds / t.steps : 0.0);
  return 0;
}

}  // namespace

void add_skill_command(cli::Command& program) {
  auto o = std::make_shared<Options>();
  cli::Command& c = program.subcommand("skill", "train a skill's policy and Q-functions with SAC (resumable)");
  c.option("NAME", o->skill, "the skill: pick, place, pull or push").required();
  c.option("--config", o->config_file, "YAML with sections sac:, environment:, test: (keys as in --describe)")
      .existing_file()
      .value_name("FILE");
  c.out(o->out, "run directory (empty: out/train/NAME)");
  c.option("--models", o->models, "install the tested model into DIR/NAME/").value_name("DIR");
  c.flag("--no-install", o->no_install, "do not install the model");
  const SkillTrainingConfig defaults;
  const auto shortcut = [&](const char* name, const std::string& key, long value, const std::string& help,
                            double min, double max) {
    Shortcut& s = o->shortcuts.emplace_back(Shortcut{key, value, cli::Option()});
    s.option = c.option(name, s.value, key + ": " + help).range(min, max).value_name("N");
  };
  shortcut("--steps", "sac.train_steps", defaults.sac.train_steps, "training steps", 0, 1e12);
  shortcut("--warmup", "sac.warmup_episodes", defaults.sac.warmup_episodes, "heuristic-action episodes first", 0,
           1e9);
  shortcut("--batch", "sac.batch_size", defaults.sac.batch_size, "transitions per update", 1, 1 << 20);
  shortcut("--seed", "sac.seed", defaults.sac.seed, "seed of the whole run", 0, 9.2e18);
  shortcut("--threads", "sac.num_threads", defaults.sac.num_threads, "threads (results do not depend on it)", 1,
           256);
  shortcut("--eval-every", "sac.eval_every", defaults.sac.eval_every, "evaluate every N steps (0: at the end)", 0,
           1e12);
  shortcut("--eval-episodes", "sac.eval_episodes", defaults.sac.eval_episodes, "episodes per evaluation", 0, 1e7);
  shortcut("--checkpoint-every", "sac.checkpoint_every", defaults.sac.checkpoint_every,
           "checkpoint every N steps (0: at the end)", 0, 1e12);
  shortcut("--test-episodes", "test.episodes", defaults.test.episodes, "held-out test episodes", 0, 1e7);
  c.option("--set", o->sets, "KEY=VALUE for any key, e.g. sac.actor_learning_rate=3e-4 (repeatable)")
      .value_name("KEY=VALUE");
  c.flag("--describe", o->describe, "print every key with its value and meaning, then exit");
  c.quiet(o->quiet);
  c.footer(kAbout);
  c.action([o] {
    resolve(*o);
    return run(*o);
  });
}

}  // namespace stap::apps
