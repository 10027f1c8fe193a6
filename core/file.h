// Reading whole files and writing files atomically. An atomic write goes to a temporary file in the
// destination's folder, is flushed to disk, then renamed over the destination: a reader sees the
// old file or the new one, never a partial one, and a failed or interrupted write leaves the old
// file intact. Temporary files are named ".<name>.posebench-tmp.XXXXXX" (see IsTemporaryFileName).
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>

namespace posebench::core {

// The whole file as bytes; throws a bad-input Error naming the file when it cannot be read.
std::string ReadFileToString(const std::filesystem::path& path);

// How far an atomic write goes before it returns. kFlushToDisk (the default) fsyncs the file and
// its folder: the file survives a power loss. kRename only renames: the file survives the process
// being killed (SIGKILL included), which is what resumable dataset writing needs when it checks
// the hashes of what it finds on resume and flushes once at the end (scenes/dataset_writer.cpp).
enum class Durability { kFlushToDisk, kRename };

// Flushes the whole filesystem holding `path` to disk (syncfs); throws an internal Error if it
// fails.
void FlushFilesystem(const std::filesystem::path& path);

// A temporary file that becomes `final_path` on Commit(). If Commit() is never called (an
// exception, an early return) the destructor deletes the temporary file and `final_path` is
// untouched. For writers that need a file name (OpenEXR, libraries); otherwise use
// WriteFileAtomically.
class AtomicOutputFile {
 public:
  // Creates the temporary file next to final_path; the folder must exist.
  explicit AtomicOutputFile(std::filesystem::path final_path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  const std::filesystem::path& temp_path() const { return temp_path_; }
  const std::filesystem::path& final_path() const { return final_path_; }

  // Flushes the temporary file to disk (unless kRename) and renames it over final_path.
  void Commit(Durability durability = Durability::kFlushToDisk);

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temp_path_;
  bool committed_ = false;
};

// Writes `contents` to `path` atomically.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents,
                         Durability durability = Durability::kFlushToDisk);
// Calls writer(stream) on a temporary file, then renames it to `path`. If writer throws, `path` is
// untouched, the temporary file is removed and the exception propagates.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& writer,
                         Durability durability = Durability::kFlushToDisk);

// True for names of temporary files made by AtomicOutputFile (left behind only by a killed
// process).
bool IsTemporaryFileName(std::string_view file_name);

}  // namespace posebench::core
