#include "stap_dds/qos.hpp"

namespace stap::dds {

namespace fdds = eprosima::fastdds::dds;

const char* to_string(QosPreset preset) {
  switch (preset) {
    case QosPreset::kLatchedState: return "latched_state";
    case QosPreset::kEvents: return "events";
    case QosPreset::kServices: return "services";
  }
  return "unknown";
}

namespace {

int depth_of(QosPreset preset) {
  switch (preset) {
    case QosPreset::kLatchedState: return 1;
    case QosPreset::kEvents: return 10;
    case QosPreset::kServices: return 16;
  }
  return 1;
}

fdds::DurabilityQosPolicyKind durability_of(QosPreset preset) {
  return preset == QosPreset::kLatchedState ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
}

}  // namespace

fdds::DataWriterQos writer_qos(QosPreset preset) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = durability_of(preset);
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth_of(preset);
  // A short heartbeat lets a reader that lost a sample (or a late joiner) recover quickly.
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  // Large payloads (MiB-sized batches) are fragmented; memory grows on demand instead of preallocating the
  // unbounded maximum.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.data_sharing().off();
  return qos;
}

fdds::DataReaderQos reader_qos(QosPreset preset) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = durability_of(preset);
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth_of(preset);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos.data_sharing().off();
  return qos;
}

}  // namespace stap::dds
