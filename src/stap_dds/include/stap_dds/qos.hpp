#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace stap::dds {

/// The QoS presets of the design. Writers and readers of one preset always match each other.
enum class QosPreset {
  /// World state, skill library info, component status: reliable, transient-local, keep-last 1 (late joiners
  /// get the last value).
  kLatchedState,
  /// Progress and events: reliable, volatile, keep-last 10.
  kEvents,
  /// Service requests and replies: reliable, volatile, keep-last 16.
  kServices,
};

const char* to_string(QosPreset preset);

eprosima::fastdds::dds::DataWriterQos writer_qos(QosPreset preset);
eprosima::fastdds::dds::DataReaderQos reader_qos(QosPreset preset);

}  // namespace stap::dds
