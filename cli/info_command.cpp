// `posebench info [--json]`: what this build is and what it can find.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "core/data_paths.h"
#include "core/json.h"
#include "core/thread_pool.h"
#include "core/version.h"
#include "render/renderer.h"

namespace posebench::cli {
namespace {

// Render backends that start on this machine (each is probed by creating a renderer).
std::vector<std::string> RenderBackends() {
  return render::AvailableBackends();
}

core::Json InfoJson() {
  const core::BuildInfo& build = core::GetBuildInfo();
  core::Json data = core::Json::object();
  for (const auto& file : core::KnownDataFiles()) {
    const auto path = core::FindDataFile(file);
    data[file.id] = {{"found", path.has_value()},
                     {"path", path ? core::Json(path->string()) : core::Json(nullptr)},
                     {"package", file.package},
                     {"relative_path", file.relative_path},
                     {"description", file.description}};
  }
  core::Json search_path = core::Json::object();
  for (const char* package : {"assimp-testmodels", "glmark2-data"}) {
    core::Json folders = core::Json::array();
    for (const auto& folder : core::DataSearchPath(package)) folders.push_back(folder.string());
    search_path[package] = folders;
  }
  return {{"version", build.version},
          {"commit", build.commit},
          {"build_type", build.build_type},
          {"compiler", build.compiler},
          {"sanitizers", build.sanitizers},
          {"threads", core::DefaultThreadCount()},
          {"render_backends", RenderBackends()},
          {"data", data},
          {"data_search_path", search_path}};
}

void PrintHuman(const core::Json& info) {
  std::cout << "posebench " << info["version"].get<std::string>() << "\n"
            << "  commit      " << info["commit"].get<std::string>() << "\n"
            << "  build       " << info["build_type"].get<std::string>() << ", "
            << info["compiler"].get<std::string>();
  if (!info["sanitizers"].get<std::string>().empty())
    std::cout << ", sanitizers " << info["sanitizers"].get<std::string>();
  std::cout << "\n  threads     " << info["threads"].get<int>() << "\n  backends    ";
  if (info["render_backends"].empty()) std::cout << "(none in this build)";
  for (const auto& backend : info["render_backends"])
    std::cout << backend.get<std::string>() << ' ';
  std::cout << "\n  data files\n";
  for (const auto& [id, entry] : info["data"].items()) {
    std::cout << "    " << (entry["found"].get<bool>() ? "found    " : "MISSING  ") << id << "  ";
    if (entry["found"].get<bool>())
      std::cout << entry["path"].get<std::string>();
    else
      std::cout << entry["relative_path"].get<std::string>() << " (Debian package "
                << entry["package"].get<std::string>() << ")";
    std::cout << '\n';
  }
}

void AddInfoCommand(CLI::App& app, CommandRegistry& registry, const GlobalOptions& /*globals*/) {
  auto* command = app.add_subcommand(
      "info", "Print the version, build, thread count, render backends and data files found");
  auto json = std::make_shared<bool>(false);
  command->add_flag("--json", *json, "Print one JSON object instead of text");
  registry.Add(command, [json] {
    const core::Json info = InfoJson();
    if (*json)
      std::cout << info.dump(2) << '\n';
    else
      PrintHuman(info);
    return 0;
  });
}

POSEBENCH_REGISTER_COMMAND(10, AddInfoCommand);

}  // namespace

}  // namespace posebench::cli
