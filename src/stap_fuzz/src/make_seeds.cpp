// Writes the seed corpora of every target into OUTDIR/<target>/ from the committed configuration: a scene
// generated from config/tasks/hook_reach_1.yaml, its skeleton, the defaults of the components' parameters,
// and tiny model, buffer and shard files written by the libraries themselves. Run once by hand when a format
// changes (the seeds are committed):  stap_fuzz_make_seeds src/stap_fuzz/corpus
// Text seeds are copies of committed files (tasks, TAMP problems, presets, PDDL domains with their problems).

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "executive/executive.hpp"
#include "motion_server/transit_service.hpp"
#include "planner_server/conversions.hpp"
#include "planner_server/planning_service.hpp"
#include "fuzz_support.hpp"
#include "sim_server/conversions.hpp"
#include "sim_server/sim_server.hpp"
#include "skill_server/skill_service.hpp"
#include "stap_core/config.hpp"
#include "stap_interfaces/msg/ComponentPubSubTypes.h"
#include "stap_interfaces/msg/DiagnosticsPubSubTypes.h"
#include "stap_interfaces/msg/MotionPubSubTypes.h"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_interfaces/msg/SimulatorPubSubTypes.h"
#include "stap_interfaces/msg/SkillsPubSubTypes.h"
#include "stap_interfaces/msg/SolveV2PubSubTypes.h"
#include "stap_interfaces/type_registry.hpp"
#include "small_camera.hpp"
#include "stap_motion/panda_model.hpp"
#include "stap_perception/perception_config.hpp"
#include "stap_perception/synthetic_camera.hpp"
#include "stap_nn/dataset_shard.hpp"
#include "stap_nn/file_io.hpp"
#include "stap_nn/model_file.hpp"
#include "stap_nn/replay_buffer.hpp"
#include "stap_sim/primitive.hpp"
#include "stap_sim/scene_generator.hpp"
#include "stap_sim/task_spec.hpp"
#include "task_planner_server/enumeration_service.hpp"

namespace fs = std::filesystem;
namespace msg = stap::msg;

namespace {

fs::path out_dir;

void write(const std::string& target, const std::string& name, const std::string& bytes) {
  const fs::path dir = out_dir / target;
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

// A typed input: the type's name, a newline, the CDR bytes.
template <class PubSubType, class Message>
std::string typed(const Message& m) {
  return std::string(PubSubType().getName()) + "\n" + stap::fuzz::encode_cdr<PubSubType>(m);
}

// The same request for cdr_requests and, as YAML, for yaml_codec.
template <class PubSubType, class Message>
void request_seed(const std::string& service_target, const std::string& name, const Message& m) {
  const std::string bytes = typed<PubSubType>(m);
  if (!service_target.empty()) write(service_target, name, bytes);
  write("cdr_requests", name, bytes);
  const auto* entry = stap_interfaces::find_type(PubSubType().getName());
  YAML::Emitter yaml;
  yaml << entry->to_yaml(&m);
  write("yaml_codec", name + ".yaml", std::string(PubSubType().getName()) + "\n" + yaml.c_str() + "\n");
}

std::string read(const fs::path& file) { return stap::nn::read_file(file.string()); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: stap_fuzz_make_seeds OUTDIR\n";
    return 2;
  }
  out_dir = argv[1];
  const fs::path root = STAP_FUZZ_SOURCE_DIR;

  // ---- a real scene and its skeleton ----
  const stap::sim::TaskSpec task = stap::sim::load_task_spec(root / "config/tasks/hook_reach_1.yaml");
  stap::sim::SceneGenerator generator(task);
  const stap::WorldSnapshot snapshot = generator.generate(1).snapshot;
  const msg::WorldSnapshot snapshot_msg = sim_server::to_message(snapshot);
  const msg::WorldState state_msg = sim_server::to_world_state(snapshot);
  std::vector<msg::SkillCall> skeleton;
  for (const auto& action : task.variants.front().skeleton) {
    msg::SkillCall call;
    call.skill(stap::sim::to_string(action.skill));
    call.arguments(action.args);
    call.action({0.1, -0.2, 0.3, 0.0});
    skeleton.push_back(call);
  }

  // ---- sim_server ----
  msg::ResetRequest reset;
  reset.header().client_id("seed");
  reset.task("hook_reach_1");
  reset.seed(3);
  request_seed<msg::ResetRequestPubSubType>("sim_requests", "reset_task", reset);
  reset.task("");
  reset.task_yaml(read(root / "config/tasks/hook_reach_1.yaml"));
  write("sim_requests", "reset_task_yaml", typed<msg::ResetRequestPubSubType>(reset));
  msg::SetStateRequest set_state;
  set_state.snapshot(snapshot_msg);
  request_seed<msg::SetStateRequestPubSubType>("sim_requests", "set_state", set_state);
  set_state.observation_only(true);
  write("sim_requests", "set_state_observation", typed<msg::SetStateRequestPubSubType>(set_state));
  msg::ExecutePrimitiveRequest execute;
  execute.call(skeleton.front());
  request_seed<msg::ExecutePrimitiveRequestPubSubType>("sim_requests", "execute", execute);
  request_seed<msg::GetStateRequestPubSubType>("", "get_state", msg::GetStateRequest{});

  // ---- skill_server ----
  msg::PolicyActionRequest policy;
  policy.state(state_msg);
  policy.call(skeleton.front());
  request_seed<msg::PolicyActionRequestPubSubType>("skill_requests", "policy_action", policy);
  msg::RolloutRequest rollout;
  rollout.initial_state(state_msg);
  rollout.skeleton(skeleton);
  rollout.action_source(msg::ROLLOUT_ACTIONS_GIVEN);
  rollout.batch(2);
  rollout.actions(std::vector<float>(skeleton.size() * 2 * 4, 0.25f));
  rollout.top_k(1);
  rollout.uncertainty(true);
  request_seed<msg::RolloutRequestPubSubType>("skill_requests", "rollout_given", rollout);
  rollout.action_source(msg::ROLLOUT_ACTIONS_POLICY);
  rollout.actions({});
  write("skill_requests", "rollout_policy", typed<msg::RolloutRequestPubSubType>(rollout));

  // ---- planner_server ----
  msg::PlanRequest plan;
  plan.initial_state(state_msg);
  plan.skeleton(skeleton);
  plan.method("policy_cem");
  plan.preset("cpu");
  plan.sample_budget(64);
  plan.seed(5);
  request_seed<msg::PlanRequestPubSubType>("planner_requests", "plan_state", plan);
  plan.initial_snapshot(snapshot_msg);
  plan.method("random_shooting");
  write("planner_requests", "plan_snapshot", typed<msg::PlanRequestPubSubType>(plan));
  request_seed<msg::CancelRequestPubSubType>("", "cancel", msg::CancelRequest{});

  // ---- motion_server ----
  msg::PlanTransitRequest transit;
  const auto home = stap::motion::PandaModel::home();
  transit.start_joints(std::vector<double>(home.data(), home.data() + 7));
  auto goal = home;
  goal[0] += 0.5;
  transit.goal_kind(msg::TRANSIT_GOAL_JOINTS);
  transit.goal_joints(std::vector<double>(goal.data(), goal.data() + 7));
  transit.scene(state_msg);
  transit.planner("RRTConnect");
  request_seed<msg::PlanTransitRequestPubSubType>("motion_requests", "transit_joints", transit);
  transit.goal_kind(msg::TRANSIT_GOAL_POSE);
  transit.goal_pose().position().x(0.4);
  transit.goal_pose().position().z(0.3);
  transit.goal_pose().orientation().w(0.0);
  transit.goal_pose().orientation().x(1.0);
  transit.attached_object(state_msg.objects().back().name());
  transit.attached_object_in_end_effector().orientation().w(1.0);
  transit.sample_period_s(0.1);
  write("motion_requests", "transit_pose_attached", typed<msg::PlanTransitRequestPubSubType>(transit));

  // ---- executive ----
  msg::SolveRequest solve;
  solve.task("hook_reach_1");
  solve.method("policy_cem");
  solve.seed(2);
  request_seed<msg::SolveRequestPubSubType>("executive_requests", "solve_task", solve);
  solve.task("");
  solve.skeleton(skeleton);
  solve.snapshot(snapshot_msg);
  write("executive_requests", "solve_skeleton", typed<msg::SolveRequestPubSubType>(solve));
  msg::SolveRequestV2 solve2;
  solve2.problem("hook_reach_tamp");
  solve2.max_skeletons(2);
  request_seed<msg::SolveRequestV2PubSubType>("executive_requests", "solve_v2_problem", solve2);
  solve2.problem("");
  solve2.goal("(and (inhand hook))");
  solve2.snapshot(snapshot_msg);
  write("executive_requests", "solve_v2_goal", typed<msg::SolveRequestV2PubSubType>(solve2));

  // ---- every component: lifecycle and parameters ----
  msg::ChangeLifecycleStateRequest change;
  change.transition(msg::TRANSITION_ACTIVATE);
  request_seed<msg::ChangeLifecycleStateRequestPubSubType>("component_requests", "change_state", change);
  request_seed<msg::GetLifecycleStateRequestPubSubType>("", "get_state_lifecycle", msg::GetLifecycleStateRequest{});
  msg::GetParametersRequest get_parameters;
  get_parameters.names({"safety_margin", "planner.time_limit"});
  request_seed<msg::GetParametersRequestPubSubType>("component_requests", "get_parameters", get_parameters);
  msg::SetParametersRequest set_parameters;
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"safety_margin", "0.02"}, {"planner.time_limit", "0.5"}, {"planner.planner", "PRM"}}) {
    msg::Parameter p;
    p.name(name);
    p.value_yaml(value);
    set_parameters.parameters().push_back(p);
  }
  request_seed<msg::SetParametersRequestPubSubType>("component_requests", "set_parameters", set_parameters);
  set_parameters.parameters()[1].value_yaml("[1, 2]");  // refused: all or nothing
  write("component_requests", "set_parameters_refused", typed<msg::SetParametersRequestPubSubType>(set_parameters));
  msg::EchoRequest echo;
  echo.payload({1, 2, 3});
  request_seed<msg::EchoRequestPubSubType>("", "echo", echo);

  // ---- a parameter file with every component's defaults ----
  {
    YAML::Node file;
    file["/**"]["parameters"] = YAML::Node(YAML::NodeType::Map);
    file["sim_server"]["parameters"] = stap::config::to_yaml(sim_server::SimServerConfig{});
    file["motion_server"]["parameters"] = stap::config::to_yaml(motion_server::MotionServerConfig{});
    file["skill_server"]["parameters"] = stap::config::to_yaml(skill_server::SkillServerConfig{});
    file["planner_server"]["parameters"] = stap::config::to_yaml(planner_server::PlannerServerConfig{});
    file["executive"]["parameters"] = stap::config::to_yaml(executive::ExecutiveConfig{});
    file["task_planner_server"]["parameters"] = stap::config::to_yaml(task_planner_server::TaskPlannerConfig{});
    YAML::Emitter yaml;
    yaml << file;
    write("parameter_files", "all_defaults.yaml", std::string(yaml.c_str()) + "\n");
  }

  // ---- tiny files written by the libraries ----
  const fs::path scratch = fs::temp_directory_path() / "stap_fuzz_seeds";
  fs::create_directories(scratch);
  {
    std::vector<float> weights(6, 0.5f);
    std::vector<std::int64_t> steps{7};
    stap::nn::write_safetensors((scratch / "tiny.safetensors").string(),
                                {{"w", stap::nn::DType::kF32, {2, 3}, weights.data()},
                                 {"step", stap::nn::DType::kI64, {1}, steps.data()}},
                                {{"format", "seed"}, {"note", "{\"json\": [1, 2]}"}});
    write("safetensors", "tiny.safetensors", read(scratch / "tiny.safetensors"));
  }
  {
    stap::nn::ReplayBuffer buffer(4);
    for (int i = 0; i < 3; ++i) {
      stap::nn::Transition t;
      t.state.setConstant(0.1f * i);
      t.next_state.setConstant(0.2f * i);
      t.action.setConstant(-0.5f);
      t.reward = static_cast<float>(i % 2);
      t.num_object_rows = 3;
      t.num_argument_rows = 2;
      buffer.add(t);
    }
    buffer.save((scratch / "replay.safetensors").string(), {{"skill", "pick"}});
    write("replay_buffer", "three_of_four.safetensors", read(scratch / "replay.safetensors"));
    write("safetensors", "replay.safetensors", read(scratch / "replay.safetensors"));
  }
  for (const std::string stem : {"pick/dynamics", "push/sac"}) {
    // The committed manifest with a tiny network in place of the real ones.
    stap::nn::ModelManifest manifest = stap::nn::read_manifest((root / "models" / stem).string());
    stap::nn::MlpArchitecture architecture;
    architecture.input_size = 3;
    architecture.hidden_sizes = {4};
    architecture.output_size = 2;
    const stap::nn::MlpF network(architecture);
    const std::string out = (scratch / "model").string();  // the name the model_files target writes
    stap::nn::save_model(out, manifest, {{"net", &network}});
    write("model_files", fs::path(stem).parent_path().string() + "_" + fs::path(stem).filename().string(),
          read(out + ".json") + std::string(stap::fuzz::kSeparator) + read(out + ".safetensors"));
  }
  {
    stap::nn::DatasetShardInfo info;
    info.primitive = "pick";
    info.seed = 11;
    info.environment.skill = "pick";
    info.environment.simulator_preset = "head";
    info.symbolic_states = {"on(red_box, table)"};
    info.calls = {"pick(red_box, table)"};
    info.call_symbolic_state = {0};
    info.failure_reasons = {"none", "collision"};
    std::vector<stap::nn::DatasetSample> samples(2);
    samples[1].transition.reward = 1.0f;
    samples[0].failure = 1;
    for (auto& s : samples) {
      s.transition.num_object_rows = 3;
      s.transition.num_argument_rows = 2;
    }
    samples[1].scene_seed = 9;
    const std::string stem = (scratch / "shard_00000").string();
    stap::nn::write_dataset_shard(stem, info, samples);
    write("dataset_shards", "two_samples",
          read(stem + ".json") + std::string(stap::fuzz::kSeparator) + read(stem + ".safetensors"));
  }
  fs::remove_all(scratch);

  // ---- committed text files ----
  for (const char* file : {"config/tasks/hook_reach_1.yaml", "config/tasks/train_pick.yaml",
                           "config/pddl/hook_reach_tamp.yaml"}) {
    write("task_yaml", fs::path(file).filename().string(), read(root / file));
  }
  for (const char* file : {"config/planners/cpu.yaml", "config/planners/paper.yaml"}) {
    write("planner_presets", fs::path(file).filename().string(), read(root / file));
  }
  for (const auto& [domain, problem] : std::vector<std::pair<std::string, std::string>>{
           {"hook_reach", "hook_reach_tamp"}, {"constrained_packing", "constrained_packing_tamp"}}) {
    write("pddl", domain, read(root / "config/pddl" / (domain + ".pddl")) + std::string(stap::fuzz::kSeparator) +
                              read(root / "config/pddl" / (problem + ".pddl")));
  }
  write("pddl", "template_valid", read(root / "config/pddl/template_valid.pddl"));
  write("perception_files", "cell_camera",
        read(root / "config/perception/camera.yaml") + std::string(stap::fuzz::kSeparator) +
            read(root / "config/perception/perception.yaml"));

  // ---- camera frames of the generated scene, as the cell camera at half resolution sees it ----
  {
    const stap::perception::SyntheticCamera camera(
        stap::fuzz::small_camera(),
        stap::perception::load_perception_config((root / "config/perception/perception.yaml").string()));
    const cv::Mat image = camera.render(snapshot, stap::perception::NoiseModel::none(), 1).image;
    std::vector<unsigned char> png, jpeg;
    cv::imencode(".png", image(cv::Rect(0, 0, image.cols / 2, image.rows / 2)), png);  // small: refused size
    cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 60});
    write("images", "hook_reach_1_quarter.png", std::string(png.begin(), png.end()));
    write("images", "hook_reach_1.jpg", std::string(jpeg.begin(), jpeg.end()));
  }
  std::cout << "seeds written to " << out_dir << "\n";
  return 0;
}
