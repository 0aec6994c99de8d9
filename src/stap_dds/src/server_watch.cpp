#include "stap_dds/server_watch.hpp"

#include <algorithm>

namespace stap::dds {

void ServerWatch::matched(const Guid& writer) {
  writers_.insert(writer);
  ++matches_;
  lost_ = false;
  registry_.found(service_);
  for (auto& [id, call] : calls_) call.new_server = call.new_server || !call.servers.count(writer);
}

void ServerWatch::unmatched(const Guid& writer) {
  writers_.erase(writer);
  // An unknown writer (no handle in the status) may be any of them.
  const bool unknown = writer == Guid::unknown();
  for (auto& [id, call] : calls_) {
    // Lost only when no server that had the request is left: a restarted server can be matched while the old
    // one's lease still runs, and it answers.
    const bool one_left = std::any_of(call.servers.begin(), call.servers.end(),
                                      [this](const Guid& g) { return writers_.count(g) > 0; });
    if (call.lost.empty() && (unknown || (call.servers.count(writer) && !one_left))) {
      const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - call.sent);
      call.lost = "the server of '" + service_ + "' left the graph (it died or shut down) " +
                  std::to_string(ms.count()) + " ms into the call";
    }
  }
  if (writers_.empty()) {
    lost_ = true;
    registry_.lost(service_);
  }
}

void ServerWatch::watch(std::uint64_t id) {
  Call call;
  call.sent = std::chrono::steady_clock::now();
  call.servers = writers_;
  calls_[id] = std::move(call);
}

std::string ServerWatch::lost(std::uint64_t id) const {
  const auto found = calls_.find(id);
  return found == calls_.end() ? std::string() : found->second.lost;
}

bool ServerWatch::new_server_since(std::uint64_t id) const {
  const auto found = calls_.find(id);
  return found != calls_.end() && found->second.new_server;
}

}  // namespace stap::dds
