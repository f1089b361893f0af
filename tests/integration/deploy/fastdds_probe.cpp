// Fast DDS stand-in participant for the deployment tests (what ddsperf is for Cyclone): loads a
// network profiles XML (profile "swarm_participant"), publishes "<name> <count>" at 10 Hz on the
// topic "deploy_probe" and reports every other participant it hears from. Exits 0 once it has
// heard `--expect N` distinct others, ran for at least `--duration` seconds and heard nobody new
// for 2 s (so that a slow starter hears it too); 1 if that has not happened after `--timeout`.
//
//   deploy_fastdds_probe --xml FILE --domain D --name NAME --expect N --duration S [--timeout S]

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <set>
#include <string>
#include <thread>

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

/// The probe sample: a NUL-padded text, CDR little-endian (a plain octet array, @final).
struct ProbeSample {
    std::array<char, 64> text{};
};

class ProbeType : public fdds::TopicDataType {
  public:
    ProbeType() {
        setName("swarm::DeployProbe");
        m_typeSize = 4 + sizeof(ProbeSample);  // encapsulation header + payload
        m_isGetKeyDefined = false;
    }
    bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
        const auto* s = static_cast<const ProbeSample*>(data);
        const std::array<unsigned char, 4> header{0x00, 0x01, 0x00, 0x00};  // CDR_LE
        std::memcpy(payload->data, header.data(), header.size());
        std::memcpy(payload->data + header.size(), s->text.data(), s->text.size());
        payload->length = m_typeSize;
        return true;
    }
    bool deserialize(rtps::SerializedPayload_t* payload, void* data) override {
        if (payload->length < m_typeSize) return false;
        auto* s = static_cast<ProbeSample*>(data);
        std::memcpy(s->text.data(), payload->data + 4, s->text.size());
        s->text.back() = '\0';
        return true;
    }
    std::function<uint32_t()> getSerializedSizeProvider(void*) override {
        return [size = m_typeSize] { return size; };
    }
    void* createData() override { return new ProbeSample(); }
    void deleteData(void* data) override { delete static_cast<ProbeSample*>(data); }
    bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }
};

struct Options {
    std::string xml;
    int domain = 0;
    std::string name = "probe";
    std::size_t expect = 1;
    double duration_s = 5.0;
    double timeout_s = 20.0;
};

bool parse(int argc, char** argv, Options& o) {
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string k = argv[i];
        const std::string v = argv[i + 1];
        if (k == "--xml")
            o.xml = v;
        else if (k == "--domain")
            o.domain = std::stoi(v);
        else if (k == "--name")
            o.name = v;
        else if (k == "--expect")
            o.expect = std::stoul(v);
        else if (k == "--duration")
            o.duration_s = std::stod(v);
        else if (k == "--timeout")
            o.timeout_s = std::stod(v);
        else
            return false;
    }
    return argc % 2 == 1 && !o.xml.empty();
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    if (!parse(argc, argv, o)) {
        std::fprintf(stderr,
                     "usage: %s --xml FILE [--domain D] [--name N] [--expect K] "
                     "[--duration S]\n",
                     argv[0]);
        return 2;
    }
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(o.xml) != ReturnCode_t::RETCODE_OK) {
        std::fprintf(stderr, "probe: cannot load %s\n", o.xml.c_str());
        return 2;
    }
    fdds::DomainParticipantQos pqos;
    if (factory->get_participant_qos_from_profile("swarm_participant", pqos) !=
        ReturnCode_t::RETCODE_OK) {
        std::fprintf(stderr, "probe: no profile swarm_participant in %s\n", o.xml.c_str());
        return 2;
    }
    pqos.name(o.name);
    fdds::DomainParticipant* p = factory->create_participant(o.domain, pqos);
    if (p == nullptr) {
        std::fprintf(stderr, "probe: cannot create a participant\n");
        return 1;
    }
    fdds::TypeSupport type(new ProbeType());
    type->auto_fill_type_information(false);
    type->auto_fill_type_object(false);
    type.register_type(p);
    fdds::Topic* topic =
        p->create_topic("deploy_probe", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos wqos = fdds::DATAWRITER_QOS_DEFAULT;
    wqos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    fdds::DataReaderQos rqos = fdds::DATAREADER_QOS_DEFAULT;
    rqos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    rqos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    fdds::DataWriter* w =
        p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(topic, wqos);
    fdds::DataReader* r =
        p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)->create_datareader(topic, rqos);
    if (w == nullptr || r == nullptr) {
        std::fprintf(stderr, "probe: cannot create the writer/reader\n");
        return 1;
    }

    std::set<std::string> heard;
    const auto t0 = std::chrono::steady_clock::now();
    auto last_new = t0;
    constexpr double kLingerS = 2.0;
    for (unsigned count = 0;; ++count) {
        ProbeSample s;
        std::snprintf(s.text.data(), s.text.size(), "%s %u", o.name.c_str(), count);
        w->write(&s);
        ProbeSample in;
        fdds::SampleInfo info;
        while (r->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            const std::string text(in.text.data());
            const std::string who = text.substr(0, text.find(' '));
            if (who != o.name && heard.insert(who).second) {
                last_new = std::chrono::steady_clock::now();
                std::printf("probe %s: heard %s\n", o.name.c_str(), who.c_str());
                std::fflush(stdout);
            }
        }
        const auto now = std::chrono::steady_clock::now();
        const std::chrono::duration<double> t = now - t0;
        const std::chrono::duration<double> quiet = now - last_new;
        if (heard.size() >= o.expect && t.count() >= o.duration_s && quiet.count() >= kLingerS) {
            break;
        }
        if (t.count() >= o.timeout_s) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::printf("probe %s: heard %zu of %zu expected\n", o.name.c_str(), heard.size(), o.expect);
    p->delete_contained_entities();
    factory->delete_participant(p);
    return heard.size() >= o.expect ? 0 : 1;
}
