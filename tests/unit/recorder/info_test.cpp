// Recording summary: sequence gap analysis against brute force, and per topic/writer counts.
#include "swarm/recorder/info.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "test_util.hpp"

namespace swarm::recorder {
namespace {

using test::make_message;

TEST(SequenceGaps, MatchBruteForceOnRandomLossAndDuplicates) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 50; ++trial) {
        const std::uint64_t first = rng() % 100;
        const std::uint64_t n = 1 + rng() % 400;
        std::vector<std::uint64_t> seqs;
        for (std::uint64_t s = first; s < first + n; ++s) {
            const auto roll = rng() % 10;
            if (roll == 0) continue;  // lost
            seqs.push_back(s);
            if (roll == 1) seqs.push_back(s);  // duplicated
        }
        if (seqs.empty()) continue;
        std::shuffle(seqs.begin(), seqs.end(), rng);
        const WriterSummary w = analyze_sequences(seqs);

        std::set<std::uint64_t> unique(seqs.begin(), seqs.end());
        const std::uint64_t lo = *unique.begin(), hi = *unique.rbegin();
        std::uint64_t missing = 0, ranges = 0;
        bool in_gap = false;
        for (std::uint64_t s = lo; s <= hi; ++s) {
            const bool absent = !unique.count(s);
            missing += absent;
            if (absent && !in_gap) ++ranges;
            in_gap = absent;
        }
        EXPECT_EQ(w.count, seqs.size());
        EXPECT_EQ(w.first_seq, lo);
        EXPECT_EQ(w.last_seq, hi);
        EXPECT_EQ(w.missing, missing);
        EXPECT_EQ(w.gap_count, ranges);
        EXPECT_EQ(w.duplicates, seqs.size() - unique.size());
        std::uint64_t listed = 0;
        for (const auto& [a, b] : w.gaps) {
            ASSERT_LE(a, b);
            for (std::uint64_t s = a; s <= b; ++s) {
                ASSERT_FALSE(unique.count(s)) << s << " listed as missing but present";
            }
            listed += b - a + 1;
        }
        if (ranges <= kMaxListedGaps) {
            EXPECT_EQ(listed, missing);
        }
    }
}

TEST(Summary, CountsTopicsWritersRatesAndGaps) {
    test::ScratchDir dir("summary");
    const std::string path = dir.file("a.swrec");
    {
        auto w = open_writer(path);
        w->set_metadata(meta::kVendor, "cyclonedds");
        std::vector<SerializedMessage> v;
        // Two state writers at 50 Hz for 2 s; writer 2 loses seq 10..12 and 40.
        for (std::uint64_t k = 1; k <= 101; ++k) {
            const std::int64_t t = 1'000'000'000 + static_cast<std::int64_t>(k - 1) * 20'000'000;
            v.push_back(make_message("swarm_state", 1, k, t));
            if ((k < 10 || k > 12) && k != 40)
                v.push_back(make_message("swarm_state", 2, k, t + 5));
        }
        v.push_back(make_message("swarm_command", 9, 1, 1'500'000'000));
        w->write(v);
    }
    auto r = open_reader(path);
    const auto s = summarize(*r, path);
    EXPECT_TRUE(s.closed_cleanly);
    EXPECT_EQ(s.message_count, 101U + 97U + 1U);
    EXPECT_EQ(s.start_ns, 1'000'000'000);
    EXPECT_NEAR(s.duration_s, 2.0, 1e-6);
    ASSERT_EQ(s.topics.size(), 2U);
    const auto& state = s.topics[1];
    EXPECT_EQ(state.info.name, "swarm_state");
    EXPECT_EQ(state.writers, 2U);
    EXPECT_NEAR(state.rate_hz, (198.0 - 1.0) / 2.0, 0.1);
    ASSERT_EQ(s.writers.size(), 3U);
    std::uint64_t missing = 0;
    for (const auto& w : s.writers) missing += w.missing;
    EXPECT_EQ(missing, 4U);
    const auto& w2 = *std::find_if(s.writers.begin(), s.writers.end(), [](const auto& w) {
        return w.topic == "swarm_state" && w.guid == test::make_guid(2);
    });
    ASSERT_EQ(w2.gaps.size(), 2U);
    EXPECT_EQ(w2.gaps[0], std::make_pair(std::uint64_t{10}, std::uint64_t{12}));
    EXPECT_EQ(w2.gaps[1], std::make_pair(std::uint64_t{40}, std::uint64_t{40}));

    const auto j = to_json(s);
    EXPECT_EQ(j["message_count"], s.message_count);
    EXPECT_EQ(j["metadata"]["run.vendor"], "cyclonedds");
    EXPECT_EQ(j["writers"].size(), 3U);
    const std::string text = to_text(s);
    EXPECT_NE(text.find("swarm_state"), std::string::npos);
    EXPECT_NE(text.find("10-12 40"), std::string::npos) << text;
}

}  // namespace
}  // namespace swarm::recorder
