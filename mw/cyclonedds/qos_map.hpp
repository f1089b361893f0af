#pragma once
// qos::Profile <-> Cyclone dds_qos_t (one place for the mapping, both directions).

#include <dds/dds.h>

#include <memory>

#include "swarm/qos/profiles.hpp"

namespace swarm::mw::cyclonedds {

struct QosDeleter {
    void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

/// The same dds_qos_t serves topics, writers and readers.
QosPtr to_qos(const qos::Profile& p);

/// The profile read back from an entity (dds_get_qos + dds_qget_*). Cyclone's heartbeat period is
/// a domain setting, not a QoS: that field is copied from `name`'s definition.
qos::Profile read_back(dds_entity_t entity, const std::string& name);

}  // namespace swarm::mw::cyclonedds
