// The Collada input check of LoadMesh (core/internal/assimp_guards.h): Debian's assimp 5.2.5 trusts
// Collada index lists and counts (unbounded loops and allocations, found by fuzzing,
// docs/fuzzing.md), so the Collada documents it would read are scanned first.
#pragma once

#include <string>

#include "core/internal/assimp_guards.h"

namespace posebench::core::internal {

// Runs the Collada check on the documents assimp may read from `file`: the file itself when it is
// a .dae or looks like Collada, each Collada document inside it when it is a zip archive (a .zae,
// or any zip: assimp's Collada reader takes zips with a .dae inside). Throws a bad-input Error
// naming `where`, the line (and the archive entry) on the first problem.
void CheckCollada(GuardedFile& file, const std::string& where);

}  // namespace posebench::core::internal
