#include "stap_core/environment.hpp"

namespace stap {

// The key function: the vtable lives in libstap_core.
SkillEnvironment::~SkillEnvironment() = default;

}  // namespace stap
