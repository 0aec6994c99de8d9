#include "executive/remote_planner.hpp"

#include <algorithm>
#include <cmath>
#include <future>

#include "planner_server/conversions.hpp"
#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/names.hpp"
#include "stap_dds/service_status.hpp"

namespace executive {

namespace msg = stap::msg;
namespace planning = stap::planning;
using namespace std::chrono_literals;

RemotePlanner::RemotePlanner(std::shared_ptr<stap::dds::Participant> participant, Options options)
    : options_(std::move(options)),
      plan_(participant, options_.service + "/plan"),
      cancel_(participant, options_.service + "/cancel"),
      progress_(participant, stap::dds::topic_name(options_.service + "/progress"), stap::dds::QosPreset::kEvents,
                [this](const msg::PlanProgress& p) { on_progress(p); }) {}

RemotePlanner::~RemotePlanner() = default;

void RemotePlanner::on_progress(const msg::PlanProgress& p) {
  if (p.client_id() != plan_.client_id()) return;
  std::lock_guard<std::mutex> lock(sink_mutex_);
  if (!sink_) return;
  planning::PlanProgress progress;
  progress.iteration = static_cast<int>(p.iteration());
  progress.samples = p.samples();
  progress.best_predicted_success = p.best_predicted_success();
  progress.elapsed_s = p.elapsed_s();
  sink_(progress);
}

planning::PlanResult RemotePlanner::plan(const planning::PlanningProblem& problem,
                                         const planning::PlanningTermination& termination, std::uint64_t seed,
                                         const planning::ProgressCallback& progress) {
  if (problem.steps.empty()) throw stap::InvalidArgumentError("the planning problem has no steps");
  msg::PlanRequest request;
  request.initial_snapshot(sim_server::to_message(problem.initial_snapshot));
  request.skeleton(planner_server::to_message(planner_server::skeleton_of(problem)));
  request.method(options_.method);
  request.preset(options_.preset);
  // The caller's budget wins over the options' default (0: the preset's).
  request.sample_budget(termination.has_sample_budget() ? termination.sample_budget() : options_.sample_budget);
  request.seed(seed);
  double timeout = options_.timeout_s;
  if (std::isfinite(termination.time_limit_s())) {
    timeout = std::min(timeout, std::max(1e-3, termination.time_limit_s() - termination.elapsed_s()));
  }
  request.timeout_s(timeout);
  {
    std::lock_guard<std::mutex> lock(sink_mutex_);
    sink_ = progress;
  }
  const auto call_timeout = std::chrono::milliseconds(static_cast<long long>(timeout * 1000)) + options_.call_margin;
  auto pending = std::async(std::launch::async, [&] { return plan_.call(request, {call_timeout, 1000ms}); });
  // Forward a cancel until the planner confirms it stopped a running plan (a cancel that arrives before the
  // plan starts finds nothing running).
  bool cancel_confirmed = false;
  std::string lost;
  while (pending.wait_for(20ms) != std::future_status::ready) {
    if (lost.empty() && options_.dependency_lost) lost = options_.dependency_lost();
    if (!cancel_confirmed && (termination.cancelled() || !lost.empty())) {
      const auto reply = cancel_.call(msg::CancelRequest(), {5000ms, 1000ms});
      cancel_confirmed = reply.status().code() == msg::STATUS_OK && reply.was_running();
      if (!cancel_confirmed) pending.wait_for(200ms);
    }
  }
  const msg::PlanReply reply = pending.get();
  {
    std::lock_guard<std::mutex> lock(sink_mutex_);
    sink_ = nullptr;
  }
  if (!lost.empty()) throw stap::dds::ServiceError(msg::STATUS_UNAVAILABLE, lost + " (planning was cancelled)");
  planner_server::throw_unless_ok(reply.status(), "planner_server '" + options_.service + "'");
  return planner_server::plan_result_from_reply(problem, reply);
}

}  // namespace executive
