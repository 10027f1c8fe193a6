#include "core/file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

namespace posebench::core {
namespace {

constexpr std::string_view kTempMarker = ".posebench-tmp.";

std::string ErrnoMessage() {
  return std::strerror(errno);
}

void FsyncPath(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) {
    if (directory) return;  // Some filesystems refuse opening folders; the rename still happened.
    throw Error::Internal(StrCat(path.string(), ": cannot reopen to flush: ", ErrnoMessage()));
  }
  const int rc = ::fsync(fd);
  const int saved_errno = errno;
  ::close(fd);
  if (rc != 0 && !directory) {
    errno = saved_errno;
    throw Error::Internal(StrCat(path.string(), ": cannot flush to disk: ", ErrnoMessage()));
  }
}

}  // namespace

std::string ReadFileToString(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error::BadInput(path.string(), StrCat("cannot open for reading: ", ErrnoMessage()));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) throw Error::BadInput(path.string(), "read failed");
  return std::move(contents).str();
}

AtomicOutputFile::AtomicOutputFile(std::filesystem::path final_path)
    : final_path_(std::move(final_path)) {
  const std::filesystem::path folder =
      final_path_.has_parent_path() ? final_path_.parent_path() : std::filesystem::path(".");
  std::string pattern =
      (folder / StrCat(".", final_path_.filename().string(), kTempMarker, "XXXXXX")).string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = ::mkstemp(buffer.data());
  if (fd < 0) {
    throw Error::BadInput(final_path_.string(), StrCat("cannot create a file in ", folder.string(),
                                                       ": ", ErrnoMessage()));
  }
  ::close(fd);
  temp_path_ = buffer.data();
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_path_, ignored);
  }
}

void FlushFilesystem(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0)
    throw Error::Internal(StrCat(path.string(), ": cannot open to flush: ", ErrnoMessage()));
  const int rc = ::syncfs(fd);
  const int saved_errno = errno;
  ::close(fd);
  if (rc != 0) {
    errno = saved_errno;
    throw Error::Internal(StrCat(path.string(), ": cannot flush to disk: ", ErrnoMessage()));
  }
}

void AtomicOutputFile::Commit(Durability durability) {
  if (committed_) throw Error::Internal(StrCat(final_path_.string(), ": committed twice"));
  const bool flush = durability == Durability::kFlushToDisk;
  if (flush) FsyncPath(temp_path_, /*directory=*/false);
  // mkstemp creates files readable by the owner only; give the result the usual permissions.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(temp_path_.c_str(), 0666 & ~mask);
  if (::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
    throw Error::Internal(StrCat(final_path_.string(),
                                 ": cannot rename temporary file into place: ", ErrnoMessage()));
  }
  committed_ = true;
  if (flush) {
    FsyncPath(final_path_.has_parent_path() ? final_path_.parent_path() : ".", /*directory=*/true);
  }
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents,
                         Durability durability) {
  AtomicOutputFile file(path);
  // POSIX calls rather than a stream, so that a full disk (ENOSPC) or a file-size limit (EFBIG)
  // is reported with its reason; every return code is checked, close() included (NFS and some
  // filesystems report a failed write only there).
  const int fd = ::open(file.temp_path().c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0)
    throw Error::Internal(StrCat(path.string(), ": cannot open for writing: ", ErrnoMessage()));
  const char* data = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = n < 0 ? ErrnoMessage() : std::string("wrote nothing");
      ::close(fd);
      throw Error::Internal(StrCat(path.string(), ": write failed: ", reason));
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  if (::close(fd) != 0)
    throw Error::Internal(StrCat(path.string(), ": write failed: ", ErrnoMessage()));
  file.Commit(durability);
}

void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& writer, Durability durability) {
  AtomicOutputFile file(path);
  {
    std::ofstream out(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!out)
      throw Error::Internal(StrCat(path.string(), ": cannot open for writing: ", ErrnoMessage()));
    errno = 0;  // The stream keeps no error code: errno of its failed write(2) is the reason.
    writer(out);
    out.flush();
    if (out) out.close();
    if (!out) {
      throw Error::Internal(StrCat(path.string(), ": write failed: ",
                                   errno != 0 ? ErrnoMessage() : std::string("stream error")));
    }
  }
  file.Commit(durability);
}

bool IsTemporaryFileName(std::string_view file_name) {
  return file_name.starts_with('.') && file_name.find(kTempMarker) != std::string_view::npos;
}

}  // namespace posebench::core
