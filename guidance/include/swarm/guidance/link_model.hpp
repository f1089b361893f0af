#pragma once
// Per directed link impairment model, applied at the receiver before a sample enters the peer
// table (distributed agent) or the neighbour set (in-process engine), by the same code.
// Every decision is a pure function of (seed, sender, receiver, sequence number[, step]) so it
// does not depend on timing or scheduling.

#include <cstdint>
#include <limits>
#include <string>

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

}  // namespace swarm::guidance
