// The executive's request journal without DDS: entries survive a reopen (a restart), an unfinished one comes
// back aborted, files are replaced whole, corrupt and foreign files are reported by name and moved aside, a
// second executive cannot share the directory, old entries are dropped; and journalled() answers a known
// request from the journal instead of running it again, and its intake records a request before its turn comes;
// over DDS (domain 153), an executive started on a
// journal answers a resend from it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "executive/executive.hpp"
#include "executive/journal.hpp"
#include "executive/journal_codec.hpp"
#include "stap_core/errors.hpp"
#include "stap_dds/service_client.hpp"
#include "stap_dds/testing.hpp"

namespace executive {
namespace {

namespace fs = std::filesystem;
namespace msg = stap::msg;

class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/test_journal_XXXXXX";
    path_ = mkdtemp(pattern);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

void spit(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& item : fs::directory_iterator(dir)) names.push_back(item.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct Reports {
  std::vector<std::string> lines;
  Journal::Report sink() {
    return [this](const std::string& line) { lines.push_back(line); };
  }
};

const JournalKey kKey{"solve", "01.0f.aa.bb.1", 7};

TEST(JournalEntryFormat, RoundTripsEveryFieldAndAnyClientId) {
  JournalEntry entry;
  entry.key = {"solve_v2", std::string("id with spaces\nand a newline\0!", 31), 18446744073709551615ull};
  entry.state = JournalState::kAccepted;
  entry.order = 42;
  entry.request = std::string("\0\1binary\n\nbytes", 15);
  const JournalEntry back = decode_journal_entry(encode_journal_entry(entry));
  EXPECT_EQ(back.key.service, "solve_v2");
  EXPECT_EQ(back.key.client_id, entry.key.client_id);
  EXPECT_EQ(back.key.sequence_number, entry.key.sequence_number);
  EXPECT_EQ(back.state, JournalState::kAccepted);
  EXPECT_EQ(back.order, 42u);
  EXPECT_EQ(back.request, entry.request);
  EXPECT_TRUE(back.reply.empty());
  // The file name is a plain name whatever the client id holds.
  const std::string name = journal_file_name(entry.key);
  EXPECT_EQ(name.find('/'), std::string::npos);
  EXPECT_EQ(name.find('\n'), std::string::npos);
  EXPECT_NE(journal_file_name(entry.key), journal_file_name({"solve", entry.key.client_id, entry.key.sequence_number}));
}

TEST(JournalEntryFormat, RefusesTruncationGarbageAndBitFlips) {
  JournalEntry entry;
  entry.key = kKey;
  entry.state = JournalState::kDone;
  entry.reply = "reply bytes";
  const std::string good = encode_journal_entry(entry);
  EXPECT_THROW(decode_journal_entry(good.substr(0, good.size() - 1)), JournalFormatError);
  EXPECT_THROW(decode_journal_entry(good.substr(0, 30)), JournalFormatError);
  EXPECT_THROW(decode_journal_entry(""), JournalFormatError);
  EXPECT_THROW(decode_journal_entry("hello world\n"), JournalFormatError);
  std::string flipped = good;
  flipped.back() ^= 1;
  try {
    decode_journal_entry(flipped);
    FAIL() << "a flipped payload bit was accepted";
  } catch (const JournalFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  JournalEntry empty_done = entry;
  empty_done.reply.clear();
  EXPECT_THROW(decode_journal_entry(encode_journal_entry(empty_done)), JournalFormatError);
}

TEST(JournalFiles, AtomicWriteReplacesWholeAndLeavesNoTemporaryFile) {
  TempDir dir;
  const fs::path file = dir.path() / "entry";
  write_file_atomically(file, "first");
  write_file_atomically(file, std::string(100000, 'x'));
  EXPECT_EQ(slurp(file), std::string(100000, 'x'));
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"entry"});
  // A directory that does not exist: the error comes out, nothing is left behind.
  EXPECT_THROW(write_file_atomically(dir.path() / "missing" / "entry", "x"), fs::filesystem_error);
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"entry"});
}

TEST(Journal, AnUnfinishedRequestComesBackAbortedAndAFinishedOneWithItsReply) {
  TempDir dir;
  const JournalKey finished{"solve_v2", "client.2", 1};
  {
    Journal journal(dir.path(), 32, {}, {});
    journal.accept(kKey, "request 7");
    EXPECT_EQ(decode_journal_entry(slurp(dir.path() / journal_file_name(kKey))).state, JournalState::kAccepted);
    journal.accept(finished, "request 1");
    journal.finish(finished, "reply 1");
  }  // the executive stops here, kKey still running
  Reports reports;
  {
    Journal journal(dir.path(), 32, {}, reports.sink());
    EXPECT_EQ(journal.recovery().aborted, 1u);
    EXPECT_EQ(journal.recovery().done, 1u);
    EXPECT_TRUE(journal.recovery().rejected.empty());
    const auto aborted = journal.find(kKey);
    ASSERT_TRUE(aborted);
    EXPECT_EQ(aborted->state, JournalState::kAborted);
    EXPECT_EQ(aborted->request, "request 7");
    const auto done = journal.find(finished);
    ASSERT_TRUE(done);
    EXPECT_EQ(done->state, JournalState::kDone);
    EXPECT_EQ(done->reply, "reply 1");
    EXPECT_FALSE(journal.find({"solve", "client.2", 1}));
    // Rewritten on disk: a second restart still answers it aborted.
    EXPECT_EQ(decode_journal_entry(slurp(dir.path() / journal_file_name(kKey))).state, JournalState::kAborted);
  }
  Journal again(dir.path(), 32, {}, {});
  EXPECT_EQ(again.recovery().aborted, 1u);
  EXPECT_TRUE(reports.lines.empty());
}

TEST(Journal, CorruptAndForeignFilesAreReportedByNameAndMovedAside) {
  TempDir dir;
  {
    Journal journal(dir.path(), 32, {}, {});
    journal.accept(kKey, "request 7");
  }
  const std::string good = journal_file_name(kKey);
  JournalEntry other;
  other.key = {"solve", "other", 3};
  other.request = "r";
  const std::string full = encode_journal_entry(other);
  spit(dir.path() / journal_file_name(other.key), full.substr(0, full.size() - 1));  // truncated
  spit(dir.path() / "garbage.entry", "\x7f" "ELF not an entry");
  spit(dir.path() / "notes.txt", "someone's notes");
  spit(dir.path() / "renamed.entry", full);  // a valid entry under a name that is not its key's
  fs::create_directory(dir.path() / "a_directory");
  spit(dir.path() / (".tmp-" + good + ".123"), "half a write");
  JournalEntry refused = other;
  refused.key = {"cancel", "x", 1};
  spit(dir.path() / journal_file_name(refused.key), encode_journal_entry(refused));

  Reports reports;
  const Journal::Validator only_solve = [](const JournalEntry& e) {
    return e.key.service == "cancel" ? std::string("service 'cancel' is not journalled") : std::string();
  };
  Journal journal(dir.path(), 32, only_solve, reports.sink());
  EXPECT_EQ(journal.recovery().aborted, 1u);
  EXPECT_EQ(journal.recovery().interrupted_writes, 1u);
  ASSERT_EQ(journal.recovery().rejected.size(), 6u);
  ASSERT_EQ(reports.lines.size(), 6u);
  const std::vector<std::string> names{journal_file_name(other.key), "garbage.entry", "notes.txt", "renamed.entry",
                                       "a_directory", journal_file_name(refused.key)};
  for (const std::string& name : names) {
    bool reported = false;
    for (const std::string& line : reports.lines) reported = reported || line.find("'" + name + "' rejected") != std::string::npos;
    EXPECT_TRUE(reported) << name << " was not reported";
    EXPECT_TRUE(fs::exists(dir.path() / "rejected" / name)) << name << " was not moved aside";
    EXPECT_FALSE(fs::exists(dir.path() / name)) << name << " is still in the journal";
  }
  // What is left: the lock, the rejected files and the one good entry.
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{".lock", "rejected", good}));
  EXPECT_TRUE(journal.find(kKey));
}

// Every truncation and many single-bit flips of a good entry: opening the journal never throws, and the file
// is either kept (its bytes still make a valid entry under its name, e.g. a changed order) or moved aside.
TEST(Journal, EveryTruncationAndBitFlipOfAnEntryIsKeptWholeOrRejectedNeverACrash) {
  TempDir dir;
  msg::SolveReply reply;
  reply.header().client_id("01.0f.aa.bb.1");
  reply.header().sequence_number(7);
  reply.task("hook_reach_1");
  JournalEntry good;
  good.key = kKey;
  good.state = JournalState::kDone;
  good.order = 12;
  good.reply = to_cdr<msg::SolveReplyPubSubType>(reply);
  const std::string bytes = encode_journal_entry(good);
  const std::string name = journal_file_name(kKey);
  std::vector<std::string> variants;
  for (std::size_t n = 0; n < bytes.size(); ++n) variants.push_back(bytes.substr(0, n));
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (const unsigned char bit : {0x01, 0x80}) {
      std::string flipped = bytes;
      flipped[i] = static_cast<char>(flipped[i] ^ bit);
      variants.push_back(flipped);
    }
  }
  std::size_t kept = 0, rejected = 0;
  fs::create_directories(dir.path() / "j");
  for (const std::string& variant : variants) {
    // One directory for all (a directory per variant made the test wait seconds on rmdir in this VM).
    fs::remove(dir.path() / "j" / "rejected" / name);
    spit(dir.path() / "j" / name, variant);
    Reports reports;
    std::unique_ptr<Journal> journal;
    ASSERT_NO_THROW(journal = std::make_unique<Journal>(dir.path() / "j", 32, validate_solve_entry, reports.sink()));
    if (journal->find(kKey)) {
      ++kept;
      EXPECT_TRUE(reports.lines.empty());
      EXPECT_EQ(journal->find(kKey)->reply, good.reply);  // the checksum covers the bytes a resend gets
    } else {
      ++rejected;
      EXPECT_EQ(journal->recovery().rejected.size(), 1u);
      EXPECT_TRUE(fs::exists(dir.path() / "j" / "rejected" / name));
    }
  }
  EXPECT_EQ(kept + rejected, variants.size());
  EXPECT_GT(rejected, variants.size() * 9 / 10);
}

TEST(Journal, ASecondExecutiveCannotOpenTheSameDirectory) {
  TempDir dir;
  Journal first(dir.path(), 32, {}, {});
  EXPECT_THROW(Journal(dir.path(), 32, {}, {}), stap::FailedPreconditionError);
}

TEST(Journal, KeepsOnlyTheNewestFinishedEntriesButNeverARunningOne) {
  TempDir dir;
  Journal journal(dir.path(), 3, {}, {});
  const JournalKey running{"solve", "c", 100};
  journal.accept(running, "long solve");
  for (std::uint64_t n = 1; n <= 5; ++n) {
    journal.accept({"solve", "c", n}, "request");
    journal.finish({"solve", "c", n}, "reply");
  }
  EXPECT_FALSE(journal.find({"solve", "c", 1}));
  EXPECT_FALSE(journal.find({"solve", "c", 2}));
  EXPECT_TRUE(journal.find({"solve", "c", 3}));
  EXPECT_TRUE(journal.find({"solve", "c", 5}));
  EXPECT_TRUE(journal.find(running));
  EXPECT_EQ(journal.size(), 4u);
  EXPECT_FALSE(fs::exists(dir.path() / journal_file_name({"solve", "c", 1})));
}

msg::SolveRequest request_with_header(const std::string& client, std::uint64_t sequence) {
  msg::SolveRequest request;
  request.header().client_id(client);
  request.header().sequence_number(sequence);
  request.task("hook_reach_1");
  request.seed(5);
  return request;
}

// The service server runs the intake as a request arrives: a request still waiting in the queue when the
// executive dies is on disk, and after the restart its resend is answered aborted like the running one's.
TEST(Journalled, AQueuedRequestIsJournalledAtIntakeAndAbortedAfterACrash) {
  TempDir dir;
  const msg::SolveRequest running = request_with_header("client.1", 1);
  const msg::SolveRequest queued = request_with_header("client.2", 1);
  {
    Journal journal(dir.path(), 32, validate_solve_entry, {});
    EXPECT_FALSE((journal_intake<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(&journal, "solve", running)));
    EXPECT_FALSE((journal_intake<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(&journal, "solve", queued)));
    const auto entry = journal.find({"solve", "client.2", 1});
    ASSERT_TRUE(entry);
    EXPECT_EQ(entry->state, JournalState::kAccepted);
    // The executive is killed while the first runs and the second waits: neither reaches journal_run.
  }
  Journal journal(dir.path(), 32, validate_solve_entry, {});
  EXPECT_EQ(journal.recovery().aborted, 2u);
  int runs = 0;
  const msg::SolveReply resent = journalled<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(
      &journal, "solve", queued, [&runs](const msg::SolveRequest&) {
        ++runs;
        return msg::SolveReply();
      });
  EXPECT_EQ(runs, 0);
  EXPECT_EQ(resent.status().code(), msg::STATUS_UNAVAILABLE);
  EXPECT_EQ(resent.status().message().rfind("aborted:", 0), 0u) << resent.status().message();
  EXPECT_EQ(resent.header().client_id(), "client.2");
}

TEST(Journalled, AKnownRequestIsAnsweredFromTheJournalNotRunAgain) {
  TempDir dir;
  int runs = 0;
  auto handler = [&runs](const msg::SolveRequest& r) {
    ++runs;
    msg::SolveReply reply;
    reply.task(r.task());
    reply.success(true);
    return reply;
  };
  const msg::SolveRequest finished = request_with_header("client.1", 1);
  const msg::SolveRequest interrupted = request_with_header("client.1", 2);
  {
    Journal journal(dir.path(), 32, validate_solve_entry, {});
    const msg::SolveReply reply =
        journalled<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(&journal, "solve", finished, handler);
    EXPECT_TRUE(reply.success());
    EXPECT_EQ(runs, 1);
    // The executive is killed while it runs the second one.
    journal.accept({"solve", "client.1", 2}, to_cdr<msg::SolveRequestPubSubType>(interrupted));
  }
  Reports reports;
  Journal journal(dir.path(), 32, validate_solve_entry, reports.sink());
  EXPECT_TRUE(reports.lines.empty());
  const msg::SolveReply again =
      journalled<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(&journal, "solve", finished, handler);
  EXPECT_EQ(runs, 1);
  EXPECT_EQ(again.status().code(), msg::STATUS_OK);
  EXPECT_TRUE(again.success());
  EXPECT_EQ(again.header().sequence_number(), 1u);
  const msg::SolveReply aborted =
      journalled<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(&journal, "solve", interrupted, handler);
  EXPECT_EQ(runs, 1);
  EXPECT_EQ(aborted.status().code(), msg::STATUS_UNAVAILABLE);
  EXPECT_EQ(aborted.status().message().rfind("aborted:", 0), 0u) << aborted.status().message();
  EXPECT_EQ(aborted.header().client_id(), "client.1");
  EXPECT_EQ(aborted.header().sequence_number(), 2u);
  EXPECT_EQ(aborted.task(), "hook_reach_1");
  EXPECT_EQ(aborted.seed(), 5u);
  // A new request (another sequence number) runs.
  journalled<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(&journal, "solve", request_with_header("client.1", 3), handler);
  EXPECT_EQ(runs, 2);
}

TEST(Journalled, SolveV2IsAbortedWithItsOwnStatusAndAFailureIsJournalledAsAnswered) {
  TempDir dir;
  msg::SolveRequestV2 request;
  request.header().client_id("c");
  request.header().sequence_number(9);
  request.goal("(on a b)");
  auto failing = [](const msg::SolveRequestV2&) -> msg::SolveReplyV2 {
    throw stap::InvalidArgumentError("no such goal");
  };
  msg::SolveRequestV2 failed = request;
  failed.header().sequence_number(10);
  {
    Journal journal(dir.path(), 32, validate_solve_entry, {});
    const auto reply =
        journalled<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>(&journal, "solve_v2", failed, failing);
    EXPECT_EQ(reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
    journal.accept({"solve_v2", "c", 9}, to_cdr<msg::SolveRequestV2PubSubType>(request));
  }
  Journal journal(dir.path(), 32, validate_solve_entry, {});
  auto never = [](const msg::SolveRequestV2&) -> msg::SolveReplyV2 {
    ADD_FAILURE() << "a journalled request ran again";
    return {};
  };
  const auto aborted =
      journalled<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>(&journal, "solve_v2", request, never);
  EXPECT_EQ(aborted.solve_status(), msg::SOLVE_STATUS_ABORTED);
  EXPECT_EQ(aborted.status().code(), msg::STATUS_UNAVAILABLE);
  EXPECT_EQ(aborted.goal(), "(on a b)");
  const auto refused =
      journalled<msg::SolveRequestV2PubSubType, msg::SolveReplyV2PubSubType>(&journal, "solve_v2", failed, never);
  EXPECT_EQ(refused.status().code(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(refused.status().message(), "no such goal");
}

TEST(Journalled, TheValidatorRefusesBytesThatAreNotTheServicesMessages) {
  JournalEntry entry;
  entry.key = {"solve", "c", 1};
  entry.request = to_cdr<msg::SolveRequestPubSubType>(request_with_header("c", 1));
  EXPECT_EQ(validate_solve_entry(entry), "");
  JournalEntry wrong_header = entry;
  wrong_header.key.sequence_number = 2;
  EXPECT_NE(validate_solve_entry(wrong_header), "");
  JournalEntry garbage = entry;
  garbage.request = "\x05\x05\x05";
  EXPECT_NE(validate_solve_entry(garbage), "");
  JournalEntry foreign = entry;
  foreign.key.service = "cancel";
  EXPECT_NE(validate_solve_entry(foreign).find("not one of"), std::string::npos);
  JournalEntry done;
  done.key = entry.key;
  done.state = JournalState::kDone;
  msg::SolveReply reply;
  reply.header().client_id("c");
  reply.header().sequence_number(1);
  done.reply = to_cdr<msg::SolveReplyPubSubType>(reply);
  EXPECT_EQ(validate_solve_entry(done), "");
}

TEST(Journalled, WithoutAJournalTheHandlerJustRuns) {
  int runs = 0;
  auto handler = [&runs](const msg::SolveRequest&) {
    ++runs;
    return msg::SolveReply();
  };
  journalled<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(nullptr, "solve", request_with_header("c", 1), handler);
  journalled<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(nullptr, "solve", request_with_header("c", 1), handler);
  EXPECT_EQ(runs, 2);
}

TEST(ExecutiveJournal, AnExecutiveStartedOnAJournalAnswersResendsFromIt) {
  using namespace std::chrono_literals;
  TempDir dir;
  const int domain = 153;
  auto participant = stap::dds::testing::client_participant(domain);
  stap::dds::ServiceClient<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType> client(participant, "executive/solve");
  // What an earlier executive left: the client's call 1 was running, call 2 had finished.
  {
    Journal earlier(dir.path(), 32, validate_solve_entry, {});
    earlier.accept({"solve", client.client_id(), 1}, to_cdr<msg::SolveRequestPubSubType>(request_with_header(client.client_id(), 1)));
    msg::SolveReply finished;
    finished.header().client_id(client.client_id());
    finished.header().sequence_number(2);
    finished.task("from the journal");
    finished.success(true);
    earlier.accept({"solve", client.client_id(), 2}, "r");
    earlier.finish({"solve", client.client_id(), 2}, to_cdr<msg::SolveReplyPubSubType>(finished));
  }
  auto exec = stap::dds::testing::make_component<Executive>("executive", domain);
  exec->set_parameters({{"journal_dir", YAML::Load(dir.path().string())}});
  exec->bring_up();
  // A second executive on the same journal refuses to configure.
  auto second = stap::dds::testing::make_component<Executive>("executive_2", domain);
  second->set_parameters({{"journal_dir", YAML::Load(dir.path().string())}});
  const auto refused = second->change_state(stap::msg::TRANSITION_CONFIGURE);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("in use by another executive"), std::string::npos) << refused.message;

  const auto aborted = client.call(request_with_header("", 0), {20s, 1s});  // the client numbers it 1
  EXPECT_EQ(aborted.status().code(), msg::STATUS_UNAVAILABLE) << aborted.status().message();
  EXPECT_EQ(aborted.status().message().rfind("aborted:", 0), 0u) << aborted.status().message();
  EXPECT_EQ(aborted.task(), "hook_reach_1");
  const auto done = client.call(request_with_header("", 0), {20s, 1s});  // 2
  EXPECT_EQ(done.status().code(), msg::STATUS_OK) << done.status().message();
  EXPECT_EQ(done.task(), "from the journal");
  EXPECT_TRUE(done.success());
  // A new request runs (and is refused: there is no such task), and the refusal is journalled as its answer.
  msg::SolveRequest unknown = request_with_header("", 0);
  unknown.task("no_such_task");
  const auto ran = client.call(unknown, {20s, 1s});  // 3
  EXPECT_EQ(ran.status().code(), msg::STATUS_INVALID_ARGUMENT) << ran.status().message();
  exec.reset();  // releases the journal's lock
  second.reset();
  Journal after(dir.path(), 32, validate_solve_entry, {});
  const auto third = after.find({"solve", client.client_id(), 3});
  ASSERT_TRUE(third);
  EXPECT_EQ(third->state, JournalState::kDone);
  msg::SolveReply journalled_reply;
  ASSERT_TRUE(from_cdr<msg::SolveReplyPubSubType>(third->reply, journalled_reply));
  EXPECT_EQ(journalled_reply.status().code(), msg::STATUS_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace executive
