#pragma once

/// A type support that refuses malformed samples instead of throwing into Fast DDS.
///
/// The code fastddsgen 2.3 generates catches only NotEnoughMemoryException in deserialize(); a payload with
/// an unknown encapsulation kind, or a bool byte other than 0 or 1, throws fastcdr's BadParamException through
/// the DataReader's thread and terminates the process (eProsima/Fast-DDS#3422, Fast-DDS-Gen#168; found by
/// src/stap_fuzz/targets/cdr_requests.cpp). Participant::topic() wraps every type in this class, so one bad packet on a
/// request topic is a dropped sample, not a dead component.

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <memory>
#include <new>
#include <stdexcept>

namespace stap::dds {

class CheckedTopicDataType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit CheckedTopicDataType(std::shared_ptr<eprosima::fastdds::dds::TopicDataType> inner)
      : inner_(std::move(inner)) {
    setName(inner_->getName());
    m_typeSize = inner_->m_typeSize;
    m_isGetKeyDefined = inner_->m_isGetKeyDefined;
    auto_fill_type_object(inner_->auto_fill_type_object());
    auto_fill_type_information(inner_->auto_fill_type_information());
    type_identifier(inner_->type_identifier());
    type_object(inner_->type_object());
    type_information(inner_->type_information());
  }

  /// False for a payload the generated code rejects in any way (Fast DDS then drops the sample), including a
  /// sequence length so large that the allocation fails.
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return inner_->deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    } catch (const std::bad_alloc&) {
      return false;
    } catch (const std::length_error&) {
      return false;
    }
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    return inner_->serialize(data, payload);
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return inner_->getSerializedSizeProvider(data);
  }
  void* createData() override { return inner_->createData(); }
  void deleteData(void* data) override { inner_->deleteData(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override {
    return inner_->getKey(data, handle, force_md5);
  }
  bool is_bounded() const override { return inner_->is_bounded(); }
  bool is_plain() const override { return inner_->is_plain(); }
  bool construct_sample(void* memory) const override { return inner_->construct_sample(memory); }

 private:
  std::shared_ptr<eprosima::fastdds::dds::TopicDataType> inner_;
};

/// `type` wrapped once (a type support that already is a CheckedTopicDataType is returned as it is).
inline eprosima::fastdds::dds::TypeSupport checked(eprosima::fastdds::dds::TypeSupport type) {
  if (dynamic_cast<CheckedTopicDataType*>(type.get()) != nullptr) return type;
  return eprosima::fastdds::dds::TypeSupport(new CheckedTopicDataType(type));
}

}  // namespace stap::dds
