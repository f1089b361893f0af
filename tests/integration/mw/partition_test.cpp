// DDS partitions across vendors (issue 14: interest management filters at the writer by
// partition): for each vendor pair, a reader on partition "agent/1" receives the writer of
// "agent/1" and nothing of "agent/2"; a reader on {"", "*"} (supervisor, recorder) receives
// every writer, the default partition's too; and a reader re-created on another partition (how
// an agent changes its interest set, since Cyclone 0.10 refuses a partition change in place)
// receives the new partition's writer, after a delay this test prints.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <thread>

#include "swarm/mw/participant.hpp"

namespace swarm::mw {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Pair {
    Vendor writer;
    Vendor reader;
    std::uint32_t domain;  // mw range 10-29: 24-27
};

std::string pair_name(const ::testing::TestParamInfo<Pair>& i) {
    return std::string(vendor_name(i.param.writer)) + "_to_" +
           std::string(vendor_name(i.param.reader));
}

bool eventually(const std::function<bool()>& done, std::chrono::milliseconds limit = 10s) {
    const auto end = Clock::now() + limit;
    while (Clock::now() < end) {
        if (done()) return true;
        std::this_thread::sleep_for(5ms);
    }
    return done();
}

msg::AgentState state(std::uint32_t id, std::uint64_t seq) {
    msg::AgentState s{};
    s.id = id;
    s.seq = seq;
    s.step = seq;
    s.t = 0.02 * static_cast<double>(seq);
    return s;
}

class Partitions : public ::testing::TestWithParam<Pair> {
  protected:
    void SetUp() override {
        const Pair& p = GetParam();
        pub_ = make_participant({p.writer, p.domain, "part_pub", {}, {}});
        sub_ = make_participant({p.reader, p.domain, "part_sub", {}, {}});
        topic_ = std::string("it_partition_") +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name();
        topic_ = topic_.substr(0, topic_.find('/'));
    }
    std::unique_ptr<Writer<msg::AgentState>> writer(std::vector<std::string> partitions) {
        return pub_->writer<msg::AgentState>(topic_, "state", partitions);
    }
    std::unique_ptr<Reader<msg::AgentState>> reader(std::vector<std::string> partitions) {
        return sub_->reader<msg::AgentState>(topic_, "state_record", partitions);
    }
    /// Writes one sample per writer every 10 ms for `d`, counting what r takes by id.
    std::map<std::uint32_t, int> exchange(
        const std::vector<std::pair<std::uint32_t, Writer<msg::AgentState>*>>& writers,
        Reader<msg::AgentState>& r, std::chrono::milliseconds d) {
        std::map<std::uint32_t, int> got;
        std::vector<Received<msg::AgentState>> buf;
        const auto end = Clock::now() + d;
        std::uint64_t seq = 0;
        while (Clock::now() < end) {
            ++seq;
            for (auto& [id, w] : writers) (void)w->write(state(id, seq));
            std::this_thread::sleep_for(10ms);
            buf.clear();
            r.take(buf);
            for (const auto& x : buf) ++got[x.data.id];
        }
        return got;
    }

    std::unique_ptr<Participant> pub_, sub_;
    std::string topic_;
};

TEST_P(Partitions, ReaderReceivesOnlyItsPartitions) {
    auto w1 = writer({"agent/1"});
    auto w2 = writer({"agent/2"});
    auto r = reader({"agent/1"});
    ASSERT_TRUE(eventually([&] { return w1->matched() > 0 && r->matched() > 0; }));
    // Let discovery settle so that a wrong match of w2 would show.
    std::this_thread::sleep_for(300ms);
    EXPECT_EQ(r->matched(), 1) << "the reader matched the other partition's writer";
    EXPECT_EQ(w2->matched(), 0) << "agent/2's writer matched a reader of agent/1";
    const auto got = exchange({{1, w1.get()}, {2, w2.get()}}, *r, 500ms);
    EXPECT_GT(got.count(1) ? got.at(1) : 0, 20);
    EXPECT_EQ(got.count(2), 0u) << "received " << got.at(2) << " samples of agent/2";
}

TEST_P(Partitions, WildcardReaderReceivesEveryPartitionAndTheDefault) {
    auto w1 = writer({"agent/1"});
    auto w2 = writer({"agent/2"});
    auto w0 = writer({});  // default partition: the supervisor's relay, an old agent
    auto r = reader({"", "*"});
    ASSERT_TRUE(eventually([&] { return r->matched() >= 3; })) << r->matched();
    const auto got = exchange({{0, w0.get()}, {1, w1.get()}, {2, w2.get()}}, *r, 500ms);
    for (std::uint32_t id : {0u, 1u, 2u}) {
        EXPECT_GT(got.count(id) ? got.at(id) : 0, 20) << "writer " << id;
    }
}

TEST_P(Partitions, RecreatedReaderMatchesTheNewPartition) {
    auto w1 = writer({"agent/1"});
    auto w2 = writer({"agent/2"});
    auto r = reader({"agent/1"});
    ASSERT_TRUE(eventually([&] { return r->matched() > 0; }));
    // Make before break: the new reader first, then the old one goes.
    const auto t0 = Clock::now();
    auto fresh = reader({"agent/2", "agent/3"});
    r.reset();
    std::vector<Received<msg::AgentState>> buf;
    std::uint64_t seq = 0;
    const bool arrived = eventually(
        [&] {
            ++seq;
            (void)w1->write(state(1, seq));
            (void)w2->write(state(2, seq));
            fresh->take(buf);
            for (const auto& x : buf) {
                if (x.data.id == 2) return true;
            }
            return false;
        },
        5s);
    ASSERT_TRUE(arrived) << "no sample of agent/2 on the re-created reader";
    std::printf("[ partition ] %s: first sample on the re-created reader after %.1f ms\n",
                pair_name({GetParam(), 0}).c_str(),
                std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    for (const auto& x : buf) EXPECT_NE(x.data.id, 1u) << "agent/1 reached the new reader";
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, Partitions,
                         ::testing::Values(Pair{Vendor::kFastDds, Vendor::kFastDds, 24},
                                           Pair{Vendor::kCycloneDds, Vendor::kCycloneDds, 25},
                                           Pair{Vendor::kFastDds, Vendor::kCycloneDds, 26},
                                           Pair{Vendor::kCycloneDds, Vendor::kFastDds, 27}),
                         pair_name);

}  // namespace
}  // namespace swarm::mw
