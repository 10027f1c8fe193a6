#include "cli/cli.h"

int main(int argc, char** argv) {
  return posebench::cli::RunCli(argc, argv);
}
