#include "stap_nn/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace stap::nn {

namespace {
std::string errno_text() { return std::strerror(errno); }

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

constexpr std::size_t kBufferBytes = 1 << 20;
}  // namespace

AtomicFileWriter::AtomicFileWriter(std::string path) : path_(std::move(path)) {
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw FileFormatError("cannot create " + tmp_ + ": " + errno_text());
  buffer_.reserve(kBufferBytes);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_.c_str());
}

namespace {
void write_all(int fd, const char* p, std::size_t left, const std::string& name) {
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileFormatError("cannot write " + name + ": " + errno_text());
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}
}  // namespace

void AtomicFileWriter::flush_buffer() {
  write_all(fd_, buffer_.data(), buffer_.size(), tmp_);
  buffer_.clear();
}

void AtomicFileWriter::write(const void* data, std::size_t bytes) {
  if (fd_ < 0) throw FileFormatError("write after commit: " + path_);
  const char* p = static_cast<const char*>(data);
  if (buffer_.size() + bytes > kBufferBytes) flush_buffer();
  if (bytes >= kBufferBytes) {
    write_all(fd_, p, bytes, tmp_);  // large blocks go straight through
    return;
  }
  buffer_.append(p, bytes);
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw FileFormatError("commit twice: " + path_);
  flush_buffer();
  if (::fsync(fd_) != 0) throw FileFormatError("cannot sync " + tmp_ + ": " + errno_text());
  if (::close(fd_) != 0) {
    fd_ = -1;
    throw FileFormatError("cannot close " + tmp_ + ": " + errno_text());
  }
  fd_ = -1;
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    throw FileFormatError("cannot rename " + tmp_ + " to " + path_ + ": " + errno_text());
  }
  committed_ = true;
  // Make the rename itself durable.
  const int dir = ::open(directory_of(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicFileWriter writer(path);
  writer.write(contents);
  writer.commit();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw FileFormatError("cannot open " + path + ": " + errno_text());
  const std::streamoff size = in.tellg();
  if (size < 0) throw FileFormatError("cannot read " + path);
  std::string out(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  in.read(out.data(), size);
  if (in.gcount() != size) throw FileFormatError("cannot read " + path + " (short read)");
  return out;
}

std::string fnv1a64_hex(const void* data, std::size_t bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace stap::nn
