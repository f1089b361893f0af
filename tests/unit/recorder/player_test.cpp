// Replay timing with an injected clock: publish times equal the recorded reception offsets
// divided by the rate; begin/end/topics select; loop restarts; stop ends.
#include "swarm/recorder/player.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.hpp"

namespace swarm::recorder {
namespace {

using test::make_message;

struct Fixture {
    test::ScratchDir dir{"player"};
    std::string path = dir.file("a.swrec");
    std::vector<SerializedMessage> msgs;  // in reception order
    std::unique_ptr<StorageReader> reader;

    Fixture() {
        std::mt19937 rng(5);
        std::int64_t t = 1'700'000'000'000'000'000;
        for (std::uint64_t k = 1; k <= 300; ++k) {
            t += 1'000'000 + static_cast<std::int64_t>(rng() % 30'000'000);  // 1-31 ms apart
            msgs.push_back(make_message(k % 4 == 0 ? "swarm_clock" : "swarm_state",
                                        static_cast<std::uint8_t>(k % 4), k, t));
        }
        auto w = open_writer(path);
        w->write(msgs);
        w->close();
        reader = open_reader(path);
    }
};

struct Published {
    std::int64_t at_ns;
    SerializedMessage m;
};

std::vector<Published> run(const Fixture& f, const PlayOptions& o, ManualClock& clock) {
    std::vector<Published> out;
    play(*f.reader, o, clock, [&](const SerializedMessage& m) {
        out.push_back({clock.now_ns(), m});
        return true;
    });
    return out;
}

TEST(Player, PublishesAtRecordedOffsetsScaledByRate) {
    Fixture f;
    for (const double rate : {1.0, 4.0, 0.5}) {
        ManualClock clock(5'000'000'000);
        PlayOptions o;
        o.rate = rate;
        const auto got = run(f, o, clock);
        ASSERT_EQ(got.size(), f.msgs.size());
        const std::int64_t t0 = f.msgs.front().reception_timestamp_ns;
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i].m.payload, f.msgs[i].payload);
            EXPECT_EQ(got[i].m.writer_seq, f.msgs[i].writer_seq);
            const double want =
                5e9 + static_cast<double>(f.msgs[i].reception_timestamp_ns - t0) / rate;
            EXPECT_NEAR(static_cast<double>(got[i].at_ns), want, 1.0) << "rate " << rate;
        }
    }
}

TEST(Player, BeginEndAndTopicsSelect) {
    Fixture f;
    ManualClock clock;
    PlayOptions o;
    o.begin_s = 1.0;
    o.end_s = 3.0;
    o.topics = {"swarm_clock"};
    const auto got = run(f, o, clock);
    const std::int64_t t0 = f.msgs.front().reception_timestamp_ns;
    std::vector<const SerializedMessage*> want;
    for (const auto& m : f.msgs) {
        const std::int64_t off = m.reception_timestamp_ns - t0;
        if (m.topic == "swarm_clock" && off >= 1'000'000'000 && off <= 3'000'000'000) {
            want.push_back(&m);
        }
    }
    ASSERT_FALSE(want.empty());
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].m.writer_seq, want[i]->writer_seq);
        // Time is measured from the first selected message.
        EXPECT_EQ(got[i].at_ns - got[0].at_ns,
                  want[i]->reception_timestamp_ns - want[0]->reception_timestamp_ns);
    }
}

TEST(Player, LoopRestartsAfterTheLastMessageUntilStopped) {
    Fixture f;
    ManualClock clock;
    PlayOptions o;
    o.loop = true;
    o.rate = 2.0;
    std::size_t n = 0;
    std::vector<std::int64_t> times;
    o.stop = [&] { return n >= 2 * f.msgs.size() + 10; };
    const auto stats = play(*f.reader, o, clock, [&](const SerializedMessage&) {
        ++n;
        times.push_back(clock.now_ns());
        return n % 50 != 0;  // some refusals are counted, not fatal
    });
    EXPECT_TRUE(stats.stopped);
    EXPECT_EQ(stats.loops, 2U);
    EXPECT_EQ(stats.published + stats.failed, n);
    EXPECT_EQ(stats.failed, n / 50);
    const std::size_t m = f.msgs.size();
    // The second pass starts when the first ended and repeats its timing.
    EXPECT_EQ(times[m], times[m - 1]);
    for (std::size_t i = 1; i < m; ++i) {
        EXPECT_EQ(times[m + i] - times[m], times[i] - times[0]);
    }
}

TEST(Player, StopsWhileWaitingForALateMessage) {
    test::ScratchDir dir("player_stop");
    const std::string path = dir.file("gap.swrec");
    {
        auto w = open_writer(path);
        std::vector<SerializedMessage> v{make_message("swarm_state", 1, 1, 0),
                                         make_message("swarm_state", 1, 2, 3'600'000'000'000)};
        w->write(v);
    }
    auto r = open_reader(path);
    ManualClock clock;
    PlayOptions o;
    o.stop = [&] { return clock.now_ns() > 1'000'000'000; };
    std::size_t n = 0;
    const auto stats = play(*r, o, clock, [&](const SerializedMessage&) { return ++n > 0; });
    EXPECT_TRUE(stats.stopped);
    EXPECT_EQ(n, 1U);
    EXPECT_LT(clock.now_ns(), 2'000'000'000) << "the stop was not polled while waiting";
}

// A burst (many messages at one reception time, as a lockstep recording holds) is spread out
// to max_rate; the messages after it keep their recorded times once the replay caught up.
TEST(Player, MaxRateSpreadsABurstAndCatchesUp) {
    test::ScratchDir dir("player_burst");
    const std::string path = dir.file("burst.swrec");
    std::vector<SerializedMessage> msgs;
    const std::int64_t t0 = 1'700'000'000'000'000'000;
    for (std::uint64_t k = 1; k <= 100; ++k) {
        msgs.push_back(make_message("swarm_state", static_cast<std::uint8_t>(k % 3), k, t0));
    }
    msgs.push_back(make_message("swarm_state", 0, 101, t0 + 1'000'000'000));  // 1 s later
    {
        auto w = open_writer(path);
        w->write(msgs);
        w->close();
    }
    auto reader = open_reader(path);
    ManualClock clock(0);
    PlayOptions o;
    o.max_rate = 1000.0;  // 1 ms apart
    std::vector<std::int64_t> at;
    const auto stats = play(*reader, o, clock, [&](const SerializedMessage&) {
        at.push_back(clock.now_ns());
        return true;
    });
    ASSERT_EQ(at.size(), 101U);
    EXPECT_EQ(stats.paced, 99U);
    for (std::size_t i = 1; i < 100; ++i) EXPECT_EQ(at[i] - at[i - 1], 1'000'000) << i;
    EXPECT_EQ(at[100], 1'000'000'000) << "the message after the burst keeps its time";
    // Without a limit the burst goes out at once.
    ManualClock c2(0);
    PlayOptions unlimited;
    std::vector<std::int64_t> at2;
    (void)play(*reader, unlimited, c2, [&](const SerializedMessage&) {
        at2.push_back(c2.now_ns());
        return true;
    });
    EXPECT_EQ(at2[99], 0);
}

TEST(Player, RejectsBadOptions) {
    PlayOptions o;
    o.rate = 0.0;
    EXPECT_THROW(validate(o), ConfigError);
    o.rate = -1.0;
    EXPECT_THROW(validate(o), ConfigError);
    o.rate = 1.0;
    o.begin_s = 5.0;
    o.end_s = 2.0;
    EXPECT_THROW(validate(o), ConfigError);
    o.begin_s = -1.0;
    o.end_s.reset();
    EXPECT_THROW(validate(o), ConfigError);
    o.begin_s.reset();
    for (const double bad : {-1.0, 0.5, 2e9, std::nan("")}) {
        o.max_rate = bad;
        EXPECT_THROW(validate(o), ConfigError) << bad;
    }
}

}  // namespace
}  // namespace swarm::recorder
