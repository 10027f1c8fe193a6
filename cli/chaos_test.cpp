// Fault tests of `posebench generate` through the real binary (docs/reliability.md):
//  - chaos: a quick dataset killed with SIGKILL at 20 seeded random moments (start-up, mid-frame,
//    finalisation), each time resumed with --resume, ends byte-identical to an uninterrupted run,
//    with no partial or temporary file; after every kill, what is on disk is consistent.
//  - full disk: a file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored, so writes fail with EFBIG as
//    on a full disk) gives a one-line error naming the file and exit 1, leaves no partial file
//    and no damaged complete dataset, and --resume without the limit completes the dataset.
#include <chrono>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include "cli/cli_testing.h"
#include "core/file.h"
#include "core/json.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "core/strings.h"
#include "core/temp_dir.h"
#include "scenes/manifest.h"

namespace posebench::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using testing::Quote;
using testing::RunPosebenchCommand;
using Clock = std::chrono::steady_clock;

const std::string kQuickConfig =
    std::string(POSEBENCH_SOURCE_DIR) + "/scenes/configs/skeleton_pairs_quick.yaml";

std::vector<std::string> TemporaryFiles(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (core::IsTemporaryFileName(it->path().filename().string()))
      found.push_back(it->path().string());
  }
  return found;
}

// Completion records of a dataset folder (frames done so far); temporary files do not count.
int64_t FramesRecorded(const fs::path& dir) {
  std::error_code ec;
  int64_t n = 0;
  for (fs::directory_iterator it(dir / ".posebench" / "frames", ec), end; !ec && it != end;
       it.increment(ec)) {
    if (!core::IsTemporaryFileName(it->path().filename().string())) ++n;
  }
  return n;
}

// What must hold after any kill: manifest.json, if present, is one posebench wrote, untouched;
// every completion record parses and the files it lists have the recorded SHA-256. Returns the
// problems found.
std::vector<std::string> InconsistenciesOnDisk(const fs::path& dir) {
  std::vector<std::string> problems;
  if (fs::exists(dir / "manifest.json")) {
    const std::string problem =
        scenes::ManifestIntegrityProblem(core::ReadFileToString(dir / "manifest.json"));
    if (!problem.empty()) problems.push_back("manifest.json " + problem);
  }
  std::error_code ec;
  for (fs::directory_iterator it(dir / ".posebench" / "frames", ec), end; !ec && it != end;
       it.increment(ec)) {
    if (core::IsTemporaryFileName(it->path().filename().string())) continue;
    try {
      const core::Json record = core::ReadJsonFile(it->path());
      for (const auto& [path, sha] : record.at("files").items()) {
        if (!fs::is_regular_file(dir / path) ||
            core::Sha256HexOfFile(dir / path) != sha.get<std::string>()) {
          problems.push_back(it->path().filename().string() + " lists a damaged " + path);
        }
      }
    } catch (const std::exception& e) {
      problems.push_back(it->path().filename().string() + ": " + e.what());
    }
  }
  return problems;
}

// Runs `posebench ARGUMENTS` with RLIMIT_FSIZE = limit_bytes (and SIGXFSZ ignored, inherited
// through exec, so an over-long write fails with EFBIG instead of killing the process). stderr
// comes back through a pipe, which the limit does not apply to.
testing::CliResult RunWithFileSizeLimit(const std::string& arguments, rlim_t limit_bytes) {
  int pipe_fds[2];
  testing::CliResult result;
  if (::pipe(pipe_fds) != 0) return result;
  const std::string command = "exec " + std::string(POSEBENCH_CLI_PATH) + " " + arguments + " 2>&" +
                              std::to_string(pipe_fds[1]) + " >/dev/null";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fds[0]);
    const rlimit limit{limit_bytes, limit_bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::signal(SIGXFSZ, SIG_IGN);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  char buffer[4096];
  ssize_t n = 0;
  while ((n = ::read(pipe_fds[0], buffer, sizeof(buffer))) > 0)
    result.error.append(buffer, static_cast<size_t>(n));
  ::close(pipe_fds[0]);
  result.exit_code = testing::WaitFor(pid);
  return result;
}

TEST(Chaos, TwentySigkillsAndResumesGiveTheUninterruptedDataset) {
  const core::ScopedTempDir temp;
  const int64_t frames = 96;
  const std::string base =
      core::StrCat("--quiet --threads 2 generate ", Quote(kQuickConfig), " --frames ", frames, " ");

  // The uninterrupted run, timed: its first completion record bounds the start-up phase.
  const fs::path reference = temp.path() / "reference";
  const auto start = Clock::now();
  const pid_t reference_pid = testing::SpawnPosebench(base + "--out " + Quote(reference));
  ASSERT_GT(reference_pid, 0);
  auto first_record = Clock::duration::zero();
  int reference_status = 0;
  for (;;) {
    if (first_record == Clock::duration::zero() && FramesRecorded(reference) > 0)
      first_record = Clock::now() - start;
    int status = 0;
    if (::waitpid(reference_pid, &status, WNOHANG) == reference_pid) {
      reference_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(reference_status, 0);
  const int64_t startup_ms = std::max<int64_t>(
      20, std::chrono::duration_cast<std::chrono::milliseconds>(first_record).count());

  // 20 kills: 5 in start-up (a random moment before the first frame would be recorded), 12
  // mid-frame (after 1-6 further frames; the other thread is then writing), in a seeded random
  // order, then 3 in finalisation (once every frame is recorded: syncfs and the final manifest,
  // or the re-hashing of a resumed complete dataset).
  enum class Phase { kStartup, kMidFrame, kFinalisation };
  std::vector<Phase> phases(5, Phase::kStartup);
  phases.insert(phases.end(), 12, Phase::kMidFrame);
  core::Rng rng(20261213);
  for (size_t i = phases.size() - 1; i > 0; --i)
    std::swap(phases[i], phases[rng.UniformInt(static_cast<uint32_t>(i + 1))]);
  phases.insert(phases.end(), 3, Phase::kFinalisation);

  const fs::path out = temp.path() / "killed";
  int killed = 0;
  for (size_t attempt = 0; attempt < phases.size(); ++attempt) {
    const pid_t pid =
        testing::SpawnPosebench(base + "--out " + Quote(out) + (attempt > 0 ? " --resume" : ""));
    ASSERT_GT(pid, 0);
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    auto exited = [&] {  // Without reaping it: WaitFor does below.
      siginfo_t info{};
      return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
             info.si_pid == pid;
    };
    if (phases[attempt] == Phase::kStartup) {
      std::this_thread::sleep_for(
          std::chrono::milliseconds(rng.UniformInt(static_cast<uint32_t>(startup_ms))));
    } else {
      const int64_t target = phases[attempt] == Phase::kMidFrame
                                 ? std::min(frames, FramesRecorded(out) + 1 + rng.UniformInt(6u))
                                 : frames;
      while (FramesRecorded(out) < target && Clock::now() < deadline && !exited())
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      if (phases[attempt] == Phase::kFinalisation)
        std::this_thread::sleep_for(std::chrono::microseconds(rng.UniformInt(3000u)));
    }
    ::kill(pid, SIGKILL);
    const int status = testing::WaitFor(pid);
    if (status == -SIGKILL) {
      ++killed;
    } else {
      ASSERT_EQ(status, 0) << "attempt " << attempt << " failed instead of being killed";
    }
    EXPECT_THAT(InconsistenciesOnDisk(out), IsEmpty()) << "after attempt " << attempt;
  }
  const auto resumed = RunPosebenchCommand(base + "--out " + Quote(out) + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.error;
  // Most kills land before the process ends (a finalisation kill may come too late).
  EXPECT_GE(killed, 15);
  EXPECT_EQ(core::ReadFileToString(out / "manifest.json"),
            core::ReadFileToString(reference / "manifest.json"));
  EXPECT_THAT(TemporaryFiles(out), IsEmpty());
  const auto verify = RunPosebenchCommand("verify " + Quote(out));
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
}

// The largest file of a dataset folder, bookkeeping excepted.
uintmax_t LargestDataFile(const fs::path& dir) {
  uintmax_t largest = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().string().find(".posebench") == std::string::npos)
      largest = std::max(largest, entry.file_size());
  }
  return largest;
}

TEST(FullDisk, AFileSizeLimitFailsWithOneLineNamingTheFileAndResumeCompletesTheDataset) {
  const core::ScopedTempDir temp;
  const std::string base = core::StrCat("--quiet generate ", Quote(kQuickConfig), " --frames 6 ");
  const fs::path reference = temp.path() / "reference";
  ASSERT_EQ(RunPosebenchCommand(base + "--out " + Quote(reference)).exit_code, 0);
  const uintmax_t manifest_bytes = fs::file_size(reference / "manifest.json");
  const uintmax_t largest = LargestDataFile(reference);
  // A limit that lets the start-up files through (config.yaml, the first manifest) but not the
  // largest frame file.
  const uintmax_t config_bytes = fs::file_size(reference / "config.yaml");
  ASSERT_LT(config_bytes, largest);
  const rlim_t limit = (std::max(config_bytes, uintmax_t{2048}) + largest) / 2;
  ASSERT_LT(limit, largest);

  const fs::path out = temp.path() / "full";
  const auto full = RunWithFileSizeLimit(base + "--out " + Quote(out), limit);
  EXPECT_EQ(full.exit_code, 1) << full.error;
  EXPECT_EQ(std::count(full.error.begin(), full.error.end(), '\n'), 1) << full.error;
  EXPECT_THAT(full.error, HasSubstr("write failed: File too large"));
  EXPECT_THAT(full.error, HasSubstr(out.string() + "/"));  // Names the file in the dataset.
  EXPECT_THAT(TemporaryFiles(out), IsEmpty());
  EXPECT_THAT(InconsistenciesOnDisk(out), IsEmpty());
  const auto incomplete = RunPosebenchCommand("verify " + Quote(out));
  EXPECT_EQ(incomplete.exit_code, 1);
  EXPECT_THAT(incomplete.output, HasSubstr("incomplete"));

  // Space freed: --resume completes it, identical to the uninterrupted run.
  const auto resumed = RunPosebenchCommand(base + "--out " + Quote(out) + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.error;
  EXPECT_EQ(core::ReadFileToString(out / "manifest.json"),
            core::ReadFileToString(reference / "manifest.json"));
  EXPECT_EQ(RunPosebenchCommand("verify " + Quote(out)).exit_code, 0);

  // A complete dataset resumed on a full disk: the only write (the final manifest, larger than
  // the limit) fails, naming it, and the dataset stays complete and intact.
  const std::string before = core::ReadFileToString(reference / "manifest.json");
  const auto again = RunWithFileSizeLimit(base + "--out " + Quote(reference) + " --resume",
                                          static_cast<rlim_t>(manifest_bytes / 2));
  EXPECT_EQ(again.exit_code, 1) << again.error;
  EXPECT_THAT(again.error, HasSubstr((reference / "manifest.json").string()));
  EXPECT_EQ(std::count(again.error.begin(), again.error.end(), '\n'), 1) << again.error;
  EXPECT_EQ(core::ReadFileToString(reference / "manifest.json"), before);
  EXPECT_THAT(TemporaryFiles(reference), IsEmpty());
  const auto verify = RunPosebenchCommand("verify " + Quote(reference));
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
}

}  // namespace
}  // namespace posebench::cli
