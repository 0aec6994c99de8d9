#pragma once

/// For decoders that only read files: writes an input to a private scratch directory of this process
/// (one per process, removed at exit) and returns the path. The directory is under $TMPDIR or /tmp.

#include <filesystem>
#include <string>
#include <string_view>

namespace stap::fuzz {

/// The scratch directory (created on first use).
const std::filesystem::path& scratch_dir();

/// Writes `contents` to scratch_dir()/name, replacing it; returns the path.
std::filesystem::path write_scratch(const std::string& name, std::string_view contents);

}  // namespace stap::fuzz
