// Checked reading of the fitting module's model JSON (the skeleton priors): members, numbers and
// fixed-length arrays, each failure a bad-input Error naming "<where>: <key>".
#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

#include "core/json.h"

namespace posebench::fitting::internal {

// json[key]; "<where>: <key>: missing" when absent.
const core::Json& Member(const core::Json& json, std::string_view where, std::string_view key);
// A finite number.
double Number(const core::Json& value, const std::string& where);
// A non-negative integer that fits an int.
int Count(const core::Json& value, const std::string& where);
// An array of exactly `size` elements.
void CheckArray(const core::Json& value, const std::string& where, size_t size);
// The object's "format" and "version" members equal `format` and `version`.
void CheckFormat(const core::Json& json, std::string_view where, std::string_view format,
                 int version);
// [x, y, z] of finite numbers.
Eigen::Vector3d Vector3(const core::Json& value, const std::string& where);
core::Json Vector3Json(const Eigen::Vector3d& v);
// "bones": the 19 bones' child joint names, in bone order.
core::Json BoneNamesJson();
void CheckBoneNames(const core::Json& json, std::string_view where);

}  // namespace posebench::fitting::internal
