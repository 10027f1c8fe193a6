#include "scenes/dataset_writer.h"

#include <charconv>
#include <mutex>
#include <set>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"
#include "core/log.h"
#include "core/sha256.h"
#include "core/thread_pool.h"
#include "core/timing.h"
#include "core/version.h"
#include "scenes/manifest.h"

namespace posebench::scenes {
namespace fs = std::filesystem;

Shard ParseShard(std::string_view text, std::string_view where) {
  const size_t slash = text.find('/');
  Shard shard;
  auto parse = [&](std::string_view part, int& value) {
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    return ec == std::errc() && ptr == part.data() + part.size() && !part.empty();
  };
  if (slash == std::string_view::npos || !parse(text.substr(0, slash), shard.index) ||
      !parse(text.substr(slash + 1), shard.count) || shard.count < 1 || shard.index < 0 ||
      shard.index >= shard.count) {
    throw core::Error::BadInput(where,
                                core::StrCat("expected I/N with 0 <= I < N, got '", text, "'"));
  }
  return shard;
}

std::pair<int64_t, int64_t> ShardFrames(int64_t frames, const Shard& shard) {
  return {frames * shard.index / shard.count, frames * (shard.index + 1) / shard.count};
}

namespace {

// Refuses paths that would escape the dataset folder or collide with bookkeeping.
void CheckRelativePath(const std::string& relative, std::string_view generator) {
  const fs::path path(relative);
  bool ok = !relative.empty() && path.is_relative() && relative != kManifestFile &&
            relative != kConfigFile;
  for (const auto& part : path) {
    if (part == ".." || part == "." || part == kBookkeepingFolder) ok = false;
  }
  if (!ok)
    throw core::Error::Internal(core::StrCat(generator, ": invalid output path '", relative, "'"));
}

// Frame files are renamed into place without an fsync each (that dominated the wall time of
// generation): a killed process loses nothing that was renamed, resume re-hashes what it finds,
// and the filesystem is flushed once before the manifest says complete.
std::string WriteOutput(const fs::path& dir, const OutputFile& file,
                        core::Durability durability = core::Durability::kRename) {
  const fs::path path = dir / file.relative_path;
  fs::create_directories(path.parent_path());
  core::WriteFileAtomically(path, file.bytes, durability);
  return core::Sha256Hex(file.bytes);
}

// Writes a dataset-level file unless it is already there with these bytes (a resume): a resume
// that cannot write (a full disk) then leaves a complete dataset as it was.
void WriteOutputUnlessPresent(const fs::path& dir, const OutputFile& file,
                              core::Durability durability = core::Durability::kRename) {
  const fs::path path = dir / file.relative_path;
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == file.bytes.size() && !ec &&
      core::Sha256HexOfFile(path) == core::Sha256Hex(file.bytes)) {
    return;
  }
  WriteOutput(dir, file, durability);
}

core::Json ReadRecord(const fs::path& path) {
  return core::ReadJsonFile(path);
}

// The files of a completed frame, or nullopt when its record is absent, unreadable or its files are
// gone.
std::optional<std::map<std::string, std::string>> CompletedFrame(const fs::path& dir,
                                                                 int64_t frame) {
  const fs::path record_path = FrameRecordPath(dir, frame);
  if (!fs::is_regular_file(record_path)) return std::nullopt;
  try {
    const core::Json record = ReadRecord(record_path);
    if (record.at("frame").get<int64_t>() != frame) return std::nullopt;
    std::map<std::string, std::string> files;
    for (const auto& [path, sha] : record.at("files").items()) {
      // Written without an fsync: after a power loss a renamed file may hold other bytes.
      if (!fs::is_regular_file(dir / path) ||
          core::Sha256Hex(core::ReadFileToString(dir / path)) != sha.get<std::string>()) {
        return std::nullopt;
      }
      files[path] = sha.get<std::string>();
    }
    return files;
  } catch (const std::exception&) {
    return std::nullopt;  // A damaged record: the frame is redone.
  }
}

void RemoveTemporaryFiles(const fs::path& dir) {
  std::vector<fs::path> stale;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file() && core::IsTemporaryFileName(entry.path().filename().string()))
      stale.push_back(entry.path());
  }
  for (const auto& path : stale) fs::remove(path);
  if (!stale.empty())
    core::LogInfo("removed ", stale.size(), " temporary file(s) left by an interrupted run");
}

bool IsEmptyFolder(const fs::path& dir) {
  return fs::is_directory(dir) && fs::directory_iterator(dir) == fs::directory_iterator();
}

// True when `dir` holds nothing but temporary files (a run killed before its first manifest
// write leaves at most the manifest's temporary file).
bool HoldsOnlyTemporaryFiles(const fs::path& dir) {
  if (!fs::is_directory(dir)) return false;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_directory()) continue;
    if (!core::IsTemporaryFileName(entry.path().filename().string())) return false;
  }
  return true;
}

Manifest BaseManifest(const FrameGenerator& generator, int64_t frames,
                      const std::string& config_sha) {
  Manifest m;
  m.kind = generator.kind();
  m.frames = frames;
  m.seed = generator.seed();
  m.posebench_version = core::GetBuildInfo().version;
  m.commit = core::GetBuildInfo().commit;
  m.config_sha256 = config_sha;
  return m;
}

}  // namespace

GenerateSummary GenerateDataset(const FrameGenerator& generator, const fs::path& out_dir,
                                const GenerateOptions& options) {
  const core::SteadyClock::time_point start = core::SteadyClock::now();
  if (options.frames < 0) throw core::Error::BadInput("--frames", "must not be negative");
  const std::string config_yaml = generator.ResolvedConfigYaml();
  const std::string config_sha = core::Sha256Hex(config_yaml);
  const std::string where = out_dir.string();

  // Never damage existing output: only an empty folder, or the same dataset resumed, is written to.
  if (fs::exists(out_dir / kManifestFile)) {
    if (!options.resume) {
      throw core::Error::BadInput(
          where, "already holds a dataset; pass --resume to continue it, or choose another folder");
    }
    const Manifest existing = ReadManifest(out_dir);
    const bool same = existing.kind == generator.kind() && existing.seed == generator.seed() &&
                      existing.frames == options.frames && existing.config_sha256 == config_sha &&
                      existing.shard.value_or(Shard{}) == options.shard;
    if (!same) {
      throw core::Error::BadInput(
          where,
          "holds a dataset made with a different config, seed, frame count or shard; "
          "it cannot be resumed with this one");
    }
    RemoveTemporaryFiles(out_dir);
  } else if (fs::exists(out_dir) && !IsEmptyFolder(out_dir)) {
    if (!HoldsOnlyTemporaryFiles(out_dir)) {
      throw core::Error::BadInput(
          where, "exists, is not empty and holds no posebench dataset; choose another folder");
    }
    RemoveTemporaryFiles(out_dir);
  }

  // The (incomplete) manifest is the first file written, so that a run killed at any later
  // moment leaves a folder that --resume recognises.
  Manifest manifest = BaseManifest(generator, options.frames, config_sha);
  if (options.shard.count > 1) manifest.shard = options.shard;
  const std::vector<OutputFile> dataset_outputs = generator.DatasetFiles();
  std::map<std::string, std::string> dataset_files{{std::string(kConfigFile), config_sha}};
  for (const auto& file : dataset_outputs) {
    CheckRelativePath(file.relative_path, generator.kind());
    dataset_files[file.relative_path] = core::Sha256Hex(file.bytes);
  }
  manifest.files = dataset_files;
  fs::create_directories(out_dir);
  // A resumed dataset keeps its manifest (complete or not) until the final one replaces it, so
  // that a resume that fails (a full disk, a kill) never makes a complete dataset incomplete.
  if (!fs::exists(out_dir / kManifestFile))
    WriteManifest(out_dir, manifest);  // complete = false until every frame is recorded.
  fs::create_directories(out_dir / kBookkeepingFolder / "frames");
  WriteOutputUnlessPresent(out_dir, OutputFile{std::string(kConfigFile), config_yaml},
                           core::Durability::kFlushToDisk);
  for (const auto& file : dataset_outputs) WriteOutputUnlessPresent(out_dir, file);

  const auto [begin, end] = ShardFrames(options.frames, options.shard);
  std::vector<std::optional<std::map<std::string, std::string>>> done(
      static_cast<size_t>(end - begin));
  GenerateSummary summary;
  summary.frames_in_shard = end - begin;
  if (options.resume) {
    core::ParallelFor(begin, end, 16, [&](int64_t b, int64_t e) {
      for (int64_t frame = b; frame < e; ++frame)
        done[static_cast<size_t>(frame - begin)] = CompletedFrame(out_dir, frame);
    });
  }
  for (const auto& slot : done) summary.frames_skipped += slot.has_value() ? 1 : 0;
  if (summary.frames_skipped > 0)
    core::LogInfo(where, ": ", summary.frames_skipped, " frame(s) already complete");

  core::Progress progress(core::StrCat("generate ", generator.kind()),
                          summary.frames_in_shard - summary.frames_skipped, options.progress);
  core::ParallelFor(begin, end, 1, [&](int64_t b, int64_t e) {
    for (int64_t frame = b; frame < e; ++frame) {
      auto& slot = done[static_cast<size_t>(frame - begin)];
      if (slot) continue;
      std::map<std::string, std::string> files;
      for (const auto& file : generator.GenerateFrame(frame)) {
        CheckRelativePath(file.relative_path, generator.kind());
        if (dataset_files.count(file.relative_path) != 0 ||
            !files.emplace(file.relative_path, "").second) {
          throw core::Error::Internal(core::StrCat(generator.kind(), ": frame ", frame, " writes '",
                                                   file.relative_path, "' twice"));
        }
        files[file.relative_path] = WriteOutput(out_dir, file);
      }
      // The record is written last: its presence means every file of the frame is in place.
      const core::Json record = {{"frame", frame}, {"files", files}};
      core::WriteFileAtomically(FrameRecordPath(out_dir, frame), record.dump(2) + "\n",
                                core::Durability::kRename);
      slot = std::move(files);
      progress.Advance();
    }
  });
  progress.Finish();

  for (const auto& files : done) {
    for (const auto& [path, sha] : *files) {
      if (!manifest.files.emplace(path, sha).second) {
        throw core::Error::Internal(
            core::StrCat(generator.kind(), ": two frames write '", path, "'"));
      }
    }
  }
  manifest.frames_done = summary.frames_in_shard;
  manifest.complete = true;
  core::FlushFilesystem(out_dir);  // Every frame's files are on disk before "complete" is.
  WriteManifest(out_dir, manifest);

  summary.frames_generated = summary.frames_in_shard - summary.frames_skipped;
  summary.elapsed_s = core::SecondsSince(start);
  summary.frames_per_s = summary.elapsed_s > 0
                             ? static_cast<double>(summary.frames_generated) / summary.elapsed_s
                             : 0.0;
  return summary;
}

void MergeDatasets(const std::vector<fs::path>& shard_dirs, const fs::path& out_dir) {
  if (shard_dirs.empty()) throw core::Error::BadInput("merge", "no shard folders given");
  if (fs::exists(out_dir) && !IsEmptyFolder(out_dir)) {
    throw core::Error::BadInput(out_dir.string(),
                                "exists and is not empty; merge needs a new folder");
  }
  // Check every shard before writing anything.
  std::vector<Manifest> manifests;
  for (const auto& dir : shard_dirs) manifests.push_back(ReadManifest(dir));
  const Manifest& first = manifests.front();
  Manifest merged = first;
  merged.shard.reset();
  merged.files.clear();
  std::set<int64_t> frames_seen;
  for (size_t s = 0; s < shard_dirs.size(); ++s) {
    const Manifest& m = manifests[s];
    const std::string where = shard_dirs[s].string();
    if (!m.complete) throw core::Error::BadInput(where, "shard is not complete; resume it first");
    if (m.kind != first.kind || m.seed != first.seed || m.frames != first.frames ||
        m.config_sha256 != first.config_sha256) {
      throw core::Error::BadInput(
          where, "shard belongs to a different dataset (kind, seed, frames or config differ)");
    }
    const auto [begin, end] = ShardFrames(m.frames, m.shard.value_or(Shard{}));
    for (int64_t frame = begin; frame < end; ++frame) {
      if (!frames_seen.insert(frame).second)
        throw core::Error::BadInput(where, core::StrCat("frame ", frame, " is in two shards"));
    }
    for (const auto& [path, sha] : m.files) {
      const auto [it, inserted] = merged.files.emplace(path, sha);
      if (!inserted && it->second != sha) {
        throw core::Error::BadInput(where,
                                    core::StrCat("'", path, "' differs from the first shard's"));
      }
    }
  }
  if (static_cast<int64_t>(frames_seen.size()) != first.frames) {
    throw core::Error::BadInput("merge", core::StrCat("the shards hold ", frames_seen.size(),
                                                      " of ", first.frames, " frames"));
  }

  fs::create_directories(out_dir / kBookkeepingFolder / "frames");
  std::set<std::string> copied;
  for (size_t s = 0; s < shard_dirs.size(); ++s) {
    const fs::path& dir = shard_dirs[s];
    const auto [begin, end] =
        ShardFrames(manifests[s].frames, manifests[s].shard.value_or(Shard{}));
    for (int64_t frame = begin; frame < end; ++frame)
      fs::copy_file(FrameRecordPath(dir, frame), FrameRecordPath(out_dir, frame));
    for (const auto& [path, sha] : manifests[s].files) {
      if (!copied.insert(path).second) continue;
      fs::create_directories((out_dir / path).parent_path());
      core::AtomicOutputFile out(out_dir / path);
      fs::copy_file(dir / path, out.temp_path(), fs::copy_options::overwrite_existing);
      out.Commit();
    }
  }
  merged.frames_done = first.frames;
  merged.complete = true;
  WriteManifest(out_dir, merged);
}

}  // namespace posebench::scenes
