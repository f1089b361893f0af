// Link impairment model: empirical rates and moments against their definitions, determinism
// independent of call order, and the ideal default.
#include "swarm/guidance/link_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "swarm/common/error.hpp"

namespace swarm::guidance {
namespace {

constexpr std::uint64_t kSeed = 12345;

struct Moments {
    double mean = 0.0;
    double var = 0.0;
};

Moments moments(const std::vector<double>& v) {
    Moments m;
    m.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    for (double x : v) m.var += (x - m.mean) * (x - m.mean);
    m.var /= static_cast<double>(v.size() - 1);
    return m;
}

TEST(LinkModel, DefaultConfigIsAnIdealLink) {
    LinkModel model(LinkConfig{}, kSeed);
    EXPECT_TRUE(model.ideal());
    for (std::uint64_t seq = 0; seq < 10000; ++seq) {
        const LinkDecision d = model.decide(1, 2, seq, 1e9);
        ASSERT_FALSE(d.dropped);
        ASSERT_EQ(d.latency, 0.0);
    }
    LinkConfig ge;  // enabled, but the default chain never leaves the good state
    ge.gilbert_elliott = true;
    LinkModel ge_model(ge, kSeed);
    EXPECT_TRUE(ge_model.ideal());
    for (std::uint64_t seq = 0; seq < 10000; ++seq)
        ASSERT_FALSE(ge_model.decide(3, 4, seq, 0).dropped);
}

TEST(LinkModel, BernoulliLossRateMatchesProbability) {
    for (double p : {0.01, 0.3, 0.9}) {
        LinkConfig c;
        c.loss = p;
        LinkModel model(c, kSeed);
        EXPECT_FALSE(model.ideal());
        const int n = 100000;
        int lost = 0;
        for (int i = 0; i < n; ++i) lost += model.decide(i % 7, 7 + i % 3, i / 21, 0.0).dropped;
        const double rate = static_cast<double>(lost) / n;
        const double sigma = std::sqrt(p * (1.0 - p) / n);
        EXPECT_NEAR(rate, p, 5.0 * sigma) << "p = " << p;
    }
    LinkConfig all;
    all.loss = 1.0;
    LinkModel model(all, kSeed);
    for (std::uint64_t seq = 0; seq < 1000; ++seq) ASSERT_TRUE(model.decide(0, 1, seq, 0).dropped);
}

TEST(LinkModel, DecisionsArePureFunctionsOfSeedLinkAndSequence) {
    LinkConfig c;
    c.loss = 0.2;
    c.gilbert_elliott = true;
    c.ge_p_good_to_bad = 0.05;
    c.ge_p_bad_to_good = 0.3;
    c.latency = 0.02;
    c.jitter = 0.01;
    c.jitter_distribution = LatencyDistribution::kNormal;
    const int n = 10000;
    LinkModel in_order(c, kSeed);
    std::vector<LinkDecision> ref;
    for (int s = 0; s < n; ++s) ref.push_back(in_order.decide(5, 9, s, 3.0));

    // Shuffled order, interleaved with other links, in a fresh model: same decisions.
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::mt19937 rng(7);
    std::shuffle(order.begin(), order.end(), rng);
    LinkModel shuffled(c, kSeed);
    for (int s : order) {
        (void)shuffled.decide(9, 5, s, 3.0);
        const LinkDecision d = shuffled.decide(5, 9, s, 3.0);
        ASSERT_EQ(d.dropped, ref[s].dropped) << "seq " << s;
        ASSERT_EQ(d.latency, ref[s].latency) << "seq " << s;
    }

    // Another seed and the reverse link give different (uncorrelated) decisions.
    LinkModel other_seed(c, kSeed + 1);
    int same_seed_diff = 0, reverse_diff = 0;
    for (int s = 0; s < n; ++s) {
        same_seed_diff += other_seed.decide(5, 9, s, 3.0).dropped != ref[s].dropped;
        reverse_diff += in_order.decide(9, 5, s, 3.0).dropped != ref[s].dropped;
    }
    EXPECT_GT(same_seed_diff, n / 20);
    EXPECT_GT(reverse_diff, n / 20);
}

TEST(LinkModel, GilbertElliottLossRateAndMeanBurstMatchTheory) {
    LinkConfig c;
    c.gilbert_elliott = true;
    c.ge_p_good_to_bad = 0.05;
    c.ge_p_bad_to_good = 0.25;
    c.ge_loss_good = 0.0;
    c.ge_loss_bad = 1.0;
    LinkModel model(c, kSeed);
    const double pi_bad = c.ge_p_good_to_bad / (c.ge_p_good_to_bad + c.ge_p_bad_to_good);
    EXPECT_DOUBLE_EQ(model.ge_stationary_bad(), pi_bad);

    const std::uint64_t n = 400000;
    std::uint64_t lost = 0, bursts = 0;
    bool prev = false;
    for (std::uint64_t s = 0; s < n; ++s) {
        const bool d = model.decide(2, 3, s, 0.0).dropped;
        lost += d;
        bursts += d && !prev;
        prev = d;
    }
    const double rate = static_cast<double>(lost) / static_cast<double>(n);
    const double mean_burst = static_cast<double>(lost) / static_cast<double>(bursts);
    // Loss rate = stationary P(bad); bursts are sojourns in bad, geometric with mean 1/p_bg.
    // Tolerances: ~5 standard errors (samples are correlated: variance x (1+rho)/(1-rho)).
    EXPECT_NEAR(rate, pi_bad, 0.01);
    EXPECT_NEAR(mean_burst, 1.0 / c.ge_p_bad_to_good, 0.2);
    // A Bernoulli link of the same rate has mean burst 1/(1-p) ~ 1.2: the bursts are real.
    EXPECT_GT(mean_burst, 2.0 / (1.0 - pi_bad));
}

TEST(LinkModel, GilbertElliottStateIsReproducibleInAnyOrderAndBoundedForHugeSeq) {
    LinkConfig c;
    c.gilbert_elliott = true;
    c.ge_p_good_to_bad = 0.1;
    c.ge_p_bad_to_good = 0.2;
    LinkModel a(c, 99), b(c, 99);
    std::vector<bool> ref;
    for (std::uint64_t s = 0; s < 3 * LinkModel::kGeBlock; ++s) ref.push_back(a.ge_bad(1, 2, s));
    for (std::uint64_t s = ref.size(); s-- > 0;) ASSERT_EQ(b.ge_bad(1, 2, s), ref[s]) << s;

    // Hostile sequence numbers cost O(kGeBlock) each, not O(seq) (this would never finish).
    for (std::uint64_t s : {~0ULL, ~0ULL / 3, 1ULL << 63, 17ULL}) (void)a.decide(1, 2, s, 0.0);
    EXPECT_EQ(a.ge_bad(1, 2, 5), ref[5]);
}

TEST(LinkModel, RangeDependentLossRisesLinearlyBetweenStartAndEnd) {
    LinkConfig c;
    c.range_loss_start = 10.0;
    c.range_loss_end = 20.0;
    LinkModel model(c, kSeed);
    const int n = 40000;
    for (double range : {0.0, 9.99, 12.5, 15.0, 17.5, 20.0, 50.0}) {
        const double p = std::clamp((range - 10.0) / 10.0, 0.0, 1.0);
        int lost = 0;
        for (int s = 0; s < n; ++s) lost += model.decide(1, 2, s, range).dropped;
        const double rate = static_cast<double>(lost) / n;
        EXPECT_NEAR(rate, p, 5.0 * std::sqrt(p * (1.0 - p) / n) + 1e-12) << "range " << range;
    }
    for (double bad : {std::nan(""), HUGE_VAL}) EXPECT_TRUE(model.decide(1, 2, 0, bad).dropped);
}

std::vector<double> latencies(const LinkConfig& c, int n) {
    LinkModel model(c, kSeed);
    std::vector<double> out;
    for (int s = 0; s < n; ++s) {
        const LinkDecision d = model.decide(4, 1, s, 0.0);
        EXPECT_FALSE(d.dropped);
        EXPECT_GE(d.latency, 0.0);
        out.push_back(d.latency);
    }
    return out;
}

TEST(LinkModel, LatencyMomentsMatchEachJitterDistribution) {
    const int n = 100000;
    LinkConfig c;
    c.latency = 0.05;
    c.jitter = 0.02;

    c.jitter_distribution = LatencyDistribution::kUniform;  // mean L + j/2, var j^2/12
    Moments m = moments(latencies(c, n));
    EXPECT_NEAR(m.mean, 0.05 + 0.01, 5.0 * std::sqrt(0.02 * 0.02 / 12.0 / n));
    EXPECT_NEAR(m.var, 0.02 * 0.02 / 12.0, 0.02 * 0.02 / 12.0 * 0.03);

    c.jitter = 0.01;  // normal: L >= 5 sigma, so the truncation at 0 is invisible
    c.jitter_distribution = LatencyDistribution::kNormal;
    m = moments(latencies(c, n));
    EXPECT_NEAR(m.mean, 0.05, 5.0 * 0.01 / std::sqrt(n));
    EXPECT_NEAR(m.var, 1e-4, 1e-4 * 0.03);

    c.jitter = 0.03;  // exponential: mean L + j, var j^2
    c.jitter_distribution = LatencyDistribution::kExponential;
    m = moments(latencies(c, n));
    EXPECT_NEAR(m.mean, 0.05 + 0.03, 5.0 * 0.03 / std::sqrt(n));
    EXPECT_NEAR(m.var, 0.03 * 0.03, 0.03 * 0.03 * 0.06);

    c.latency = 0.0;  // normal around 0: truncated, never negative, half the mass at 0
    c.jitter_distribution = LatencyDistribution::kNormal;
    const std::vector<double> trunc = latencies(c, n);
    const auto zeros = std::count(trunc.begin(), trunc.end(), 0.0);
    EXPECT_NEAR(static_cast<double>(zeros) / n, 0.5, 0.01);

    LinkConfig fixed;
    fixed.latency = 0.2;
    for (double l : latencies(fixed, 100)) EXPECT_EQ(l, 0.2);
}

TEST(LinkModel, DroppedSamplesCarryNoLatency) {
    LinkConfig c;
    c.loss = 0.5;
    c.latency = 0.1;
    LinkModel model(c, kSeed);
    for (int s = 0; s < 1000; ++s) {
        const LinkDecision d = model.decide(1, 2, s, 0.0);
        EXPECT_EQ(d.latency, d.dropped ? 0.0 : 0.1);
    }
}

TEST(LinkModel, RejectsOutOfRangeConfigurationNamingTheField) {
    const auto expect_error = [](LinkConfig c, const std::string& field) {
        try {
            LinkModel m(c, 1);
            FAIL() << "no error for " << field;
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
        }
    };
    LinkConfig c;
    c.loss = 1.5;
    expect_error(c, "network.links.loss");
    c = {};
    c.ge_p_bad_to_good = -0.1;
    expect_error(c, "ge_p_bad_to_good");
    c = {};
    c.ge_loss_bad = std::nan("");
    expect_error(c, "ge_loss_bad");
    c = {};
    c.range_loss_start = 30.0;
    c.range_loss_end = 20.0;
    expect_error(c, "range_loss_end");
    c = {};
    c.latency = -0.01;
    expect_error(c, "latency");
    c = {};
    c.jitter = HUGE_VAL;
    expect_error(c, "jitter");

    EXPECT_EQ(parse_latency_distribution("exponential"), LatencyDistribution::kExponential);
    EXPECT_THROW((void)parse_latency_distribution("gauss"), ConfigError);
}

}  // namespace
}  // namespace swarm::guidance
