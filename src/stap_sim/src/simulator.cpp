#include "stap_sim/simulator.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <set>

#include "episode.hpp"
#include "primitives.hpp"
#include "stap_sim/action_scaling.hpp"
#include "stap_sim/scene.hpp"
#include "stap_sim/transit_free_space_planner.hpp"
#include "world.hpp"

namespace stap::sim {
namespace {

bool finite(const Pose& p) {
  return p.position.allFinite() && p.orientation.coeffs().allFinite();
}

constexpr double kMinFeatureSize = 1e-3;  // [m]
constexpr double kMaxFeatureSize = 10.0;

void validate_objects(const std::vector<SceneObject>& objects) {
  if (objects.size() > static_cast<std::size_t>(kMaxObjects - 1)) {
    throw InvalidSceneError("a scene holds at most " + std::to_string(kMaxObjects - 1) + " objects, got " +
                            std::to_string(objects.size()));
  }
  std::set<std::string> names;
  int tables = 0;
  for (const SceneObject& o : objects) {
    if (o.name.empty()) throw InvalidSceneError("an object has an empty name");
    if (!names.insert(o.name).second) throw InvalidSceneError("duplicate object name '" + o.name + "'");
    if (!finite(o.state.pose)) throw InvalidSceneError("object '" + o.name + "' has a non-finite pose");
    if (std::abs(o.state.pose.orientation.norm() - 1.0) > 1e-6) {
      throw InvalidSceneError("object '" + o.name + "' has a non-unit orientation quaternion");
    }
    if (o.kind == ObjectKind::kTable) ++tables;
    // The legs of a rack lower than its top plate and bars would have a negative height, and ODE aborts the
    // process when the world is built (found by src/stap_fuzz/targets/sim_requests); 0 or less means the default.
    if (o.kind == ObjectKind::kRack && o.state.box_size.z() > 0.0 && !(o.state.box_size.z() > 2 * kRackThickness)) {
      throw InvalidSceneError("rack '" + o.name + "' needs a box_size z above " + std::to_string(2 * kRackThickness) +
                              " m (its top plate and bars)");
    }
    // Shape features outside [1 mm, 10 m] give bodies whose mass or inertia ODE refuses by aborting the process
    // (dMassCheck in dBodySetMass; found by src/stap_fuzz/targets/sim_requests). Zero (or less) means the default shape.
    for (const double v : {o.state.box_size.x(), o.state.box_size.y(), o.state.box_size.z(), o.state.head_length,
                           o.state.handle_length}) {
      if (v > 0.0 && !(v >= kMinFeatureSize && v <= kMaxFeatureSize)) {
        throw InvalidSceneError("object '" + o.name + "' has a size of " + std::to_string(v) +
                                " m; sizes must lie in [0.001, 10] m");
      }
    }
    if (o.kind == ObjectKind::kBox && !(o.state.box_size.minCoeff() > 0.0 && o.state.box_size.allFinite())) {
      throw InvalidSceneError("box '" + o.name + "' needs a positive, finite box_size");
    }
  }
  if (tables != 1) throw InvalidSceneError("a scene needs exactly one table, got " + std::to_string(tables));
}

}  // namespace

struct Simulator::Impl {
  SimulationConfig config;
  motion::PandaModel model;
  std::shared_ptr<FreeSpacePlanner> planner;
  std::optional<WorldSnapshot> state;
  std::uint64_t seed = 0;

  WorldSnapshot home_state(const std::vector<SceneObject>& objects) const {
    WorldSnapshot s;
    s.objects = objects;
    s.arm_joints = kHomeArmJoints;
    motion::JointVector q;
    for (int i = 0; i < 7; ++i) q[i] = s.arm_joints[i];
    s.end_effector = Pose::from_isometry(model.end_effector_pose(q));
    s.gripper_opening = kGripperOpenOpening;
    return s;
  }

  void settle(double timeout) {
    detail::World world(config, model, *state, seed);
    detail::Episode episode(world, *state, *planner);
    episode.settle(timeout);
    state = episode.snapshot(*state);
  }
};

Simulator::Simulator(SimulationConfig config) : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->config = std::move(config);
  if (impl_->config.free_space_planner == "ompl") {
    TransitFreeSpacePlannerOptions options;
    options.planner.max_checks = impl_->config.transit_max_checks;
    options.planner.time_limit = impl_->config.transit_time_limit;
    impl_->planner = std::make_shared<TransitFreeSpacePlanner>(options);
  } else {
    impl_->planner = std::make_shared<StraightLineJointPlanner>();
  }
}

Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const SimulationConfig& Simulator::config() const { return impl_->config; }
const motion::PandaModel& Simulator::model() const { return impl_->model; }
std::uint64_t Simulator::seed() const { return impl_->seed; }
void Simulator::set_seed(std::uint64_t seed) { impl_->seed = seed; }

void Simulator::set_free_space_planner(std::shared_ptr<FreeSpacePlanner> planner) {
  if (!planner) throw InvalidArgumentError("set_free_space_planner: planner is null");
  impl_->planner = std::move(planner);
}

void Simulator::reset(const std::vector<SceneObject>& objects, std::uint64_t seed) {
  validate_objects(objects);
  impl_->seed = seed;
  impl_->state = impl_->home_state(objects);
  impl_->settle(impl_->config.reset_settle_timeout);
}

WorldSnapshot Simulator::snapshot() const {
  if (!impl_->state) throw FailedPreconditionError("Simulator::snapshot before reset()");
  return *impl_->state;
}

void Simulator::restore(const WorldSnapshot& snapshot) {
  validate_objects(snapshot.objects);
  for (double q : snapshot.arm_joints) {
    if (!std::isfinite(q)) throw InvalidSceneError("snapshot arm joints are not finite");
  }
  if (!std::isfinite(snapshot.gripper_opening)) throw InvalidSceneError("snapshot gripper opening is not finite");
  if (snapshot.holding()) {
    const SceneObject* held = snapshot.find_object(snapshot.held_object);
    if (held == nullptr) throw NotFoundError("snapshot holds '" + snapshot.held_object + "', which is not in the scene");
    if (held->kind == ObjectKind::kTable) throw InvalidSceneError("snapshot holds the table");
    if (!finite(snapshot.grasp_transform)) throw InvalidSceneError("snapshot grasp transform is not finite");
  }
  impl_->state = snapshot;
}

void Simulator::restore(const Observation& observation, const std::vector<SceneObject>& layout) {
  if (!observation.allFinite()) throw InvalidSceneError("observation contains NaN or infinite values");
  const int rows = count_object_rows(observation);
  if (rows != static_cast<int>(layout.size())) {
    throw InvalidSceneError("observation has " + std::to_string(rows) + " object rows, layout has " +
                            std::to_string(layout.size()));
  }
  std::vector<SceneObject> objects = layout;
  for (int i = 0; i < rows; ++i) objects[i].state = object_state_at(observation, i + 1);
  validate_objects(objects);
  impl_->state = impl_->home_state(objects);
}

void Simulator::restore(const Observation& observation) {
  if (!impl_->state) throw FailedPreconditionError("Simulator::restore(observation) needs a layout: reset() first");
  const std::vector<SceneObject> layout = impl_->state->objects;
  restore(observation, layout);
}

void Simulator::settle(double timeout) {
  if (!impl_->state) throw FailedPreconditionError("Simulator::settle before reset()");
  if (!(timeout >= 0.0) || !std::isfinite(timeout)) throw InvalidArgumentError("settle: timeout must be >= 0");
  impl_->settle(timeout);
}

PrimitiveResult Simulator::execute(const PrimitiveCall& call) {
  if (!impl_->state) throw FailedPreconditionError("Simulator::execute before reset()");
  const std::optional<Skill> skill = parse_skill(call.skill);
  if (!skill) {
    throw InvalidPrimitiveCallError("unknown skill '" + call.skill + "' (expected pick, place, pull or push)");
  }
  const int n = static_cast<int>(call.arguments.size());
  if (n < min_arguments(*skill) || n > max_arguments(*skill)) {
    throw InvalidPrimitiveCallError(std::string(to_string(*skill)) + " takes " +
                                    std::to_string(min_arguments(*skill)) +
                                    (*skill == Skill::kPush ? " or 3" : "") + " arguments, got " + std::to_string(n));
  }
  const WorldSnapshot& state = *impl_->state;
  std::vector<int> index;
  for (const std::string& name : call.arguments) {
    int found = -1;
    for (std::size_t i = 0; i < state.objects.size(); ++i) {
      if (state.objects[i].name == name) found = static_cast<int>(i);
    }
    if (found < 0) throw NotFoundError(std::string(to_string(*skill)) + ": no object called '" + name + "'");
    for (int other : index) {
      if (other == found) throw InvalidPrimitiveCallError(std::string(to_string(*skill)) + ": '" + name +
                                                          "' is passed twice");
    }
    index.push_back(found);
  }
  if (!is_valid_action(call.action)) {
    throw InvalidPrimitiveCallError(std::string(to_string(*skill)) +
                                    ": every action component must be finite and within [-1, 1]");
  }
  const auto kind = [&](int i) { return state.objects[index[i]].kind; };
  const auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw InvalidPrimitiveCallError(std::string(to_string(*skill)) + ": " + what);
  };
  switch (*skill) {
    case Skill::kPick:
    case Skill::kPlace:
      require(kind(0) != ObjectKind::kTable, "the table cannot be picked or placed");
      break;
    case Skill::kPull:
    case Skill::kPush:
      require(kind(0) != ObjectKind::kTable && kind(0) != ObjectKind::kHook, "the target must be a movable object");
      require(kind(1) == ObjectKind::kHook, "the second argument must be a hook, '" + call.arguments[1] + "' is not");
      if (n == 3) require(kind(2) == ObjectKind::kRack, "the third argument must be a rack");
      break;
  }

  const auto wall_start = std::chrono::steady_clock::now();
  detail::World world(impl_->config, impl_->model, state, impl_->seed);
  detail::Episode episode(world, state, *impl_->planner);
  detail::PrimitiveArguments args;
  args.first = index[0];
  args.second = index[1];
  if (n == 3) args.third = index[2];
  const std::array<double, 4> scaled = scale_action(*skill, call.action);
  switch (*skill) {
    case Skill::kPick: detail::run_pick(episode, args, scaled); break;
    case Skill::kPlace: detail::run_place(episode, args, scaled); break;
    case Skill::kPull: detail::run_pull(episode, args, scaled); break;
    case Skill::kPush: detail::run_push(episode, args, scaled); break;
  }
  // An aborted motion leaves things moving; the snapshot has no velocities, so let them come to rest.
  if (episode.failed() && episode.failure() != FailureReason::kPhysicsError) {
    episode.settle(impl_->config.settle_timeout);
  }
  PrimitiveResult result;
  result.failure = episode.failure();
  result.message = episode.message();
  result.truncated = episode.truncated();
  result.reward = episode.failed() ? 0.0 : 1.0;
  result.state = episode.snapshot(state);
  result.steps = world.steps();
  result.simulated_time = static_cast<double>(world.steps()) * impl_->config.time_step;
  impl_->state = result.state;
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace stap::sim
