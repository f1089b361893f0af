// Malformed payloads from the wire never crash a reader of either vendor, and valid samples
// written after them still arrive. A raw Fast DDS writer registers the type names of the swarm
// (same key kind) but sends hand-made CDR bytes: truncated, wrong encapsulation, garbage, and a
// ClockGrant whose sequence length is far beyond the payload. (Found with it: an unknown
// encapsulation made fastcdr throw out of Fast DDS's take, leaving the sample at the head of the
// reader history and blocking that reader for good; mw/fastdds wraps deserialize.)
//
// The state case uses the BEST_EFFORT `state` profile, as agents do. With a RELIABLE writer a
// payload that a reader rejects at the packet level is never acknowledged and stalls that
// writer's own stream (Cyclone); the reader itself is unaffected.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <random>
#include <thread>

#include "qos_map.hpp"
#include "swarm/mw/codec.hpp"
#include "swarm/mw/participant.hpp"

namespace swarm::mw {
namespace {

namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

constexpr std::uint32_t kDomain = 16;  // this test's own domain (mw range 10-29)
constexpr std::uint32_t kSeed = 4242;  // garbage payloads

struct RawSample {
    codec::Bytes bytes;  ///< full payload incl. encapsulation header
    std::uint32_t key = 0;
};

// Sends RawSample::bytes verbatim under a swarm type name.
class RawType : public dds::TopicDataType {
  public:
    RawType(std::string_view name, bool keyed) {
        setName(std::string(name).c_str());
        m_typeSize = 4096;
        m_isGetKeyDefined = keyed;
    }
    bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
        const auto* s = static_cast<RawSample*>(data);
        if (s->bytes.size() > payload->max_size) return false;
        std::memcpy(payload->data, s->bytes.data(), s->bytes.size());
        payload->length = static_cast<std::uint32_t>(s->bytes.size());
        payload->encapsulation = CDR_LE;
        return true;
    }
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override {
        return false;
    }
    std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
        return [data] {
            return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size());
        };
    }
    void* createData() override { return new RawSample(); }
    void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
    bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
        // The key hash of a single uint32 key: its big-endian CDR, zero-padded to 16 bytes.
        const std::uint32_t k = static_cast<RawSample*>(data)->key;
        for (int i = 0; i < 16; ++i) handle->value[i] = 0;
        handle->value[0] = static_cast<std::uint8_t>(k >> 24);
        handle->value[1] = static_cast<std::uint8_t>(k >> 16);
        handle->value[2] = static_cast<std::uint8_t>(k >> 8);
        handle->value[3] = static_cast<std::uint8_t>(k);
        return true;
    }
};

class RawWriter {
  public:
    RawWriter(const std::string& topic, std::string_view type, bool keyed, const char* profile) {
        auto* f = dds::DomainParticipantFactory::get_instance();
        EXPECT_EQ(f->load_XML_profiles_file(qos::config_file(qos::kFastDdsConfigFile)),
                  ReturnCode::RETCODE_OK);
        dds::DomainParticipantQos pq;
        EXPECT_EQ(
            f->get_participant_qos_from_profile(std::string(qos::kFastDdsParticipantProfile), pq),
            ReturnCode::RETCODE_OK);
        participant_ = f->create_participant(kDomain, pq);
        dds::TypeSupport ts(new RawType(type, keyed));
        ts->auto_fill_type_information(false);
        ts->auto_fill_type_object(false);
        ts.register_type(participant_);
        auto* t = participant_->create_topic(topic, std::string(type), dds::TOPIC_QOS_DEFAULT);
        auto* pub = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
        writer_ = pub->create_datawriter(t, fastdds::writer_qos(qos::profile(profile)));
    }
    ~RawWriter() {
        participant_->delete_contained_entities();
        dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }
    RawWriter(const RawWriter&) = delete;
    RawWriter& operator=(const RawWriter&) = delete;

    bool ok() const { return writer_ != nullptr; }
    int matched() const {
        dds::PublicationMatchedStatus st;
        writer_->get_publication_matched_status(st);
        return st.current_count;
    }
    void write(codec::Bytes bytes, std::uint32_t key) {
        RawSample s{std::move(bytes), key};
        writer_->write(&s);
    }

  private:
    using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
    dds::DomainParticipant* participant_ = nullptr;
    dds::DataWriter* writer_ = nullptr;
};

template <class T>
bool wait_match(const T& a, const Reader<msg::AgentState>& r) {
    for (int i = 0; i < 500; ++i) {
        if (a.matched() > 0 && r.matched() > 0) return true;
        std::this_thread::sleep_for(10ms);
    }
    return false;
}

std::vector<codec::Bytes> malformed(codec::Bytes valid) {
    std::mt19937 rng(kSeed);
    std::vector<codec::Bytes> out;
    out.push_back(codec::Bytes(valid.begin(), valid.begin() + 4));   // header only
    out.push_back(codec::Bytes(valid.begin(), valid.begin() + 10));  // truncated mid-field
    codec::Bytes xcdr2 = valid;
    xcdr2[1] = 0x07;  // PL_CDR2_LE: not what a @final XCDR1 reader expects
    out.push_back(xcdr2);
    for (int i = 0; i < 5; ++i) {
        codec::Bytes g(4 + rng() % 300);
        for (auto& b : g) b = static_cast<std::uint8_t>(rng());
        out.push_back(g);
    }
    return out;
}

class Hostile : public ::testing::TestWithParam<Vendor> {};

TEST_P(Hostile, MalformedStatesNeverCrashAndValidOnesStillArrive) {
    auto p = make_participant({GetParam(), kDomain, "hostile_reader", {}, {}});
    const std::string topic = "hostile_state_" + std::string(vendor_name(GetParam()));
    auto r = p->reader<msg::AgentState>(topic, "state");
    RawWriter raw(topic, codec::kStateType, true, "state");
    ASSERT_TRUE(raw.ok());
    ASSERT_TRUE(wait_match(raw, *r));
    msg::AgentState good;
    good.id = 31337;
    good.seq = 5;
    good.position = {1.0, 2.0, 3.0};
    const auto bad = malformed(codec::encode(good));
    for (std::uint32_t k = 0; k < bad.size(); ++k) raw.write(bad[k], k);
    raw.write(codec::encode(good), good.id);
    std::vector<Received<msg::AgentState>> got;
    bool found = false;
    for (int i = 0; i < 300 && !found; ++i) {
        r->wait(10ms);
        r->take(got);
        for (const auto& g : got) found = found || (g.data.id == good.id && g.data.seq == 5);
    }
    EXPECT_TRUE(found) << "valid sample after malformed ones did not arrive; got " << got.size();
    EXPECT_LE(got.size(), bad.size() + 1);  // delivered what arrived, nothing invented
}

TEST_P(Hostile, HugeSequenceLengthIsDroppedWithoutCrash) {
    auto p = make_participant({GetParam(), kDomain, "hostile_clock", {}, {}});
    const std::string topic = "hostile_clock_" + std::string(vendor_name(GetParam()));
    auto r = p->reader<msg::ClockGrant>(topic, "clock");
    RawWriter raw(topic, codec::kClockType, false, "clock");
    ASSERT_TRUE(raw.ok());
    for (int i = 0; i < 500 && (raw.matched() == 0 || r->matched() == 0); ++i) {
        std::this_thread::sleep_for(10ms);
    }
    ASSERT_GT(r->matched(), 0);
    codec::Bytes huge = codec::encode(msg::ClockGrant{1, 0.5, 9, 0, {1, 2}});
    // The member count follows step, t, run_id and command_seq (4 x 8 bytes).
    huge[4 + 32] = 0xff;
    huge[4 + 33] = 0xff;
    huge[4 + 34] = 0xff;
    huge[4 + 35] = 0x7f;
    raw.write(huge, 0);
    raw.write(codec::encode(msg::ClockGrant{2, 1.0, 9, 0, {7, 8, 9}}), 0);
    std::vector<Received<msg::ClockGrant>> got;
    for (int i = 0; i < 300 && got.empty(); ++i) {
        r->wait(10ms);
        r->take(got);
    }
    ASSERT_FALSE(got.empty());
    for (const auto& g : got) EXPECT_LE(g.data.members.size(), 3u);
    EXPECT_EQ(got.back().data.step, 2u);
    EXPECT_EQ(got.back().data.members, (std::vector<std::uint32_t>{7, 8, 9}));
}

INSTANTIATE_TEST_SUITE_P(BothVendors, Hostile,
                         ::testing::Values(Vendor::kFastDds, Vendor::kCycloneDds),
                         [](const auto& tp) { return std::string(vendor_name(tp.param)); });

}  // namespace
}  // namespace swarm::mw
