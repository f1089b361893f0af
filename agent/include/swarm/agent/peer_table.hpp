#pragma once
// The agent's view of its peers: the latest accepted state of each peer, by id (pure, no DDS).
//
// Rules (docs/agent.md "Peer table"):
//  - A sample is validated first (validate_peer_state): an id outside [0, agent_count), the own
//    id, a non-finite field, or a position/velocity beyond the configured bounds is rejected.
//  - An entry is never overwritten by an older sample: a sample whose seq is not greater than
//    the entry's seq, or whose time t is smaller than the entry's t, is rejected.
//  - A sample whose time t is more than max_future ahead of the local time is rejected: its t
//    could otherwise hold the entry (every real sample "older") and never expire.
//  - An entry expires when its state time t is more than stale_timeout behind the local time.
//    After expiry any sample of that peer is accepted again (a restarted peer with seq 0).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace swarm::agent {

/// A peer's state as received (the domain fields of msg::AgentState, Eigen-typed).
struct PeerState {
    std::uint32_t id = 0;                                  ///< agent id
    std::uint64_t seq = 0;                                 ///< per-writer sequence number
    std::uint64_t step = 0;                                ///< simulation step index of the state
    double t = 0.0;                                        ///< simulation time of the state [s]
    Eigen::Vector3d position = Eigen::Vector3d::Zero();    ///< world frame [m]
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();    ///< world frame [m/s]
    Eigen::Vector3d euler = Eigen::Vector3d::Zero();       ///< roll, pitch, yaw [rad]
    Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();  ///< p, q, r body FRD [rad/s]
    std::uint32_t phase = 0;                               ///< phase index the peer is applying
    std::uint32_t neighbours = 0;                          ///< neighbours the peer used [-]
};

enum class Reject {
    kUnknownId,    ///< id >= agent_count
    kOwnId,        ///< id == own id (a sample claiming to be us)
    kNonFinite,    ///< NaN or inf in t, position, velocity, attitude or rates
    kOutOfBounds,  ///< |position| or |velocity| beyond the bounds, or t < 0
    kOlder,        ///< seq or t not newer than the table entry (duplicate, reordered, replayed)
    kFuture,       ///< t more than max_future ahead of the local time
};
inline constexpr int kRejectKinds = 6;
[[nodiscard]] std::string_view reject_name(Reject r) noexcept;

struct PeerTableConfig {
    std::uint32_t self_id = 0;      ///< own agent id
    std::uint32_t agent_count = 0;  ///< ids 0..agent_count-1 are valid
    double stale_timeout = 0.5;     ///< entry lifetime after its state time [s] (>= 0)
    double max_position = 1e6;      ///< bound on |position| [m]
    double max_velocity = 1e3;      ///< bound on |velocity| [m/s]
    /// Largest lead of a sample's t over the local time [s]: peers step ahead by at most the
    /// lockstep window, and realtime clocks agree to well under a second.
    double max_future = 2.0;
};

/// Checks the fields of a sample against the configuration (not against the table).
[[nodiscard]] std::optional<Reject> validate_peer_state(const PeerState& s,
                                                        const PeerTableConfig& config) noexcept;

class PeerTable {
  public:
    struct Entry {
        PeerState state;
        double updated_at = 0.0;  ///< local time the entry was last written [s]
    };

    /// Throws ConfigError if agent_count == 0, self_id >= agent_count or stale_timeout < 0.
    explicit PeerTable(const PeerTableConfig& config);

    /// Validates and, if newer, stores the sample. Returns the reason of a rejection.
    std::optional<Reject> update(const PeerState& s, double now) noexcept;

    /// Removes every entry with now - state.t > stale_timeout. Returns the ids removed.
    std::vector<std::uint32_t> expire(double now) noexcept;

    /// Removes the entry of a peer (interest management: it left the interest set). Returns
    /// true if there was one.
    bool erase(std::uint32_t id) noexcept;

    /// The entry of a peer, if present.
    [[nodiscard]] const Entry* find(std::uint32_t id) const noexcept;
    /// Entries present, in ascending id.
    [[nodiscard]] std::vector<const Entry*> entries() const;
    [[nodiscard]] std::size_t size() const noexcept { return size_; }
    [[nodiscard]] const PeerTableConfig& config() const noexcept { return config_; }

  private:
    PeerTableConfig config_;
    std::vector<std::optional<Entry>> slots_;  ///< indexed by id
    std::size_t size_ = 0;
};

}  // namespace swarm::agent
