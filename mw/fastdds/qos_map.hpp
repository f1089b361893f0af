#pragma once
// qos::Profile <-> Fast DDS entity QoS (one place for the mapping, both directions).

#include <cstdint>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <optional>

#include "swarm/qos/profiles.hpp"

namespace swarm::mw::fastdds {

/// Experiment knobs of the RELIABLE endpoints (issue 15's comparison runs, docs/benchmarks.md),
/// from the environment; unset: the library's default. Not a configuration surface: the run's
/// QoS is still the profile's. writer_qos() and reader_qos() read them once, at first use.
struct Knobs {
    std::optional<std::int64_t> heartbeat_period_ns;          ///< SWARM_FASTDDS_HB_MS [ms]
    std::optional<std::int64_t> nack_response_delay_ns;       ///< SWARM_FASTDDS_NACK_RESP_MS [ms]
    std::optional<std::int64_t> heartbeat_response_delay_ns;  ///< SWARM_FASTDDS_HB_RESP_MS [ms]
    bool no_piggyback = false;  ///< SWARM_FASTDDS_NO_PIGGYBACK=1: no heartbeat piggyback
    bool async = false;         ///< SWARM_FASTDDS_ASYNC=1: asynchronous publish mode
};

/// The knobs as the environment has them now. A value that is not a number of milliseconds in
/// [0, 3.6e6], or a switch other than 0 or 1, throws ConfigError naming the variable and value.
Knobs read_knobs();

eprosima::fastdds::dds::DataWriterQos writer_qos(const qos::Profile& p);
eprosima::fastdds::dds::DataReaderQos reader_qos(const qos::Profile& p);

/// The profile as read back from an entity's QoS (name copied from `name`). A Fast DDS reader
/// has no heartbeat period: the field is copied from `name`'s definition.
qos::Profile read_back(const eprosima::fastdds::dds::DataWriterQos& q, const std::string& name);
qos::Profile read_back(const eprosima::fastdds::dds::DataReaderQos& q, const std::string& name);

}  // namespace swarm::mw::fastdds
