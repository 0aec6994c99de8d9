#include "solve.hpp"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <iostream>
#include <memory>

#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_interfaces/msg/SolveV2PubSubTypes.h"
#include "stap_interfaces/yaml_codec.hpp"
#include "resend.hpp"
#include "typed_call.hpp"

namespace stapctl {

namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;

std::string action_text(const std::array<double, 4>& a) {
  char text[96];
  std::snprintf(text, sizeof text, "[%+.2f, %+.2f, %+.2f, %+.2f]", a[0], a[1], a[2], a[3]);
  return text;
}

std::string call_text(const msg::SkillCall& call) {
  std::string out = call.skill() + "(";
  for (std::size_t i = 0; i < call.arguments().size(); ++i) out += (i ? ", " : "") + call.arguments()[i];
  return out + ")";
}

int report(const msg::ReplyStatus& status) {
  if (status.code() == msg::STATUS_OK) return 0;
  std::cerr << "stapctl: " << stap_interfaces::to_string(status.code()) << ": " << status.message() << "\n";
  return 1;
}

// The executive writes the frames: it gets an absolute path.
std::string absolute(const std::string& directory) {
  char cwd[4096];
  if (!directory.empty() && directory[0] != '/' && getcwd(cwd, sizeof cwd) != nullptr) {
    return std::string(cwd) + "/" + directory;
  }
  return directory;
}

template <class RequestPubSub, class ReplyPubSub>
typename ReplyPubSub::type call(const SolveOptions& options, const std::string& service,
                                const typename RequestPubSub::type& request) {
  // --timeout bounds every plan; the call waits for all of them and the execution.
  const std::chrono::milliseconds wait = options.plan_timeout ? *options.plan_timeout * 20 + 60000ms : 600000ms;
  if (options.resend_after_restart.count() > 0) {
    return call_with_resend<RequestPubSub, ReplyPubSub>(options.domain_id, options.executive, service, request, wait,
                                                        options.resend_after_restart);
  }
  return typed_call<RequestPubSub, ReplyPubSub>(options.domain_id, service, request, wait);
}

// The fields both solve requests share.
template <class Request>
void fill_common(Request& request, const SolveOptions& options) {
  request.task(options.task);
  request.seed(options.seed);
  request.method(options.method);
  request.preset(options.preset);
  request.sample_budget(options.budget);
  request.render_directory(absolute(options.render_directory));
  request.plan_only(options.plan_only);
  request.open_loop(options.open_loop);
  if (options.plan_timeout) request.timeout_s(options.plan_timeout->count() / 1000.0);
}

// The first plan, then every executed step with its predicted and actual outcome (the demo's output).
template <class Reply>
void print_plan_and_execution(const Reply& reply) {
  const auto& plan = reply.first_plan();
  const std::size_t T = plan.plan().size();
  std::printf("plan: predicted success %.3f, %s in %.2f s, %lld samples\n", plan.predicted_success(),
              plan.plan_status().c_str(), plan.planning_time_s(), static_cast<long long>(plan.samples()));
  for (std::size_t t = 0; t < T; ++t) {
    std::printf("  %zu/%zu %-24s a=%s  Q=%.3f\n", t + 1, T, call_text(plan.plan()[t]).c_str(),
                action_text(plan.plan()[t].action()).c_str(), plan.q_mean()[t]);
  }
  if (reply.executed()) {
    std::printf("executed:\n");
    for (std::size_t t = 0; t < reply.steps().size(); ++t) {
      const auto& s = reply.steps()[t];
      const std::string outcome = s.reward() > 0.5 ? "success"
                                                   : "FAILED (" + s.failure_reason() + ": " + s.failure_message() + ")";
      std::printf("  %zu/%zu %-24s a=%s  predicted Q=%.3f  actual: %s\n", t + 1, T, call_text(s.call()).c_str(),
                  action_text(s.call().action()).c_str(), s.predicted_q(), outcome.c_str());
    }
    for (std::size_t t = reply.steps().size(); t < T; ++t) {
      std::printf("  %zu/%zu %-24s not reached\n", t + 1, T, call_text(plan.plan()[t]).c_str());
    }
    std::printf("task success: %s (sub-goals %.0f/%zu), predicted success %.3f%s, planning %.2f s, total %.2f s\n",
                reply.success() ? "yes" : "no", reply.subgoal_completion() * static_cast<double>(T), T,
                reply.predicted_success(), reply.cancelled() ? ", cancelled" : "", reply.planning_time_s(),
                reply.total_time_s());
  }
  if (!reply.frames().empty()) {
    std::printf("frames: %zu PNG files, %s ... %s\n", reply.frames().size(), reply.frames().front().c_str(),
                reply.frames().back().c_str());
  }
}

const char* mode(bool executed, bool open_loop) {
  return !executed ? "plan only" : open_loop ? "open loop" : "closed loop";
}

int solve_task(const SolveOptions& options) {
  msg::SolveRequest request;
  fill_common(request, options);
  const auto reply =
      call<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(options, options.executive + "/solve", request);
  if (const int code = report(reply.status())) return code;
  std::printf("solve %s seed %llu: %s (%s preset), %s\n", reply.task().c_str(),
              static_cast<unsigned long long>(reply.seed()), reply.method().c_str(), reply.preset().c_str(),
              mode(reply.executed(), options.open_loop));
  print_plan_and_execution(reply);
  return 0;
}

const char* solve_status_text(msg::SolveStatus status) {
  switch (status) {
    case msg::SOLVE_STATUS_REFUSED: return "refused";
    case msg::SOLVE_STATUS_SUCCEEDED: return "succeeded";
    case msg::SOLVE_STATUS_FAILED: return "failed";
    case msg::SOLVE_STATUS_PLANNED: return "planned";
    case msg::SOLVE_STATUS_CANCELLED: return "cancelled";
    case msg::SOLVE_STATUS_NO_SKELETON: return "no skeleton";
    case msg::SOLVE_STATUS_ABORTED: return "aborted";
  }
  return "?";
}

int solve_goal(const SolveOptions& options) {
  msg::SolveRequestV2 request;
  fill_common(request, options);
  request.problem(options.problem);
  request.goal(options.goal);
  request.domain(options.pddl_domain);
  request.max_depth(static_cast<std::uint32_t>(options.max_depth));
  request.max_skeletons(static_cast<std::uint32_t>(options.max_skeletons));
  const auto reply = call<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>(
      options, options.executive + "/solve_v2", request);
  if (reply.solve_status() == msg::SOLVE_STATUS_ABORTED) std::printf("solve status: aborted\n");
  if (const int code = report(reply.status())) return code;
  const std::string scene = !reply.problem().empty() ? reply.problem() : !reply.task().empty() ? reply.task() : "the current scene";
  std::printf("solve goal %s over %s seed %llu: %s (%s preset), %s\n", reply.goal().c_str(), scene.c_str(),
              static_cast<unsigned long long>(reply.seed()), reply.method().c_str(), reply.preset().c_str(),
              mode(reply.executed(), options.open_loop));
  std::printf("task planning: %zu candidate skeleton(s) planned (domain %s), %.1f ms\n", reply.candidates().size(),
              reply.domain().c_str(), reply.task_planning_time_s() * 1000);
  for (std::size_t i = 0; i < reply.candidates().size(); ++i) {
    const auto& c = reply.candidates()[i];
    std::string steps;
    for (const auto& s : c.skeleton().steps()) steps += (steps.empty() ? "" : " -> ") + call_text(s);
    std::printf("%s candidate %zu: predicted success %.3f, uncertainty %.3f, %s in %.2f s: %s\n",
                c.chosen() ? "*" : " ", i + 1, c.predicted_success(), c.uncertainty(), c.plan_status().c_str(),
                c.planning_time_s(), steps.c_str());
  }
  if (reply.chosen() >= 0) {
    std::printf("chosen: candidate %d\n", reply.chosen() + 1);
    print_plan_and_execution(reply);
  }
  std::printf("solve status: %s\n", solve_status_text(reply.solve_status()));
  return 0;
}

}  // namespace

int run_solve(const SolveOptions& options) {
  const int given = !options.task.empty() + !options.problem.empty();
  if (given == 0 && options.goal.empty()) {
    std::cerr << "stapctl solve: give a TASK, --problem NAME or --goal GOAL\n";
    return 2;
  }
  if (given > 1) {
    std::cerr << "stapctl solve: give a TASK or --problem NAME, not both\n";
    return 2;
  }
  const bool task_planning = !options.problem.empty() || !options.goal.empty();
  if (!task_planning && (!options.pddl_domain.empty() || options.max_depth > 0 || options.max_skeletons > 0)) {
    std::cerr << "stapctl solve: --pddl-domain, --max-depth and --max-skeletons need --goal or --problem\n";
    return 2;
  }
  return task_planning ? solve_goal(options) : solve_task(options);
}

}  // namespace stapctl
