// The source revision this binary was built from, for the provenance of run outputs.
#pragma once

namespace cylpack {

// `git describe --always --dirty --abbrev=12` of the source tree at build time (a commit hash,
// "-dirty" where the tree had uncommitted changes), or "unknown" where it was not a git checkout.
// Defined in a file the build generates (cmake/source_revision.cmake).
const char* source_revision();

}  // namespace cylpack
