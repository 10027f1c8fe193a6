#include "fitting/internal/json_fields.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/strings.h"
#include "fitting/skeleton_feature.h"

namespace posebench::fitting::internal {

const core::Json& Member(const core::Json& json, std::string_view where, std::string_view key) {
  const auto it = json.find(key);
  if (it == json.end()) throw core::Error::BadInput(core::StrCat(where, ": ", key), "missing");
  return *it;
}

double Number(const core::Json& value, const std::string& where) {
  if (!value.is_number()) throw core::Error::BadInput(where, "must be a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw core::Error::BadInput(where, "must be finite");
  return x;
}

int Count(const core::Json& value, const std::string& where) {
  if (!value.is_number_integer() || value.get<int64_t>() < 0 ||
      value.get<int64_t>() > std::numeric_limits<int>::max())
    throw core::Error::BadInput(where, "must be a non-negative integer");
  return static_cast<int>(value.get<int64_t>());
}

void CheckArray(const core::Json& value, const std::string& where, size_t size) {
  if (!value.is_array() || value.size() != size)
    throw core::Error::BadInput(where, core::StrCat("must be an array of ", size, " values"));
}

void CheckFormat(const core::Json& json, std::string_view where, std::string_view format,
                 int version) {
  if (!json.is_object()) throw core::Error::BadInput(where, "must be a JSON object");
  const core::Json& f = Member(json, where, "format");
  if (!f.is_string() || f.get<std::string>() != format)
    throw core::Error::BadInput(core::StrCat(where, ": format"),
                                core::StrCat("must be \"", format, "\""));
  const core::Json& v = Member(json, where, "version");
  if (!v.is_number_integer() || v.get<int64_t>() != version)
    throw core::Error::BadInput(core::StrCat(where, ": version"),
                                core::StrCat("must be ", version));
}

Eigen::Vector3d Vector3(const core::Json& value, const std::string& where) {
  CheckArray(value, where, 3);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = Number(value[static_cast<size_t>(i)], core::StrCat(where, "[", i, "]"));
  return v;
}

core::Json Vector3Json(const Eigen::Vector3d& v) {
  return core::Json::array({v.x(), v.y(), v.z()});
}

core::Json BoneNamesJson() {
  core::Json names = core::Json::array();
  for (int b = 0; b < kNumBones; ++b)
    names.push_back(std::string(bodymodels::JointName(BoneChild(b))));
  return names;
}

void CheckBoneNames(const core::Json& json, std::string_view where) {
  const core::Json& bones = Member(json, where, "bones");
  const std::string bones_where = core::StrCat(where, ": bones");
  CheckArray(bones, bones_where, kNumBones);
  for (int b = 0; b < kNumBones; ++b) {
    const std::string_view name = bodymodels::JointName(BoneChild(b));
    const core::Json& value = bones[static_cast<size_t>(b)];
    if (!value.is_string() || value.get<std::string>() != name)
      throw core::Error::BadInput(core::StrCat(bones_where, "[", b, "]"),
                                  core::StrCat("must be \"", name, "\""));
  }
}

}  // namespace posebench::fitting::internal
