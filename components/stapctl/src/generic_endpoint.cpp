#include "generic_endpoint.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/publisher/PublisherListener.hpp>

#include <thread>

#include "stap_dds/errors.hpp"

namespace stapctl {

namespace fdds = eprosima::fastdds::dds;

GenericReader::GenericReader(std::shared_ptr<stap::dds::Participant> participant, const std::string& topic,
                             const stap_interfaces::TypeEntry& type, stap::dds::QosPreset preset)
    : participant_(std::move(participant)), type_(type) {
  auto* dds_topic = participant_->topic(topic, fdds::TypeSupport(type.make_type_support()));
  fdds::DataReaderQos qos = stap::dds::reader_qos(preset);
  qos.history().depth = 100;
  reader_ = participant_->subscriber()->create_datareader(
      dds_topic, qos, this, fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
  if (reader_ == nullptr) throw stap::dds::DdsError("cannot read topic '" + topic + "'");
}

GenericReader::~GenericReader() {
  reader_->set_listener(nullptr);
  participant_->subscriber()->delete_datareader(reader_);
}

void GenericReader::on_data_available(fdds::DataReader* reader) {
  for (;;) {
    std::shared_ptr<void> sample = type_.make_sample();
    fdds::SampleInfo info;
    if (reader->take_next_sample(sample.get(), &info) != ReturnCode_t::RETCODE_OK) return;
    if (!info.valid_data) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.push_back(std::move(sample));
    changed_.notify_all();
  }
}

void GenericReader::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  writers_ = status.current_count;
  changed_.notify_all();
}

bool GenericReader::wait_for_writers(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return writers_ > 0; });
}

std::shared_ptr<void> GenericReader::next_sample(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return !samples_.empty(); })) return nullptr;
  auto sample = std::move(samples_.front());
  samples_.pop_front();
  return sample;
}

YAML::Node GenericReader::next(std::chrono::milliseconds timeout) {
  auto sample = next_sample(timeout);
  return sample ? type_.to_yaml(sample.get()) : YAML::Node(YAML::NodeType::Undefined);
}

GenericWriter::GenericWriter(std::shared_ptr<stap::dds::Participant> participant, const std::string& topic,
                             const stap_interfaces::TypeEntry& type, stap::dds::QosPreset preset)
    : participant_(std::move(participant)) {
  auto* dds_topic = participant_->topic(topic, fdds::TypeSupport(type.make_type_support()));
  writer_ = participant_->publisher()->create_datawriter(dds_topic, stap::dds::writer_qos(preset));
  if (writer_ == nullptr) throw stap::dds::DdsError("cannot write topic '" + topic + "'");
}

GenericWriter::~GenericWriter() { participant_->publisher()->delete_datawriter(writer_); }

bool GenericWriter::wait_for_readers(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  fdds::PublicationMatchedStatus status;
  while (std::chrono::steady_clock::now() < deadline) {
    writer_->get_publication_matched_status(status);
    if (status.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace stapctl
