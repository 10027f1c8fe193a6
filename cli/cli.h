// The `posebench` command line. RunCli parses the arguments with CLI11, runs the chosen subcommand
// and maps failures to exit codes: 0 success, 2 bad usage or bad input (one line
// "posebench: error: <message>" on stderr), 1 internal failure. Subcommands may return other codes
// with their own documented meaning (e.g. a comparison that found a regression).
#pragma once

#include <functional>
#include <vector>

namespace CLI {
class App;
}

namespace posebench::cli {

// Options every subcommand shares, set before the subcommand runs.
struct GlobalOptions {
  bool quiet = false;    // --quiet: warnings and errors only, no progress.
  bool verbose = false;  // --verbose: debug messages.
  int threads = 0;  // --threads N: size of the thread pool (0: $POSEBENCH_THREADS or all cores).
};

// Subcommands register an action to run when they are the one the user chose.
class CommandRegistry {
 public:
  using Action = std::function<int()>;  // Returns the process exit status.
  void Add(CLI::App* command, Action action);
  // The action of the deepest parsed command; nullptr when none was parsed.
  const Action* Chosen() const;

 private:
  std::vector<std::pair<CLI::App*, Action>> entries_;
};

// Each cli/<name>_command.cpp defines a function that adds its subcommand(s) to the app and
// registers it with POSEBENCH_REGISTER_COMMAND(order, function); RunCli adds all of them in
// increasing `order` (the order `posebench --help` lists them). The files are compiled straight
// into the executable, so the static registrations are never dropped by the linker.
using AddCommandFunction = void (*)(CLI::App& app, CommandRegistry& registry,
                                    const GlobalOptions& globals);

struct CommandRegistration {
  int order;
  const char* name;
  AddCommandFunction add;
};
std::vector<CommandRegistration>& RegisteredCommands();

class CommandRegistrar {
 public:
  CommandRegistrar(int order, const char* name, AddCommandFunction add) {
    RegisteredCommands().push_back({order, name, add});
  }
};

// The whole program; returns the exit status.
int RunCli(int argc, char** argv);

}  // namespace posebench::cli

#define POSEBENCH_REGISTER_COMMAND(order, function) \
  static const ::posebench::cli::CommandRegistrar function##_registrar(order, #function, function)
