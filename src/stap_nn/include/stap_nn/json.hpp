#pragma once

/// @file
/// A small JSON value with a strict parser and a writer: enough for safetensors headers, model manifests and
/// checkpoint metadata. Objects keep their insertion order (so files read back the way they were written);
/// integers are kept as int64 (data offsets of large files stay exact); doubles are written in the shortest
/// form that reads back to the same bits.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace stap::nn {

/// Malformed JSON text (with the byte offset) or a value of the wrong type.
class JsonError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Json {
 public:
  enum class Type { kNull, kBool, kInt, kDouble, kString, kArray, kObject };
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool value) : type_(Type::kBool), bool_(value) {}
  Json(int value) : type_(Type::kInt), int_(value) {}
  Json(long value) : type_(Type::kInt), int_(value) {}
  Json(long long value) : type_(Type::kInt), int_(value) {}
  Json(unsigned value) : type_(Type::kInt), int_(value) {}
  /// @throws JsonError if the value does not fit an int64.
  Json(unsigned long value);
  Json(unsigned long long value);
  Json(double value) : type_(Type::kDouble), double_(value) {}
  Json(float value) : type_(Type::kDouble), double_(value) {}
  Json(const char* value) : type_(Type::kString), string_(value) {}
  Json(std::string value) : type_(Type::kString), string_(std::move(value)) {}

  static Json array() { Json j; j.type_ = Type::kArray; return j; }
  static Json object() { Json j; j.type_ = Type::kObject; return j; }
  template <class T>
  static Json array_of(const T& values) {
    Json j = array();
    for (const auto& v : values) j.push_back(Json(v));
    return j;
  }

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }
  bool is_bool() const { return type_ == Type::kBool; }
  bool is_int() const { return type_ == Type::kInt; }
  bool is_number() const { return type_ == Type::kInt || type_ == Type::kDouble; }
  bool is_string() const { return type_ == Type::kString; }
  bool is_array() const { return type_ == Type::kArray; }
  bool is_object() const { return type_ == Type::kObject; }

  /// Typed access. @throws JsonError naming the expected and the actual type.
  bool as_bool() const;
  std::int64_t as_int() const;        ///< an integer; a double only if it is integral
  double as_double() const;           ///< any number; null reads as NaN (non-finite numbers are written as null)
  const std::string& as_string() const;
  const Array& as_array() const;
  const Object& as_object() const;

  /// Array and object sizes (0 for scalars).
  std::size_t size() const;
  /// Array element. @throws JsonError if not an array or out of range.
  const Json& operator[](std::size_t index) const;
  void push_back(Json value);

  /// Object member, inserted (as null) when missing; a null value becomes an object first.
  /// @throws JsonError if this is neither an object nor null.
  Json& operator[](const std::string& key);
  /// Object member. @throws JsonError if not an object or the key is missing (the message names the key).
  const Json& at(const std::string& key) const;
  /// Object member or nullptr.
  const Json* find(const std::string& key) const;
  bool contains(const std::string& key) const { return find(key) != nullptr; }

  /// Compact text (indent < 0) or pretty-printed with `indent` spaces.
  std::string dump(int indent = -1) const;
  /// Parses one JSON value (surrounding whitespace allowed). Duplicate object keys are an error.
  /// @throws JsonError with the byte offset of the problem.
  static Json parse(const std::string& text);

  /// Deep equality; an int and a double compare equal when they hold the same number.
  bool operator==(const Json& other) const;
  bool operator!=(const Json& other) const { return !(*this == other); }

  static const char* type_name(Type type);

 private:
  void dump_to(std::string& out, int indent, int depth) const;

  Type type_ = Type::kNull;
  bool bool_ = false;
  std::int64_t int_ = 0;
  double double_ = 0;
  std::string string_;
  Array array_;
  Object object_;
};

}  // namespace stap::nn
