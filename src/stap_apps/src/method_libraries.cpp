#include "method_libraries.hpp"

#include "stap_core/errors.hpp"

namespace stap::apps {

MethodLibraries::MethodLibraries(const std::string& models, const std::vector<std::string>& methods,
                                 const planning::PlannerPreset& preset, const std::string& scod_cache) {
  for (const std::string& m : methods) {
    const std::string u = planning::method_uncertainty(m, preset);
    uncertainty_of_[m] = u;
    if (by_uncertainty_.count(u)) continue;
    nn::SkillLibraryOptions options;
    options.uncertainty = nn::parse_library_uncertainty(u);
    options.scod_cache = scod_cache;
    by_uncertainty_[u] = nn::SkillLibrary::load(models, options);
  }
}

const nn::SkillLibrary& MethodLibraries::library(const std::string& method) const {
  const auto it = uncertainty_of_.find(method);
  if (it == uncertainty_of_.end()) throw InvalidArgumentError("no skill library was loaded for method '" + method + "'");
  return *by_uncertainty_.at(it->second);
}

}  // namespace stap::apps
