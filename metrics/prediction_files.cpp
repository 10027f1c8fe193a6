#include "metrics/prediction_files.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include <Eigen/LU>

#include "core/error.h"
#include "core/file.h"
#include "core/json.h"

namespace posebench::metrics {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

std::string Where(const std::filesystem::path& path, int64_t line) {
  return core::StrCat(path.string(), ":", line);
}

Eigen::Vector3d ReadPoint(const core::Json& value, const std::string& where, const char* what) {
  if (!value.is_array() || value.size() != 3)
    throw core::Error::BadInput(where, core::StrCat(what, " must be [x, y, z]"));
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    if (!value[static_cast<size_t>(i)].is_number())
      throw core::Error::BadInput(where, core::StrCat(what, " must hold numbers"));
    p[i] = value[static_cast<size_t>(i)].get<double>();
  }
  if (!p.allFinite()) throw core::Error::BadInput(where, core::StrCat(what, " is not finite"));
  return p;
}

core::Json PointJson(const Eigen::Vector3d& p) {
  return core::Json::array({p.x(), p.y(), p.z()});
}

}  // namespace

std::map<int64_t, JointPredictionFrame> ReadJointPredictions(const std::filesystem::path& path,
                                                             int num_joints) {
  const std::string text = core::ReadFileToString(path);
  std::map<int64_t, JointPredictionFrame> frames;
  std::istringstream lines(text);
  std::string line;
  int64_t line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = Where(path, line_number);
    const core::Json json = core::ParseJson(line, where);
    if (!json.is_object()) throw core::Error::BadInput(where, "each line must be a JSON object");
    if (!json.contains("frame") && json.contains("format")) {
      // Types first: json.value() throws nlohmann's type_error for a "format" that is not a
      // string (fuzz finding 20).
      const core::Json& format = json["format"];
      const bool version_ok = json.contains("version") && json["version"].is_number_integer() &&
                              json["version"].get<int64_t>() == kJointFormatVersion;
      if (!format.is_string() || format.get<std::string>() != "posebench.joints" || !version_ok) {
        throw core::Error::BadInput(
            where, core::StrCat("unsupported format header; expected posebench.joints version ",
                                kJointFormatVersion));
      }
      continue;
    }
    for (const auto& [key, value] : json.items()) {
      if (key != "frame" && key != "joints" && key != "proposals") {
        throw core::Error::BadInput(where, core::StrCat("unknown key '", key, "'"));
      }
    }
    if (!json.contains("frame") || !json["frame"].is_number_integer() ||
        json["frame"].get<int64_t>() < 0) {
      throw core::Error::BadInput(where, "\"frame\" must be a non-negative integer");
    }
    const int64_t frame = json["frame"].get<int64_t>();
    if (frames.count(frame) != 0)
      throw core::Error::BadInput(where, core::StrCat("frame ", frame, " appears twice"));
    if (!json.contains("joints") || !json["joints"].is_array())
      throw core::Error::BadInput(where, "\"joints\" must be a list");
    const core::Json& joints = json["joints"];
    if (static_cast<int>(joints.size()) != num_joints) {
      throw core::Error::BadInput(
          where, core::StrCat("\"joints\" has ", joints.size(), " rows, expected ", num_joints));
    }
    JointPredictionFrame entry;
    entry.joints = JointSet::Constant(num_joints, 3, kNan);
    for (int j = 0; j < num_joints; ++j) {
      const core::Json& row = joints[static_cast<size_t>(j)];
      if (row.is_null()) continue;
      entry.joints.row(j) = ReadPoint(row, where, core::StrCat("joint ", j).c_str()).transpose();
    }
    if (json.contains("proposals")) {
      if (!json["proposals"].is_array())
        throw core::Error::BadInput(where, "\"proposals\" must be a list");
      for (const auto& proposal : json["proposals"]) {
        if (!proposal.is_object() || !proposal.contains("joint") ||
            !proposal["joint"].is_number_integer() || !proposal.contains("position") ||
            !proposal.contains("confidence") || !proposal["confidence"].is_number()) {
          throw core::Error::BadInput(
              where, "each proposal needs \"joint\", \"position\" and \"confidence\"");
        }
        const int joint = proposal["joint"].get<int>();
        if (joint < 0 || joint >= num_joints)
          throw core::Error::BadInput(where,
                                      core::StrCat("proposal joint ", joint, " is out of range"));
        const double confidence = proposal["confidence"].get<double>();
        if (!std::isfinite(confidence))
          throw core::Error::BadInput(where, "proposal confidence is not finite");
        entry.proposals.push_back({frame, joint,
                                   ReadPoint(proposal["position"], where, "proposal position"),
                                   confidence});
      }
    }
    frames.emplace(frame, std::move(entry));
  }
  return frames;
}

void WriteJointPredictions(const std::filesystem::path& path,
                           const std::map<int64_t, JointPredictionFrame>& frames) {
  std::string text;
  for (const auto& [frame, entry] : frames) {
    core::Json joints = core::Json::array();
    for (Eigen::Index j = 0; j < entry.joints.rows(); ++j) {
      const Eigen::Vector3d p = entry.joints.row(j).transpose();
      joints.push_back(p.allFinite() ? PointJson(p) : core::Json(nullptr));
    }
    core::Json line = {{"frame", frame}, {"joints", joints}};
    if (!entry.proposals.empty()) {
      core::Json proposals = core::Json::array();
      for (const auto& p : entry.proposals) {
        proposals.push_back({{"joint", p.joint},
                             {"position", PointJson(p.position_m)},
                             {"confidence", p.confidence}});
      }
      line["proposals"] = proposals;
    }
    text += line.dump();
    text += '\n';
  }
  core::WriteFileAtomically(path, text);
}

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields = core::StrSplit(line, ',');
  for (auto& field : fields) {
    const size_t begin = field.find_first_not_of(" \t\r");
    const size_t end = field.find_last_not_of(" \t\r");
    field = begin == std::string::npos ? "" : field.substr(begin, end - begin + 1);
  }
  return fields;
}

template <typename T>
T ParseNumber(const std::string& text, const std::string& where, const char* column) {
  T value{};
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || text.empty()) {
    throw core::Error::BadInput(where,
                                core::StrCat("column ", column, ": '", text, "' is not a number"));
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value))
      throw core::Error::BadInput(where, core::StrCat("column ", column, " is not finite"));
  }
  return value;
}

std::vector<double> ParseNumbers(const std::string& text, size_t count, const std::string& where,
                                 const char* column) {
  std::vector<double> values;
  std::istringstream in(text);
  std::string token;
  while (in >> token) values.push_back(ParseNumber<double>(token, where, column));
  if (values.size() != count) {
    throw core::Error::BadInput(where, core::StrCat("column ", column, " has ", values.size(),
                                                    " numbers, expected ", count));
  }
  return values;
}

}  // namespace

std::vector<BopResult> ReadBopResults(const std::filesystem::path& path) {
  const std::string text = core::ReadFileToString(path);
  std::istringstream lines(text);
  std::string line;
  int64_t line_number = 0;
  std::vector<BopResult> results;
  bool header_seen = false;
  while (std::getline(lines, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = Where(path, line_number);
    const std::vector<std::string> fields = SplitCsv(line);
    if (!header_seen) {
      if (fields !=
          std::vector<std::string>{"scene_id", "im_id", "obj_id", "score", "R", "t", "time"}) {
        throw core::Error::BadInput(where,
                                    "expected the header scene_id,im_id,obj_id,score,R,t,time");
      }
      header_seen = true;
      continue;
    }
    if (fields.size() != 7)
      throw core::Error::BadInput(where, core::StrCat(fields.size(), " columns, expected 7"));
    BopResult result;
    result.scene_id = ParseNumber<int64_t>(fields[0], where, "scene_id");
    result.im_id = ParseNumber<int64_t>(fields[1], where, "im_id");
    result.obj_id = ParseNumber<int>(fields[2], where, "obj_id");
    result.score = ParseNumber<double>(fields[3], where, "score");
    const std::vector<double> r = ParseNumbers(fields[4], 9, where, "R");
    const std::vector<double> t_mm = ParseNumbers(fields[5], 3, where, "t");
    for (int i = 0; i < 9; ++i) result.pose.R(i / 3, i % 3) = r[static_cast<size_t>(i)];
    if (!(result.pose.R.transpose() * result.pose.R).isApprox(Eigen::Matrix3d::Identity(), 1e-4) ||
        result.pose.R.determinant() < 0) {
      throw core::Error::BadInput(where, "column R is not a rotation matrix");
    }
    for (int i = 0; i < 3; ++i) result.pose.t_m[i] = t_mm[static_cast<size_t>(i)] / 1000.0;
    result.time_s = ParseNumber<double>(fields[6], where, "time");
    results.push_back(result);
  }
  if (!header_seen) throw core::Error::BadInput(path.string(), "empty results file");
  return results;
}

void WriteBopResults(const std::filesystem::path& path, const std::vector<BopResult>& results) {
  std::ostringstream out;
  out.precision(17);
  out << "scene_id,im_id,obj_id,score,R,t,time\n";
  for (const auto& result : results) {
    out << result.scene_id << ',' << result.im_id << ',' << result.obj_id << ',' << result.score
        << ',';
    for (int i = 0; i < 9; ++i) out << (i ? " " : "") << result.pose.R(i / 3, i % 3);
    out << ',';
    for (int i = 0; i < 3; ++i) out << (i ? " " : "") << result.pose.t_m[i] * 1000.0;
    out << ',' << result.time_s << '\n';
  }
  core::WriteFileAtomically(path, out.str());
}

}  // namespace posebench::metrics
