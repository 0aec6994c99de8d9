#include "planner_server/planner_server.hpp"

#include "planner_server/conversions.hpp"
#include "planner_server/skill_server_models.hpp"
#include "stap_dds/component_registry.hpp"
#include "stap_dds/names.hpp"

namespace planner_server {

namespace msg = stap::msg;
namespace nn = stap::nn;

PlannerServer::PlannerServer(stap::dds::ComponentOptions options)
    : stap::dds::Component("planner_server::PlannerServer", std::move(options)) {
  declare_parameters(&config_);
}

PlannerServer::~PlannerServer() { shut_down(); }

stap::dds::TransitionResult PlannerServer::on_configure() {
  const PlannerServerConfig config = parameters_copy(config_);
  try {
    if (config.skills == "in_process") {
      nn::SkillLibraryOptions options;
      options.uncertainty = nn::parse_library_uncertainty(config.uncertainty);
      options.scod_cache = config.scod_cache;
      library_ = nn::SkillLibrary::load(config.library_directory, options);
      pool_ = std::make_unique<nn::ThreadPool>(config.num_threads);
      stap::planning::LibrarySkillModels::Options models;
      models.max_batch = config.max_batch;
      models_ = std::make_unique<stap::planning::LibrarySkillModels>(*library_, pool_.get(), models);
    } else {
      SkillServerModels::Options options;
      options.service = config.skill_service;
      options.timeout = std::chrono::milliseconds(static_cast<long long>(config.skill_call_timeout_s * 1000));
      models_ = std::make_unique<SkillServerModels>(participant(), options);
    }
  } catch (const std::exception& e) {
    return stap::dds::TransitionResult::failure("cannot set up the skills: " + std::string(e.what()));
  }
  service_ = std::make_unique<PlanningService>(config, *models_);
  progress_ = std::make_unique<stap::dds::Publisher<msg::PlanProgressPubSubType>>(
      participant(), stap::dds::topic_name(name() + "/progress"), stap::dds::QosPreset::kEvents);
  plan_ = create_service<msg::PlanRequestPubSubType, msg::PlanReplyPubSubType>(
      name() + "/plan", [this](const msg::PlanRequest& r) { return plan(r); });
  // A plan whose requester died (an executive killed mid-solve) is cancelled instead of running out its budget
  // for nobody, so the next request, e.g. from the restarted executive, is served at once.
  plan_->on_requester_left([this] { run_.cancel_all(); });
  cancel_service_ = create_service<msg::CancelRequestPubSubType, msg::CancelReplyPubSubType>(
      name() + "/cancel", [this](const msg::CancelRequest& r) { return run_.cancel(r); });
  return stap::dds::TransitionResult::ok();
}

stap::dds::TransitionResult PlannerServer::on_cleanup() {
  run_.cancel_all();
  cancel_service_.reset();
  plan_.reset();
  progress_.reset();
  service_.reset();
  models_.reset();
  pool_.reset();
  library_.reset();
  return stap::dds::TransitionResult::ok();
}

msg::PlanReply PlannerServer::plan(const msg::PlanRequest& request) {
  const CancellableRun::Scope running(run_);
  if (plan_->executing_requester_left()) run_.cancel_all();  // it left before this scope cleared the flag
  return service_->plan(request, run_.flag(), [&](const stap::planning::PlanProgress& p) {
    progress_->publish(to_message(p, request.header()));
  });
}

}  // namespace planner_server

STAP_REGISTER_COMPONENT(planner_server::PlannerServer, "planner_server::PlannerServer", "planner")
