#pragma once
// Per directed link impairment model, applied at the receiver before a sample enters the peer
// table (distributed agent) or the neighbour set (in-process engine), by the same code.
// Every decision is a pure function of (seed, sender, receiver, sequence number[, step]) so it
// does not depend on timing or scheduling.

#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

namespace swarm::guidance {

enum class LatencyDistribution { kUniform, kNormal, kExponential };

/// Scenario section `network.links` (all fields have defaults = an ideal link).
struct LinkConfig {
    // Loss ------------------------------------------------------------------------------------
    double loss = 0.0;  ///< Bernoulli loss probability per sample [0, 1]
    /// Gilbert-Elliott burst loss (used when enabled): two-state Markov chain per link.
    bool gilbert_elliott = false;
    double ge_p_good_to_bad = 0.0;  ///< P(good -> bad) per sample [0, 1]
    double ge_p_bad_to_good = 1.0;  ///< P(bad -> good) per sample [0, 1]
    double ge_loss_good = 0.0;      ///< loss probability in the good state [0, 1]
    double ge_loss_bad = 1.0;       ///< loss probability in the bad state [0, 1]
    /// Range-dependent loss: extra loss rising linearly from 0 at range_loss_start to 1 at
    /// range_loss_end [m]; disabled when range_loss_end <= 0.
    double range_loss_start = 0.0;
    double range_loss_end = 0.0;
    // Latency ---------------------------------------------------------------------------------
    double latency = 0.0;  ///< fixed latency [s] >= 0
    double jitter = 0.0;   ///< jitter scale [s] >= 0 (uniform: [0, jitter]; normal: sigma,
                           ///< truncated at 0; exponential: mean)
    LatencyDistribution jitter_distribution = LatencyDistribution::kUniform;
};

/// Parses "uniform" | "normal" | "exponential"; throws ConfigError otherwise.
LatencyDistribution parse_latency_distribution(const std::string& name);

/// Counter-based random numbers: splitmix64 mixing of a key, no state. Every draw of the link
/// model is u = uniform01(hash_key(seed, sender, receiver, seq, stream)).
[[nodiscard]] std::uint64_t splitmix64(std::uint64_t x) noexcept;
[[nodiscard]] std::uint64_t hash_key(std::uint64_t seed, std::uint32_t sender,
                                     std::uint32_t receiver, std::uint64_t seq,
                                     std::uint64_t stream) noexcept;
/// The top 53 bits of h as a double in [0, 1).
[[nodiscard]] double uniform01(std::uint64_t h) noexcept;

/// Outcome of one sample on one directed link.
struct LinkDecision {
    bool dropped = false;  ///< lost on the link (never delivered)
    double latency = 0.0;  ///< delay before the sample may be used [s] >= 0 (0 if dropped)
};

/// The impairment model of one scenario (all directed links share the configuration; each link
/// has its own random streams). Definitions (docs/agent.md):
///  - Bernoulli: dropped with probability `loss`.
///  - Gilbert-Elliott: a two-state Markov chain per link indexed by the sender's sequence number
///    n: P(G->B) = ge_p_good_to_bad, P(B->G) = ge_p_bad_to_good per sample; loss probability
///    ge_loss_good / ge_loss_bad in the state. So the chain state of seq n is a pure function
///    of (seed, link, n), it restarts from its stationary distribution at every multiple of
///    kGeBlock (bounded cost for any seq, also for hostile ones).
///  - Range: extra loss probability clamp((d - start) / (end - start), 0, 1), d = sender-receiver
///    distance [m].
///  - The three loss mechanisms draw independently; a sample is lost if any of them drops it.
///  - Latency = max(0, latency + J), J ~ U[0, jitter], N(0, jitter^2) or Exp(mean jitter).
class LinkModel {
  public:
    static constexpr std::uint64_t kGeBlock = 4096;  ///< GE chain restart period [samples]

    /// Validates config (throws ConfigError naming network.links.<field> and its range).
    LinkModel(const LinkConfig& config, std::uint64_t seed);

    /// Decision for sample `seq` from `sender` to `receiver` at distance `range` [m] (a
    /// non-finite range counts as beyond range_loss_end). Deterministic in (seed, sender,
    /// receiver, seq, range); the per-link GE cache only saves work.
    [[nodiscard]] LinkDecision decide(std::uint32_t sender, std::uint32_t receiver,
                                      std::uint64_t seq, double range) noexcept;

    /// Gilbert-Elliott state of sample seq on the link: true = bad.
    [[nodiscard]] bool ge_bad(std::uint32_t sender, std::uint32_t receiver,
                              std::uint64_t seq) noexcept;

    /// True if no configured mechanism can drop or delay a sample.
    [[nodiscard]] bool ideal() const noexcept { return ideal_; }
    [[nodiscard]] const LinkConfig& config() const noexcept { return config_; }
    [[nodiscard]] std::uint64_t seed() const noexcept { return seed_; }

    /// Stationary probability of the bad state, p_gb / (p_gb + p_bg) (0 if both are 0).
    [[nodiscard]] double ge_stationary_bad() const noexcept;

  private:
    struct GeCursor {
        std::uint64_t seq = 0;
        bool bad = false;
    };
    LinkConfig config_;
    std::uint64_t seed_;
    bool ideal_ = true;
    std::unordered_map<std::uint64_t, GeCursor> ge_cursor_;  ///< key: sender << 32 | receiver
};

/// Validates a link configuration; throws ConfigError naming `where`.<field> and the range.
void validate_link_config(const LinkConfig& config, const std::string& where = "network.links");

}  // namespace swarm::guidance
