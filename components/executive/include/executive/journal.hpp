#pragma once

// The executive's request journal: every accepted solve request is kept on disk until it has a reply, so that
// an executive killed mid-solve and started again answers a client that resends that request (same header)
// SOLVE_STATUS_ABORTED instead of silently forgetting it, and one that resends a finished request its reply.
//
// This file is the byte level (no DDS types): one file per request in the journal directory, written to a
// temporary file and renamed (a reader never sees half an entry), the previous run's unfinished entries turned
// into aborted ones when the journal is opened, and corrupt or foreign files moved aside to rejected/.
// journal_codec.hpp adds the message types.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace executive {

/// Which request: the service it came to and the header the client gave it (a resend reuses the header).
struct JournalKey {
  std::string service;  ///< "solve" or "solve_v2"
  std::string client_id;
  std::uint64_t sequence_number = 0;
  bool operator<(const JournalKey& other) const {
    return std::tie(service, client_id, sequence_number) <
           std::tie(other.service, other.client_id, other.sequence_number);
  }
};

enum class JournalState {
  kAccepted,  ///< running (or waiting for the other solve service); no reply yet
  kAborted,   ///< was accepted when the previous executive stopped: never finished, never answered
  kDone,      ///< finished; `reply` holds the reply
};

const char* to_string(JournalState state);

struct JournalEntry {
  JournalKey key;
  JournalState state = JournalState::kAccepted;
  std::uint64_t order = 0;  ///< when it was written, counted across runs (the oldest are dropped first)
  std::string request;      ///< the request's CDR bytes (kept for accepted and aborted entries)
  std::string reply;        ///< the reply's CDR bytes (done entries)
};

/// A journal file that is not an entry this code wrote: what is wrong with it.
class JournalFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The file format: a text head (magic and version, order, service, state, sequence number, client id in hex,
/// the byte counts and an FNV-1a 64 checksum of the bytes), an empty line, then the request and reply bytes.
std::string encode_journal_entry(const JournalEntry& entry);
/// @throws JournalFormatError naming the first thing that is wrong (truncation, a bad field, a bad checksum).
JournalEntry decode_journal_entry(const std::string& bytes);
/// The file name of a key's entry: readable (service, client id, sequence number) and unique (a hash of the key,
/// since a client id from another DDS vendor may hold characters a file name cannot).
std::string journal_file_name(const JournalKey& key);

/// Writes `bytes` to `path` so that `path` holds either its old content or all of `bytes`: a temporary file in
/// the same directory, fsync, rename over `path`, fsync of the directory.
/// @throws std::filesystem::filesystem_error when a step fails (the temporary file is removed).
void write_file_atomically(const std::filesystem::path& path, const std::string& bytes);

/// Thread-safe: the solve and solve_v2 services write from their own threads.
class Journal {
 public:
  /// Checks an entry beyond its format (its bytes decode as the service's message types, the request's header
  /// is the key): "" when good, else why not. Entries it refuses are rejected like corrupt ones.
  using Validator = std::function<std::string(const JournalEntry&)>;
  using Report = std::function<void(const std::string&)>;

  struct Recovery {
    std::size_t aborted = 0;                    ///< unfinished entries of the previous run, now aborted
    std::size_t done = 0;                       ///< finished entries kept for resends
    std::vector<std::string> rejected;          ///< files moved to rejected/ (corrupt or foreign), by name
    std::size_t interrupted_writes = 0;         ///< temporary files of a write the previous run did not finish
  };

  /// Opens `directory` (created when missing), locks it against a second executive, and reads every entry:
  /// accepted ones become aborted (rewritten so), a file that is not a valid entry is reported through `report`
  /// by name and moved to `directory`/rejected/, leftover temporary files are removed. At most `keep` finished
  /// and aborted entries are kept (the oldest go first).
  /// @throws stap::FailedPreconditionError when another process holds the directory's lock;
  ///         std::filesystem::filesystem_error when the directory cannot be created or read.
  Journal(std::filesystem::path directory, std::size_t keep, Validator validator, Report report);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  const std::filesystem::path& directory() const { return directory_; }
  const Recovery& recovery() const { return recovery_; }

  /// The entry of `key` (aborted or done from an earlier run, or from this one), if any.
  std::optional<JournalEntry> find(const JournalKey& key) const;
  /// Records an accepted request before it runs. @throws std::filesystem::filesystem_error.
  void accept(const JournalKey& key, std::string request_cdr);
  /// Replaces the accepted entry by the finished one with its reply, then drops the oldest finished entries
  /// beyond `keep`. @throws std::filesystem::filesystem_error.
  void finish(const JournalKey& key, std::string reply_cdr);
  /// Entries held (any state).
  std::size_t size() const;

 private:
  void recover();
  void reject(const std::filesystem::path& file, const std::string& why);
  void store(const JournalKey& key, JournalState state, std::string request, std::string reply);
  void prune();

  std::filesystem::path directory_;
  std::size_t keep_;
  Validator validator_;
  Report report_;
  mutable std::mutex mutex_;
  int lock_fd_ = -1;
  std::uint64_t next_order_ = 1;
  std::map<JournalKey, JournalEntry> entries_;
  Recovery recovery_;
};

}  // namespace executive
