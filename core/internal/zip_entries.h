// A minimal zip reader for the Collada check of .zae archives (core/internal/collada_guard.h):
// it sees the entries assimp's minizip would inflate, without minizip's allocation at the size an
// entry's directory record states.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace posebench::core::internal {

// The uncompressed entries of a zip archive, for the Collada check of a .zae (assimp reads the
// .dae named by its manifest, or the first .dae, through minizip). Returns false when `bytes` is
// no zip archive we can read (no end-of-central-directory record, zip64, or an inconsistent
// directory). assimp's minizip reader allocates each entry at the size the directory states
// before inflating it, so an entry that states more than 256 MiB is refused here. The entries
// are inflated with zlib, at most to their stated size.
bool ForEachZipEntry(std::string_view bytes, const std::string& where,
                     const std::function<void(const std::string&, const std::string&)>& visit);

}  // namespace posebench::core::internal
