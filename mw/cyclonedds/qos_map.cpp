#include "qos_map.hpp"

#include "swarm/common/error.hpp"

namespace swarm::mw::cyclonedds {
namespace {

dds_duration_t to_duration(std::int64_t ns) { return ns == qos::kInfinite ? DDS_INFINITY : ns; }
std::int64_t from_duration(dds_duration_t d) { return d == DDS_INFINITY ? qos::kInfinite : d; }

dds_liveliness_kind_t to_cyclone(qos::Liveliness l) {
    switch (l) {
        case qos::Liveliness::kManualByParticipant:
            return DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
        case qos::Liveliness::kManualByTopic:
            return DDS_LIVELINESS_MANUAL_BY_TOPIC;
        case qos::Liveliness::kAutomatic:
            break;
    }
    return DDS_LIVELINESS_AUTOMATIC;
}

qos::Liveliness from_cyclone(dds_liveliness_kind_t l) {
    switch (l) {
        case DDS_LIVELINESS_MANUAL_BY_PARTICIPANT:
            return qos::Liveliness::kManualByParticipant;
        case DDS_LIVELINESS_MANUAL_BY_TOPIC:
            return qos::Liveliness::kManualByTopic;
        default:
            return qos::Liveliness::kAutomatic;
    }
}

}  // namespace

QosPtr to_qos(const qos::Profile& p) {
    QosPtr q(dds_create_qos());
    dds_qset_reliability(q.get(),
                         p.reliability == qos::Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                                      : DDS_RELIABILITY_BEST_EFFORT,
                         to_duration(p.max_blocking_time_ns));
    dds_qset_durability(q.get(), p.durability == qos::Durability::kTransientLocal
                                     ? DDS_DURABILITY_TRANSIENT_LOCAL
                                     : DDS_DURABILITY_VOLATILE);
    dds_qset_history(
        q.get(),
        p.history == qos::History::kKeepLast ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL,
        p.depth);
    dds_qset_resource_limits(q.get(), p.limits.max_samples, p.limits.max_instances,
                             p.limits.max_samples_per_instance);
    // Cyclone keeps a TRANSIENT_LOCAL writer's history for late joiners by the DURABILITY_SERVICE
    // history (default KEEP_LAST 1), unlike Fast DDS, which uses the writer history: mirror it.
    dds_qset_durability_service(
        q.get(), 0,
        p.history == qos::History::kKeepLast ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL,
        p.depth, p.limits.max_samples, p.limits.max_instances, p.limits.max_samples_per_instance);
    dds_qset_liveliness(q.get(), to_cyclone(p.liveliness), to_duration(p.lease_ns));
    dds_qset_deadline(q.get(), to_duration(p.deadline_ns));
    if (p.ignore_local) dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
    return q;
}

qos::Profile read_back(dds_entity_t entity, const std::string& name) {
    qos::Profile p = qos::profile(name);
    QosPtr q(dds_create_qos());
    if (dds_get_qos(entity, q.get()) != DDS_RETCODE_OK) {
        throw RuntimeError("Cyclone: dds_get_qos failed");
    }
    dds_reliability_kind_t rel{};
    dds_duration_t blocking = 0;
    dds_durability_kind_t dur{};
    dds_history_kind_t hist{};
    int32_t depth = 0;
    int32_t ms = 0, mi = 0, mspi = 0;
    dds_liveliness_kind_t live{};
    dds_duration_t lease = 0;
    dds_duration_t deadline = 0;
    if (!dds_qget_reliability(q.get(), &rel, &blocking) || !dds_qget_durability(q.get(), &dur) ||
        !dds_qget_history(q.get(), &hist, &depth) ||
        !dds_qget_resource_limits(q.get(), &ms, &mi, &mspi) ||
        !dds_qget_liveliness(q.get(), &live, &lease) || !dds_qget_deadline(q.get(), &deadline)) {
        throw RuntimeError("Cyclone: a QoS policy is missing on the entity");
    }
    p.reliability = rel == DDS_RELIABILITY_RELIABLE ? qos::Reliability::kReliable
                                                    : qos::Reliability::kBestEffort;
    p.max_blocking_time_ns = from_duration(blocking);
    p.durability = dur == DDS_DURABILITY_TRANSIENT_LOCAL ? qos::Durability::kTransientLocal
                                                         : qos::Durability::kVolatile;
    p.history = hist == DDS_HISTORY_KEEP_LAST ? qos::History::kKeepLast : qos::History::kKeepAll;
    p.depth = depth;
    p.limits = {ms, mi, mspi};
    // What a late joiner gets from a TRANSIENT_LOCAL writer is bounded by the durability service.
    dds_duration_t cleanup = 0;
    dds_history_kind_t ds_hist{};
    int32_t ds_depth = 0, ds_ms = 0, ds_mi = 0, ds_mspi = 0;
    if (p.durability == qos::Durability::kTransientLocal &&
        dds_qget_durability_service(q.get(), &cleanup, &ds_hist, &ds_depth, &ds_ms, &ds_mi,
                                    &ds_mspi) &&
        (ds_hist != hist || ds_depth < depth)) {
        p.depth = ds_hist != hist ? -1 : ds_depth;
    }
    p.liveliness = from_cyclone(live);
    p.lease_ns = from_duration(lease);
    p.deadline_ns = from_duration(deadline);
    dds_ignorelocal_kind_t local = DDS_IGNORELOCAL_NONE;
    p.ignore_local = dds_qget_ignorelocal(q.get(), &local) && local == DDS_IGNORELOCAL_PARTICIPANT;
    return p;
}

}  // namespace swarm::mw::cyclonedds
