#pragma once

#include <stdexcept>

namespace stap::dds {

/// A DDS entity could not be created (participant, topic, reader, writer) or a profile is missing.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stap::dds
