#include "qos_map.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "swarm/common/env.hpp"

namespace swarm::mw::fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

Duration_t to_duration(std::int64_t ns) {
    if (ns == qos::kInfinite) return eprosima::fastrtps::c_TimeInfinite;
    return Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                      static_cast<std::uint32_t>(ns % 1'000'000'000));
}

std::int64_t from_duration(const Duration_t& d) {
    if (d == eprosima::fastrtps::c_TimeInfinite) return qos::kInfinite;
    return static_cast<std::int64_t>(d.seconds) * 1'000'000'000 + d.nanosec;
}

dds::LivelinessQosPolicyKind to_fast(qos::Liveliness l) {
    switch (l) {
        case qos::Liveliness::kManualByParticipant:
            return dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
        case qos::Liveliness::kManualByTopic:
            return dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
        case qos::Liveliness::kAutomatic:
            break;
    }
    return dds::AUTOMATIC_LIVELINESS_QOS;
}

qos::Liveliness from_fast(dds::LivelinessQosPolicyKind l) {
    switch (l) {
        case dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS:
            return qos::Liveliness::kManualByParticipant;
        case dds::MANUAL_BY_TOPIC_LIVELINESS_QOS:
            return qos::Liveliness::kManualByTopic;
        default:
            return qos::Liveliness::kAutomatic;
    }
}

// The policies common to writers and readers.
template <class Q>
void apply_common(const qos::Profile& p, Q& q) {
    q.reliability().kind = p.reliability == qos::Reliability::kReliable
                               ? dds::RELIABLE_RELIABILITY_QOS
                               : dds::BEST_EFFORT_RELIABILITY_QOS;
    q.reliability().max_blocking_time = to_duration(p.max_blocking_time_ns);
    q.durability().kind = p.durability == qos::Durability::kTransientLocal
                              ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                              : dds::VOLATILE_DURABILITY_QOS;
    q.history().kind = p.history == qos::History::kKeepLast ? dds::KEEP_LAST_HISTORY_QOS
                                                            : dds::KEEP_ALL_HISTORY_QOS;
    q.history().depth = p.depth;
    q.resource_limits().max_samples = p.limits.max_samples;
    q.resource_limits().max_instances = p.limits.max_instances;
    q.resource_limits().max_samples_per_instance = p.limits.max_samples_per_instance;
    q.liveliness().kind = to_fast(p.liveliness);
    q.liveliness().lease_duration = to_duration(p.lease_ns);
    q.deadline().period = to_duration(p.deadline_ns);
    // Data sharing would put history segments in /dev/shm; the swarm stays on the transports
    // chosen in the network XML (UDP loopback by default).
    q.data_sharing().off();
}

template <class Q>
qos::Profile read_common(const Q& q, const std::string& name) {
    qos::Profile p = qos::profile(name);  // fields Fast DDS does not have keep the definition
    p.reliability = q.reliability().kind == dds::RELIABLE_RELIABILITY_QOS
                        ? qos::Reliability::kReliable
                        : qos::Reliability::kBestEffort;
    p.max_blocking_time_ns = from_duration(q.reliability().max_blocking_time);
    p.durability = q.durability().kind == dds::TRANSIENT_LOCAL_DURABILITY_QOS
                       ? qos::Durability::kTransientLocal
                       : qos::Durability::kVolatile;
    p.history = q.history().kind == dds::KEEP_LAST_HISTORY_QOS ? qos::History::kKeepLast
                                                               : qos::History::kKeepAll;
    p.depth = q.history().depth;
    p.limits = {q.resource_limits().max_samples, q.resource_limits().max_instances,
                q.resource_limits().max_samples_per_instance};
    p.liveliness = from_fast(q.liveliness().kind);
    p.lease_ns = from_duration(q.liveliness().lease_duration);
    p.deadline_ns = from_duration(q.deadline().period);
    return p;
}

std::optional<std::int64_t> knob_ns(const char* name) {
    // Up to an hour: a Duration_t holds seconds in 32 bits, and nothing here wants more.
    const std::optional<double> ms = env_number(name, 0.0, 3.6e6);
    if (!ms) return std::nullopt;
    return static_cast<std::int64_t>(std::llround(*ms * 1e6));
}

// Read once, at the first entity: every endpoint of the process gets the same values, and a bad
// value is the first entity's ConfigError (a throw from a static's initialiser leaves it unset,
// so each later call throws the same error).
const Knobs& knobs() {
    static const Knobs k = read_knobs();
    return k;
}

}  // namespace

Knobs read_knobs() {
    Knobs k;
    k.heartbeat_period_ns = knob_ns("SWARM_FASTDDS_HB_MS");
    k.nack_response_delay_ns = knob_ns("SWARM_FASTDDS_NACK_RESP_MS");
    k.heartbeat_response_delay_ns = knob_ns("SWARM_FASTDDS_HB_RESP_MS");
    k.no_piggyback = env_flag("SWARM_FASTDDS_NO_PIGGYBACK");
    k.async = env_flag("SWARM_FASTDDS_ASYNC");
    return k;
}

dds::DataWriterQos writer_qos(const qos::Profile& p) {
    dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
    apply_common(p, q);
    q.reliable_writer_qos().times.heartbeatPeriod = to_duration(p.heartbeat_period_ns);
    if (p.reliability == qos::Reliability::kReliable) {
        const Knobs& k = knobs();
        if (k.heartbeat_period_ns) {
            q.reliable_writer_qos().times.heartbeatPeriod = to_duration(*k.heartbeat_period_ns);
        }
        if (k.nack_response_delay_ns) {
            q.reliable_writer_qos().times.nackResponseDelay =
                to_duration(*k.nack_response_delay_ns);
        }
        if (k.no_piggyback) q.reliable_writer_qos().disable_heartbeat_piggyback = true;
        if (k.async) q.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;
    }
    return q;
}

dds::DataReaderQos reader_qos(const qos::Profile& p) {
    dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
    apply_common(p, q);
    if (p.reliability == qos::Reliability::kReliable) {
        if (const auto ns = knobs().heartbeat_response_delay_ns) {
            q.reliable_reader_qos().times.heartbeatResponseDelay = to_duration(*ns);
        }
    }
    return q;
}

qos::Profile read_back(const dds::DataWriterQos& q, const std::string& name) {
    qos::Profile p = read_common(q, name);
    p.heartbeat_period_ns = from_duration(q.reliable_writer_qos().times.heartbeatPeriod);
    return p;
}

qos::Profile read_back(const dds::DataReaderQos& q, const std::string& name) {
    return read_common(q, name);
}

}  // namespace swarm::mw::fastdds
