#include "core/json_params.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/internal/value_type_name.h"
#include "core/strings.h"

namespace posebench::core {
namespace {

template <typename T>
T Convert(const Json& value, const std::string& where) {
  const auto fail = [&] {
    return Error::BadInput(
        where, StrCat("expected ", internal::ValueTypeName<T>(), ", got ", value.dump()));
  };
  if constexpr (std::is_same_v<T, bool>) {
    if (!value.is_boolean()) throw fail();
    return value.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    if (value.is_number_unsigned()) {
      const auto v = value.get<uint64_t>();
      if (v > static_cast<uint64_t>(std::numeric_limits<T>::max())) throw fail();
      return static_cast<T>(v);
    }
    if (!value.is_number_integer()) throw fail();
    const auto v = value.get<int64_t>();
    if constexpr (std::is_unsigned_v<T>) {
      if (v < 0 || static_cast<uint64_t>(v) > std::numeric_limits<T>::max()) throw fail();
    } else {
      if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) throw fail();
    }
    return static_cast<T>(v);
  } else {
    static_assert(std::is_floating_point_v<T>);
    if (!value.is_number()) throw fail();
    const T v = value.get<T>();
    if (!std::isfinite(v)) throw fail();
    return v;
  }
}

template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};

}  // namespace

JsonParams::JsonParams(const Json& params, std::string_view source_name)
    : params_(params), source_name_(source_name) {
  if (!params_.is_null() && !params_.is_object())
    throw Error::BadInput(StrCat(source_name_, ": <top level>"),
                          StrCat("expected a mapping, got ", params_.type_name()));
}

std::string JsonParams::Where(std::string_view key) const {
  return StrCat(source_name_, ": ", key.empty() ? "<top level>" : key);
}

const Json* JsonParams::Lookup(std::string_view key) const {
  const Json* current = &params_;
  std::string path;
  for (const std::string& part : StrSplit(key, '.')) {
    if (current->is_null()) return nullptr;
    if (!current->is_object())
      throw Error::BadInput(Where(path), StrCat("expected a mapping, got ", current->type_name()));
    if (!path.empty()) parents_.insert(path);
    path = path.empty() ? part : StrCat(path, ".", part);
    const auto it = current->find(part);
    if (it == current->end()) return nullptr;
    current = &*it;
  }
  read_.insert(path);
  return current;
}

template <typename T>
T JsonParams::Get(std::string_view key, const T& default_value) const {
  const Json* value = Lookup(key);
  if (value == nullptr) return default_value;
  const std::string where = Where(key);
  if (value->is_null()) throw Error::BadInput(where, "has no value");
  if constexpr (IsVector<T>::value) {
    if (!value->is_array())
      throw Error::BadInput(where, StrCat("expected a list, got ", value->dump()));
    T values;
    values.reserve(value->size());
    for (size_t i = 0; i < value->size(); ++i)
      values.push_back(Convert<typename T::value_type>((*value)[i], StrCat(where, "[", i, "]")));
    return values;
  } else {
    return Convert<T>(*value, where);
  }
}

template <typename T>
T JsonParams::GetInRange(std::string_view key, const T& default_value, const T& min_value,
                         const T& max_value) const {
  const T value = Get<T>(key, default_value);
  if (!(value >= min_value && value <= max_value))
    throw Error::BadInput(Where(key),
                          StrCat("must be in [", min_value, ", ", max_value, "], got ", value));
  return value;
}

void JsonParams::RejectUnknownKeys() const {
  if (params_.is_object()) RejectUnknownKeys(params_, "");
}

void JsonParams::RejectUnknownKeys(const Json& object, const std::string& path) const {
  for (const auto& [key, value] : object.items()) {
    const std::string full = path.empty() ? key : StrCat(path, ".", key);
    if (read_.contains(full)) continue;
    if (parents_.contains(full) && value.is_object()) {
      RejectUnknownKeys(value, full);
      continue;
    }
    throw Error::BadInput(Where(full), "unknown key");
  }
}

template bool JsonParams::Get<bool>(std::string_view, const bool&) const;
template int JsonParams::Get<int>(std::string_view, const int&) const;
template uint64_t JsonParams::Get<uint64_t>(std::string_view, const uint64_t&) const;
template double JsonParams::Get<double>(std::string_view, const double&) const;
template std::vector<double> JsonParams::Get<std::vector<double>>(std::string_view,
                                                                  const std::vector<double>&) const;
template int JsonParams::GetInRange<int>(std::string_view, const int&, const int&,
                                         const int&) const;
template double JsonParams::GetInRange<double>(std::string_view, const double&, const double&,
                                               const double&) const;

}  // namespace posebench::core
