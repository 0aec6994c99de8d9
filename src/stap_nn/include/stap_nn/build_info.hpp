#pragma once

namespace stap::nn {

/// The git revision the library was built from ("<sha>", "<sha>-dirty" or "unknown"), taken at build time on
/// every build; model manifests record it.
const char* build_git_revision();

}  // namespace stap::nn
