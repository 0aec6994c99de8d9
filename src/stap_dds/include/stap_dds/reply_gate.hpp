#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "stap_dds/publisher.hpp"

namespace stap::dds {

/// Bounds of the wait before a reply is written.
struct ReplyGateOptions {
  /// false: replies are written at once (the behaviour that loses single-shot replies to Cyclone DDS clients;
  /// kept for the test that shows it).
  bool enabled = true;
  /// A request can arrive before the server's reply writer has matched the requester's reply reader; the
  /// reply waits this long for that reader, then is written anyway.
  std::chrono::milliseconds match_timeout{2000};
  /// How long a primer waits for every matched reader's acknowledgement: two heartbeat periods of the services
  /// preset (100 ms). The writer heartbeats while any reader has not acknowledged, so when a reader does not
  /// answer in time (a client that vanished without unmatching), the requesters waiting since before the primer
  /// have been heartbeated all the same and are let through.
  std::chrono::milliseconds ack_timeout{200};
};

/// Holds a service's reply back until the requester's reply reader can receive it, so that a client of any
/// DDS vendor that sends one request right after discovery gets its reply without resending.
///
/// Two things can lose such a reply: the server's writer may not have matched the requester's reader yet
/// (the reply goes to nobody), and a volatile reader of Cyclone DDS takes the first HEARTBEAT it gets from a
/// writer as its starting point and drops every sequence number up to that heartbeat's last one, including a
/// reply that arrived just before. So the gate waits until a reader of the requester's participant (the GUID
/// prefix of the request's writer) is matched and has been primed: for every newly matched reader, a thread of
/// the gate writes a primer sample (a reply with an empty header, which every client ignores) and waits until
/// the matched readers acknowledge it. An acknowledgement proves the reader has processed a heartbeat, so a
/// reply written later has a later sequence number and is delivered. Correlation stays in the payload
/// (DESIGN §4); the GUID prefix only says which reader to wait for. A reader is primed once, usually while its
/// client is still discovering the rest of the service, so only a client's first call can wait (about one
/// heartbeat period, 100 ms).
class ReplyGate {
 public:
  using Guid = MatchCounter::Guid;
  using GuidPrefix = MatchCounter::GuidPrefix;

  /// @param write_primer writes the primer sample on `writer`; false when DDS refused it.
  ReplyGate(MatchCounter& matches, eprosima::fastdds::dds::DataWriter* writer, std::function<bool()> write_primer,
            ReplyGateOptions options = {});
  ~ReplyGate();
  ReplyGate(const ReplyGate&) = delete;
  ReplyGate& operator=(const ReplyGate&) = delete;

  /// Blocks until a reply to a requester of participant `requester` can be delivered.
  /// @returns false when a bound elapsed first (the caller writes the reply anyway).
  bool open_for(const GuidPrefix& requester);
  /// Lets every waiting open_for return at once (the server is shutting down).
  void stop();

  /// Primers written and bounds that elapsed so far (for tests and diagnostics).
  uint64_t primers() const { return primers_.load(); }
  uint64_t timeouts() const { return timeouts_.load(); }

 private:
  void prime_readers();
  bool stopped();
  void request_primer(const Guid& reader);

  MatchCounter& matches_;
  eprosima::fastdds::dds::DataWriter* writer_;
  std::function<bool()> write_primer_;
  ReplyGateOptions options_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<Guid> pending_;    // readers to prime
  std::set<Guid> waiting_;    // readers a reply is waiting for (their client has discovered the writer)
  std::set<Guid> confirmed_;  // readers known to have processed a heartbeat of this writer
  bool stopping_ = false;
  std::atomic<uint64_t> primers_{0};
  std::atomic<uint64_t> timeouts_{0};
  std::thread primer_thread_;
};

}  // namespace stap::dds
