#include "stap_data/held_out_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "stap_core/errors.hpp"
#include "stap_data/dataset_action.hpp"
#include "stap_nn/random.hpp"

namespace stap::data {
namespace {

constexpr std::uint64_t kPlannerNoiseStream = 0x4e4f4953ull;  // "NOIS"
constexpr std::uint64_t kSearchStream = 0x53524348ull;        // "SRCH"

ActionOutcome predict(const nn::LibrarySkill& skill, const StateVector& state, const ActionVector& action) {
  const nn::RolloutSkill& r = skill.rollout;
  if (r.critics.empty()) throw InvalidArgumentError("skill '" + r.name + "' has no critics");
  nn::MatrixF input(1, kStateDimension + kActionDimension);
  input.leftCols(kStateDimension) = state;
  input.rightCols(kActionDimension) = action;
  double lowest = std::numeric_limits<double>::infinity(), sum = 0;
  for (const nn::MlpF* critic : r.critics) {
    const double q = critic->predict(input)(0, 0);
    lowest = std::min(lowest, q);
    sum += std::clamp(q, 0.0, 1.0);
  }
  ActionOutcome out;
  out.q_min = std::clamp(lowest, 0.0, 1.0);
  out.q_mean = sum / static_cast<double>(r.critics.size());
  return out;
}

ActionOutcome execute(SkillEnvironment& environment, std::uint64_t seed, const nn::LibrarySkill& skill,
                      const ActionVector& action) {
  const SkillObservation obs = environment.reset(seed);
  ActionOutcome out = predict(skill, obs.policy_state, action);
  const SkillStepResult step = environment.step(action);
  out.success = step.reward > 0.5f;
  out.failure = step.failure.substr(0, step.failure.find(':'));
  return out;
}

std::string format_double(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

nn::Json calibration_json(const nn::CalibrationMetrics& m) {
  nn::Json j = nn::Json::object();
  j["samples"] = m.samples;
  j["success_rate"] = m.success_rate;
  j["mean_q"] = m.mean_q;
  j["ece"] = m.ece;
  j["auroc"] = std::isfinite(m.auroc) ? nn::Json(m.auroc) : nn::Json(nullptr);
  j["brier"] = m.brier;
  return j;
}

}  // namespace

void HeldOutEvaluationConfig::validate() const {
  if (episodes < 1) throw ConfigError("episodes", "must be at least 1");
  if (search_actions < 0) throw ConfigError("search_actions", "must not be negative");
  if (!(planner_noise >= 0.0)) throw ConfigError("planner_noise", "must not be negative");
  if (calibration_bins < 1) throw ConfigError("calibration_bins", "must be at least 1");
}

std::uint64_t held_out_episode_seed(const HeldOutEvaluationConfig& config, int index) {
  return nn::derive_seed(config.seed, kHeldOutEpisodeStream, static_cast<std::uint64_t>(index));
}

HeldOutEpisode evaluate_held_out_episode(SkillEnvironment& environment, const SearchSampler& search,
                                         const std::vector<SkillUnderTest>& skills,
                                         const HeldOutEvaluationConfig& config, int index) {
  HeldOutEpisode episode;
  episode.index = index;
  episode.seed = held_out_episode_seed(config, index);
  std::mt19937_64 noise(nn::derive_seed(episode.seed, kPlannerNoiseStream, 0));
  for (const SkillUnderTest& s : skills) {
    if (s.skill == nullptr || s.skill->rollout.actor == nullptr) {
      throw InvalidArgumentError("skill under test '" + s.name + "' has no actor");
    }
    const SkillObservation obs = environment.reset(episode.seed);
    const ActionVector deterministic = nn::policy_action(*s.skill, obs.policy_state);
    const sim::Action planner_like = planner_like_action(*s.skill, obs.policy_state, config.planner_noise, noise);
    ActionVector noisy = deterministic;
    for (int i = 0; i < kActionDimension; ++i) noisy[i] = static_cast<float>(planner_like[static_cast<std::size_t>(i)]);
    SkillEpisodeOutcome outcome;
    outcome.deterministic = execute(environment, episode.seed, *s.skill, deterministic);
    outcome.planner_like = execute(environment, episode.seed, *s.skill, noisy);
    episode.feasible = episode.feasible || outcome.deterministic.success || outcome.planner_like.success;
    episode.skills.push_back(outcome);
  }
  std::mt19937_64 search_rng(nn::derive_seed(episode.seed, kSearchStream, 0));
  while (!episode.search_succeeded && episode.search_executions < config.search_actions) {
    environment.reset(episode.seed);
    const ActionVector action = search(search_rng);
    ++episode.search_executions;
    episode.search_succeeded = environment.step(action).reward > 0.5f;
  }
  episode.feasible = episode.feasible || episode.search_succeeded;
  return episode;
}

HeldOutSummary summarize_held_out(const std::vector<HeldOutEpisode>& episodes, const std::vector<std::string>& names,
                                  int calibration_bins) {
  HeldOutSummary summary;
  summary.episodes = static_cast<int>(episodes.size());
  int skill_successes = 0, recalled = 0;
  for (const HeldOutEpisode& e : episodes) {
    if (e.skills.size() != names.size()) {
      throw InvalidArgumentError("episode " + std::to_string(e.index) + " has " + std::to_string(e.skills.size()) +
                                 " skill outcomes, not " + std::to_string(names.size()));
    }
    summary.feasible_episodes += e.feasible ? 1 : 0;
    summary.search_executions += e.search_executions;
    const bool skill_succeeded = std::any_of(e.skills.begin(), e.skills.end(), [](const SkillEpisodeOutcome& o) {
      return o.deterministic.success || o.planner_like.success;
    });
    skill_successes += skill_succeeded ? 1 : 0;
    recalled += skill_succeeded && e.search_succeeded ? 1 : 0;
  }
  summary.search_recall = skill_successes > 0 ? static_cast<double>(recalled) / skill_successes
                                              : std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < names.size(); ++k) {
    SkillHeldOutMetrics m;
    m.name = names[k];
    m.episodes = summary.episodes;
    std::vector<double> q_det, y_det, q_min, q_mean, y_noisy;
    int successes = 0, feasible_successes = 0;
    for (const HeldOutEpisode& e : episodes) {
      const SkillEpisodeOutcome& o = e.skills[k];
      successes += o.deterministic.success ? 1 : 0;
      if (e.feasible) {
        ++m.feasible_episodes;
        feasible_successes += o.deterministic.success ? 1 : 0;
      }
      q_det.push_back(o.deterministic.q_min);
      y_det.push_back(o.deterministic.success ? 1.0 : 0.0);
      q_min.push_back(o.planner_like.q_min);
      q_mean.push_back(o.planner_like.q_mean);
      y_noisy.push_back(o.planner_like.success ? 1.0 : 0.0);
    }
    m.success_rate = summary.episodes > 0 ? static_cast<double>(successes) / summary.episodes : 0.0;
    m.feasible_success_rate = m.feasible_episodes > 0 ? static_cast<double>(feasible_successes) / m.feasible_episodes
                                                      : std::numeric_limits<double>::quiet_NaN();
    if (!episodes.empty()) {
      m.deterministic_min = nn::calibration_metrics(q_det, y_det, calibration_bins);
      m.planner_like_min = nn::calibration_metrics(q_min, y_noisy, calibration_bins);
      m.planner_like_mean = nn::calibration_metrics(q_mean, y_noisy, calibration_bins);
    }
    summary.skills.push_back(std::move(m));
  }
  return summary;
}

nn::Json HeldOutSummary::to_json() const {
  nn::Json j = nn::Json::object();
  j["episodes"] = episodes;
  j["feasible_episodes"] = feasible_episodes;
  j["feasible_fraction"] = episodes > 0 ? static_cast<double>(feasible_episodes) / episodes : 0.0;
  j["search_executions"] = search_executions;
  j["search_recall"] = std::isfinite(search_recall) ? nn::Json(search_recall) : nn::Json(nullptr);
  nn::Json list = nn::Json::array();
  for (const SkillHeldOutMetrics& m : skills) {
    nn::Json s = nn::Json::object();
    s["name"] = m.name;
    s["success_rate"] = m.success_rate;
    s["feasible_episodes"] = m.feasible_episodes;
    s["feasible_success_rate"] =
        std::isfinite(m.feasible_success_rate) ? nn::Json(m.feasible_success_rate) : nn::Json(nullptr);
    s["deterministic_min_q"] = calibration_json(m.deterministic_min);
    s["planner_like_min_q"] = calibration_json(m.planner_like_min);
    s["planner_like_mean_q"] = calibration_json(m.planner_like_mean);
    list.push_back(s);
  }
  j["skills"] = list;
  return j;
}

std::string held_out_csv_header(const std::vector<std::string>& names) {
  std::string h = "episode,seed,feasible,search_succeeded,search_executions";
  for (const std::string& n : names) {
    for (const char* kind : {"det", "noisy"}) {
      for (const char* field : {"success", "q_min", "q_mean", "failure"}) h += "," + n + "." + kind + "." + field;
    }
  }
  return h;
}

std::string held_out_csv_row(const HeldOutEpisode& e) {
  std::string row = std::to_string(e.index) + "," + std::to_string(e.seed) + "," + (e.feasible ? "1" : "0") + "," +
                    (e.search_succeeded ? "1" : "0") + "," + std::to_string(e.search_executions);
  for (const SkillEpisodeOutcome& o : e.skills) {
    for (const ActionOutcome* a : {&o.deterministic, &o.planner_like}) {
      row += std::string(",") + (a->success ? "1" : "0") + "," + format_double(a->q_min) + "," +
             format_double(a->q_mean) + "," + a->failure;
    }
  }
  return row;
}

HeldOutEpisode parse_held_out_csv_row(const std::string& line, std::size_t num_skills) {
  std::vector<std::string> f;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) f.push_back(cell);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  const std::size_t expected = 5 + num_skills * 8;
  if (f.size() != expected) {
    throw InvalidArgumentError("held-out row has " + std::to_string(f.size()) + " fields, not " +
                               std::to_string(expected) + ": '" + line + "'");
  }
  try {
    HeldOutEpisode e;
    e.index = std::stoi(f[0]);
    e.seed = std::stoull(f[1]);
    e.feasible = f[2] == "1";
    e.search_succeeded = f[3] == "1";
    e.search_executions = std::stoi(f[4]);
    for (std::size_t k = 0; k < num_skills; ++k) {
      SkillEpisodeOutcome o;
      ActionOutcome* actions[2] = {&o.deterministic, &o.planner_like};
      for (int a = 0; a < 2; ++a) {
        const std::size_t base = 5 + k * 8 + static_cast<std::size_t>(a) * 4;
        actions[a]->success = f[base] == "1";
        actions[a]->q_min = std::stod(f[base + 1]);
        actions[a]->q_mean = std::stod(f[base + 2]);
        actions[a]->failure = f[base + 3];
      }
      e.skills.push_back(o);
    }
    return e;
  } catch (const std::logic_error&) {
    throw InvalidArgumentError("held-out row has a field that is not a number: '" + line + "'");
  }
}

}  // namespace stap::data
