// Per-pixel prediction folders (docs/formats.md): body-part labels as PNG label images and dense
// body-surface correspondences as EXR images, one image per frame, the size of the dataset's
// images. Any method, ours or an external one, writes them to be scored by `posebench eval --task
// human_parts` or `--task human_correspondences`; `posebench export-gt` writes the ground truth the
// same way.
//
// A folder holds `format.json` ({"format": "posebench.parts" or "posebench.correspondences",
// "version": 1}) and one file per predicted frame, `NNNNNN.png` or `NNNNNN.exr` (the frame index,
// zero-padded to 6 digits). A frame without a file counts as not predicted.
//
// Parts, version 1: 8-bit grey PNG, a part 0..30 (bodymodels/parts.h, Shotton's 31 parts) per
// pixel, 255 = no part predicted.
// Correspondences, version 1: EXR with float32 (or half) channels canonical.X, canonical.Y,
// canonical.Z: the predicted point on the canonical (Vitruvian: the base body's rest pose, body
// frame, metres) surface, NaN = no prediction; optionally a uint32 channel vertex_index, the
// predicted base-mesh vertex (0xFFFFFFFF = none), which, where present, is used instead of the
// point (the point is then snapped to its nearest rest-pose vertex by the scorer).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "core/image.h"

namespace posebench::metrics {

inline constexpr int kPartsFormatVersion = 1;
inline constexpr int kCorrespondencesFormatVersion = 1;
inline constexpr std::string_view kPartsFormat = "posebench.parts";
inline constexpr std::string_view kCorrespondencesFormat = "posebench.correspondences";
inline constexpr uint8_t kNoPartPredicted = 255;
inline constexpr uint32_t kNoVertexPredicted = 0xFFFFFFFFu;

struct CorrespondenceImage {
  core::Image<float> canonical_m;      // 3 channels (x, y, z), NaN where not predicted.
  core::Image<uint32_t> vertex_index;  // Empty unless the file has the channel.
};

// Writes a prediction folder: files go into a staging folder next to `out`, which replaces `out`
// only on Commit(), so an interrupted or failed run never leaves a half-written or mixed folder
// and never loses the previous one. Write* are thread-safe for distinct frames.
class PredictionFolderWriter {
 public:
  PredictionFolderWriter(std::filesystem::path out, std::string_view format, int version);
  ~PredictionFolderWriter();
  PredictionFolderWriter(const PredictionFolderWriter&) = delete;
  PredictionFolderWriter& operator=(const PredictionFolderWriter&) = delete;

  void WriteParts(int64_t frame, core::ImageView<const uint8_t> parts) const;
  void WriteCorrespondences(int64_t frame, const CorrespondenceImage& image) const;
  void Commit();

 private:
  std::filesystem::path out_, staging_;
  bool committed_ = false;
};

// Checks format.json of a prediction folder (bad-input Error naming the file otherwise) and lists
// the frames it has files for, ascending; a file that is not NNNNNN.<extension> (or format.json)
// is an error naming it.
std::vector<int64_t> OpenPredictionFolder(const std::filesystem::path& dir, std::string_view format,
                                          int version);

// One frame's prediction; nullopt when the folder has no file for it. Errors (bad-input, naming
// the file): wrong size, not 8-bit grey, a label above 30 other than 255; missing or non-float
// canonical channels, a non-uint vertex_index.
std::optional<core::Image<uint8_t>> ReadPartsPrediction(const std::filesystem::path& dir,
                                                        int64_t frame, int width, int height);
std::optional<CorrespondenceImage> ReadCorrespondencePrediction(const std::filesystem::path& dir,
                                                                int64_t frame, int width,
                                                                int height);

}  // namespace posebench::metrics
