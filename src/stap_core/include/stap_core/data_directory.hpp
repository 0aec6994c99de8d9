#pragma once

/// @file
/// Where a package's data files (task files, planner presets) are found, one rule for all of them. First
/// match wins:
///   1. an explicit directory passed by the caller (it must exist: a typo is an error, never a fall-through);
///   2. an environment variable (likewise);
///   3. share/<package>/<subdirectory>/ beside the lib/ directory holding the package's library;
///   4. a fallback, usually the source tree's config/<subdirectory>/ compiled in.

#include <filesystem>
#include <string>
#include <vector>

namespace stap {

/// share/<package>/<subdirectory>/ beside the lib/ directory of the shared library that contains
/// `symbol_in_library` (the address of any function of that library); empty when it cannot be told.
std::filesystem::path installed_data_directory(const void* symbol_in_library, const std::string& package,
                                               const std::string& subdirectory);

struct DataDirectorySearch {
  std::string what;                  ///< for messages, e.g. "tasks"
  std::string environment_variable;  ///< e.g. "STAP_TASKS_DIR"
  std::filesystem::path installed;   ///< rule 3 (installed_data_directory)
  std::filesystem::path fallback;    ///< rule 4
};

/// The directory by the rule of the file comment.
/// @throws stap::NotFoundError if an explicit or environment directory does not exist, or none is found.
std::filesystem::path resolve_data_directory(const std::filesystem::path& explicit_dir, const DataDirectorySearch& search);

/// Stems of the *.yaml files directly in `directory`, sorted.
std::vector<std::string> yaml_file_stems(const std::filesystem::path& directory);

}  // namespace stap
