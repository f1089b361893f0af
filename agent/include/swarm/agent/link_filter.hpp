#pragma once
// The receive path of one agent (pure, no DDS): every peer sample taken from the middleware goes
//   offered -> validated (reject) -> link model (drop) -> latency queue (delay) -> peer table
// and is counted per directed link (sender -> this agent) at each stage.
//
// Time base: all times are simulation seconds. The caller chooses the instant latency counts
// from (the time source's business): the realtime agent passes the reception time, a lockstep
// agent the sample's own state time, so a sample sent at t_k with latency L is usable from
// t_k + L (issue 5).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <queue>
#include <span>
#include <vector>

#include "swarm/agent/peer_table.hpp"
#include "swarm/guidance/link_model.hpp"

namespace swarm::agent {

/// Counters of one directed link sender -> receiver.
/// Invariant: offered = rejected + dropped + used + (held in the latency queue).
struct LinkCounters {
    std::uint64_t offered = 0;   ///< samples from this sender taken from the middleware
    std::uint64_t dropped = 0;   ///< dropped by the link model
    std::uint64_t delayed = 0;   ///< not usable at the step they arrived in (latency)
    std::uint64_t used = 0;      ///< entered the peer table
    std::uint64_t rejected = 0;  ///< rejected (malformed or older than the table entry)
    std::array<std::uint64_t, kRejectKinds> rejected_by{};  ///< rejected, by Reject kind
    std::uint64_t expired = 0;  ///< times this peer's entry expired (stale)
    /// Table entries forgotten because the peer left the interest set (samples still in the
    /// latency queue stay: they were received).
    std::uint64_t forgotten = 0;
};

class LinkFilter {
  public:
    /// model decides per (seed, sender, receiver = table.self_id, seq).
    LinkFilter(const PeerTableConfig& table, const guidance::LinkModel& model);

    /// What happened to an offered sample.
    enum class Outcome { kRejected, kDropped, kQueued, kUsed };

    /// One sample taken from the middleware.
    /// @param latency_base  the instant latency counts from [s]
    /// @param now           current local time (step time) [s]
    /// @param own_position  receiver position for range-dependent loss, world [m]
    Outcome offer(const PeerState& s, double latency_base, double now,
                  const Eigen::Vector3d& own_position) noexcept;

    /// Moves queued samples with usable time <= now into the table (in usable-time order),
    /// then expires stale entries. Call once per step before selecting neighbours.
    void advance(double now) noexcept;

    /// Interest management: forgets the table entry of every peer not in `keep`; its later
    /// samples are accepted as from a new peer.
    void retain_only(std::span<const std::uint32_t> keep) noexcept;

    [[nodiscard]] const PeerTable& table() const noexcept { return table_; }
    /// Counters indexed by sender id (the own id's entry counts samples claiming our id).
    [[nodiscard]] const std::vector<LinkCounters>& counters() const noexcept { return counters_; }
    /// Samples whose sender id is outside the scenario (no link to count them on).
    [[nodiscard]] std::uint64_t unknown_sender() const noexcept { return unknown_sender_; }
    /// Total rejections of every link and of unknown senders.
    [[nodiscard]] std::uint64_t rejected_total() const noexcept;
    [[nodiscard]] std::size_t queued() const noexcept { return queue_.size(); }

  private:
    struct Pending {
        double usable_at;
        std::uint64_t order;  ///< arrival order: ties leave in arrival order
        PeerState state;
        bool operator>(const Pending& o) const noexcept {
            return usable_at != o.usable_at ? usable_at > o.usable_at : order > o.order;
        }
    };
    void insert(const PeerState& s, double now) noexcept;

    PeerTable table_;
    guidance::LinkModel model_;
    std::vector<LinkCounters> counters_;
    std::uint64_t unknown_sender_ = 0;
    std::uint64_t arrivals_ = 0;
    std::priority_queue<Pending, std::vector<Pending>, std::greater<>> queue_;
};

}  // namespace swarm::agent
