#include <cstdio>
#include <iomanip>
#include <sstream>

#include "stap_dds/client_id.hpp"

namespace stap::dds {

namespace {

constexpr const char* kReaderMark = ".r";

bool parse_hex_bytes(const std::string& text, unsigned char* out, std::size_t count) {
  if (text.size() != 2 * count) return false;
  for (std::size_t i = 0; i < count; ++i) {
    unsigned value = 0;
    for (int k = 0; k < 2; ++k) {
      const char c = text[2 * i + k];
      const int digit = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
      if (digit < 0) return false;
      value = value * 16 + static_cast<unsigned>(digit);
    }
    out[i] = static_cast<unsigned char>(value);
  }
  return true;
}

}  // namespace

std::string make_client_id(const Participant& participant, const eprosima::fastrtps::rtps::GUID_t& reply_reader) {
  std::ostringstream id;
  id << participant.guid_prefix() << kReaderMark;
  for (auto byte : reply_reader.entityId.value) {
    id << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(byte);
  }
  return id.str();
}

std::optional<eprosima::fastrtps::rtps::GUID_t> reply_reader_of_client_id(const std::string& client_id) {
  const auto mark = client_id.find(kReaderMark);
  if (mark == std::string::npos) return std::nullopt;
  eprosima::fastrtps::rtps::GUID_t reader;
  if (!parse_hex_bytes(client_id.substr(0, mark), reader.guidPrefix.value, reader.guidPrefix.size) ||
      !parse_hex_bytes(client_id.substr(mark + 2), reader.entityId.value, reader.entityId.size)) {
    return std::nullopt;
  }
  return reader;
}

}  // namespace stap::dds
