#pragma once
// qos::Profile <-> Fast DDS entity QoS (one place for the mapping, both directions).

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "swarm/qos/profiles.hpp"

namespace swarm::mw::fastdds {

eprosima::fastdds::dds::DataWriterQos writer_qos(const qos::Profile& p);
eprosima::fastdds::dds::DataReaderQos reader_qos(const qos::Profile& p);

/// The profile as read back from an entity's QoS (name copied from `name`). A Fast DDS reader
/// has no heartbeat period: the field is copied from `name`'s definition.
qos::Profile read_back(const eprosima::fastdds::dds::DataWriterQos& q, const std::string& name);
qos::Profile read_back(const eprosima::fastdds::dds::DataReaderQos& q, const std::string& name);

}  // namespace swarm::mw::fastdds
