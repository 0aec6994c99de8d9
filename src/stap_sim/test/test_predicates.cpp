// The geometric predicate evaluator (stap_sim/predicates.hpp) on hand-built scenes.

#include <gtest/gtest.h>

#include <cmath>

#include "stap_core/errors.hpp"
#include "stap_sim/predicates.hpp"
#include "stap_sim/scene.hpp"

namespace stap::sim {
namespace {

Predicate P(const std::string& text) { return parse_predicate(text); }

// A blue box (0.05 × 0.05 × 0.106) called `name`.
SceneObject blue(const std::string& name, double x, double y, double yaw = 0.0, double support_z = 0.0) {
  SceneObject o = make_box("blue_box", default_box_size("blue_box"), x, y, yaw, support_z);
  o.name = name;
  return o;
}

TEST(PredicateSyntax, ParsesAndPrints) {
  const Predicate p = P("  nonblocking( blue_box ,rack ) ");
  EXPECT_EQ(p.name, "nonblocking");
  ASSERT_EQ(p.args.size(), 2u);
  EXPECT_EQ(p.args[0], "blue_box");
  EXPECT_EQ(p.args[1], "rack");
  EXPECT_EQ(p.to_string(), "nonblocking(blue_box, rack)");
  EXPECT_EQ(P("free(hook)"), (Predicate{"free", {"hook"}}));
}

TEST(PredicateSyntax, RejectsMalformedText) {
  for (const char* bad : {"free", "free(", "free(hook", "(hook)", "free(a,)", "free(a b)", "on(a, (b))", "f-x(a)"}) {
    EXPECT_THROW(parse_predicate(bad), InvalidArgumentError) << bad;
  }
}

TEST(PredicateVocabulary, ValidationNamesTheProblem) {
  const auto kinds = [](const std::string& name) -> std::optional<ObjectKind> {
    if (name == "table") return ObjectKind::kTable;
    if (name == "rack") return ObjectKind::kRack;
    if (name == "hook") return ObjectKind::kHook;
    if (name == "red_box") return ObjectKind::kBox;
    return std::nullopt;
  };
  EXPECT_EQ(validate_predicate(P("on(red_box, rack)"), kinds), "");
  EXPECT_NE(validate_predicate(P("onn(red_box, rack)"), kinds).find("unknown predicate 'onn'"), std::string::npos);
  EXPECT_NE(validate_predicate(P("on(red_box)"), kinds).find("on takes 2 arguments, got 1"), std::string::npos);
  EXPECT_NE(validate_predicate(P("free(green_box)"), kinds).find("unknown object 'green_box'"), std::string::npos);
  EXPECT_NE(validate_predicate(P("infront(red_box, hook)"), kinds).find("must be a rack"), std::string::npos);
  EXPECT_NE(validate_predicate(P("on(table, rack)"), kinds).find("must be a movable object"), std::string::npos);
  EXPECT_NE(validate_predicate(P("nonblocking(rack, rack)"), kinds).find("repeated"), std::string::npos);
  EXPECT_NE(validate_predicate(P("handlegrasp(red_box)"), kinds).find("must be a hook"), std::string::npos);
  for (const char* name : {"inworkspace", "beyondworkspace", "inoperationalzone", "inobstructionzone", "infront", "on",
                           "free", "nonblocking", "aligned", "poslimit", "tippable", "inhand", "under"}) {
    EXPECT_NE(find_predicate(name), nullptr) << name;
  }
}

TEST(PredicateZones, ReferenceBoundaries) {
  const std::vector<SceneObject> objects{make_table(),       blue("in", 0.55, 0.0),       blue("near", 0.39, 0.0),
                                         blue("far", 0.60, 0.40), blue("beyond", 0.82, 0.0), blue("op", 0.55, 0.2),
                                         blue("obst", 0.58, -0.1), blue("coll", 0.45, 0.0), blue("ood", 0.2, 0.3)};
  // r of "far" = 0.721: beyond, not in the workspace.
  EXPECT_TRUE(holds(P("inworkspace(in)"), objects));
  EXPECT_FALSE(holds(P("inworkspace(near)"), objects));
  EXPECT_FALSE(holds(P("inworkspace(far)"), objects));
  EXPECT_TRUE(holds(P("beyondworkspace(far)"), objects));
  EXPECT_TRUE(holds(P("beyondworkspace(beyond)"), objects));
  EXPECT_FALSE(holds(P("beyondworkspace(in)"), objects));
  EXPECT_TRUE(holds(P("inoperationalzone(op)"), objects));
  EXPECT_FALSE(holds(P("inoperationalzone(coll)"), objects));
  EXPECT_TRUE(holds(P("inobstructionzone(obst)"), objects));
  EXPECT_FALSE(holds(P("inobstructionzone(op)"), objects));
  EXPECT_TRUE(holds(P("incollisionzone(coll)"), objects));
  EXPECT_TRUE(holds(P("inoodzone(ood)"), objects));
  EXPECT_FALSE(holds(P("inoodzone(in)"), objects));
  const PredicateResult r = evaluate(P("inworkspace(near)"), objects);
  EXPECT_NE(r.reason.find("x 0.390"), std::string::npos) << r.reason;
}

TEST(PredicateOn, RestingAboveTouchingAndUpright) {
  SceneObject rack = make_rack(0.44, -0.33, M_PI / 2);
  SceneObject on_table = blue("a", 0.55, 0.1);
  SceneObject lifted = blue("b", 0.55, -0.1, 0.0, 0.06);      // 6 cm above the table
  SceneObject on_rack = blue("c", 0.44, -0.33, 0.3, 0.16);    // on the rack's top face
  SceneObject tipped = on_table;
  tipped.name = "d";
  tipped.state.pose.position = Eigen::Vector3d(0.5, 0.3, 0.025);
  tipped.state.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
  const std::vector<SceneObject> objects{make_table(), rack, on_table, lifted, on_rack, tipped};
  EXPECT_TRUE(holds(P("on(rack, table)"), objects));
  EXPECT_TRUE(holds(P("on(a, table)"), objects));
  EXPECT_FALSE(holds(P("on(b, table)"), objects));
  EXPECT_TRUE(holds(P("on(c, rack)"), objects));
  EXPECT_FALSE(holds(P("on(a, rack)"), objects));  // not over the rack
  EXPECT_FALSE(holds(P("on(d, table)"), objects));  // not upright
  const std::vector<Predicate> state{P("tippable(d)")};
  PredicateContext with_tippable;
  with_tippable.state = &state;
  EXPECT_TRUE(holds(P("on(d, table)"), objects, with_tippable));
  PredicateContext holding;
  holding.held_object = "a";
  EXPECT_FALSE(holds(P("on(a, table)"), objects, holding));
}

TEST(PredicateRack, UnderAndInFront) {
  const SceneObject rack = make_rack(0.82, 0.0, 0.0);  // x ∈ [0.71, 0.93], y ∈ [−0.16, 0.16]
  const std::vector<SceneObject> objects{make_table(), rack,
                                         blue("under", 0.82, 0.05),  blue("front", 0.6, 0.1),
                                         blue("side", 0.6, 0.3),     blue("top", 0.82, 0.0, 0.0, 0.16)};
  EXPECT_TRUE(holds(P("under(under, rack)"), objects));
  EXPECT_FALSE(holds(P("under(front, rack)"), objects));
  EXPECT_FALSE(holds(P("under(top, rack)"), objects));  // above it
  EXPECT_TRUE(holds(P("infront(front, rack)"), objects));
  EXPECT_FALSE(holds(P("infront(side, rack)"), objects));
  EXPECT_FALSE(holds(P("infront(under, rack)"), objects));
  EXPECT_FALSE(holds(P("free(under)"), objects));  // under the rack
}

TEST(PredicateFree, KindPairSpacings) {
  // Boxes 0.05 wide: centres 0.09 apart → 0.04 gap; 0.11 apart → 0.06 gap.
  std::vector<SceneObject> objects{make_table(), blue("a", 0.5, 0.0), blue("b", 0.59, 0.0), blue("c", 0.5, 0.3)};
  EXPECT_FALSE(holds(P("free(a)"), objects));
  const PredicateResult r = evaluate(P("free(a)"), objects);
  EXPECT_NE(r.reason.find("0.040 m from b (min 0.050)"), std::string::npos) << r.reason;
  objects[2].state.pose.position.x() = 0.61;
  EXPECT_TRUE(holds(P("free(a)"), objects));
  // infront(a, ·) in the state relaxes the spacing to 0.04.
  objects[2].state.pose.position.x() = 0.595;
  EXPECT_FALSE(holds(P("free(a)"), objects));
  objects.push_back(make_rack(0.82, 0.0, 0.0));
  const std::vector<Predicate> state{P("infront(a, rack)")};
  PredicateContext c;
  c.state = &state;
  EXPECT_TRUE(holds(P("free(a)"), objects, c));
  // Box–rack: 0.1, relaxed to 0.04 with beyondworkspace(rack). The box's near face is 0.07 from the rack's legs.
  std::vector<SceneObject> rack_scene{make_table(), make_rack(0.82, 0.0, 0.0), blue("a", 0.615, 0.0)};
  EXPECT_FALSE(holds(P("free(a)"), rack_scene));
  const std::vector<Predicate> beyond{P("beyondworkspace(rack)")};
  c.state = &beyond;
  EXPECT_TRUE(holds(P("free(a)"), rack_scene, c));
  // A held object does not count.
  PredicateContext holding;
  holding.held_object = "b";
  objects[2].state.pose.position.x() = 0.56;
  EXPECT_TRUE(holds(P("free(a)"), objects, holding));
}

TEST(PredicateNonBlocking, GrownHullAgainstTheLineFromTheBase) {
  // The rack in the workspace, turned by π/2: footprint x ∈ [0.28, 0.60], y ∈ [−0.44, −0.22]; a box blocks
  // with margin 3 × 0.05 = 0.15, so the grown hull reaches y = −0.07.
  const SceneObject rack = make_rack(0.44, -0.33, M_PI / 2);
  std::vector<SceneObject> objects{make_table(), rack, blue("a", 0.8, 0.0)};
  EXPECT_TRUE(holds(P("nonblocking(a, rack)"), objects));
  objects[2].state.pose.position = Eigen::Vector3d(0.8, -0.2, 0.053);  // line passes y ≈ −0.1 at x = 0.4
  EXPECT_FALSE(holds(P("nonblocking(a, rack)"), objects));
  objects[2].state.pose.position = Eigen::Vector3d(0.8, -0.05, 0.053);  // y = −0.047 at x = 0.75: clear
  EXPECT_TRUE(holds(P("nonblocking(a, rack)"), objects));
  // (rack, hook): the hook's footprint grown by 0.25 × 0.32 = 0.08.
  std::vector<SceneObject> push{make_table(), make_rack(0.82, 0.0, 0.0), make_hook(0.5, 0.2, 0.0)};
  EXPECT_TRUE(holds(P("nonblocking(rack, hook)"), push));  // hook y ∈ [0.09, 0.31], grown to 0.01
  push[2].state.pose.position.y() = 0.15;                  // grown hull crosses y = 0
  EXPECT_FALSE(holds(P("nonblocking(rack, hook)"), push));
}

TEST(PredicateRackPose, AlignedAndPosLimit) {
  std::vector<SceneObject> objects{make_table(), make_rack(0.445, -0.335, M_PI / 2 + 0.08)};
  EXPECT_TRUE(holds(P("aligned(rack)"), objects));
  EXPECT_TRUE(holds(P("poslimit(rack)"), objects));
  objects[1] = make_rack(0.44, -0.33, 0.0);
  EXPECT_FALSE(holds(P("aligned(rack)"), objects));  // in the workspace it should be turned by π/2
  objects[1] = make_rack(0.82, 0.0, -0.05);
  EXPECT_TRUE(holds(P("aligned(rack)"), objects));
  EXPECT_TRUE(holds(P("poslimit(rack)"), objects));
  objects[1] = make_rack(0.70, 0.0, 0.0);
  EXPECT_FALSE(holds(P("poslimit(rack)"), objects));
  EXPECT_TRUE(holds(P("tippable(rack)"), objects));
}

TEST(PredicateInHand, HeldObjectAndGraspModes) {
  const std::vector<SceneObject> objects{make_table(), make_hook(0.5, 0.0, 0.0), blue("a", 0.5, 0.3)};
  PredicateContext c;
  EXPECT_FALSE(holds(P("inhand(hook)"), objects, c));
  c.held_object = "hook";
  EXPECT_TRUE(holds(P("inhand(hook)"), objects, c));
  EXPECT_FALSE(holds(P("inhand(a)"), objects, c));
  // End effector at hook-frame point (x, −0.09, 0.01): the grasp transform is the hook in the EE frame.
  const auto grasp_at = [](double x, double y) {
    Eigen::Isometry3d ee_in_hook = Eigen::Isometry3d::Identity();
    ee_in_hook.translation() = Eigen::Vector3d(x, y, 0.01);
    ee_in_hook.linear() = top_down_quaternion(0.0).toRotationMatrix();
    return Pose::from_isometry(ee_in_hook.inverse());
  };
  c.grasp_transform = grasp_at(-0.1, -0.09);
  EXPECT_TRUE(holds(P("handlegrasp(hook)"), objects, c));
  EXPECT_FALSE(holds(P("upperhandlegrasp(hook)"), objects, c));
  c.grasp_transform = grasp_at(0.1, -0.085);
  EXPECT_FALSE(holds(P("handlegrasp(hook)"), objects, c));
  EXPECT_TRUE(holds(P("upperhandlegrasp(hook)"), objects, c));
  c.grasp_transform = grasp_at(0.18, 0.05);  // on the head
  EXPECT_FALSE(holds(P("upperhandlegrasp(hook)"), objects, c));
}

TEST(PredicateEvaluation, BadPredicatesThrow) {
  const std::vector<SceneObject> objects{make_table(), blue("a", 0.5, 0.0)};
  EXPECT_THROW(evaluate(P("free(nothing)"), objects), InvalidArgumentError);
  EXPECT_THROW(evaluate(P("on(a)"), objects), InvalidArgumentError);
  EXPECT_THROW(evaluate(P("sideways(a)"), objects), InvalidArgumentError);
  const std::vector<Predicate> state{P("on(a, table)"), P("inworkspace(a)"), P("beyondworkspace(a)")};
  const auto bad = unsatisfied(state, objects);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].first.to_string(), "beyondworkspace(a)");
}

TEST(PredicateGeometry, BoxDistancesAreExact) {
  OrientedBox a, b;
  a.half = b.half = Eigen::Vector3d(0.5, 0.5, 0.5);
  b.center = Eigen::Vector3d(1.1, 0, 0);
  EXPECT_NEAR(box_distance(a, b), 0.1, 1e-12);
  b.center = Eigen::Vector3d(1.3, 1.4, 0);  // corner to corner in xy: (0.3, 0.4)
  EXPECT_NEAR(box_distance(a, b), 0.5, 1e-12);
  b.center = Eigen::Vector3d(0.9, 0.2, 0.1);
  EXPECT_EQ(box_distance(a, b), 0.0);
  // b turned by 45° about z, its edge pointing at a's face: the edge is 0.5·√2 from b's centre.
  b.rotation = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.center = Eigen::Vector3d(0.5 + 0.5 * std::sqrt(2.0) + 0.2, 0, 0);
  EXPECT_NEAR(box_distance(a, b), 0.2, 1e-12);
  // Edge–edge: b turned about x and z, above a's top edge.
  b.rotation = (Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY())).toRotationMatrix();
  b.center = Eigen::Vector3d(0.5 + 0.5 * std::sqrt(2.0) + 0.3, 0, 0);
  EXPECT_NEAR(box_distance(a, b), 0.3, 1e-12);
}

TEST(PredicateGeometry, ShapesAndFootprints) {
  const SceneObject rack = make_rack(0.44, -0.33, M_PI / 2);
  EXPECT_EQ(object_boxes(rack).size(), 7u);
  const Eigen::AlignedBox3d r = world_aabb(rack);
  EXPECT_NEAR(r.min().x(), 0.28, 1e-9);
  EXPECT_NEAR(r.max().x(), 0.60, 1e-9);
  EXPECT_NEAR(r.min().z(), 0.0, 1e-9);
  EXPECT_NEAR(r.max().z(), 0.16, 1e-9);
  const SceneObject hook = make_hook(0.5, 0.0, 0.0);
  const Eigen::AlignedBox3d h = world_aabb(hook);
  EXPECT_NEAR(h.sizes().x(), 0.40, 1e-9);
  EXPECT_NEAR(h.sizes().y(), 0.22, 1e-9);
  EXPECT_NEAR(h.min().z(), 0.0, 1e-9);
  EXPECT_EQ(footprint(hook).size(), 4u);
  // A box standing between the rack's legs is closest to the underside of the top slab (at z = 0.15).
  const SceneObject inside = make_box("blue_box", default_box_size("blue_box"), 0.44, -0.33, 0.0);
  EXPECT_NEAR(object_distance(inside, rack), 0.15 - 0.106, 1e-9);
  EXPECT_TRUE(segment_intersects_polygon({0, 0}, {1, 0}, {{0.4, -0.1}, {0.6, -0.1}, {0.6, 0.1}, {0.4, 0.1}}));
  EXPECT_FALSE(segment_intersects_polygon({0, 0}, {1, 0}, {{0.4, 0.05}, {0.6, 0.05}, {0.6, 0.1}, {0.4, 0.1}}));
  EXPECT_TRUE(segment_intersects_polygon({0.5, 0}, {0.5, 0.01}, {{0.4, -0.1}, {0.6, -0.1}, {0.6, 0.1}, {0.4, 0.1}}));
}

}  // namespace
}  // namespace stap::sim
