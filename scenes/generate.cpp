#include "scenes/generate.h"

#include "core/strings.h"
#include "core/thread_pool.h"
#include "scenes/generators.h"

namespace posebench::scenes {

GenerateRunSummary GenerateFromConfig(const std::filesystem::path& config_path,
                                      const std::filesystem::path& out_dir,
                                      const GenerateRunOptions& options) {
  const LoadedGenerator loaded = LoadGenerator(config_path, options.frames);
  GenerateOptions writer;
  writer.frames = loaded.frames;
  writer.shard = options.shard;
  writer.resume = options.resume;
  writer.progress = options.progress;
  GenerateRunSummary summary;
  summary.kind = loaded.generator->kind();
  summary.frames = loaded.frames;
  summary.shard = options.shard;
  summary.writer = GenerateDataset(*loaded.generator, out_dir, writer);
  summary.threads = core::DefaultThreadCount();
  return summary;
}

std::string GenerateRunLine(const GenerateRunSummary& summary,
                            const std::filesystem::path& out_dir) {
  const GenerateSummary& w = summary.writer;
  std::string line = core::StrCat(summary.kind, ": ", w.frames_generated, " frame(s) generated");
  if (w.frames_skipped > 0) line += core::StrCat(", ", w.frames_skipped, " already done");
  line += core::StrCat(" (shard ", summary.shard.index, "/", summary.shard.count, ", ",
                       w.frames_in_shard, " frames) in ", w.elapsed_s, " s, ", w.frames_per_s,
                       " frames/s on ", summary.threads, " thread(s) -> ", out_dir.string());
  return line;
}

}  // namespace posebench::scenes
