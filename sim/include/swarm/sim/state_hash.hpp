#pragma once
// A fingerprint of a whole trajectory, for determinism checks: the in-process engines, the
// lockstep time master and `swarm analyze` (from a record) all hash the same states in the same
// canonical order, so two runs are bit-identical iff their hashes (and counts) agree.
//
// Canonical order: ascending step k, then ascending agent id. Each state contributes the bytes
// of id (uint32), step (uint64) and the IEEE-754 bit patterns of position, velocity, euler and
// body_rates (12 doubles), little-endian, to a 64-bit FNV-1a hash. -0.0 and 0.0 differ, as
// do NaN payloads: the hash compares bits, not values.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "swarm/plant/vehicle.hpp"

namespace swarm::sim {

class StateHash {
  public:
    /// Adds one state; call in canonical order.
    void add(std::uint32_t id, std::uint64_t step, const Eigen::Vector3d& position,
             const Eigen::Vector3d& velocity, const Eigen::Vector3d& euler,
             const Eigen::Vector3d& body_rates) noexcept;
    void add(std::uint32_t id, std::uint64_t step, const plant::VehicleState& s) noexcept {
        add(id, step, s.position, s.velocity, s.euler, s.body_rates);
    }
    [[nodiscard]] std::uint64_t value() const noexcept { return h_; }
    [[nodiscard]] std::uint64_t count() const noexcept { return n_; }
    /// value() as 16 lowercase hex digits (what summary.json stores: JSON numbers lose bits).
    [[nodiscard]] std::string hex() const;

  private:
    void bytes(std::uint64_t v, int n) noexcept;
    std::uint64_t h_ = 0xcbf29ce484222325ULL;  // FNV-1a 64 offset basis
    std::uint64_t n_ = 0;
};

}  // namespace swarm::sim
