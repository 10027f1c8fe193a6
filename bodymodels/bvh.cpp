#include "bodymodels/bvh.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/file.h"
#include "core/log.h"

namespace posebench::bodymodels {
namespace {

struct Token {
  std::string_view text;
  int line;
};

std::vector<Token> Tokenize(std::string_view text) {
  std::vector<Token> tokens;
  int line = 1;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else {
      const size_t start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r' &&
             text[i] != '\n')
        ++i;
      tokens.push_back({text.substr(start, i - start), line});
    }
  }
  return tokens;
}

class Parser {
 public:
  Parser(std::string_view text, std::string_view source)
      : tokens_(Tokenize(text)), source_(source) {}

  [[noreturn]] void Fail(const std::string& what) const {
    const int line =
        pos_ < tokens_.size() ? tokens_[pos_].line : (tokens_.empty() ? 1 : tokens_.back().line);
    throw core::Error::BadInput(core::StrCat(source_, ":", line), what);
  }
  // Like Fail, naming the line of the token just consumed.
  [[noreturn]] void FailAtPrevious(const std::string& what) {
    if (pos_ > 0) --pos_;
    Fail(what);
  }
  bool AtEnd() const { return pos_ >= tokens_.size(); }
  size_t Remaining() const { return tokens_.size() - pos_; }
  std::string_view Peek() const { return AtEnd() ? std::string_view() : tokens_[pos_].text; }
  std::string_view Next() {
    if (AtEnd()) Fail("unexpected end of file");
    return tokens_[pos_++].text;
  }
  void Expect(std::string_view word) {
    if (AtEnd() || tokens_[pos_].text != word)
      Fail(core::StrCat("expected '", word, "', found '", Peek(), "'"));
    ++pos_;
  }
  double Number() {
    const std::string word(Next());
    char* end = nullptr;
    const double value = std::strtod(word.c_str(), &end);
    if (word.empty() || end != word.c_str() + word.size() || !std::isfinite(value)) {
      --pos_;
      Fail(core::StrCat("expected a number, found '", word, "'"));
    }
    return value;
  }
  long Integer() {
    const double value = Number();
    if (value != std::floor(value) || value < 0 || value > 1e8) {
      --pos_;
      Fail("expected a non-negative integer");
    }
    return static_cast<long>(value);
  }

 private:
  std::vector<Token> tokens_;
  std::string source_;
  size_t pos_ = 0;
};

int ChannelCode(std::string_view name) {
  static constexpr std::string_view kNames[6] = {"Xposition", "Yposition", "Zposition",
                                                 "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i)
    if (name == kNames[i]) return i;
  return -1;
}

void ParseJoint(Parser& p, BvhMotion& motion, int parent, std::string name, int depth,
                bool end_site) {
  if (depth > 256) p.Fail("hierarchy nested too deeply");
  const int index = static_cast<int>(motion.joints.size());
  motion.joints.push_back(
      {std::move(name), parent, Eigen::Vector3d::Zero(), {}, motion.num_channels});
  p.Expect("{");
  p.Expect("OFFSET");
  Eigen::Vector3d offset;
  for (int k = 0; k < 3; ++k) offset[k] = p.Number();
  motion.joints[static_cast<size_t>(index)].offset = offset;
  if (!end_site) {
    p.Expect("CHANNELS");
    const long n = p.Integer();
    if (n > 6) p.Fail("more than 6 channels");
    for (long k = 0; k < n; ++k) {
      const std::string_view channel = p.Next();
      const int code = ChannelCode(channel);
      if (code < 0) p.FailAtPrevious(core::StrCat("unknown channel '", channel, "'"));
      motion.joints[static_cast<size_t>(index)].channels.push_back(code);
    }
    motion.num_channels += static_cast<int>(n);
  }
  while (!end_site && p.Peek() != "}") {
    const std::string_view word = p.Next();
    if (word == "JOINT") {
      ParseJoint(p, motion, index, std::string(p.Next()), depth + 1, false);
    } else if (word == "End") {
      p.Expect("Site");
      ParseJoint(p, motion, index, motion.joints[static_cast<size_t>(index)].name + "_End",
                 depth + 1, true);
    } else {
      p.Fail(core::StrCat("expected JOINT, End Site or '}', found '", word, "'"));
    }
  }
  p.Expect("}");
}

}  // namespace

int BvhMotion::FindJoint(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<Eigen::Vector3d> BvhMotion::GlobalPositions(int frame) const {
  std::vector<Eigen::Vector3d> positions(joints.size());
  std::vector<Eigen::Matrix3d> rotations(joints.size());
  const double* values = frame >= 0 ? frames[static_cast<size_t>(frame)].data() : nullptr;
  for (size_t j = 0; j < joints.size(); ++j) {
    const BvhJoint& joint = joints[j];
    Eigen::Vector3d translation = joint.offset;
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    for (size_t c = 0; c < joint.channels.size(); ++c) {
      const double value = values ? values[static_cast<size_t>(joint.first_channel) + c] : 0.0;
      const int code = joint.channels[c];
      if (code < 3) {
        translation[code] += value;
      } else {
        rotation =
            rotation * Eigen::AngleAxisd(value * M_PI / 180.0, Eigen::Vector3d::Unit(code - 3))
                           .toRotationMatrix();
      }
    }
    if (joint.parent < 0) {
      positions[j] = translation;
      rotations[j] = rotation;
    } else {
      const auto p = static_cast<size_t>(joint.parent);
      positions[j] = positions[p] + rotations[p] * translation;
      rotations[j] = rotations[p] * rotation;
    }
  }
  return positions;
}

BvhMotion ParseBvh(std::string_view text, std::string_view source) {
  Parser p(text, source);
  BvhMotion motion;
  motion.source = std::string(source);
  p.Expect("HIERARCHY");
  p.Expect("ROOT");
  ParseJoint(p, motion, -1, std::string(p.Next()), 0, false);
  p.Expect("MOTION");
  p.Expect("Frames:");
  const long num_frames = p.Integer();
  p.Expect("Frame");
  p.Expect("Time:");
  motion.frame_time_s = p.Number();
  if (!(motion.frame_time_s > 0.0)) p.Fail("Frame Time must be positive");
  motion.frames.resize(static_cast<size_t>(num_frames));
  for (auto& frame : motion.frames) {
    frame.resize(static_cast<size_t>(motion.num_channels));
    for (double& value : frame) value = p.Number();
  }
  // Boxing_Toes.bvh of assimp-testmodels holds one frame line more than its "Frames:" count; like
  // assimp, keep the declared frames, and refuse only a trailing partial frame.
  const size_t extra = p.Remaining();
  if (extra % static_cast<size_t>(std::max(motion.num_channels, 1)) != 0)
    p.Fail("values after the last frame do not form whole frames");
  if (extra > 0)
    core::LogDebug(source, ": ignoring ", extra / static_cast<size_t>(motion.num_channels),
                   " frame(s) beyond the declared count");
  if (motion.frames.empty()) p.Fail("no frames");
  return motion;
}

BvhMotion ReadBvhFile(const std::filesystem::path& path) {
  return ParseBvh(core::ReadFileToString(path), path.string());
}

}  // namespace posebench::bodymodels
