#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/replay_buffer.hpp"

namespace stap::nn {
namespace {

// Transition i: row r of the state holds the value 100·i + r in every feature (rows ≤ objects), the action
// holds i, so a sampled row can be traced back.
Transition make_transition(int i, int objects = 5, int arguments = 2) {
  Transition t;
  for (int r = 0; r <= objects; ++r) {
    for (int f = 0; f < kObjectFeatures; ++f) t.state[r * kObjectFeatures + f] = static_cast<float>(100 * i + r);
  }
  t.next_state = t.state * 2;
  t.action.setConstant(static_cast<float>(i));
  t.reward = static_cast<float>(i % 2);
  t.num_object_rows = objects;
  t.num_argument_rows = arguments;
  return t;
}

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()))).string();
}

TEST(ReplayBuffer, RingKeepsTheNewest) {
  ReplayBuffer b(3);
  EXPECT_TRUE(b.empty());
  for (int i = 0; i < 5; ++i) b.add(make_transition(i));
  EXPECT_EQ(b.size(), 3u);
  EXPECT_EQ(b.at(0), make_transition(2));
  EXPECT_EQ(b.at(2), make_transition(4));
  EXPECT_THROW(b.at(3), std::out_of_range);
  EXPECT_THROW(ReplayBuffer(0), InvalidArgumentError);
  Transition bad = make_transition(0);
  bad.num_argument_rows = 6;
  EXPECT_THROW(b.add(bad), InvalidArgumentError);
}

TEST(ReplayBuffer, SaveLoadIsBitExactWithTheRingState) {
  ReplayBuffer b(4);
  for (int i = 0; i < 6; ++i) b.add(make_transition(i, 1 + i % 5, i % 2));
  Json description = Json::object();
  description["skill"] = "pick";
  const std::string path = temp_file("replay.safetensors");
  b.save(path, description);
  Json back_description;
  ReplayBuffer back = ReplayBuffer::load(path, &back_description);
  EXPECT_TRUE(back == b);
  EXPECT_EQ(back_description.at("skill").get<std::string>(), "pick");
  // Adding to both keeps them equal (the ring position came back too).
  back.add(make_transition(9));
  b.add(make_transition(9));
  EXPECT_TRUE(back == b);
  // A file that is not a replay buffer is refused.
  write_file_atomically(path, "garbage!");
  EXPECT_THROW(ReplayBuffer::load(path), FileFormatError);
  std::filesystem::remove(path);
}

TEST(ReplayBuffer, SamplesReshuffleOnlyTheOtherObjects) {
  ReplayBuffer b(100);
  for (int i = 0; i < 50; ++i) b.add(make_transition(i, 5, 2));
  Rng rng(3);
  SacBatch batch;
  std::set<std::vector<int>> orders;
  for (int round = 0; round < 20; ++round) {
    b.sample(32, rng, true, batch);
    ASSERT_EQ(batch.states.rows(), 32);
    for (int k = 0; k < 32; ++k) {
      const int i = static_cast<int>(batch.actions(k, 0));
      EXPECT_EQ(batch.rewards(k, 0), static_cast<float>(i % 2));
      std::vector<int> rows;
      for (int r = 0; r < kMaxObjects; ++r) rows.push_back(static_cast<int>(batch.states(k, r * kObjectFeatures)) - 100 * i);
      // EE and the two arguments stay, rows 3..5 are a permutation of the others, 6..7 stay empty.
      EXPECT_EQ(rows[0], 0);
      EXPECT_EQ(rows[1], 1);
      EXPECT_EQ(rows[2], 2);
      EXPECT_EQ(std::set<int>(rows.begin() + 3, rows.begin() + 6), (std::set<int>{3, 4, 5}));
      EXPECT_EQ(batch.states(k, 6 * kObjectFeatures), 0.0f);
      orders.insert(std::vector<int>(rows.begin() + 3, rows.begin() + 6));
    }
  }
  EXPECT_EQ(orders.size(), 6u);  // every permutation of three objects shows up
  b.sample(16, rng, false, batch);
  for (int k = 0; k < 16; ++k) {
    const int i = static_cast<int>(batch.actions(k, 0));
    EXPECT_EQ(batch.states.row(k), make_transition(i).state);
  }
  ReplayBuffer empty(3);
  EXPECT_THROW(empty.sample(4, rng, true, batch), FailedPreconditionError);
}

}  // namespace
}  // namespace stap::nn
