#include "stap_nn/safetensors.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <set>

#include "stap_core/errors.hpp"
#include "stap_nn/json_values.hpp"

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "stap_nn writes tensors in host byte order and needs a little-endian machine"
#endif

namespace stap::nn {

const char* dtype_name(DType dtype) {
  switch (dtype) {
    case DType::kF32: return "F32";
    case DType::kF64: return "F64";
    case DType::kI32: return "I32";
    case DType::kI64: return "I64";
    case DType::kU8: return "U8";
  }
  return "?";
}

std::size_t dtype_size(DType dtype) {
  switch (dtype) {
    case DType::kF32: return 4;
    case DType::kF64: return 8;
    case DType::kI32: return 4;
    case DType::kI64: return 8;
    case DType::kU8: return 1;
  }
  return 0;
}

namespace {
bool parse_dtype(const std::string& name, DType& out) {
  for (DType d : {DType::kF32, DType::kF64, DType::kI32, DType::kI64, DType::kU8}) {
    if (name == dtype_name(d)) {
      out = d;
      return true;
    }
  }
  return false;
}
}  // namespace

std::int64_t numel(const std::vector<std::int64_t>& shape) {
  std::int64_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

std::string shape_string(const std::vector<std::int64_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

std::string encode_safetensors_header(const std::vector<TensorView>& tensors,
                                      const std::map<std::string, std::string>& metadata) {
  Json header = Json::object();
  if (!metadata.empty()) {
    Json meta = Json::object();
    for (const auto& [k, v] : metadata) meta[k] = v;
    header["__metadata__"] = meta;
  }
  std::set<std::string> names;
  std::uint64_t offset = 0;
  for (const TensorView& t : tensors) {
    if (t.name.empty() || t.name == "__metadata__") {
      throw InvalidArgumentError("safetensors: invalid tensor name '" + t.name + "'");
    }
    if (!names.insert(t.name).second) throw InvalidArgumentError("safetensors: duplicate tensor '" + t.name + "'");
    for (auto d : t.shape) {
      if (d < 0) throw InvalidArgumentError("safetensors: tensor '" + t.name + "' has a negative dimension");
    }
    const std::uint64_t bytes = static_cast<std::uint64_t>(numel(t.shape)) * dtype_size(t.dtype);
    Json entry = Json::object();
    entry["dtype"] = dtype_name(t.dtype);
    entry["shape"] = t.shape;
    entry["data_offsets"] = {offset, offset + bytes};
    header[t.name] = entry;
    offset += bytes;
  }
  std::string text = header.dump();
  while ((8 + text.size()) % 8 != 0) text.push_back(' ');
  std::string out(8, '\0');
  const std::uint64_t n = text.size();
  std::memcpy(out.data(), &n, 8);
  return out + text;
}

void write_safetensors(const std::string& path, const std::vector<TensorView>& tensors,
                       const std::map<std::string, std::string>& metadata) {
  const std::string header = encode_safetensors_header(tensors, metadata);
  AtomicFileWriter writer(path);
  writer.write(header);
  for (const TensorView& t : tensors) {
    const std::size_t bytes = static_cast<std::size_t>(numel(t.shape)) * dtype_size(t.dtype);
    if (bytes > 0) writer.write(t.data, bytes);
  }
  writer.commit();
}

SafetensorsFile SafetensorsFile::read(const std::string& path) { return parse(read_file(path), path); }

SafetensorsFile SafetensorsFile::parse(std::string bytes, const std::string& name) {
  SafetensorsFile f;
  f.name_ = name;
  f.bytes_ = std::move(bytes);
  auto fail = [&](const std::string& what) -> FileFormatError {
    return FileFormatError(name + ": not a valid safetensors file: " + what);
  };
  if (f.bytes_.size() < 8) throw fail("shorter than the 8-byte header length");
  std::uint64_t n = 0;
  std::memcpy(&n, f.bytes_.data(), 8);
  if (n > f.bytes_.size() - 8) {
    throw fail("header length " + std::to_string(n) + " exceeds the file size " + std::to_string(f.bytes_.size()));
  }
  Json header;
  try {
    header = Json::parse(f.bytes_.substr(8, n));
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for a number that overflows
    throw fail(std::string("header: ") + e.what());
  }
  if (!header.is_object()) throw fail("header is not a JSON object");
  f.data_start_ = 8 + n;
  const std::size_t data_size = f.bytes_.size() - f.data_start_;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;
  try {
    for (const auto& [key, value] : header.items()) {
      if (key == "__metadata__") {
        for (const auto& [mk, mv] : json_object(value).items()) {
          if (!mv.is_string()) throw fail("metadata '" + mk + "' is not a string");
          f.metadata_[mk] = mv.get<std::string>();
        }
        continue;
      }
      Entry e;
      const std::string dtype = value.at("dtype").get<std::string>();
      if (!parse_dtype(dtype, e.dtype)) throw fail("tensor '" + key + "' has unsupported dtype " + dtype);
      for (const Json& d : json_array(value.at("shape"))) {
        const std::int64_t size = json_int(d);
        if (size < 0) throw fail("tensor '" + key + "' has a negative dimension");
        e.shape.push_back(size);
      }
      const Json& offsets = json_array(value.at("data_offsets"));
      if (offsets.size() != 2) throw fail("tensor '" + key + "': data_offsets must have two entries");
      const std::int64_t b = json_int(offsets[0]), end = json_int(offsets[1]);
      if (b < 0 || end < b || static_cast<std::uint64_t>(end) > data_size) {
        throw fail("tensor '" + key + "': data_offsets [" + std::to_string(b) + ", " + std::to_string(end) +
                   "] outside the data section of " + std::to_string(data_size) + " bytes");
      }
      e.begin = static_cast<std::size_t>(b);
      e.bytes = static_cast<std::size_t>(end - b);
      const long double expected = static_cast<long double>(numel(e.shape)) * dtype_size(e.dtype);
      if (expected != static_cast<long double>(e.bytes)) {
        throw fail("tensor '" + key + "': " + std::to_string(e.bytes) + " bytes for " + dtype_name(e.dtype) + " " +
                   shape_string(e.shape));
      }
      ranges.emplace_back(e.begin, e.begin + e.bytes);
      f.entries_[key] = e;
      f.order_.push_back(key);
    }
  } catch (const Json::exception& e) {
    throw fail(std::string("header: ") + e.what());
  }
  std::sort(ranges.begin(), ranges.end());
  for (std::size_t i = 1; i < ranges.size(); ++i) {
    if (ranges[i].first < ranges[i - 1].second) throw fail("tensor data ranges overlap");
  }
  return f;
}

const std::string& SafetensorsFile::metadata(const std::string& key) const {
  auto it = metadata_.find(key);
  if (it == metadata_.end()) throw FileFormatError(name_ + ": metadata '" + key + "' is missing");
  return it->second;
}

const SafetensorsFile::Entry& SafetensorsFile::entry(const std::string& tensor) const {
  auto it = entries_.find(tensor);
  if (it == entries_.end()) throw FileFormatError(name_ + ": tensor '" + tensor + "' is missing");
  return it->second;
}

const unsigned char* SafetensorsFile::data(const std::string& tensor) const {
  return reinterpret_cast<const unsigned char*>(bytes_.data()) + data_start_ + entry(tensor).begin;
}

void SafetensorsFile::copy_to(const std::string& tensor, DType dtype, const std::vector<std::int64_t>& shape,
                              void* out) const {
  const Entry& e = entry(tensor);
  if (e.dtype != dtype) {
    throw FileFormatError(name_ + ": tensor '" + tensor + "' is " + dtype_name(e.dtype) + ", expected " +
                          dtype_name(dtype));
  }
  if (e.shape != shape) {
    throw FileFormatError(name_ + ": tensor '" + tensor + "' has shape " + shape_string(e.shape) + ", expected " +
                          shape_string(shape));
  }
  if (e.bytes > 0) std::memcpy(out, data(tensor), e.bytes);
}

std::vector<float> SafetensorsFile::floats(const std::string& tensor) const {
  const Entry& e = entry(tensor);
  std::vector<float> out(static_cast<std::size_t>(numel(e.shape)));
  copy_to(tensor, DType::kF32, e.shape, out.data());
  return out;
}

}  // namespace stap::nn
