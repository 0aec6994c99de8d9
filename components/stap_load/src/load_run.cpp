#include "load_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "stap_dds/service_client.hpp"
#include "stap_dds/service_status.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_interfaces/msg/SimulatorPubSubTypes.h"
#include "stap_interfaces/msg/SkillsPubSubTypes.h"

namespace stap_load {

namespace msg = stap::msg;
using Clock = std::chrono::steady_clock;

namespace {

// The refusal a ServiceServer gives when its queue is full (service_server.hpp, admit): "... requests waiting".
bool is_queue_full(const msg::ReplyStatus& status) {
  return status.code() == msg::STATUS_UNAVAILABLE && status.message().find("requests waiting") != std::string::npos;
}

// What the load keeps of a reply.
struct Answer {
  msg::ReplyStatus status;
  bool executed = false;
  bool task_success = false;
};

// Counts completions, samples memory at the thresholds, and keeps every outcome.
class Recorder {
 public:
  explicit Recorder(const LoadOptions& options) : options_(options) {
    thresholds_ = options.rss_after;
    std::sort(thresholds_.begin(), thresholds_.end());
  }

  void sent() {
    std::lock_guard<std::mutex> lock(mutex_);
    ++result_.tally.sent;
  }

  void replied(const Answer& answer, double latency_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    result_.tally.outcomes.push_back({stap::dds::to_string(answer.status.code()), is_queue_full(answer.status),
                                      latency_s, answer.executed, answer.task_success});
    const std::uint64_t done = result_.tally.outcomes.size();
    if (std::find(thresholds_.begin(), thresholds_.end(), done) != thresholds_.end()) sample(done);
  }

  LoadResult finish(double wall_s) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint64_t done = result_.tally.outcomes.size();
    if (result_.memory.empty() || result_.memory.back().after_requests != done) sample(done);
    result_.wall_s = wall_s;
    return result_;
  }

 private:
  void sample(std::uint64_t done) {
    MemorySample m{done, {}};
    for (const auto& [name, pid] : options_.pids) m.resident_kib[name] = resident_kib(pid);
    result_.memory.push_back(m);
  }

  const LoadOptions& options_;
  std::vector<std::uint64_t> thresholds_;
  std::mutex mutex_;
  LoadResult result_;
};

// options.clients clients of `service`, each on a participant of its own (declared first: destroyed last).
template <class Client>
struct Clients {
  std::vector<std::shared_ptr<stap::dds::Participant>> participants;
  std::vector<std::unique_ptr<Client>> clients;

  Clients(const LoadOptions& options, const std::string& service) {
    for (int c = 0; c < options.clients; ++c) {
      stap::dds::ParticipantOptions p;
      p.name = "stap_load_client_" + std::to_string(c);
      p.domain_id = options.domain_id;
      participants.push_back(std::make_shared<stap::dds::Participant>(p));
      clients.push_back(std::make_unique<Client>(participants.back(), service));
    }
  }
};

// Runs `requests` calls over clients x concurrent threads; call(client, index) makes request `index` on the
// given client and returns what is kept of the reply.
template <class Client>
LoadResult drive(const LoadOptions& options, const std::vector<std::unique_ptr<Client>>& clients,
                 const std::function<Answer(Client&, std::uint64_t)>& call) {
  const std::uint64_t total =
      options.requests > 0 ? options.requests : static_cast<std::uint64_t>(options.clients) * options.concurrent;
  Recorder recorder(options);
  std::atomic<std::uint64_t> next{0};
  const auto start = Clock::now();
  std::vector<std::thread> threads;
  for (std::size_t c = 0; c < clients.size(); ++c) {
    for (int t = 0; t < options.concurrent; ++t) {
      threads.emplace_back([&, c] {
        for (std::uint64_t i = next++; i < total; i = next++) {
          recorder.sent();
          const auto sent_at = Clock::now();
          const Answer answer = call(*clients[c], i);
          recorder.replied(answer, std::chrono::duration<double>(Clock::now() - sent_at).count());
        }
      });
    }
  }
  for (std::thread& t : threads) t.join();
  return recorder.finish(std::chrono::duration<double>(Clock::now() - start).count());
}

stap::dds::CallOptions call_options(const LoadOptions& options) {
  stap::dds::CallOptions call;
  call.timeout = std::chrono::milliseconds(static_cast<long long>(options.timeout_s * 1000));
  return call;
}

template <class Client>
void wait_for_servers(const std::vector<std::unique_ptr<Client>>& clients, const std::string& service) {
  for (const auto& client : clients) {
    if (!client->wait_for_server(std::chrono::seconds(20))) {
      throw std::runtime_error("no server of '" + service + "' matched within 20 s");
    }
  }
}

}  // namespace

LoadResult run_solves(const LoadOptions& options, const SolveLoad& load) {
  using Client = stap::dds::ServiceClient<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>;
  Clients<Client> clients(options, load.executive + "/solve");
  wait_for_servers(clients.clients, load.executive + "/solve");
  const stap::dds::CallOptions call = call_options(options);
  return drive<Client>(options, clients.clients, [&](Client& client, std::uint64_t index) {
    msg::SolveRequest request;
    request.task(load.task);
    request.seed(index);
    request.plan_only(!load.execute);
    const msg::SolveReply reply = client.call(request, call);
    return Answer{reply.status(), reply.executed(), reply.success()};
  });
}

LoadResult run_rollouts(const LoadOptions& options, const RolloutLoad& load) {
  using Client = stap::dds::ServiceClient<msg::RolloutRequestPubSubType, msg::RolloutReplyPubSubType>;
  using Reset = stap::dds::ServiceClient<msg::ResetRequestPubSubType, msg::ResetReplyPubSubType>;
  Clients<Client> clients(options, load.skills + "/rollout");
  msg::ResetRequest reset_request;
  reset_request.task(load.task);
  const msg::ResetReply scene =
      Reset(clients.participants.front(), load.sim + "/reset").call(reset_request, {std::chrono::seconds(30)});
  if (scene.status().code() != msg::STATUS_OK) {
    throw std::runtime_error(load.sim + "/reset: " + scene.status().message());
  }
  wait_for_servers(clients.clients, load.skills + "/rollout");
  msg::SkillCall pick;
  pick.skill("pick");
  pick.arguments({"hook", "table"});
  const stap::dds::CallOptions call = call_options(options);
  return drive<Client>(options, clients.clients, [&](Client& client, std::uint64_t index) {
    msg::RolloutRequest request;
    request.initial_state(scene.snapshot().state());
    request.skeleton({pick});
    request.action_source(msg::ROLLOUT_ACTIONS_POLICY);
    request.batch(load.batch);
    request.top_k(1);
    request.seed(index);
    return Answer{client.call(request, call).status()};
  });
}

}  // namespace stap_load
