#include "executive/sim_server_task.hpp"

#include "planner_server/conversions.hpp"
#include "sim_server/conversions.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/service_status.hpp"

namespace executive {

namespace msg = stap::msg;

template <class Reply>
Reply SimServerTask::checked(Reply reply, const char* call) const {
  // A reply from a sim_server that is not the one the solve set up (or none: it died) is no answer.
  if (const std::string gone = lost(); !gone.empty()) throw stap::dds::ServiceError(msg::STATUS_UNAVAILABLE, gone);
  planner_server::throw_unless_ok(reply.status(), service_ + call);
  return reply;
}

std::array<std::uint64_t, 4> SimServerTask::servers_matched() const {
  return {reset_.servers_matched(), get_.servers_matched(), set_.servers_matched(), execute_.servers_matched()};
}

SimServerTask::SimServerTask(std::shared_ptr<stap::dds::Participant> participant, const std::string& service,
                             std::chrono::milliseconds timeout)
    : participant_(participant),
      service_(service),
      options_{timeout, std::chrono::milliseconds(1000)},
      reset_(participant, service + "/reset"),
      get_(participant, service + "/get_world_state"),
      set_(participant, service + "/set_world_state"),
      execute_(participant, service + "/execute_primitive") {}

stap::WorldSnapshot SimServerTask::reset(const std::string& task, std::uint64_t seed) {
  msg::ResetRequest request;
  request.task(task);
  request.seed(seed);
  return sim_server::from_message(checked(reset_.call(request, options_), "/reset").snapshot());
}

stap::WorldSnapshot SimServerTask::reset_inline(const std::string& task_yaml, std::uint64_t seed) {
  msg::ResetRequest request;
  request.task_yaml(task_yaml);
  request.seed(seed);
  return sim_server::from_message(checked(reset_.call(request, options_), "/reset").snapshot());
}

stap::WorldSnapshot SimServerTask::snapshot() const {
  return sim_server::from_message(
      checked(get_.call(msg::GetStateRequest(), options_), "/get_world_state").snapshot());
}

void SimServerTask::restore(const stap::WorldSnapshot& snapshot) {
  msg::SetStateRequest request;
  request.snapshot(sim_server::to_message(snapshot));
  checked(set_.call(request, options_), "/set_world_state");
}

stap::TaskStepOutcome SimServerTask::execute(const stap::SkeletonStep& step, const stap::ActionVector& action) {
  msg::ExecutePrimitiveRequest request;
  request.call(planner_server::to_message(step, action));
  const auto reply = checked(execute_.call(request, options_), "/execute_primitive");
  stap::TaskStepOutcome outcome;
  outcome.reward = reply.reward();
  outcome.failure_reason = reply.failure_reason();
  outcome.failure_message = reply.failure_message();
  outcome.state = sim_server::from_message(reply.snapshot());
  return outcome;
}

std::string SimServerTask::lost() const {
  if (world_servers_) {
    const std::array<std::uint64_t, 4> now = servers_matched();
    for (std::size_t i = 0; i < now.size(); ++i) {
      if ((*world_servers_)[i] > 0 && now[i] != (*world_servers_)[i]) {
        return "sim_server '" + service_ + "' was restarted during the solve (the new one does not have its world)";
      }
    }
  }
  const bool lost = execute_.server_lost() || reset_.server_lost() || get_.server_lost() || set_.server_lost();
  if (!lost) return "";
  std::string text = "sim_server '" + service_ + "' died";
  for (const char* name : {"/execute_primitive", "/reset", "/get_world_state", "/set_world_state"}) {
    if (const auto since = participant_->lost_servers().lost_since(service_ + name)) {
      const auto ago = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - *since);
      return text + " " + std::to_string(ago.count()) + " ms ago";
    }
  }
  return text;
}

}  // namespace executive
