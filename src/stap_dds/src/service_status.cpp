#include "stap_dds/service_status.hpp"

#include <exception>

#include "stap_core/errors.hpp"
#include "stap_interfaces/yaml_codec.hpp"

namespace stap::dds {

stap::msg::ReplyStatus make_status(StatusCode code, const std::string& message) {
  stap::msg::ReplyStatus status;
  status.code(code);
  status.message(message);
  return status;
}

stap::msg::ReplyStatus status_from_current_exception() {
  try {
    throw;
  } catch (const ServiceError& e) {
    return make_status(e.code(), e.what());
  } catch (const stap::FailedPreconditionError& e) {
    return make_status(stap::msg::STATUS_FAILED_PRECONDITION, e.what());
  } catch (const std::invalid_argument& e) {
    return make_status(stap::msg::STATUS_INVALID_ARGUMENT, e.what());
  } catch (const std::exception& e) {
    return make_status(stap::msg::STATUS_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return make_status(stap::msg::STATUS_INTERNAL, "internal error: unknown exception");
  }
}

const char* to_string(StatusCode code) { return stap_interfaces::to_string(code); }

}  // namespace stap::dds
