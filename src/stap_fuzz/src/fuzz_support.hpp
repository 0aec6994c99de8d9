#pragma once

/// @file
/// What every fuzz target shares: the libFuzzer entry point's signature, splitting one input into parts,
/// decoding a CDR payload into a STAP message, and the rule for exceptions.
///
/// The rule: a decoder or validator may refuse bad input only with the typed errors it documents
/// (stap::InvalidArgumentError and its kin, stap::nn::FileFormatError, ...). A target catches exactly those;
/// anything else (a signal, a sanitizer report, an undocumented exception such as std::length_error or a
/// json type_error leaking out) escapes and is a finding.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <memory>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "stap_dds/checked_type_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace stap::fuzz {

/// The parts of an input separated by kSeparator (a line of its own in the seed files, so the seeds stay
/// readable): "a\n--8<--\nb" gives {"a", "b"}. At most `max_parts`; the last part keeps any further separators.
inline constexpr std::string_view kSeparator = "\n--8<--\n";
std::vector<std::string> split_parts(std::string_view input, std::size_t max_parts);

/// Called with every refusal a target accepts. Silent, unless STAP_FUZZ_VERBOSE is set: then it prints the
/// reason, so that one can see how far a seed or a found input gets (`STAP_FUZZ_VERBOSE=1 fuzz_x FILE`).
void refused(const std::exception& error);
void refused(const char* reason);

/// Runs `f`, passing each of `Errors` it throws to refused(); any other exception escapes (a finding).
/// `refusing<stap::InvalidArgumentError, stap::NotFoundError>([&] { ... });`
template <class... Errors>
struct Refusals;
template <>
struct Refusals<> {
  template <class F>
  static void run(F& f) {
    f();
  }
};
template <class Error, class... Rest>
struct Refusals<Error, Rest...> {
  template <class F>
  static void run(F& f) {
    try {
      Refusals<Rest...>::run(f);
    } catch (const Error& e) {
      refused(e);
    }
  }
};
template <class... Errors, class F>
void refusing(F&& f) {
  Refusals<Errors...>::run(f);
}

/// Decodes `bytes` (a CDR encapsulation header, then the body: what a DDS reader hands the type support)
/// into `sample` with `PubSubType` as every topic of stap_dds wraps it (CheckedTopicDataType), as a request
/// topic's reader does. False when the type support refuses it.
template <class PubSubType, class Message>
bool decode_cdr(std::string_view bytes, Message& sample) {
  // The payload owns a copy: Fast CDR reads in place and must not see past `length`.
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  for (std::size_t i = 0; i < bytes.size(); ++i) payload.data[i] = static_cast<unsigned char>(bytes[i]);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  // No catch: whatever escapes the checked type support would reach Fast DDS's reader thread.
  stap::dds::CheckedTopicDataType type(std::make_shared<PubSubType>());
  if (type.deserialize(&payload, &sample)) return true;
  refused("the type support refused the CDR payload");
  return false;
}

/// The CDR bytes of `sample` (a seed generator's and the tests' inverse of decode_cdr).
template <class PubSubType, class Message>
std::string encode_cdr(const Message& sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<Message*>(&sample))());
  type.serialize(const_cast<Message*>(&sample), &payload);
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

}  // namespace stap::fuzz
