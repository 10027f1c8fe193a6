#include "cli/cli.h"
#include "core/thread_pool.h"

int main(int argc, char** argv) {
  const int status = posebench::cli::RunCli(argc, argv);
  // Workers exit now, before the libraries' atexit cleanups (see ShutdownDefaultThreadPool).
  posebench::core::ShutdownDefaultThreadPool();
  return status;
}
