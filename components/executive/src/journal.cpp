#include "executive/journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "stap_core/errors.hpp"

namespace executive {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMagic = "stap-executive-journal 1";
constexpr const char* kEntrySuffix = ".entry";
constexpr const char* kTemporaryPrefix = ".tmp-";
constexpr const char* kLockName = ".lock";
constexpr const char* kRejectedDirectory = "rejected";
// Larger than any solve request or reply (a reply's frames are file names, not images).
constexpr std::size_t kMaxBytes = 64u << 20;

std::uint64_t fnv1a(const std::string& a, const std::string& b) {
  std::uint64_t hash = 1469598103934665603ull;
  for (const std::string* part : {&a, &b}) {
    for (const char c : *part) {
      hash ^= static_cast<unsigned char>(c);
      hash *= 1099511628211ull;
    }
  }
  return hash;
}

std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (const char c : bytes) {
    out += digits[static_cast<unsigned char>(c) >> 4];
    out += digits[static_cast<unsigned char>(c) & 15];
  }
  return out;
}

std::string unhex(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
  };
  if (text.size() % 2 != 0) throw JournalFormatError("client_id is not hex (odd length)");
  std::string out;
  for (std::size_t i = 0; i < text.size(); i += 2) {
    const int high = value(text[i]), low = value(text[i + 1]);
    if (high < 0 || low < 0) throw JournalFormatError("client_id is not lower-case hex");
    out += static_cast<char>(high * 16 + low);
  }
  return out;
}

std::uint64_t parse_number(const std::string& text, const std::string& field) {
  if (text.empty() || text.size() > 20 || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw JournalFormatError(field + " is not a number: '" + text + "'");
  }
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) throw JournalFormatError(field + " is out of range: '" + text + "'");
  return value;
}

JournalState parse_state(const std::string& text) {
  for (const JournalState s : {JournalState::kAccepted, JournalState::kAborted, JournalState::kDone}) {
    if (text == to_string(s)) return s;
  }
  throw JournalFormatError("unknown state '" + text + "'");
}

// Reads the head line by line: each must be "<field> <value>", in the order encode_journal_entry writes.
class HeadReader {
 public:
  explicit HeadReader(const std::string& bytes) : bytes_(bytes) {}
  std::string line(const char* what) {
    const auto end = bytes_.find('\n', position_);
    if (end == std::string::npos || end - position_ > 4096) {
      throw JournalFormatError(std::string("truncated or garbled before ") + what);
    }
    std::string text = bytes_.substr(position_, end - position_);
    position_ = end + 1;
    return text;
  }
  std::string field(const char* name) {
    const std::string text = line(name);
    const std::string prefix = std::string(name) + " ";
    if (text.compare(0, prefix.size(), prefix) != 0) throw JournalFormatError(std::string("expected field '") + name + "'");
    return text.substr(prefix.size());
  }
  std::size_t position() const { return position_; }

 private:
  const std::string& bytes_;
  std::size_t position_ = 0;
};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw JournalFormatError("cannot be read");
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

void fsync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw fs::filesystem_error("open for fsync", path, std::error_code(errno, std::generic_category()));
  const int result = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (result != 0) throw fs::filesystem_error("fsync", path, std::error_code(error, std::generic_category()));
}

}  // namespace

const char* to_string(JournalState state) {
  switch (state) {
    case JournalState::kAccepted: return "accepted";
    case JournalState::kAborted: return "aborted";
    case JournalState::kDone: return "done";
  }
  return "?";
}

std::string encode_journal_entry(const JournalEntry& entry) {
  std::ostringstream head;
  char checksum[17];
  std::snprintf(checksum, sizeof checksum, "%016llx",
                static_cast<unsigned long long>(fnv1a(entry.request, entry.reply)));
  head << kMagic << "\n"
       << "order " << entry.order << "\n"
       << "service " << entry.key.service << "\n"
       << "state " << to_string(entry.state) << "\n"
       << "sequence_number " << entry.key.sequence_number << "\n"
       << "client_id " << hex(entry.key.client_id) << "\n"
       << "request_bytes " << entry.request.size() << "\n"
       << "reply_bytes " << entry.reply.size() << "\n"
       << "checksum " << checksum << "\n\n";
  return head.str() + entry.request + entry.reply;
}

JournalEntry decode_journal_entry(const std::string& bytes) {
  HeadReader head(bytes);
  if (head.line("the magic line") != kMagic) throw JournalFormatError(std::string("not a journal entry (no '") + kMagic + "' line)");
  JournalEntry entry;
  entry.order = parse_number(head.field("order"), "order");
  entry.key.service = head.field("service");
  if (entry.key.service.empty() || entry.key.service.find(' ') != std::string::npos) {
    throw JournalFormatError("bad service name '" + entry.key.service + "'");
  }
  entry.state = parse_state(head.field("state"));
  entry.key.sequence_number = parse_number(head.field("sequence_number"), "sequence_number");
  entry.key.client_id = unhex(head.field("client_id"));
  const std::uint64_t request_bytes = parse_number(head.field("request_bytes"), "request_bytes");
  const std::uint64_t reply_bytes = parse_number(head.field("reply_bytes"), "reply_bytes");
  const std::string checksum = head.field("checksum");
  if (!head.line("the payload").empty()) throw JournalFormatError("no empty line after the head");
  if (request_bytes > kMaxBytes || reply_bytes > kMaxBytes) throw JournalFormatError("byte counts out of range");
  const std::size_t payload = bytes.size() - head.position();
  if (payload != request_bytes + reply_bytes) {
    throw JournalFormatError("holds " + std::to_string(payload) + " payload bytes, its head says " +
                             std::to_string(request_bytes + reply_bytes) + " (truncated?)");
  }
  entry.request = bytes.substr(head.position(), request_bytes);
  entry.reply = bytes.substr(head.position() + request_bytes);
  char expected[17];
  std::snprintf(expected, sizeof expected, "%016llx", static_cast<unsigned long long>(fnv1a(entry.request, entry.reply)));
  if (checksum != expected) throw JournalFormatError("checksum mismatch (" + checksum + ", bytes give " + expected + ")");
  if (entry.state == JournalState::kDone ? entry.reply.empty() : entry.request.empty()) {
    throw JournalFormatError(std::string("a ") + to_string(entry.state) + " entry without its " +
                             (entry.state == JournalState::kDone ? "reply" : "request"));
  }
  return entry;
}

std::string journal_file_name(const JournalKey& key) {
  std::string readable;
  for (const char c : key.client_id.substr(0, 48)) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-';
    readable += plain ? c : '_';
  }
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(
                    fnv1a(key.service + '\n' + key.client_id, '\n' + std::to_string(key.sequence_number))));
  return key.service + "_" + readable + "_" + std::to_string(key.sequence_number) + "_" + hash + kEntrySuffix;
}

void write_file_atomically(const fs::path& path, const std::string& bytes) {
  const fs::path temporary =
      path.parent_path() / (kTemporaryPrefix + path.filename().string() + "." + std::to_string(::getpid()));
  try {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      out.flush();
      if (!out) throw fs::filesystem_error("write", temporary, std::error_code(EIO, std::generic_category()));
    }
    fsync_path(temporary, O_RDONLY);
    fs::rename(temporary, path);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  // The rename itself survives a crash of the machine once the directory is on disk.
  fsync_path(path.parent_path(), O_RDONLY | O_DIRECTORY);
}

Journal::Journal(fs::path directory, std::size_t keep, Validator validator, Report report)
    : directory_(std::move(directory)), keep_(std::max<std::size_t>(keep, 1)), validator_(std::move(validator)),
      report_(std::move(report)) {
  fs::create_directories(directory_);
  const fs::path lock = directory_ / kLockName;
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw fs::filesystem_error("open", lock, std::error_code(errno, std::generic_category()));
  // Two executives on one journal would abort each other's requests. The kernel drops the lock with the process.
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    throw stap::FailedPreconditionError("the directory is in use by another executive (its .lock is held)");
  }
  try {
    recover();
  } catch (...) {
    ::close(lock_fd_);  // no destructor runs for a constructor that throws
    throw;
  }
}

Journal::~Journal() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void Journal::reject(const fs::path& file, const std::string& why) {
  const fs::path aside = directory_ / kRejectedDirectory;
  std::error_code error;
  fs::create_directories(aside, error);
  fs::path target = aside / file.filename();
  for (int n = 1; fs::exists(target, error) && n < 1000; ++n) target = aside / (file.filename().string() + "." + std::to_string(n));
  fs::rename(file, target, error);
  const std::string where = error ? "could not be moved aside (" + error.message() + "); ignored"
                                  : "moved to " + target.string();
  recovery_.rejected.push_back(file.filename().string());
  if (report_) report_("journal entry '" + file.filename().string() + "' rejected: " + why + "; " + where);
}

void Journal::recover() {
  std::vector<fs::path> files;
  for (const fs::directory_entry& item : fs::directory_iterator(directory_)) files.push_back(item.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    if (name == kLockName || name == kRejectedDirectory) continue;
    std::error_code error;
    if (name.rfind(kTemporaryPrefix, 0) == 0) {
      // A write the previous run did not finish: the entry it was replacing (if any) is still whole.
      fs::remove(file, error);
      ++recovery_.interrupted_writes;
      continue;
    }
    if (!fs::is_regular_file(file, error)) {
      reject(file, "not a regular file");
      continue;
    }
    JournalEntry entry;
    try {
      entry = decode_journal_entry(read_file(file));
    } catch (const JournalFormatError& e) {
      reject(file, e.what());
      continue;
    }
    if (name != journal_file_name(entry.key)) {
      reject(file, "its name does not match its key (expected " + journal_file_name(entry.key) + ")");
      continue;
    }
    if (validator_) {
      const std::string why = validator_(entry);
      if (!why.empty()) {
        reject(file, why);
        continue;
      }
    }
    next_order_ = std::max(next_order_, entry.order + 1);
    if (entry.state == JournalState::kAccepted) {
      // The previous executive stopped while it ran: it will never finish.
      entry.state = JournalState::kAborted;
      write_file_atomically(file, encode_journal_entry(entry));
    }
    entries_[entry.key] = std::move(entry);
  }
  prune();
  for (const auto& [key, entry] : entries_) {
    if (entry.state == JournalState::kAborted) ++recovery_.aborted;
    if (entry.state == JournalState::kDone) ++recovery_.done;
  }
}

std::optional<JournalEntry> Journal::find(const JournalKey& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(key);
  if (found == entries_.end()) return std::nullopt;
  return found->second;
}

std::size_t Journal::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return entries_.size();
}

void Journal::store(const JournalKey& key, JournalState state, std::string request, std::string reply) {
  JournalEntry entry;
  entry.key = key;
  entry.state = state;
  entry.order = next_order_++;
  entry.request = std::move(request);
  entry.reply = std::move(reply);
  write_file_atomically(directory_ / journal_file_name(key), encode_journal_entry(entry));
  entries_[key] = std::move(entry);
}

void Journal::accept(const JournalKey& key, std::string request_cdr) {
  std::lock_guard<std::mutex> lock(mutex_);
  store(key, JournalState::kAccepted, std::move(request_cdr), "");
}

void Journal::finish(const JournalKey& key, std::string reply_cdr) {
  std::lock_guard<std::mutex> lock(mutex_);
  // The request is no longer needed: a resend gets this reply.
  store(key, JournalState::kDone, "", std::move(reply_cdr));
  prune();
}

void Journal::prune() {
  // Entries still running are never dropped; of the others the oldest go beyond `keep`.
  std::vector<std::pair<std::uint64_t, JournalKey>> settled;
  for (const auto& [key, entry] : entries_) {
    if (entry.state != JournalState::kAccepted) settled.emplace_back(entry.order, key);
  }
  if (settled.size() <= keep_) return;
  std::sort(settled.begin(), settled.end());
  for (std::size_t i = 0; i + keep_ < settled.size(); ++i) {
    std::error_code ignored;
    fs::remove(directory_ / journal_file_name(settled[i].second), ignored);
    entries_.erase(settled[i].second);
  }
}

}  // namespace executive
