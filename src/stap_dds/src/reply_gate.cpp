#include "stap_dds/reply_gate.hpp"

#include <utility>

namespace stap::dds {

ReplyGate::ReplyGate(MatchCounter& matches, eprosima::fastdds::dds::DataWriter* writer,
                     std::function<bool()> write_primer, ReplyGateOptions options)
    : matches_(matches), writer_(writer), write_primer_(std::move(write_primer)), options_(options) {
  if (!options_.enabled) return;
  primer_thread_ = std::thread([this] { prime_readers(); });
  // Readers matched from now on are primed as they come; those matched before are primed on first use.
  matches_.on_reader_matched([this](const Guid& reader) { request_primer(reader); });
}

ReplyGate::~ReplyGate() {
  matches_.on_reader_matched({});
  stop();
  if (primer_thread_.joinable()) primer_thread_.join();
}

void ReplyGate::stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stopping_ = true;
  changed_.notify_all();
}

bool ReplyGate::stopped() {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopping_;
}

void ReplyGate::request_primer(const Guid& reader) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (confirmed_.count(reader)) return;
  pending_.insert(reader);
  changed_.notify_all();
}

bool ReplyGate::open_for(const GuidPrefix& requester) {
  if (!options_.enabled) return true;
  std::optional<Guid> reader;
  const auto match_deadline = std::chrono::steady_clock::now() + options_.match_timeout;
  while (!reader && !stopped() && std::chrono::steady_clock::now() < match_deadline) {
    reader = matches_.wait_for_reader_in(requester, std::chrono::milliseconds(20));
  }
  if (!reader) {
    ++timeouts_;
    return false;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (confirmed_.count(*reader)) return true;
  waiting_.insert(*reader);
  pending_.insert(*reader);
  changed_.notify_all();
  // At most two primer rounds: one that was already under way, and the one this request asked for.
  const auto deadline = std::chrono::steady_clock::now() + 2 * options_.ack_timeout + std::chrono::milliseconds(100);
  const bool ok = changed_.wait_until(lock, deadline, [&] { return stopping_ || confirmed_.count(*reader) > 0; });
  waiting_.erase(*reader);
  if (!ok) ++timeouts_;
  return ok && !stopping_;
}

void ReplyGate::prime_readers() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !pending_.empty(); });
    if (stopping_) return;
    const std::set<Guid> batch = std::move(pending_);
    pending_.clear();
    // Whose client has discovered the writer (a request of theirs came): the primer's heartbeats reach them.
    std::set<Guid> requested;
    for (const Guid& reader : batch) {
      if (waiting_.count(reader)) requested.insert(reader);
    }
    lock.unlock();
    ++primers_;
    const auto wait = eprosima::fastrtps::Duration_t(static_cast<double>(options_.ack_timeout.count()) / 1000.0);
    const bool acknowledged =
        write_primer_() && writer_->wait_for_acknowledgments(wait) == ReturnCode_t::RETCODE_OK;
    const std::set<Guid> matched = matches_.matched_readers();
    lock.lock();
    // Keep only readers still matched, so that the set does not grow with every client that came and went.
    std::set<Guid> confirmed;
    for (const Guid& reader : acknowledged ? batch : requested) {
      if (matched.count(reader)) confirmed.insert(reader);
    }
    for (const Guid& reader : confirmed_) {
      if (matched.count(reader)) confirmed.insert(reader);
    }
    confirmed_ = std::move(confirmed);
    changed_.notify_all();
  }
}

}  // namespace stap::dds
