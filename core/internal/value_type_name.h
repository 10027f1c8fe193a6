// How configuration readers name the type a key expects in their errors ("expected an integer"),
// shared by the YAML reader (core/config.h) and the JSON one (core/json_params.h), so both say the
// same thing.
#pragma once

#include <type_traits>

namespace posebench::core::internal {

template <typename T>
constexpr const char* ValueTypeName() {
  if constexpr (std::is_same_v<T, bool>)
    return "a boolean (true or false)";
  else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>)
    return "a non-negative integer";
  else if constexpr (std::is_integral_v<T>)
    return "an integer";
  else if constexpr (std::is_floating_point_v<T>)
    return "a finite number";
  else
    return "a string";
}

}  // namespace posebench::core::internal
