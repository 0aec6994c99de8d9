// Transit planning inside the primitives: the OMPL free-space planner steers around an obstacle that the
// straight joint-space move would knock over, fails with its own reason when it cannot, stays deterministic,
// and plans against the same shapes the physics world simulates.

#include <gtest/gtest.h>

#include <cmath>

#include "stap_motion/scene_geometry.hpp"
#include "stap_sim/scene.hpp"
#include "stap_sim/simulator.hpp"
#include "stap_sim/transit_free_space_planner.hpp"
#include "world.hpp"

namespace stap::sim {
namespace {

constexpr Action kBoxGrasp{0.0, 0.0, 0.0, -0.5};

// The straight joint-space move from home to the pre-grasp pose above red_box (0.5, 0.25, 0.4) sweeps the
// hand through the top of a 44 cm pole standing at (0.46, 0.09); nothing else is in the way.
std::vector<SceneObject> pole_scene() {
  return {make_table(), make_box("red_box", default_box_size("red_box"), 0.5, 0.25, 0.0),
          make_box("pole", Eigen::Vector3d(0.05, 0.05, 0.44), 0.46, 0.09, 0.0)};
}

// Takes the straight line whatever is in the way: what a planner without collision checks would do.
class BlindPlanner final : public FreeSpacePlanner {
 public:
  FreeSpacePath plan(const motion::PandaModel&, const motion::JointVector& start, const motion::JointVector& goal,
                     CollisionQuery&) override {
    FreeSpacePath path;
    path.ok = true;
    path.waypoints = {start, goal};
    return path;
  }
};

const Pose& pose_of(const WorldSnapshot& s, const std::string& name) { return s.find_object(name)->state.pose; }

TEST(TransitPrimitives, APickWhoseStraightMoveWouldKnockAPoleOverNowSucceeds) {
  const auto scene = pole_scene();
  // Blind straight line: the hand hits the pole and knocks it over.
  {
    Simulator sim;
    sim.set_free_space_planner(std::make_shared<BlindPlanner>());
    sim.reset(scene, 0);
    const PrimitiveResult r = sim.execute({"pick", {"red_box", "table"}, kBoxGrasp});
    EXPECT_EQ(r.failure, FailureReason::kObjectMoved) << to_string(r.failure) << ": " << r.message;
    EXPECT_LT((pose_of(r.state, "pole").orientation * Eigen::Vector3d::UnitZ()).z(), 0.5) << "the pole fell";
  }
  // Straight line with collision checks: refused before anything moves.
  {
    SimulationConfig config;
    config.free_space_planner = "straight_line";
    Simulator sim(config);
    sim.reset(scene, 0);
    const PrimitiveResult r = sim.execute({"pick", {"red_box", "table"}, kBoxGrasp});
    EXPECT_EQ(r.failure, FailureReason::kNoCollisionFreePath) << r.message;
    EXPECT_NE(r.message.find("pole"), std::string::npos) << r.message;
  }
  // Transit planning (the default): around the pole, and the pick succeeds with the pole untouched.
  {
    auto planner = std::make_shared<TransitFreeSpacePlanner>();
    Simulator sim;
    sim.set_free_space_planner(planner);
    sim.reset(scene, 0);
    const Pose pole = pose_of(sim.snapshot(), "pole");
    const PrimitiveResult r = sim.execute({"pick", {"red_box", "table"}, kBoxGrasp});
    ASSERT_TRUE(r.success()) << to_string(r.failure) << ": " << r.message;
    EXPECT_EQ(r.state.held_object, "red_box");
    EXPECT_LT((pose_of(r.state, "pole").position - pole.position).norm(), 2e-3);
    EXPECT_GT((pose_of(r.state, "pole").orientation * Eigen::Vector3d::UnitZ()).z(), 0.999);
    const TransitFreeSpaceStats stats = planner->stats();
    EXPECT_EQ(stats.calls, 1);
    EXPECT_EQ(stats.planned, 1);
    EXPECT_EQ(stats.failures, 0);
    const motion::TransitResult last = planner->last_result();
    EXPECT_TRUE(last.ok()) << last.message;
    EXPECT_FALSE(last.straight_line);
    EXPECT_GE(last.path.size(), 3u);
  }
}

TEST(TransitPrimitives, StraightMovesAreNotPlannedAndTheDefaultIsOmpl) {
  EXPECT_EQ(SimulationConfig{}.free_space_planner, "ompl");
  SimulationConfig bad;
  bad.free_space_planner = "teleport";
  EXPECT_THROW(bad.validate(), InvalidArgumentError);
  auto planner = std::make_shared<TransitFreeSpacePlanner>();
  Simulator sim;
  sim.set_free_space_planner(planner);
  std::mt19937_64 rng(1);
  sim.reset(pick_scene(rng), 1);
  const PrimitiveResult r = sim.execute({"pick", {"red_box", "table"}, kBoxGrasp});
  EXPECT_TRUE(r.success()) << r.message;
  EXPECT_EQ(planner->stats().straight_line, 1);
  EXPECT_EQ(planner->stats().planned, 0);
}

TEST(TransitPrimitives, ATransitFailureIsAPrimitiveFailureWithItsOwnReason) {
  TransitFreeSpacePlannerOptions options;
  options.planner.max_checks = 30;  // far too few to get around the pole
  Simulator sim;
  sim.set_free_space_planner(std::make_shared<TransitFreeSpacePlanner>(options));
  sim.reset(pole_scene(), 0);
  const WorldSnapshot before = sim.snapshot();
  const PrimitiveResult r = sim.execute({"pick", {"red_box", "table"}, kBoxGrasp});
  EXPECT_EQ(r.failure, FailureReason::kNoCollisionFreePath);
  EXPECT_NE(r.message.find("transit planning: timeout"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("pole"), std::string::npos) << r.message;
  EXPECT_TRUE(approx_equal(r.state, before, 1e-4, 1e-3)) << "nothing moved";
}

TEST(TransitPrimitives, PlannedPrimitivesAreDeterministicAndCached) {
  auto planner = std::make_shared<TransitFreeSpacePlanner>();
  Simulator sim;
  sim.set_free_space_planner(planner);
  sim.reset(pole_scene(), 0);
  const WorldSnapshot start = sim.snapshot();
  const PrimitiveResult first = sim.execute({"pick", {"red_box", "table"}, kBoxGrasp});
  ASSERT_TRUE(first.success()) << first.message;
  sim.restore(start);
  const PrimitiveResult again = sim.execute({"pick", {"red_box", "table"}, kBoxGrasp});
  EXPECT_EQ(planner->stats().cache_hits, 1);
  EXPECT_TRUE(again.state == first.state) << "bit-identical outcome from the cached path";
  // A fresh planner (no cache) plans the same path again.
  Simulator other;
  other.restore(start);
  const PrimitiveResult fresh = other.execute({"pick", {"red_box", "table"}, kBoxGrasp});
  EXPECT_TRUE(fresh.state == first.state) << "bit-identical outcome from a fresh, seeded query";
}

TEST(TransitPrimitives, PlannerShapesAreThePhysicsWorldsShapes) {
  // Every object kind, turned: the AABB of stap_motion's parts equals that of the ODE geoms.
  WorldSnapshot snapshot;
  snapshot.objects = {make_table(), make_box("red_box", default_box_size("red_box"), 0.5, 0.1, 0.4),
                      make_hook(0.45, -0.2, 0.7), make_rack(0.7, 0.2, -0.3)};
  const SimulationConfig config;
  const motion::PandaModel model;
  detail::World world(config, model, snapshot, 0);
  for (int i = 0; i < world.object_count(); ++i) {
    const SceneObject& object = snapshot.objects[i];
    Eigen::AlignedBox3d expected;
    for (const motion::LinkGeometry& part : motion::object_geometry(object)) {
      const Eigen::Isometry3d pose = object.state.pose.isometry() * part.offset;
      if (part.shape == motion::LinkGeometry::kBox) {
        for (int c = 0; c < 8; ++c) {
          const Eigen::Vector3d corner((c & 1 ? 0.5 : -0.5) * part.box_size.x(), (c & 2 ? 0.5 : -0.5) * part.box_size.y(),
                                       (c & 4 ? 0.5 : -0.5) * part.box_size.z());
          expected.extend(pose * corner);
        }
      } else {
        const Eigen::Vector3d half_axis = pose.linear().col(2) * 0.5 * part.length;
        const Eigen::Vector3d r = Eigen::Vector3d::Constant(part.radius);
        expected.extend(pose.translation() + half_axis + r);
        expected.extend(pose.translation() + half_axis - r);
        expected.extend(pose.translation() - half_axis + r);
        expected.extend(pose.translation() - half_axis - r);
      }
    }
    const Eigen::AlignedBox3d actual = world.object_aabb(i);
    EXPECT_LT((actual.min() - expected.min()).cwiseAbs().maxCoeff(), 1e-6) << object.name;
    EXPECT_LT((actual.max() - expected.max()).cwiseAbs().maxCoeff(), 1e-6) << object.name;
  }
}

}  // namespace
}  // namespace stap::sim
