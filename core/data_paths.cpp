#include "core/data_paths.h"

#include <cstdlib>

#include "core/error.h"

namespace posebench::core {
namespace {

std::string DefaultFolder(std::string_view package) {
  if (package == "assimp-testmodels") return "/usr/share/assimp/models";
  if (package == "glmark2-data") return "/usr/share/glmark2/models";
  return "";
}

}  // namespace

const std::vector<DataFile>& KnownDataFiles() {
  static const std::vector<DataFile> files = {
      {"makehuman", "assimp-testmodels", "Collada/human.zae",
       "MakeHuman base mesh (rigged body source)"},
      {"bvh_01_01", "assimp-testmodels", "BVH/01_01.bvh", "CMU mocap subject 01 trial 01"},
      {"bvh_01_03", "assimp-testmodels", "BVH/01_03.bvh", "CMU mocap subject 01 trial 03"},
      {"bvh_boxing_toes", "assimp-testmodels", "BVH/Boxing_Toes.bvh",
       "boxing mocap, 21-joint skeleton"},
      {"duck", "assimp-testmodels", "Collada/duck.dae", "object model: rubber duck"},
      {"teapots", "assimp-testmodels", "Collada/teapots.DAE", "object model: teapots"},
      {"spider", "assimp-testmodels", "OBJ/spider.obj", "object model: spider"},
      {"wuson", "assimp-testmodels", "OBJ/WusonOBJ.obj", "object model: Wuson"},
      {"bunny", "glmark2-data", "bunny.obj", "object model: Stanford bunny"},
      {"cat", "glmark2-data", "cat.3ds", "object model: cat"},
      {"horse", "glmark2-data", "horse.3ds", "object model: horse"},
  };
  return files;
}

const DataFile& GetDataFile(std::string_view id) {
  for (const auto& file : KnownDataFiles()) {
    if (file.id == id) return file;
  }
  throw Error::Internal(StrCat("unknown data file id '", id, "'"));
}

std::vector<std::filesystem::path> DataSearchPath(std::string_view package) {
  std::vector<std::filesystem::path> folders;
  if (const char* env = std::getenv("POSEBENCH_DATA_PATH")) {
    for (const auto& folder : StrSplit(env, ':')) {
      if (!folder.empty()) folders.emplace_back(folder);
    }
  }
  if (const std::string folder = DefaultFolder(package); !folder.empty())
    folders.emplace_back(folder);
  return folders;
}

std::optional<std::filesystem::path> FindDataFile(const DataFile& file) {
  for (const auto& folder : DataSearchPath(file.package)) {
    std::error_code ec;
    const std::filesystem::path candidate = folder / file.relative_path;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate;
  }
  return std::nullopt;
}

std::filesystem::path RequireDataFile(std::string_view id) {
  return RequireDataFile(GetDataFile(id));
}

std::filesystem::path RequireDataFile(const DataFile& file) {
  if (auto path = FindDataFile(file)) return *path;
  std::vector<std::string> folders;
  for (const auto& folder : DataSearchPath(file.package)) folders.push_back(folder.string());
  throw Error::BadInput(file.relative_path,
                        StrCat(file.description, " not found (searched ", StrJoin(folders, ", "),
                               "); install the Debian package ", file.package,
                               " (scripts/install-deps.sh) or set POSEBENCH_DATA_PATH"));
}

}  // namespace posebench::core
