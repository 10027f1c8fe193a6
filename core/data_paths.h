// Where posebench finds its input data: files of the Debian packages assimp-testmodels and
// glmark2-data (installed by scripts/install-deps.sh). Nothing is ever downloaded.
//
// Search order for a file: each folder of $POSEBENCH_DATA_PATH (colon-separated), then the
// package's install folder (/usr/share/assimp/models, /usr/share/glmark2/models).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace posebench::core {

struct DataFile {
  std::string id;             // Stable name used in code and in `posebench info`, e.g. "makehuman".
  std::string package;        // Debian package that ships it.
  std::string relative_path;  // Path below the package's data folder.
  std::string description;
};

// Every data file posebench knows of.
const std::vector<DataFile>& KnownDataFiles();
// The entry with this id; throws an internal Error for an unknown id.
const DataFile& GetDataFile(std::string_view id);

// Folders searched for `package`'s files, in order.
std::vector<std::filesystem::path> DataSearchPath(std::string_view package);

// The first existing file for this entry on its search path.
std::optional<std::filesystem::path> FindDataFile(const DataFile& file);
// Like FindDataFile, but throws a bad-input Error naming the file, the folders searched and the
// Debian package to install when it is absent.
std::filesystem::path RequireDataFile(const DataFile& file);
std::filesystem::path RequireDataFile(std::string_view id);

}  // namespace posebench::core
