// ServerWatch on its own: which server departures end a call in flight.

#include <gtest/gtest.h>

#include "stap_dds/lost_servers.hpp"
#include "stap_dds/server_watch.hpp"

namespace stap::dds {
namespace {

ServerWatch::Guid writer(unsigned char id) {
  ServerWatch::Guid g;
  g.guidPrefix.value[0] = id;
  g.entityId.value[3] = 0x03;
  return g;
}

TEST(ServerWatch, ACallIsLostWhenItsOnlyServerLeaves) {
  LostServers registry;
  ServerWatch watch(registry, "sim/reset");
  watch.matched(writer(1));
  watch.watch(7);
  EXPECT_EQ(watch.lost(7), "");
  watch.unmatched(writer(1));
  EXPECT_NE(watch.lost(7).find("left the graph"), std::string::npos) << watch.lost(7);
  EXPECT_TRUE(watch.server_lost());
  EXPECT_TRUE(registry.lost_since("sim/reset").has_value());
}

TEST(ServerWatch, ACallSurvivesTheOldServerLeavingWhileARestartedOneHasIt) {
  // A restarted server is matched before the dead one's discovery lease ends; the call reaches both.
  LostServers registry;
  ServerWatch watch(registry, "skills/rollout");
  watch.matched(writer(1));
  watch.matched(writer(2));
  watch.watch(7);
  watch.unmatched(writer(1));
  EXPECT_EQ(watch.lost(7), "") << "the server still matched answers";
  EXPECT_FALSE(watch.server_lost());
  watch.unmatched(writer(2));
  EXPECT_NE(watch.lost(7), "");
}

TEST(ServerWatch, AServerMatchedAfterTheCallDoesNotKeepItAlive) {
  LostServers registry;
  ServerWatch watch(registry, "sim/execute_primitive");
  watch.matched(writer(1));
  watch.watch(7);
  watch.matched(writer(2));  // does not know the request
  EXPECT_TRUE(watch.new_server_since(7));
  watch.unmatched(writer(1));
  EXPECT_NE(watch.lost(7), "");
}

}  // namespace
}  // namespace stap::dds
