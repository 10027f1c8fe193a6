#include "cli/cli.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "core/log.h"
#include "core/thread_pool.h"
#include "core/version.h"

namespace posebench::cli {
namespace {

int Depth(const CLI::App* app) {
  int depth = 0;
  for (const CLI::App* parent = app->get_parent(); parent != nullptr; parent = parent->get_parent())
    ++depth;
  return depth;
}

void PrintError(std::string_view message) {
  std::cerr << "posebench: error: " << message << '\n';
}

}  // namespace

std::vector<CommandRegistration>& RegisteredCommands() {
  static std::vector<CommandRegistration> commands;
  return commands;
}

void CommandRegistry::Add(CLI::App* command, Action action) {
  entries_.emplace_back(command, std::move(action));
}

const CommandRegistry::Action* CommandRegistry::Chosen() const {
  const Action* chosen = nullptr;
  int chosen_depth = -1;
  for (const auto& [command, action] : entries_) {
    if (command->parsed() && Depth(command) > chosen_depth) {
      chosen = &action;
      chosen_depth = Depth(command);
    }
  }
  return chosen;
}

int RunCli(int argc, char** argv) {
  const core::BuildInfo& build = core::GetBuildInfo();
  CLI::App app{
      "posebench: synthetic training data for pose estimation, and benchmarks of the "
      "methods trained on it.",
      "posebench"};
  app.set_version_flag("--version",
                       std::string("posebench ") + build.version + " (" + build.commit + ")");
  app.require_subcommand(0, 1);
  app.fallthrough();  // Global flags may follow the subcommand: `posebench info --quiet`.

  GlobalOptions globals;
  app.add_flag("-q,--quiet", globals.quiet, "Only warnings and errors; no progress output");
  app.add_flag("-v,--verbose", globals.verbose, "Debug messages");
  app.add_option("--threads", globals.threads,
                 "Worker threads (default: $POSEBENCH_THREADS or all cores)")
      ->check(CLI::Range(1, 4096));

  CommandRegistry registry;
  std::vector<CommandRegistration> commands = RegisteredCommands();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& command : commands) command.add(app, registry, globals);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success))
      return app.exit(e);  // --help, --version.
    const std::vector<std::string> extras = app.remaining();
    if (app.get_subcommands().empty() && !extras.empty() && !extras.front().starts_with('-')) {
      PrintError(std::string("unknown subcommand '") + extras.front() + "'");
    } else {
      PrintError(e.what());
    }
    std::cerr << "Run 'posebench --help' for usage.\n";
    return 2;
  }

  try {
    if (globals.quiet && globals.verbose)
      throw core::Error::BadInput("--quiet", "cannot be combined with --verbose");
    core::SetLogLevel(globals.quiet
                          ? core::LogLevel::kWarning
                          : (globals.verbose ? core::LogLevel::kDebug : core::LogLevel::kInfo));
    if (globals.threads > 0) core::SetDefaultThreadCount(globals.threads);
    const CommandRegistry::Action* action = registry.Chosen();
    if (action == nullptr) {
      PrintError("a subcommand is required");
      std::cerr << app.help();
      return 2;
    }
    return (*action)();
  } catch (const core::Error& e) {
    PrintError(e.what());
    return core::ExitCodeFor(e.kind());
  } catch (const std::exception& e) {
    std::cerr << "posebench: internal error: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace posebench::cli
