#include "stap_core/data_directory.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>

#include "stap_core/errors.hpp"

namespace stap {

namespace fs = std::filesystem;

fs::path installed_data_directory(const void* symbol_in_library, const std::string& package,
                                  const std::string& subdirectory) {
  Dl_info info{};
  if (dladdr(symbol_in_library, &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const fs::path library = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  if (ec) return {};
  return library.parent_path().parent_path() / "share" / package / subdirectory;
}

fs::path resolve_data_directory(const fs::path& explicit_dir, const DataDirectorySearch& search) {
  std::error_code ec;
  if (!explicit_dir.empty()) {
    if (!fs::is_directory(explicit_dir, ec)) {
      throw NotFoundError(search.what + " directory '" + explicit_dir.string() + "' does not exist");
    }
    return explicit_dir;
  }
  if (const char* env = std::getenv(search.environment_variable.c_str()); env != nullptr && *env != '\0') {
    if (!fs::is_directory(env, ec)) {
      throw NotFoundError(search.environment_variable + "='" + std::string(env) + "' is not a directory");
    }
    return env;
  }
  if (!search.installed.empty() && fs::is_directory(search.installed, ec)) return search.installed;
  if (!search.fallback.empty() && fs::is_directory(search.fallback, ec)) return search.fallback;
  throw NotFoundError("no " + search.what + " directory: pass one, set " + search.environment_variable +
                      ", or install one (tried '" + search.installed.string() + "' and '" +
                      search.fallback.string() + "')");
}

std::vector<std::string> yaml_file_stems(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace stap
