#pragma once

#include <stdexcept>
#include <string>

#include "stap_interfaces/msg/Common.h"

namespace stap::dds {

using StatusCode = stap::msg::StatusCode;

/// Whether a ServiceServer keeps an answer in its reply cache (ServiceOptions::cached_replies), where a resend
/// of the same header finds it instead of being executed.
enum class ReplyCaching {
  kCached,     ///< the answer is about the request: a resend gets it again, nothing runs twice
  kNotCached,  ///< the answer is about the server's moment (a component not active): a resend is executed anew
};

/// Thrown by a service handler to answer with a specific status; other exceptions are mapped by
/// `status_from_exception`.
class ServiceError : public std::runtime_error {
 public:
  ServiceError(StatusCode code, const std::string& message, ReplyCaching caching = ReplyCaching::kCached)
      : std::runtime_error(message), code_(code), caching_(caching) {}
  StatusCode code() const { return code_; }
  ReplyCaching caching() const { return caching_; }

 private:
  StatusCode code_;
  ReplyCaching caching_;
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
