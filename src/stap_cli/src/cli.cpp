#include "stap_cli/cli.hpp"

#include <CLI/CLI.hpp>

#include <cctype>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>

#include "stap_core/errors.hpp"

namespace stap::cli {

namespace detail {

// Owned by the Program: every subcommand object (stable addresses) and the body of each command.
struct Registry {
  std::deque<std::unique_ptr<Command>> commands;
  std::map<const CLI::App*, std::function<int()>> bodies;
  std::string command_line;
  struct PassThrough {
    std::string prefix;
    std::vector<std::string>* passed;
  };
  std::map<const CLI::App*, PassThrough> pass_through;

  Command& add(CLI::App* app) {
    commands.emplace_back(new Command());
    commands.back()->app_ = app;
    commands.back()->registry_ = this;
    return *commands.back();
  }
};

}  // namespace detail

namespace {

bool all_digits(const std::string& s) {
  if (s.empty() || s.size() > 18) return false;
  for (char c : s) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

std::string number_text(double x) {
  char buffer[32];
  // Whole numbers as integers ("1000000", not "1e+06"), others as short decimals.
  std::snprintf(buffer, sizeof(buffer), x == static_cast<double>(static_cast<long long>(x)) ? "%.0f" : "%g", x);
  return buffer;
}

// The command the parse ended in: the deepest parsed subcommand, else the root.
const CLI::App* chosen_command(const CLI::App* app) {
  for (;;) {
    const std::vector<CLI::App*> parsed = app->get_subcommands();
    if (parsed.empty()) return app;
    app = parsed.front();
  }
}

std::string command_path(const CLI::App* app) {
  std::string path = app->get_name();
  for (const CLI::App* parent = app->get_parent(); parent != nullptr; parent = parent->get_parent()) {
    path = parent->get_name() + " " + path;
  }
  return path;
}

void usage_error(const CLI::App* where, const std::string& message) {
  const std::string path = command_path(where);
  std::cerr << path << ": " << message << "\nRun '" << path << " --help' for the options.\n";
}

}  // namespace

SeedRange parse_seed_range(const std::string& text) {
  const std::size_t colon = text.find(':');
  const std::string a = text.substr(0, colon);
  const std::string b = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  if (!all_digits(a) || (colon != std::string::npos && !all_digits(b))) {
    throw UsageError("expected A:B (seeds A to B-1) or N, got '" + text + "'");
  }
  SeedRange r;
  r.first = std::stoull(a);
  r.last = colon == std::string::npos ? r.first + 1 : std::stoull(b);
  if (r.last <= r.first) throw UsageError("the seed range '" + text + "' is empty (need A < B)");
  return r;
}

std::string to_string(const SeedRange& range) {
  if (range.size() == 1) return std::to_string(range.first);
  return std::to_string(range.first) + ":" + std::to_string(range.last);
}

// --- Option -----------------------------------------------------------------------------------------------

Option& Option::range(double min, double max) {
  const std::string bounds = "[" + number_text(min) + ", " + number_text(max) + "]";
  option_->check(CLI::Validator(
      [min, max, bounds](std::string& text) -> std::string {
        std::size_t used = 0;
        double x = 0;
        try {
          x = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size()) return "'" + text + "' is not a number";
        if (!(x >= min && x <= max)) return "value " + text + " is outside " + bounds;
        return std::string();
      },
      "in " + bounds));
  return *this;
}

Option& Option::choices(const std::vector<std::string>& names) {
  option_->check(CLI::IsMember(names));
  return *this;
}

Option& Option::required() {
  option_->required();
  return *this;
}

Option& Option::env(const std::string& name) {
  option_->envname(name);
  return *this;
}

// The validators' own descriptions would repeat the type in --help ("FILE:FILE"): the type name says it.
Option& Option::existing_file() {
  option_->check(CLI::Validator(CLI::ExistingFile).description(""))->type_name("FILE");
  return *this;
}

Option& Option::existing_directory() {
  option_->check(CLI::Validator(CLI::ExistingDirectory).description(""))->type_name("DIR");
  return *this;
}

Option& Option::value_name(const std::string& name) {
  option_->type_name(name);
  return *this;
}

bool Option::given() const { return option_->count() > 0; }

Option& Option::delimiter(char separator) {
  option_->delimiter(separator);
  return *this;
}

// --- Command ----------------------------------------------------------------------------------------------

Option Command::option(const std::string& name, std::string& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::option(const std::string& name, int& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::option(const std::string& name, long& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::option(const std::string& name, std::uint64_t& value, const std::string& help) {
  // CLI11 2.1 reads "-1" into an unsigned as 2^64 - 1; only digits are a count or a seed.
  return Option(app_->add_option(name, value, help)->check(CLI::Validator(
      [](std::string& text) -> std::string {
        return all_digits(text) ? std::string() : "expected a non-negative integer, got '" + text + "'";
      },
      "")));
}
Option Command::option(const std::string& name, double& value, const std::string& help) {
  return Option(app_->add_option(name, value, help));
}
Option Command::option(const std::string& name, std::vector<std::string>& values, const std::string& help) {
  return Option(app_->add_option(name, values, help));
}
Option Command::option(const std::string& name, std::vector<double>& values, const std::string& help) {
  return Option(app_->add_option(name, values, help));
}

Option Command::option(const std::string& name, SeedRange& value, const std::string& help) {
  CLI::Option* o = app_->add_option_function<std::string>(
      name, [&value](const std::string& text) { value = parse_seed_range(text); }, help);
  o->check(CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          parse_seed_range(text);
          return std::string();
        } catch (const UsageError& e) {
          return e.what();
        }
      },
      ""));
  o->type_name("A:B");
  o->default_str(to_string(value));
  return Option(o);
}

Option Command::flag(const std::string& name, bool& value, const std::string& help) {
  return Option(app_->add_flag(name, value, help));
}

Option Command::domain(int& id) {
  return option("--domain", id, "DDS domain id").range(0, 232).env("STAP_DOMAIN_ID").value_name("ID");
}

Option Command::params(std::string& file) {
  return option("--params", file, "parameter file (YAML, ROS 2 shape: <name>: {parameters: {...}})")
      .existing_file()
      .value_name("FILE");
}

Option Command::out(std::string& directory, const std::string& help) {
  return option("--out", directory, help).value_name("DIR");
}

Option Command::seed(std::uint64_t& seed, const std::string& help) {
  return option("--seed", seed, help).value_name("N");
}

Option Command::seeds(SeedRange& range, const std::string& help) { return option("--seeds", range, help); }

Option Command::threads(int& n, const std::string& help) {
  return option("--threads", n, help).range(1, 256).value_name("N");
}

Option Command::quiet(bool& quiet) { return flag("--quiet", quiet, "no progress output"); }

Command& Command::subcommand(const std::string& name, const std::string& description) {
  CLI::App* sub = app_->add_subcommand(name, description);
  sub->fallthrough();  // the parent's options (--domain, --timeout, ...) also after the subcommand's name
  return registry_->add(sub);
}

Command& Command::action(std::function<int()> body) {
  registry_->bodies[app_] = std::move(body);
  return *this;
}

Command& Command::pass_through(const std::string& prefix, std::vector<std::string>* passed) {
  app_->allow_extras();
  registry_->pass_through[app_] = {prefix, passed};
  return *this;
}

Command& Command::footer(const std::string& text) {
  app_->footer(text);
  return *this;
}

std::string Command::path() const { return command_path(app_); }

std::string Command::command_line() const { return registry_->command_line; }

// --- Program ----------------------------------------------------------------------------------------------

Program::Program(const std::string& name, const std::string& description, const BuildInfo& build)
    : root_(std::make_unique<CLI::App>(description, name)), owned_registry_(std::make_unique<detail::Registry>()) {
  app_ = root_.get();
  registry_ = owned_registry_.get();
  // Every option shows its default in --help; subcommands inherit these settings when they are created.
  root_->option_defaults()->always_capture_default();
  // A repeated option takes its last value, as scripts that append to a base command line expect (list
  // options keep every value).
  root_->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  root_->get_formatter()->column_width(36);
  root_->set_version_flag("--version", name + " " + build.git_revision + " (" + build.build_type + ")");
}

Program::~Program() = default;

int Program::run(int argc, const char* const* argv) {
  registry_->command_line = root_->get_name();
  for (int i = 1; i < argc; ++i) registry_->command_line += std::string(" ") + argv[i];
  return run_parsed([&] { root_->parse(argc, argv); });
}

int Program::run(const std::vector<std::string>& arguments) {
  std::vector<const char*> argv{root_->get_name().c_str()};
  for (const std::string& a : arguments) argv.push_back(a.c_str());
  return run(static_cast<int>(argv.size()), argv.data());
}

int Program::run_parsed(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return root_->exit(e);  // --help, --version: printed on stdout
    // CLI11 checks required options before it reports unknown ones; name the unknown ones first, since a
    // misspelt option is the likelier cause ("--tsk x" would otherwise read "--task is required").
    std::string unknown;
    for (const std::string& extra : root_->remaining(true)) {
      const auto pass = registry_->pass_through.find(chosen_command(root_.get()));
      if (pass != registry_->pass_through.end() && extra.rfind(pass->second.prefix, 0) == 0) continue;
      unknown += (unknown.empty() ? "" : " ") + extra;
    }
    usage_error(chosen_command(root_.get()),
                unknown.empty() || dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr
                    ? std::string(e.what())
                    : "The following argument was not expected: " + unknown);
    return kExitUsage;
  }
  const CLI::App* chosen = chosen_command(root_.get());
  const auto pass = registry_->pass_through.find(chosen);
  if (pass != registry_->pass_through.end()) {
    pass->second.passed->clear();
    for (const std::string& extra : chosen->remaining()) {
      if (extra.rfind(pass->second.prefix, 0) != 0) {
        usage_error(chosen, "The following argument was not expected: " + extra);
        return kExitUsage;
      }
      pass->second.passed->push_back(extra);
    }
  }
  const auto body = registry_->bodies.find(chosen);
  if (body == registry_->bodies.end()) {
    std::string names;
    for (const CLI::App* sub : chosen->get_subcommands([](const CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    usage_error(chosen, "a command is required (" + names + ")");
    return kExitUsage;
  }
  try {
    return body->second();
  } catch (const UsageError& e) {
    usage_error(chosen, e.what());
    return kExitUsage;
  } catch (const ConfigError& e) {
    std::cerr << command_path(chosen) << ": bad configuration: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << command_path(chosen) << ": " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace stap::cli
