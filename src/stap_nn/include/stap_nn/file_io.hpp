#pragma once

/// @file
/// Files written atomically (write a temporary beside the target, fsync, rename over it, fsync the
/// directory): a reader, or a run killed half-way, sees either the old file or the new one, never a torn one.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace stap::nn {

/// A file that is missing, unreadable, truncated or not in the expected format. The message names the file.
class FileFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class AtomicFileWriter {
 public:
  /// Creates `<path>.tmp.<pid>` (the directory must exist). @throws FileFormatError if it cannot.
  explicit AtomicFileWriter(std::string path);
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// @throws FileFormatError on a write error (disk full, …).
  void write(const void* data, std::size_t bytes);
  void write(const std::string& text) { write(text.data(), text.size()); }
  /// Flushes, fsyncs and renames the temporary over the target. @throws FileFormatError on failure.
  void commit();

  const std::string& path() const { return path_; }
  const std::string& temporary_path() const { return tmp_; }

 private:
  void flush_buffer();
  std::string path_;
  std::string tmp_;
  int fd_ = -1;
  bool committed_ = false;
  std::string buffer_;
};

/// write_file_atomically(path, text): one AtomicFileWriter round.
void write_file_atomically(const std::string& path, const std::string& contents);

/// The whole file. @throws FileFormatError naming the file if it cannot be read.
std::string read_file(const std::string& path);

/// 64-bit FNV-1a of a byte range (file checksums in manifests), as 16 lower-case hex digits.
std::string fnv1a64_hex(const void* data, std::size_t bytes);

}  // namespace stap::nn
