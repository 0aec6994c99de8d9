#include <gtest/gtest.h>

#include <unistd.h>

#include "stap_load/load_stats.hpp"

namespace {

TEST(Quantile, NearestRank) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // unsorted on purpose
  EXPECT_EQ(stap_load::quantile(v, 0.5), 50);
  EXPECT_EQ(stap_load::quantile(v, 0.99), 99);
  EXPECT_EQ(stap_load::quantile(v, 1.0), 100);
  EXPECT_EQ(stap_load::quantile(v, 0.0), 1);
  EXPECT_EQ(stap_load::quantile({7}, 0.99), 7);
  EXPECT_THROW(stap_load::quantile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(stap_load::quantile({1}, 1.5), std::invalid_argument);
}

TEST(Resident, ParsesVmRss) {
  EXPECT_EQ(stap_load::resident_kib_from_status("Name:\tx\nVmPeak:\t  9 kB\nVmRSS:\t   1234 kB\nThreads: 3\n"), 1234);
  EXPECT_THROW(stap_load::resident_kib_from_status("Name:\tkthreadd\n"), std::runtime_error);
  EXPECT_THROW(stap_load::resident_kib_from_status("VmRSS:\tlots\n"), std::runtime_error);
  EXPECT_GT(stap_load::resident_kib(static_cast<int>(getpid())), 0);
  EXPECT_THROW(stap_load::resident_kib(-5), std::runtime_error);
}

TEST(Tally, OneReplyEach) {
  stap_load::Tally t;
  t.sent = 3;
  t.outcomes = {{"STATUS_OK", false, 1}, {"STATUS_UNAVAILABLE", true, 0.01}};
  EXPECT_FALSE(t.exactly_one_reply_each());  // one reply missing
  t.outcomes.push_back({"STATUS_UNAVAILABLE", false, 10});  // the server died: not the documented refusal
  EXPECT_FALSE(t.exactly_one_reply_each());
  EXPECT_EQ(t.unexpected(), 1u);
  t.outcomes.back() = {"STATUS_OK", false, 2};
  EXPECT_TRUE(t.exactly_one_reply_each());
  EXPECT_EQ(t.by_status().at("STATUS_UNAVAILABLE (queue full)"), 1u);
  EXPECT_EQ(t.by_status().at("STATUS_OK"), 2u);
}

}  // namespace
