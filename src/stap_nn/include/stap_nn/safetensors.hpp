#pragma once

/// @file
/// The safetensors format (https://github.com/huggingface/safetensors): an 8-byte little-endian header
/// length N, N bytes of JSON {name: {"dtype", "shape", "data_offsets": [begin, end]}, "__metadata__":
/// {string: string}}, then the raw little-endian tensor data (offsets relative to its start). The header is
/// padded with spaces so the data starts 8-byte aligned, and tensors are laid out back to back in the order
/// given, as the reference implementation does. Metadata values are strings, as the format requires (put
/// structured values there as JSON text).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "stap_nn/file_io.hpp"

namespace stap::nn {

enum class DType { kF32, kF64, kI32, kI64, kU8 };
/// "F32", "F64", "I32", "I64", "U8".
const char* dtype_name(DType dtype);
std::size_t dtype_size(DType dtype);

/// A tensor to write: a view of `numel(shape)` contiguous little-endian values at `data`.
struct TensorView {
  std::string name;
  DType dtype = DType::kF32;
  std::vector<std::int64_t> shape;
  const void* data = nullptr;
};

std::int64_t numel(const std::vector<std::int64_t>& shape);
/// "[256, 100]".
std::string shape_string(const std::vector<std::int64_t>& shape);

/// The encoded header (length prefix and padding included) for these tensors and metadata.
/// @throws stap::InvalidArgumentError for an empty or duplicate name, "__metadata__" as a name, or a
///         negative dimension.
std::string encode_safetensors_header(const std::vector<TensorView>& tensors,
                                      const std::map<std::string, std::string>& metadata);

/// Writes a safetensors file atomically (AtomicFileWriter). @throws as encode_safetensors_header, or
/// FileFormatError if the file cannot be written.
void write_safetensors(const std::string& path, const std::vector<TensorView>& tensors,
                       const std::map<std::string, std::string>& metadata = {});

/// A safetensors file read into memory.
class SafetensorsFile {
 public:
  struct Entry {
    DType dtype = DType::kF32;
    std::vector<std::int64_t> shape;
    std::size_t begin = 0;  ///< offset into the data section
    std::size_t bytes = 0;
  };

  /// Reads and validates: header length within the file, JSON header, known dtypes, non-negative shapes,
  /// offsets that match dtype × shape, lie inside the data section and do not overlap, string metadata.
  /// @throws FileFormatError naming the file and what is wrong.
  static SafetensorsFile read(const std::string& path);
  /// The same from bytes in memory; `name` is used in messages.
  static SafetensorsFile parse(std::string bytes, const std::string& name);

  const std::string& name() const { return name_; }
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  /// The metadata value. @throws FileFormatError naming the key if it is missing.
  const std::string& metadata(const std::string& key) const;
  /// Tensor names in file order.
  const std::vector<std::string>& tensor_names() const { return order_; }
  bool contains(const std::string& tensor) const { return entries_.count(tensor) != 0; }
  /// @throws FileFormatError naming the tensor if it is missing.
  const Entry& entry(const std::string& tensor) const;
  const unsigned char* data(const std::string& tensor) const;

  /// Copies a tensor into `out`, after checking its dtype and shape.
  /// @throws FileFormatError saying what differs (missing tensor, dtype, shape).
  void copy_to(const std::string& tensor, DType dtype, const std::vector<std::int64_t>& shape, void* out) const;
  /// A whole tensor's values (any shape). @throws FileFormatError on a dtype mismatch or a missing tensor.
  std::vector<float> floats(const std::string& tensor) const;

 private:
  std::string name_;
  std::string bytes_;
  std::size_t data_start_ = 0;
  std::map<std::string, std::string> metadata_;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
};

}  // namespace stap::nn
