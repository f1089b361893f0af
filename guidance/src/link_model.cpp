#include "swarm/guidance/link_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swarm/common/error.hpp"

namespace swarm::guidance {

namespace {

// Independent random streams of one (link, seq) key.
enum Stream : std::uint64_t {
    kStreamBernoulli = 1,
    kStreamGeInit = 2,
    kStreamGeStep = 3,
    kStreamGeLoss = 4,
    kStreamRange = 5,
    kStreamJitterA = 6,
    kStreamJitterB = 7,
};

std::uint64_t link_key(std::uint32_t sender, std::uint32_t receiver) noexcept {
    return (static_cast<std::uint64_t>(sender) << 32) | receiver;
}

void check_probability(double p, const std::string& where, const char* field) {
    if (!(p >= 0.0 && p <= 1.0)) {
        throw ConfigError(where + "." + field + " = " + std::to_string(p) +
                          ": must be a probability in [0, 1]");
    }
}

void check_non_negative(double v, const std::string& where, const char* field) {
    if (!(v >= 0.0 && std::isfinite(v))) {
        throw ConfigError(where + "." + field + " = " + std::to_string(v) +
                          ": must be finite and >= 0");
    }
}

}  // namespace

LatencyDistribution parse_latency_distribution(const std::string& name) {
    if (name == "uniform") return LatencyDistribution::kUniform;
    if (name == "normal") return LatencyDistribution::kNormal;
    if (name == "exponential") return LatencyDistribution::kExponential;
    throw ConfigError("network.links.jitter_distribution: unknown value '" + name +
                      "' (allowed: uniform, normal, exponential)");
}

std::uint64_t splitmix64(std::uint64_t x) noexcept {
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

std::uint64_t hash_key(std::uint64_t seed, std::uint32_t sender, std::uint32_t receiver,
                       std::uint64_t seq, std::uint64_t stream) noexcept {
    // Chained mixing: each word passes through the full avalanche before the next is added, so
    // keys that differ in one word give unrelated outputs.
    std::uint64_t h = splitmix64(seed);
    h = splitmix64(h ^ link_key(sender, receiver));
    h = splitmix64(h ^ seq);
    return splitmix64(h ^ stream);
}

double uniform01(std::uint64_t h) noexcept { return static_cast<double>(h >> 11) * 0x1.0p-53; }

void validate_link_config(const LinkConfig& c, const std::string& where) {
    check_probability(c.loss, where, "loss");
    check_probability(c.ge_p_good_to_bad, where, "ge_p_good_to_bad");
    check_probability(c.ge_p_bad_to_good, where, "ge_p_bad_to_good");
    check_probability(c.ge_loss_good, where, "ge_loss_good");
    check_probability(c.ge_loss_bad, where, "ge_loss_bad");
    check_non_negative(c.range_loss_start, where, "range_loss_start");
    if (!std::isfinite(c.range_loss_end)) {
        throw ConfigError(where + ".range_loss_end: must be finite");
    }
    if (c.range_loss_end > 0.0 && c.range_loss_end <= c.range_loss_start) {
        throw ConfigError(where + ".range_loss_end = " + std::to_string(c.range_loss_end) +
                          ": must be > range_loss_start = " + std::to_string(c.range_loss_start) +
                          " (or <= 0 to disable range-dependent loss)");
    }
    check_non_negative(c.latency, where, "latency");
    check_non_negative(c.jitter, where, "jitter");
}

LinkModel::LinkModel(const LinkConfig& config, std::uint64_t seed) : config_(config), seed_(seed) {
    validate_link_config(config_);
    const bool ge_can_drop =
        config_.gilbert_elliott &&
        (config_.ge_loss_good > 0.0 || (config_.ge_loss_bad > 0.0 && ge_stationary_bad() > 0.0));
    ideal_ = config_.loss == 0.0 && !ge_can_drop && config_.range_loss_end <= 0.0 &&
             config_.latency == 0.0 && config_.jitter == 0.0;
}

double LinkModel::ge_stationary_bad() const noexcept {
    const double sum = config_.ge_p_good_to_bad + config_.ge_p_bad_to_good;
    return sum > 0.0 ? config_.ge_p_good_to_bad / sum : 0.0;
}

bool LinkModel::ge_bad(std::uint32_t sender, std::uint32_t receiver, std::uint64_t seq) noexcept {
    const std::uint64_t block_start = seq - seq % kGeBlock;
    GeCursor& cur = ge_cursor_[link_key(sender, receiver)];
    if (cur.seq > seq || cur.seq < block_start) {
        // Restart the chain at the block start from its stationary distribution.
        cur.seq = block_start;
        cur.bad = uniform01(hash_key(seed_, sender, receiver, block_start, kStreamGeInit)) <
                  ge_stationary_bad();
    }
    while (cur.seq < seq) {
        ++cur.seq;
        const double u = uniform01(hash_key(seed_, sender, receiver, cur.seq, kStreamGeStep));
        cur.bad = cur.bad ? !(u < config_.ge_p_bad_to_good) : (u < config_.ge_p_good_to_bad);
    }
    return cur.bad;
}

LinkDecision LinkModel::decide(std::uint32_t sender, std::uint32_t receiver, std::uint64_t seq,
                               double range) noexcept {
    LinkDecision d;
    if (ideal_) return d;
    const auto draw = [&](std::uint64_t stream) {
        return uniform01(hash_key(seed_, sender, receiver, seq, stream));
    };
    if (config_.loss > 0.0 && draw(kStreamBernoulli) < config_.loss) d.dropped = true;
    if (config_.gilbert_elliott) {
        const double p = ge_bad(sender, receiver, seq) ? config_.ge_loss_bad : config_.ge_loss_good;
        if (draw(kStreamGeLoss) < p) d.dropped = true;
    }
    if (config_.range_loss_end > 0.0) {
        const double span = config_.range_loss_end - config_.range_loss_start;
        const double p = std::isfinite(range)
                             ? std::clamp((range - config_.range_loss_start) / span, 0.0, 1.0)
                             : 1.0;
        if (draw(kStreamRange) < p) d.dropped = true;
    }
    if (d.dropped) return d;

    double jitter = 0.0;
    if (config_.jitter > 0.0) {
        const double ua = draw(kStreamJitterA);
        switch (config_.jitter_distribution) {
            case LatencyDistribution::kUniform:
                jitter = config_.jitter * ua;
                break;
            case LatencyDistribution::kNormal: {
                // Box-Muller; 1 - ua is in (0, 1], so the log is finite.
                const double ub = draw(kStreamJitterB);
                jitter = config_.jitter * std::sqrt(-2.0 * std::log(1.0 - ua)) *
                         std::cos(2.0 * std::numbers::pi * ub);
                break;
            }
            case LatencyDistribution::kExponential:
                jitter = -config_.jitter * std::log(1.0 - ua);
                break;
        }
    }
    d.latency = std::max(0.0, config_.latency + jitter);
    return d;
}

}  // namespace swarm::guidance
