// stapctl: the command-line introspection tool of a STAP graph, in the spirit of `ros2`.
//
//   stapctl list                                  live components, their type, lifecycle state and services
//   stapctl topics                                every topic of the graph with its type
//   stapctl echo TOPIC [--count N]                print samples of a topic as YAML
//   stapctl call SERVICE [YAML]                   call a service with a YAML request, print the reply
//   stapctl param get COMPONENT [NAME]            print parameters
//   stapctl param set COMPONENT NAME VALUE        set one parameter (VALUE is YAML)
//   stapctl lifecycle get COMPONENT               print the lifecycle state
//   stapctl lifecycle set COMPONENT TRANSITION    configure | activate | deactivate | cleanup | shutdown
//   stapctl solve TASK [--seed N] [--method M] [--preset P] [--budget N] [--no-execute] [--open-loop]
//                 [--timeout S] [--render DIR] [--executive NAME]
//                                                 plan (and execute) a task through the executive; prints the
//                                                 plan and the predicted and actual outcome of every step
//
// Options: --timeout SECONDS (discovery and call timeout, default 5), --domain ID (default STAP_DOMAIN_ID).
// Exit code: 0 on success, 1 when the graph answered with an error status or nothing answered, 2 for usage.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "generic_endpoint.hpp"
#include "graph.hpp"
#include "stap_dds/component.hpp"
#include "stap_dds/names.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_interfaces/yaml_codec.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;

struct Options {
  std::chrono::milliseconds timeout{5000};
  bool timeout_given = false;
  int domain_id = -1;
  int count = 0;  // echo: 0 = until interrupted
  std::vector<std::string> words;
};

int usage() {
  std::cerr << "usage: stapctl [--timeout S] [--domain ID] COMMAND ...\n"
               "  list | topics | echo TOPIC [--count N] | call SERVICE [YAML]\n"
               "  param get COMPONENT [NAME] | param set COMPONENT NAME VALUE\n"
               "  lifecycle get COMPONENT | lifecycle set COMPONENT TRANSITION\n"
               "  solve TASK [--seed N] [--method M] [--preset P] [--budget N] [--no-execute] [--open-loop]\n"
               "        [--timeout S (per plan)] [--render DIR] [--executive NAME]\n";
  return 2;
}

Options parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--timeout") {
      options.timeout = std::chrono::milliseconds(static_cast<int64_t>(std::stod(value()) * 1000));
      options.timeout_given = true;
    } else if (arg == "--domain") {
      options.domain_id = std::stoi(value());
    } else if (arg == "--count") {
      options.count = std::stoi(value());
    } else {
      options.words.push_back(arg);
    }
  }
  if (options.domain_id < 0) options.domain_id = stap::dds::domain_id_from_environment();
  return options;
}

std::string full_topic_name(const std::string& name) {
  if (name.rfind("rt/", 0) == 0 || name.rfind("rq/", 0) == 0 || name.rfind("rr/", 0) == 0) return name;
  return stap::dds::topic_name(name);
}

void print_yaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  std::cout << out.c_str() << "\n";
}

int list_components(const Options& options) {
  stapctl::Graph graph(options.domain_id);
  const auto* type = stap_interfaces::find_type("stap::msg::ComponentStatus");
  stapctl::GenericReader reader(graph.participant(), stap::dds::component_status_topic(), *type,
                                stap::dds::QosPreset::kLatchedState);
  // Heartbeats come once a second; listen a little longer than that to hear every live component.
  std::map<std::string, YAML::Node> components;
  const auto deadline = std::chrono::steady_clock::now() + std::min(options.timeout, std::chrono::milliseconds(1500));
  while (std::chrono::steady_clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    YAML::Node status = reader.next(left);
    if (!status.IsDefined()) break;
    components[status["name"].as<std::string>()] = status;
  }
  if (components.empty()) {
    std::cout << "no components on domain " << options.domain_id << "\n";
    return 1;
  }
  int type_width = 28;  // wide enough for the longest type, e.g. planner_server::PlannerServer
  for (const auto& [name, status] : components) {
    type_width = std::max<int>(type_width, static_cast<int>(status["type"].as<std::string>().size()) + 2);
  }
  std::cout << std::left << std::setw(20) << "NAME" << std::setw(type_width) << "TYPE" << std::setw(14) << "STATE"
            << std::setw(8) << "PID" << std::setw(10) << "UPTIME" << std::setw(8) << "SERVED" << "SERVICES\n";
  for (const auto& [name, status] : components) {
    std::string state = status["state"].as<std::string>();
    state = state.substr(state.find('_') + 1);
    std::transform(state.begin(), state.end(), state.begin(), ::tolower);
    std::ostringstream uptime;
    uptime << std::fixed << std::setprecision(1) << status["uptime_s"].as<double>() << "s";
    std::string services;
    for (const auto& service : status["services"]) {
      const std::string s = service.as<std::string>();
      if (s.rfind(name + "/", 0) == 0 && s.find('/', name.size() + 1) == std::string::npos) {
        const std::string short_name = s.substr(name.size() + 1);
        if (short_name == "get_state" || short_name == "change_state" || short_name == "get_parameters" ||
            short_name == "set_parameters") {
          continue;  // every component has these
        }
      }
      services += (services.empty() ? "" : " ") + s;
    }
    std::cout << std::left << std::setw(20) << name << std::setw(type_width) << status["type"].as<std::string>()
              << std::setw(14) << state << std::setw(8) << status["pid"].as<int>() << std::setw(10) << uptime.str()
              << std::setw(8) << status["requests_served"].as<uint64_t>() << services << "\n";
  }
  return 0;
}

int list_topics(const Options& options) {
  stapctl::Graph graph(options.domain_id);
  std::this_thread::sleep_for(std::min(options.timeout, std::chrono::milliseconds(1500)));
  const auto topics = graph.topics();
  if (topics.empty()) {
    std::cout << "no topics on domain " << options.domain_id << "\n";
    return 1;
  }
  for (const auto& [name, info] : topics) {
    std::cout << std::left << std::setw(48) << name << std::setw(44) << info.type << info.writers << " writer(s), "
              << info.readers << " reader(s)" << (info.transient_local_writer ? ", latched" : "") << "\n";
  }
  return 0;
}

const stap_interfaces::TypeEntry* type_of(const stapctl::Graph& graph, const std::string& topic) {
  const auto topics = graph.topics();
  auto found = topics.find(topic);
  if (found == topics.end()) return nullptr;
  const auto* type = stap_interfaces::find_type(found->second.type);
  if (type == nullptr) throw std::runtime_error("topic '" + topic + "' has type " + found->second.type +
                                                ", which is not a STAP type stapctl knows");
  return type;
}

int echo(const Options& options) {
  if (options.words.size() != 2) return usage();
  const std::string topic = full_topic_name(options.words[1]);
  stapctl::Graph graph(options.domain_id);
  if (!graph.wait_for_topic(topic, options.timeout, true)) {
    std::cerr << "stapctl: no writer of '" << topic << "' found within " << options.timeout.count() << " ms\n";
    return 1;
  }
  const auto* type = type_of(graph, topic);
  const bool latched = graph.topics()[topic].transient_local_writer;
  stapctl::GenericReader reader(graph.participant(), topic, *type,
                                latched ? stap::dds::QosPreset::kLatchedState : stap::dds::QosPreset::kEvents);
  int printed = 0;
  while (options.count == 0 || printed < options.count) {
    YAML::Node sample = reader.next(options.count == 0 ? std::chrono::milliseconds(3600000) : options.timeout);
    if (!sample.IsDefined()) break;
    print_yaml(sample);
    std::cout << "---" << std::endl;
    ++printed;
  }
  return printed > 0 ? 0 : 1;
}

int call(const Options& options) {
  if (options.words.size() < 2 || options.words.size() > 3) return usage();
  const std::string service = options.words[1];
  const std::string request_topic = stap::dds::request_topic_name(service);
  const std::string reply_topic = stap::dds::reply_topic_name(service);
  stapctl::Graph graph(options.domain_id);
  const auto start = std::chrono::steady_clock::now();
  if (!graph.wait_for_topic(request_topic, options.timeout, false) ||
      !graph.wait_for_topic(reply_topic, options.timeout, true)) {
    std::cerr << "stapctl: no server of '" << service << "' found within " << options.timeout.count() << " ms\n";
    return 1;
  }
  const auto* request_type = type_of(graph, request_topic);
  const auto* reply_type = type_of(graph, reply_topic);
  if (!request_type->is_request || !reply_type->is_reply) {
    std::cerr << "stapctl: '" << service << "' is not a STAP service\n";
    return 2;
  }
  auto request = request_type->make_sample();
  try {
    const YAML::Node fields = options.words.size() == 3 ? YAML::Load(options.words[2]) : YAML::Node();
    request_type->from_yaml(fields, request.get());
  } catch (const std::exception& e) {
    std::cerr << "stapctl: bad request for " << request_type->name << ": " << e.what() << "\n";
    return 2;
  }
  const std::string client_id = graph.participant()->guid_prefix() + ".stapctl";
  request_type->set_header(request.get(), client_id, 1);
  stapctl::GenericReader replies(graph.participant(), reply_topic, *reply_type, stap::dds::QosPreset::kServices);
  stapctl::GenericWriter requests(graph.participant(), request_topic, *request_type, stap::dds::QosPreset::kServices);
  const auto left = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(start + options.timeout - std::chrono::steady_clock::now());
  };
  if (!requests.wait_for_readers(left()) || !replies.wait_for_writers(left())) {
    std::cerr << "stapctl: could not match '" << service << "'\n";
    return 1;
  }
  // Resend every second until answered: the server executes a resend once and answers it again.
  std::optional<YAML::Node> reply;
  while (!reply && left().count() > 0) {
    requests.write(request.get());
    YAML::Node answer = replies.next_matching(std::min(left(), std::chrono::milliseconds(1000)), [&](const void* sample) {
      return reply_type->get_header(sample).first == client_id;
    });
    if (answer.IsDefined()) reply = answer;
  }
  if (!reply) {
    std::cerr << "stapctl: no reply from '" << service << "' within " << options.timeout.count() << " ms\n";
    return 1;
  }
  print_yaml(*reply);
  return (*reply)["status"]["code"].as<std::string>() == "STATUS_OK" ? 0 : 1;
}

template <class RequestPubSub, class ReplyPubSub>
typename ReplyPubSub::type typed_call(const Options& options, const std::string& service,
                                      const typename RequestPubSub::type& request) {
  stap::dds::ParticipantOptions participant_options;
  participant_options.name = "stapctl";
  participant_options.domain_id = options.domain_id;
  auto participant = std::make_shared<stap::dds::Participant>(participant_options);
  stap::dds::ServiceClient<RequestPubSub, ReplyPubSub> client(participant, service);
  return client.call(request, stap::dds::CallOptions{options.timeout, 1000ms});
}

int report(const msg::ReplyStatus& status) {
  if (status.code() == msg::STATUS_OK) return 0;
  std::cerr << "stapctl: " << stap_interfaces::to_string(status.code()) << ": " << status.message() << "\n";
  return 1;
}

int param(const Options& options) {
  const auto& w = options.words;
  if (w.size() >= 3 && w[1] == "get" && w.size() <= 4) {
    msg::GetParametersRequest request;
    if (w.size() == 4) request.names({w[3]});
    const auto reply = typed_call<msg::GetParametersRequestPubSubType, msg::GetParametersReplyPubSubType>(
        options, w[2] + "/get_parameters", request);
    if (const int code = report(reply.status())) return code;
    for (const auto& p : reply.parameters()) {
      std::cout << p.name() << ": " << p.value_yaml() << "    # " << p.type()
                << (p.constraint().empty() ? "" : ", " + p.constraint())
                << (p.description().empty() ? "" : "; " + p.description()) << "\n";
    }
    return 0;
  }
  if (w.size() == 5 && w[1] == "set") {
    msg::SetParametersRequest request;
    msg::Parameter parameter;
    parameter.name(w[3]);
    parameter.value_yaml(w[4]);
    request.parameters().push_back(parameter);
    const auto reply = typed_call<msg::SetParametersRequestPubSubType, msg::SetParametersReplyPubSubType>(
        options, w[2] + "/set_parameters", request);
    if (const int code = report(reply.status())) return code;
    for (const auto& p : reply.parameters()) std::cout << p.name() << ": " << p.value_yaml() << "\n";
    return 0;
  }
  return usage();
}

int lifecycle(const Options& options) {
  const auto& w = options.words;
  auto print_state = [](msg::LifecycleState state) { std::cout << stap::dds::to_string(state) << "\n"; };
  if (w.size() == 3 && w[1] == "get") {
    const auto reply = typed_call<msg::GetLifecycleStateRequestPubSubType, msg::GetLifecycleStateReplyPubSubType>(
        options, w[2] + "/get_state", msg::GetLifecycleStateRequest());
    if (const int code = report(reply.status())) return code;
    print_state(reply.state());
    return 0;
  }
  if (w.size() == 4 && w[1] == "set") {
    msg::ChangeLifecycleStateRequest request;
    bool known = false;
    for (auto t : {msg::TRANSITION_CONFIGURE, msg::TRANSITION_ACTIVATE, msg::TRANSITION_DEACTIVATE,
                   msg::TRANSITION_CLEANUP, msg::TRANSITION_SHUTDOWN}) {
      if (w[3] == stap::dds::to_string(t)) {
        request.transition(t);
        known = true;
      }
    }
    if (!known) {
      std::cerr << "stapctl: unknown transition '" << w[3]
                << "' (configure, activate, deactivate, cleanup, shutdown)\n";
      return 2;
    }
    const auto reply = typed_call<msg::ChangeLifecycleStateRequestPubSubType, msg::ChangeLifecycleStateReplyPubSubType>(
        options, w[2] + "/change_state", request);
    if (const int code = report(reply.status())) return code;
    print_state(reply.state());
    return 0;
  }
  return usage();
}

std::string action_text(const std::array<double, 4>& a) {
  char text[96];
  std::snprintf(text, sizeof text, "[%+.2f, %+.2f, %+.2f, %+.2f]", a[0], a[1], a[2], a[3]);
  return text;
}

std::string call_text(const msg::SkillCall& call) {
  std::string out = call.skill() + "(";
  for (std::size_t i = 0; i < call.arguments().size(); ++i) out += (i ? ", " : "") + call.arguments()[i];
  return out + ")";
}

int solve(const Options& options) {
  const auto& w = options.words;
  if (w.size() < 2) return usage();
  msg::SolveRequest request;
  request.task(w[1]);
  std::string executive = "executive";
  for (std::size_t i = 2; i < w.size(); ++i) {
    const std::string& arg = w[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= w.size()) throw std::invalid_argument(arg + " needs a value");
      return w[++i];
    };
    if (arg == "--seed") request.seed(std::stoull(value()));
    else if (arg == "--method") request.method(value());
    else if (arg == "--preset") request.preset(value());
    else if (arg == "--budget") request.sample_budget(std::stoll(value()));
    else if (arg == "--render") request.render_directory(value());
    else if (arg == "--executive") executive = value();
    else if (arg == "--no-execute") request.plan_only(true);
    else if (arg == "--open-loop") request.open_loop(true);
    else return usage();
  }
  // --timeout is the time limit of every plan here; the call waits for all of them and the execution.
  Options call_options = options;
  call_options.timeout = std::chrono::milliseconds(600000);
  if (options.timeout_given) {
    request.timeout_s(options.timeout.count() / 1000.0);
    call_options.timeout = options.timeout * 20 + std::chrono::milliseconds(60000);
  }
  if (!request.render_directory().empty()) {
    // The executive writes the frames: give it an absolute path.
    char cwd[4096];
    if (request.render_directory()[0] != '/' && getcwd(cwd, sizeof cwd) != nullptr) {
      request.render_directory(std::string(cwd) + "/" + request.render_directory());
    }
  }
  const auto reply =
      typed_call<msg::SolveRequestPubSubType, msg::SolveReplyPubSubType>(call_options, executive + "/solve", request);
  if (const int code = report(reply.status())) return code;
  const auto& plan = reply.first_plan();
  const std::size_t T = plan.plan().size();
  std::printf("solve %s seed %llu: %s (%s preset), %s\n", reply.task().c_str(),
              static_cast<unsigned long long>(reply.seed()), reply.method().c_str(), reply.preset().c_str(),
              !reply.executed() ? "plan only" : request.open_loop() ? "open loop" : "closed loop");
  std::printf("plan: predicted success %.3f, %s in %.2f s, %lld samples\n", plan.predicted_success(),
              plan.plan_status().c_str(), plan.planning_time_s(), static_cast<long long>(plan.samples()));
  for (std::size_t t = 0; t < T; ++t) {
    std::printf("  %zu/%zu %-24s a=%s  Q=%.3f\n", t + 1, T, call_text(plan.plan()[t]).c_str(),
                action_text(plan.plan()[t].action()).c_str(), plan.q_mean()[t]);
  }
  if (reply.executed()) {
    std::printf("executed:\n");
    for (std::size_t t = 0; t < reply.steps().size(); ++t) {
      const auto& s = reply.steps()[t];
      const std::string outcome = s.reward() > 0.5 ? "success"
                                                   : "FAILED (" + s.failure_reason() + ": " + s.failure_message() + ")";
      std::printf("  %zu/%zu %-24s a=%s  predicted Q=%.3f  actual: %s\n", t + 1, T, call_text(s.call()).c_str(),
                  action_text(s.call().action()).c_str(), s.predicted_q(), outcome.c_str());
    }
    for (std::size_t t = reply.steps().size(); t < T; ++t) {
      std::printf("  %zu/%zu %-24s not reached\n", t + 1, T, call_text(plan.plan()[t]).c_str());
    }
    std::printf("task success: %s (sub-goals %.0f/%zu), predicted success %.3f%s, planning %.2f s, total %.2f s\n",
                reply.success() ? "yes" : "no", reply.subgoal_completion() * static_cast<double>(T), T,
                reply.predicted_success(), reply.cancelled() ? ", cancelled" : "", reply.planning_time_s(),
                reply.total_time_s());
  }
  if (!reply.frames().empty()) {
    std::printf("frames: %zu PNG files, %s ... %s\n", reply.frames().size(), reply.frames().front().c_str(),
                reply.frames().back().c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse(argc, argv);
    if (options.words.empty()) return usage();
    const std::string& command = options.words[0];
    if (command == "list") return list_components(options);
    if (command == "topics") return list_topics(options);
    if (command == "echo") return echo(options);
    if (command == "call") return call(options);
    if (command == "param") return param(options);
    if (command == "lifecycle") return lifecycle(options);
    if (command == "solve") return solve(options);
    return usage();
  } catch (const std::exception& e) {
    std::cerr << "stapctl: " << e.what() << "\n";
    return 1;
  }
}
