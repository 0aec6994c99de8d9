#pragma once

#include <fastdds/rtps/common/Guid.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>

#include "stap_dds/lost_servers.hpp"

namespace stap::dds {

/// What a ServiceClient knows of the servers of its service: their matched reply writers, and which calls in
/// flight each would take down when it leaves the graph. A server process that dies (SIGKILL included) leaves
/// when its participant's discovery lease ends (config/dds/loopback.xml: 3 s). Fed from the client's DDS
/// listener; not thread-safe (the client holds its own mutex around it).
///
/// A call depends on the writers matched when it was sent; it is lost when one of them leaves. A writer that
/// matches after the call was sent is another server, which does not know the request: the client stops
/// resending to it.
class ServerWatch {
 public:
  using Guid = eprosima::fastrtps::rtps::GUID_t;

  ServerWatch(LostServers& registry, std::string service) : registry_(registry), service_(std::move(service)) {}

  void matched(const Guid& writer);
  void unmatched(const Guid& writer);

  /// A server to send to.
  bool ready() const { return !writers_.empty(); }
  /// Whether the servers seen so far all left and none has matched since.
  bool server_lost() const { return lost_; }
  /// Reply writers matched so far: a change means another server (e.g. a restarted one) appeared.
  std::uint64_t matches() const { return matches_; }

  /// Starts watching call `id` (just before it is sent).
  void watch(std::uint64_t id);
  void forget(std::uint64_t id) { calls_.erase(id); }
  /// Why call `id` will get no reply (its server left); empty while it still may.
  std::string lost(std::uint64_t id) const;
  /// Whether a writer matched after call `id` was sent.
  bool new_server_since(std::uint64_t id) const;

 private:
  struct Call {
    std::set<Guid> servers;
    std::string lost;
    bool new_server = false;
    std::chrono::steady_clock::time_point sent;
  };

  LostServers& registry_;
  std::string service_;
  std::set<Guid> writers_;  // matched reply writers
  std::map<std::uint64_t, Call> calls_;
  bool lost_ = false;
  std::uint64_t matches_ = 0;
};

}  // namespace stap::dds
