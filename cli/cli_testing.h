// Shared helpers of the CLI tests: run the real `posebench` binary (POSEBENCH_CLI_PATH) in a
// subprocess and collect its exit status and output.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/file.h"
#include "core/strings.h"

namespace posebench::cli::testing {

// A path as one shell word for the command lines below.
inline std::string Quote(const std::filesystem::path& path) {
  return core::ShellQuote(path.string());
}

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout
  std::string error;   // stderr
};

// Runs `posebench ARGUMENTS` through the shell (quote paths yourself).
inline CliResult RunPosebenchCommand(const std::string& arguments) {
  char stderr_path[] = "/tmp/posebench-cli-stderr.XXXXXX";
  const int fd = ::mkstemp(stderr_path);
  if (fd >= 0) ::close(fd);
  const std::string command =
      std::string(POSEBENCH_CLI_PATH) + " " + arguments + " 2>" + stderr_path;
  CliResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe != nullptr) {
    std::array<char, 4096> buffer{};
    size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
      result.output.append(buffer.data(), n);
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::error_code ec;
  if (std::filesystem::exists(stderr_path, ec)) {
    result.error = core::ReadFileToString(stderr_path);
    std::filesystem::remove(stderr_path, ec);
  }
  return result;
}

// Starts `posebench ARGUMENTS` (through /bin/sh -c "exec ...") without waiting; returns its pid.
inline pid_t SpawnPosebench(const std::string& arguments) {
  const std::string command =
      "exec " + std::string(POSEBENCH_CLI_PATH) + " " + arguments + " >/dev/null 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid`; returns its exit status, or -signal if a signal ended it.
inline int WaitFor(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1000;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1000;
}

}  // namespace posebench::cli::testing
