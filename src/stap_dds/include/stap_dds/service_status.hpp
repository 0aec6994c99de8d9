#pragma once

#include <stdexcept>
#include <string>

#include "stap_interfaces/msg/Common.h"

namespace stap::dds {

using StatusCode = stap::msg::StatusCode;

/// Thrown by a service handler to answer with a specific status; other exceptions are mapped by
/// `status_from_exception`.
class ServiceError : public std::runtime_error {
 public:
  ServiceError(StatusCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  StatusCode code() const { return code_; }

 private:
  StatusCode code_;
};

stap::msg::ReplyStatus make_status(StatusCode code, const std::string& message = "");

/// Maps the exception in flight (call inside a catch block) to a status: ServiceError keeps its code,
/// std::invalid_argument (stap::NotFoundError included: an unknown name in a request is bad input) →
/// INVALID_ARGUMENT,
/// stap::FailedPreconditionError → FAILED_PRECONDITION, anything else → INTERNAL.
stap::msg::ReplyStatus status_from_current_exception();

/// "STATUS_OK" etc.
const char* to_string(StatusCode code);

}  // namespace stap::dds
