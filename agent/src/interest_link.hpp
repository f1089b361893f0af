#pragma once
// The agent's side of interest management over DDS (issue 14; docs/middleware.md "Interest
// management"), private to the agent runtime:
//  - beacons: every agent writes its position on swarm_beacon at the beacon steps (k % B == 0),
//    to everyone (a small sample at a low rate), and takes everyone's into its InterestTracker;
//  - partitions: agent j writes its full-rate state into partition "agent/j" only; agent i's
//    state reader subscribes to the partitions of the agents in its interest set, so a writer
//    sends nothing to an agent that does not want its states (writer-side filtering). Neither
//    vendor here changes a reader's partitions in place in a way both honour (Cyclone 0.10
//    refuses it, a Cyclone writer never re-matches a Fast DDS reader that did), so a change
//    creates a new reader first and drops the old one after a grace period (make-before-break);
//    samples both readers deliver are taken once (per-sender sequence numbers).
//  - traffic: what each sender's samples cost this agent, counted at the reader (taken from the
//    middleware, before any logic): the numbers the benchmark and the tests compare.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "swarm/agent/core.hpp"
#include "swarm/agent/interest.hpp"
#include "swarm/mw/participant.hpp"

namespace swarm::agent {

/// Per-sender traffic counted at the state reader.
struct Traffic {
    std::vector<std::uint64_t> received;      ///< full-rate states taken, by sender id
    std::vector<double> first_state_t;        ///< sim time of the first one taken (NaN: none)
    std::uint64_t duplicates = 0;             ///< taken twice during a re-subscription, skipped
    std::uint64_t beacons = 0;                ///< beacons taken (all senders)
    std::uint64_t neighbour_set_changes = 0;  ///< peers entering or leaving the used set
    /// Sum over the steps of the peers this agent wants states from (N - 1 without interest
    /// management): the denominator of the benchmark's table coverage.
    std::uint64_t wanted_peer_steps = 0;
    /// DDS Security: states and beacons dropped because their writer may not speak for their
    /// id (mw::drop_forged; docs/security.md).
    std::uint64_t forged = 0;
    [[nodiscard]] std::uint64_t received_total() const noexcept;
};

class InterestLink {
  public:
    using OpenStateReader = std::function<std::unique_ptr<mw::Reader<msg::AgentState>>(
        const std::vector<std::string>& partitions)>;

    /// Interest off: one state reader on every partition's default (all-to-all), no beacons.
    /// On: the beacon endpoints, and a state reader on the partitions of the interest set of
    /// step 0 (computed from the seeded initial states, known to every agent).
    /// `secured` (DDS Security, docs/security.md): the agent's partition binds its id, so the
    /// own beacons go into partition agent/<self>, all-to-all readers read every partition, and
    /// a state or beacon whose writer may not speak for its id is dropped (Traffic::forged).
    InterestLink(const sim::Scenario& scenario, std::uint32_t self, mw::Participant& participant,
                 std::string_view beacon_qos, OpenStateReader open_state_reader,
                 bool secured = false);

    [[nodiscard]] bool enabled() const noexcept { return tracker_.has_value(); }
    [[nodiscard]] const InterestTracker* tracker() const noexcept {
        return tracker_ ? &*tracker_ : nullptr;
    }

    /// Appends the states of the current reader (and of the previous one during a
    /// re-subscription, duplicates skipped); counts them per sender at sim time `now`. Never
    /// creates or deletes a reader (safe on a reader's thread).
    void take_states(std::vector<mw::Received<msg::AgentState>>& out, double now);
    /// Takes the beacons into the tracker. Returns the number of distinct peers whose beacon
    /// was ever seen (the start condition's count).
    std::uint32_t take_beacons();
    /// Before step k: re-evaluates the interest set; on a change forgets the peers that left
    /// (AgentCore::retain_only). Then the subscription: the set of step k, plus, from half the
    /// discovery delay after the next beacon step on, the set that beacon step will give (so
    /// the readers are matched when it takes effect). Realtime re-subscribes at once; with
    /// `defer` (lockstep: this may run on a reader's thread, which must not delete readers) it
    /// is left to apply_pending(). Returns true if the set changed.
    bool update(std::int64_t k, AgentCore& core, bool defer = false);
    /// Main thread only (it deletes readers): drops the previous reader after its grace period
    /// and applies a deferred re-subscription.
    void housekeeping();
    /// Lockstep: true if the beacons of the step the set of step k is judged on are held from
    /// every one of `members` (the set is then the same in every run).
    [[nodiscard]] bool ready_for(std::int64_t k, std::span<const std::uint32_t> members) const;
    /// Calls fn when beacons arrive.
    void on_beacon(std::function<void()> fn);
    /// After a step: publishes the own beacon if `s` (x_k) is of a beacon step.
    void publish_beacon(const PeerState& s);
    /// The `neighbours` of a start announcement with interest management on: the peers whose
    /// beacon arrived, but at most N - 2 until a state of every agent in the interest set of
    /// step 0 arrived too (the supervisor starts once every agent reports N - 1: then the
    /// beacon topic and the state pairs that matter are matched).
    [[nodiscard]] std::uint32_t start_seen() const noexcept;
    /// Calls fn when states arrive on the current reader and on every later one.
    void on_data(std::function<void()> fn);
    /// The used neighbour set after a step (for the neighbour-set change count).
    void note_neighbours(std::span<const std::uint32_t> ids);

    [[nodiscard]] const Traffic& traffic() const noexcept { return traffic_; }
    [[nodiscard]] std::uint64_t resubscriptions() const noexcept { return resubscriptions_; }
    /// The "traffic" section of the counters file.
    /// @param used  states that entered the peer table (LinkCounters::used, all senders)
    [[nodiscard]] nlohmann::json json(double t, std::uint64_t used) const;

  private:
    void resubscribe(const std::vector<std::uint32_t>& ids);
    [[nodiscard]] static std::vector<std::string> partitions(const std::vector<std::uint32_t>& ids);
    void count(const mw::Received<msg::AgentState>& r, double now);

    std::uint32_t self_;
    std::uint32_t n_;
    bool secured_ = false;
    std::optional<InterestTracker> tracker_;
    OpenStateReader open_;
    std::unique_ptr<mw::Reader<msg::AgentState>> reader_;
    std::vector<std::uint32_t> subscribed_;  ///< the agents whose partitions reader_ reads
    std::optional<std::vector<std::uint32_t>> pending_;      ///< deferred re-subscription
    std::unique_ptr<mw::Reader<msg::AgentState>> previous_;  ///< during a re-subscription
    std::chrono::steady_clock::time_point previous_until_{};
    std::vector<std::uint64_t> last_seq_;  ///< per sender, for duplicates of two readers
    std::unique_ptr<mw::Writer<msg::Beacon>> beacon_out_;
    std::unique_ptr<mw::Reader<msg::Beacon>> beacon_in_;
    std::vector<mw::Received<msg::Beacon>> beacons_;
    std::vector<bool> beacon_seen_;
    std::uint32_t beacon_seen_count_ = 0;
    std::vector<std::uint32_t> used_;
    std::function<void()> on_data_;  ///< the neighbour set of the last step
    Traffic traffic_;
    std::uint64_t resubscriptions_ = 0;
    std::int64_t last_beacon_step_ = -1;
};

}  // namespace swarm::agent
