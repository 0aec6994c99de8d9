#pragma once

namespace stap::nn {

/// The git revision the library was configured from ("<sha>", "<sha>-dirty" or "unknown"); model manifests
/// record it.
const char* build_git_revision();

}  // namespace stap::nn
