#pragma once

/// Inputs of the service targets: the first line names the request type ("stap::msg::SetStateRequest"), the
/// rest is its CDR payload as the request topic's reader receives it. `dispatch<PubSubType>(input, handler)`
/// decodes and calls the handler when the line names that type and the type support accepts the bytes.

#include <string>
#include <string_view>

#include "fuzz_support.hpp"

namespace stap::fuzz {

struct TypedInput {
  std::string_view type;   ///< the first line
  std::string_view bytes;  ///< the rest
  bool valid = false;      ///< a first line was there
};

inline TypedInput typed_input(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = input.find('\n');
  if (newline == std::string_view::npos) return {};
  return {input.substr(0, newline), input.substr(newline + 1), true};
}

template <class PubSubType, class Handler>
void dispatch(const TypedInput& input, Handler&& handler) {
  using Message = typename PubSubType::type;
  if (!input.valid || input.type != PubSubType().getName()) return;
  Message message;
  if (decode_cdr<PubSubType>(input.bytes, message)) handler(message);
}

}  // namespace stap::fuzz
