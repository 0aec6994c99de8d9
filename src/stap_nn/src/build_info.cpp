#include "stap_nn/build_info.hpp"

#ifndef STAP_NN_GIT_REVISION
#define STAP_NN_GIT_REVISION "unknown"
#endif

namespace stap::nn {

const char* build_git_revision() { return STAP_NN_GIT_REVISION; }

}  // namespace stap::nn
