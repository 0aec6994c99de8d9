// stapctl: the command-line introspection tool of a STAP graph, in the spirit of `ros2`.
//
//   stapctl list                                  live components, their type, lifecycle state, restarts and
//                                                 services
//   stapctl topics                                every topic of the graph with its type
//   stapctl topics --component TYPE[=NAME]... [--params FILE]
//                                                 the topics those components publish and subscribe, read from
//                                                 the components themselves (component_topics.hpp)
//   stapctl echo TOPIC [--count N]                print samples of a topic as YAML
//   stapctl call SERVICE [YAML]                   call a service with a YAML request, print the reply
//   stapctl param get COMPONENT [NAME]            print parameters
//   stapctl param set COMPONENT NAME VALUE        set one parameter (VALUE is YAML)
//   stapctl lifecycle get COMPONENT               print the lifecycle state
//   stapctl lifecycle set COMPONENT TRANSITION    configure | activate | deactivate | cleanup | shutdown
//   stapctl solve TASK [--seed N] [--method M] [--preset P] [--budget N] [--no-execute] [--open-loop]
//                 [--timeout S] [--render DIR] [--executive NAME] [--resend-after-restart S]
//                                                 plan (and execute) a task through the executive; prints the
//                                                 plan and the predicted and actual outcome of every step
//   stapctl solve [TASK] --goal GOAL | --problem NAME [--pddl-domain D] [--max-depth N] [--max-skeletons N] ...
//                                                 a goal through <executive>/solve_v2: also every candidate
//                                                 skeleton with its predicted success (solve.cpp)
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

#include "component_topics.hpp"
#include "generic_endpoint.hpp"
#include "stap_cli/this_build.hpp"
#include "graph.hpp"
#include "solve.hpp"
#include "typed_call.hpp"
#include "stap_dds/component.hpp"
#include "stap_dds/names.hpp"
#include "stap_interfaces/msg/PlannerPubSubTypes.h"
#include "stap_interfaces/yaml_codec.hpp"

namespace {

using namespace std::chrono_literals;
namespace msg = stap::msg;

struct Options {
  double timeout_s = 5;                // --timeout: discovery and calls (solve: every plan)
  bool timeout_given = false;
  std::chrono::milliseconds timeout{5000};
  int domain_id = 0;
  int count = 0;  // echo: 0 = until interrupted
  std::string topic, service, request_yaml, component, parameter, value, transition;
  std::vector<std::string> topic_components;  // topics --component
  std::string parameter_file;                 // topics --params
  stapctl::SolveOptions solve;
  double resend_after_restart_s = 0;    // solve --resend-after-restart
};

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
  // ComponentStatusV2: ComponentStatus with the supervisor's restart count.
  const auto* type = stap_interfaces::find_type("stap::msg::ComponentStatusV2");
  stapctl::GenericReader reader(graph.participant(), stap::dds::component_status_v2_topic(), *type,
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
            << std::setw(8) << "PID" << std::setw(10) << "UPTIME" << std::setw(8) << "SERVED" << std::setw(10)
            << "RESTARTS" << "SERVICES\n";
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
              << std::setw(8) << status["requests_served"].as<uint64_t>() << std::setw(10)
              << status["restarts"].as<uint32_t>() << services << "\n";
  }
  return 0;
}

int list_topics(const Options& options) {
  if (!options.topic_components.empty()) {
    const auto topics = stapctl::component_topics(options.topic_components, options.parameter_file, options.domain_id);
    for (const auto& t : topics.publish) std::cout << "publish " << t << "\n";
    for (const auto& t : topics.subscribe) std::cout << "subscribe " << t << "\n";
    return 0;
  }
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
  const std::string topic = full_topic_name(options.topic);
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
  const std::string& service = options.service;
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
    const YAML::Node fields = options.request_yaml.empty() ? YAML::Node() : YAML::Load(options.request_yaml);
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
  return stapctl::typed_call<RequestPubSub, ReplyPubSub>(options.domain_id, service, request, options.timeout);
}

int report(const msg::ReplyStatus& status) {
  if (status.code() == msg::STATUS_OK) return 0;
  std::cerr << "stapctl: " << stap_interfaces::to_string(status.code()) << ": " << status.message() << "\n";
  return 1;
}

int param_get(const Options& options) {
  msg::GetParametersRequest request;
  if (!options.parameter.empty()) request.names({options.parameter});
  const auto reply = typed_call<msg::GetParametersRequestPubSubType, msg::GetParametersReplyPubSubType>(
      options, options.component + "/get_parameters", request);
  if (const int code = report(reply.status())) return code;
  for (const auto& p : reply.parameters()) {
    std::cout << p.name() << ": " << p.value_yaml() << "    # " << p.type()
              << (p.constraint().empty() ? "" : ", " + p.constraint())
              << (p.description().empty() ? "" : "; " + p.description()) << "\n";
  }
  return 0;
}

int param_set(const Options& options) {
  msg::SetParametersRequest request;
  msg::Parameter parameter;
  parameter.name(options.parameter);
  parameter.value_yaml(options.value);
  request.parameters().push_back(parameter);
  const auto reply = typed_call<msg::SetParametersRequestPubSubType, msg::SetParametersReplyPubSubType>(
      options, options.component + "/set_parameters", request);
  if (const int code = report(reply.status())) return code;
  for (const auto& p : reply.parameters()) std::cout << p.name() << ": " << p.value_yaml() << "\n";
  return 0;
}

void print_state(msg::LifecycleState state) { std::cout << stap::dds::to_string(state) << "\n"; }

int lifecycle_get(const Options& options) {
  const auto reply = typed_call<msg::GetLifecycleStateRequestPubSubType, msg::GetLifecycleStateReplyPubSubType>(
      options, options.component + "/get_state", msg::GetLifecycleStateRequest());
  if (const int code = report(reply.status())) return code;
  print_state(reply.state());
  return 0;
}

const std::vector<msg::LifecycleTransition>& transitions() {
  static const std::vector<msg::LifecycleTransition> all{msg::TRANSITION_CONFIGURE, msg::TRANSITION_ACTIVATE,
                                                         msg::TRANSITION_DEACTIVATE, msg::TRANSITION_CLEANUP,
                                                         msg::TRANSITION_SHUTDOWN};
  return all;
}

int lifecycle_set(const Options& options) {
  msg::ChangeLifecycleStateRequest request;
  for (auto t : transitions()) {
    if (options.transition == stap::dds::to_string(t)) request.transition(t);
  }
  const auto reply = typed_call<msg::ChangeLifecycleStateRequestPubSubType, msg::ChangeLifecycleStateReplyPubSubType>(
      options, options.component + "/change_state", request);
  if (const int code = report(reply.status())) return code;
  print_state(reply.state());
  return 0;
}

int solve(const Options& options) {
  stapctl::SolveOptions solve = options.solve;
  solve.domain_id = options.domain_id;
  solve.resend_after_restart = std::chrono::milliseconds(static_cast<std::int64_t>(options.resend_after_restart_s * 1000));
  if (options.timeout_given) solve.plan_timeout = options.timeout;
  return stapctl::run_solve(solve);
}

// The commands, their arguments and options; each action runs one of the functions above.
void add_commands(stap::cli::Program& program, Options& o) {
  using stap::cli::Command;
  const auto timeout = program.option("--timeout", o.timeout_s, "discovery and call timeout in seconds (solve: of every plan)")
                           .range(0.001, 86400)
                           .value_name("S");
  program.domain(o.domain_id);
  // Runs after parsing, before a command: the timeout as a duration, and whether solve was given one.
  const auto with = [&o, timeout](int (*command)(const Options&)) {
    return [&o, timeout, command] {
      o.timeout = std::chrono::milliseconds(static_cast<std::int64_t>(o.timeout_s * 1000));
      o.timeout_given = timeout.given();
      return command(o);
    };
  };
  program.subcommand("list", "live components: type, state, pid, uptime, requests served, restarts, services")
      .action(with(list_components));
  Command& topics = program.subcommand("topics", "every topic of the graph with its type, writers and readers");
  topics.option("--component", o.topic_components,
                "instead: the topics this component publishes and subscribes (package::Class[=NAME], repeatable)")
      .value_name("TYPE");
  topics.params(o.parameter_file);
  topics.footer(
      "With --component the components are created and configured (not activated) on a participant of --domain,\n"
      "and every topic of their writers and readers is printed as 'publish TOPIC' or 'subscribe TOPIC'; the\n"
      "services they call (parameters named *_service) as patterns. launch_scripts/security.sh derives\n"
      "permissions from this.");
  topics.action(with(list_topics));

  Command& echo_command = program.subcommand("echo", "print samples of a topic as YAML");
  echo_command.option("TOPIC", o.topic, "topic name (component_status, sim/world_state, or rt/stap/...)").required();
  echo_command.option("--count", o.count, "samples to print (0: until interrupted)").range(0, 1e9).value_name("N");
  echo_command.action(with(echo));

  Command& call_command = program.subcommand("call", "call a service with a YAML request; print the YAML reply");
  call_command.option("SERVICE", o.service, "service name, e.g. relay/echo").required();
  call_command.option("YAML", o.request_yaml, "the request's fields, e.g. '{text: hi}' (the header is filled in)");
  call_command.action(with(call));

  Command& param = program.subcommand("param", "get or set a component's parameters");
  Command& get = param.subcommand("get", "print parameters with type, range and description");
  get.option("COMPONENT", o.component, "component name").required();
  get.option("NAME", o.parameter, "one parameter (empty: all)");
  get.action(with(param_get));
  Command& set = param.subcommand("set", "set one parameter");
  set.option("COMPONENT", o.component, "component name").required();
  set.option("NAME", o.parameter, "parameter name").required();
  set.option("VALUE", o.value, "the new value (YAML)").required();
  set.action(with(param_set));

  std::vector<std::string> transition_names;
  for (auto t : transitions()) transition_names.push_back(stap::dds::to_string(t));
  Command& lifecycle = program.subcommand("lifecycle", "get or change a component's lifecycle state");
  Command& state = lifecycle.subcommand("get", "print the lifecycle state");
  state.option("COMPONENT", o.component, "component name").required();
  state.action(with(lifecycle_get));
  Command& change = lifecycle.subcommand("set", "apply a lifecycle transition; print the new state");
  change.option("COMPONENT", o.component, "component name").required();
  change.option("TRANSITION", o.transition, "the transition").required().choices(transition_names);
  change.action(with(lifecycle_set));

  Command& solve_command = program.subcommand(
      "solve", "plan and execute a task through <executive>/solve, or a goal through <executive>/solve_v2");
  stapctl::SolveOptions& s = o.solve;
  solve_command.option("TASK", s.task, "a task of config/tasks (its scene and skeleton; with --goal: its scene)");
  solve_command.option("--problem", s.problem, "a TAMP problem of config/pddl: its scene, domain and goal")
      .value_name("NAME");
  solve_command.option("--goal", s.goal, "a PDDL goal over the scene (the TASK's, the problem's, or the current one)")
      .value_name("GOAL");
  solve_command.option("--pddl-domain", s.pddl_domain, "the PDDL domain of --goal (empty: the problem's, else table)")
      .value_name("NAME");
  solve_command.option("--max-depth", s.max_depth, "most actions per candidate skeleton (0: the problem's, else 4)")
      .range(0, 64);
  solve_command.option("--max-skeletons", s.max_skeletons, "plan at most this many candidates (0: all)").range(0, 1e6);
  solve_command.seed(s.seed, "scene seed");
  solve_command.option("--method", s.method, "planner method (empty: the executive's default, policy_cem)");
  solve_command.option("--preset", s.preset, "planner preset (empty: cpu)");
  solve_command.option("--budget", s.budget, "sample budget of every plan (0: the preset's)").range(0, 1e12);
  solve_command.flag("--no-execute", s.plan_only, "plan only, do not execute");
  solve_command.flag("--open-loop", s.open_loop, "execute the first plan as is instead of re-planning after every step");
  solve_command.option("--render", s.render_directory, "the executive writes PNG frames of the execution to DIR")
      .value_name("DIR");
  solve_command.option("--executive", s.executive, "the executive component's name");
  solve_command.option("--resend-after-restart", o.resend_after_restart_s,
                       "after UNAVAILABLE or no reply, wait up to S s for the executive to be active again and "
                       "resend the request with the same header (a journalled executive answers it aborted or "
                       "with its reply)")
      .range(0, 86400)
      .value_name("S");
  solve_command.footer(
      "With --goal or --problem the task planner proposes the candidate skeletons; every one is planned and the\n"
      "highest predicted success is executed (the candidates are printed, * marks the winner).\n"
      "--timeout S is the time limit of every plan here (the call waits as long as the plans and the execution "
      "take).\nExit status 0 when the executive answered (whether or not the task succeeded), 1 for a rejected "
      "request,\nan unsolvable goal or no answer, 2 for bad usage.");
  solve_command.action(with(solve));
}

}  // namespace

int main(int argc, char** argv) {
  stap::cli::Program program("stapctl", "The command-line tool of a STAP graph: components, topics, services, "
                                        "parameters, lifecycle, solve.", STAP_THIS_BUILD);
  program.footer("Exit status: 0 on success, 1 when the graph answered with an error status or nothing answered, "
                 "2 for bad usage.");
  Options options;
  add_commands(program, options);
  return program.run(argc, argv);
}
