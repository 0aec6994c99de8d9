#pragma once

/// @file
/// JSON in stap_nn (manifests, safetensors headers, checkpoint metadata, trainer records) is nlohmann-json's
/// order-preserving value, so files read back in the order they were written. Typed reads go through the
/// helpers below where nlohmann's own conversions are laxer than the files need: nlohmann converts booleans
/// and truncates fractions when asked for an integer, and writes non-finite doubles as null (read back as NaN).
/// Errors are nlohmann's exceptions (`Json::exception`: parse_error with the byte position, type_error,
/// out_of_range naming the missing key); loaders turn them into stap::FileFormatError with the file name.

#include <cstdint>

#include <nlohmann/json.hpp>

namespace stap::nn {

using Json = nlohmann::ordered_json;

/// An integer that fits an int64 (offsets of large files stay exact); a double only when it is integral.
/// @throws Json::type_error otherwise.
std::int64_t json_int(const Json& value);
/// Any number; null reads as NaN (the writer's form of NaN and ±inf). @throws Json::type_error otherwise.
double json_double(const Json& value);
/// `value` itself, checked to be an array (or an object). @throws Json::type_error otherwise.
const Json& json_array(const Json& value);
const Json& json_object(const Json& value);

}  // namespace stap::nn
