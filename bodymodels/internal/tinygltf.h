// tinygltf compiled into bodymodels inside namespace posebench::bodymodels::internal::gltf. The
// system's libtinygltf cannot be linked: libdraco (pulled in by assimp) exports its own, different
// tinygltf symbols, and the dynamic linker picks those. Standard and JSON headers are included
// first, so that their include guards keep them out of the namespace.
#pragma once

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE

namespace posebench::bodymodels::internal::gltf {
#include <tiny_gltf.h>
}  // namespace posebench::bodymodels::internal::gltf
