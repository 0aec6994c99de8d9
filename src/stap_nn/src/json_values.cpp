#include "stap_nn/json_values.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace stap::nn {

namespace {
[[noreturn]] void wrong_type(const char* expected, const Json& value) {
  throw Json::type_error::create(302, std::string("type must be ") + expected + ", but is " + value.type_name(),
                                 &value);
}
}  // namespace

std::int64_t json_int(const Json& value) {
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      wrong_type("an integer that fits an int64", value);
    }
    return static_cast<std::int64_t>(u);
  }
  if (value.is_number_integer()) return value.get<std::int64_t>();
  if (value.is_number_float()) {
    const double d = value.get<double>();
    // 2^63 is exactly representable; every integral double below it in magnitude fits.
    if (std::isfinite(d) && std::floor(d) == d && std::fabs(d) < 9223372036854775808.0) {
      return static_cast<std::int64_t>(d);
    }
  }
  wrong_type("an integer", value);
}

double json_double(const Json& value) {
  if (value.is_number()) return value.get<double>();
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  wrong_type("a number", value);
}

const Json& json_array(const Json& value) {
  if (!value.is_array()) wrong_type("an array", value);
  return value;
}

const Json& json_object(const Json& value) {
  if (!value.is_object()) wrong_type("an object", value);
  return value;
}

}  // namespace stap::nn
