#pragma once

#include <string>

namespace stap::dds {

/// DDS topic names, following the ROS 2 mapping users know: topics "rt/stap/<name>", services as the pair
/// "rq/stap/<name>Request" and "rr/stap/<name>Reply".
inline std::string topic_name(const std::string& name) { return "rt/stap/" + name; }
inline std::string request_topic_name(const std::string& service) { return "rq/stap/" + service + "Request"; }
inline std::string reply_topic_name(const std::string& service) { return "rr/stap/" + service + "Reply"; }

/// The topic every component's heartbeat goes to.
inline const char* component_status_topic() { return "rt/stap/component_status"; }
/// ComponentStatusV2: the heartbeat with the supervisor's restart count.
inline const char* component_status_v2_topic() { return "rt/stap/component_status_v2"; }

/// Checks a component, topic or service name: non-empty, [A-Za-z0-9_/] only, no leading, trailing or double
/// slash. Returns an empty string when valid, otherwise the reason.
std::string validate_name(const std::string& name);

}  // namespace stap::dds
