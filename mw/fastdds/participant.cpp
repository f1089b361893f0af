// Fast DDS participant, writers and readers. Samples are serialized by the project's codec
// (codec.hpp, byte-equal to fastddsgen's code: tests/unit/mw/codec_fastdds_test.cpp) through one
// TopicDataType for every message, so this backend has nothing per message type. Entities hold a
// shared_ptr to the participant core, so a writer or reader outliving its Participant object is
// still deleted safely.

#include <fastrtps/utils/md5.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "backend.hpp"
#include "qos_map.hpp"
#include "swarm/common/clock.hpp"
#include "swarm/common/env.hpp"
#include "swarm/common/error.hpp"

namespace swarm::mw::fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

constexpr std::size_t kMaxTakePerCall = 1 << 16;  // samples per take() call

std::int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
    return static_cast<std::int64_t>(t.seconds()) * 1'000'000'000 + t.nanosec();
}

// Loads the network XML once per process and path (Fast DDS keeps profiles globally).
void load_profiles_once(const std::string& path) {
    static std::mutex m;
    static std::set<std::string> loaded;
    std::lock_guard lock(m);
    if (loaded.contains(path)) return;
    if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
        ReturnCode::RETCODE_OK) {
        throw ConfigError("Fast DDS could not load the profiles XML '" + path + "'");
    }
    loaded.insert(path);
}

// One message type, serialized by the codec. The payload is exactly the codec's bytes (header
// included), as fastddsgen's serialize() writes them; the instance key is the big-endian key
// fields, as its getKey() computes it. No type information is announced (Cyclone 0.10 rejects
// PID_TYPE_INFORMATION). deserialize() never throws: a malformed sample is dropped.
class CodecType final : public dds::TopicDataType {
  public:
    explicit CodecType(const mw::detail::TypeSupport& ts) : ts_(ts) {
        setName(std::string(ts.type_name).c_str());
        m_typeSize = static_cast<std::uint32_t>(ts.max_size);
        m_isGetKeyDefined = ts.has_key;
        auto_fill_type_information(false);
        auto_fill_type_object(false);
    }
    bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
        try {
            const codec::Bytes b = ts_.encode(data);
            if (b.size() > payload->max_size) return false;  // sized by getSerializedSizeProvider
            std::memcpy(payload->data, b.data(), b.size());
            payload->length = static_cast<std::uint32_t>(b.size());
            payload->encapsulation = CDR_LE;
            return true;
        } catch (...) {
            return false;
        }
    }
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
        return ts_.decode({payload->data, payload->length}, data);
    }
    std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
        return [this, data] {
            try {
                return static_cast<std::uint32_t>(ts_.encode(data).size());
            } catch (...) {
                return m_typeSize;
            }
        };
    }
    void* createData() override { return ts_.create(); }
    void deleteData(void* data) override { ts_.destroy(data); }
    bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
                bool force_md5) override {
        if (!m_isGetKeyDefined) return false;
        auto key = ts_.key_hash(data);
        if (force_md5) {
            MD5 md5;
            md5.init();
            md5.update(key.data(), static_cast<unsigned int>(ts_.key_size));
            md5.finalize();
            std::copy(std::begin(md5.digest), std::end(md5.digest), key.begin());
        }
        for (std::size_t i = 0; i < key.size(); ++i) handle->value[i] = key[i];
        return true;
    }

  private:
    const mw::detail::TypeSupport& ts_;
};

// The OMG builtin plugins of Fast DDS 2.9 (compiled into Debian's libfastrtps), configured by
// participant properties; paths as file:// URIs (Fast DDS rejects "file:" + path).
void add_security(dds::DomainParticipantQos& pqos, const SecurityFiles& f) {
    auto& props = pqos.properties().properties();
    const auto set = [&](const std::string& name, const std::string& value) {
        props.emplace_back(name, value);
    };
    const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
    const std::string ac = "dds.sec.access.builtin.Access-Permissions.";
    set("dds.sec.auth.plugin", "builtin.PKI-DH");
    set(pki + "identity_ca", "file://" + f.identity_ca);
    set(pki + "identity_certificate", "file://" + f.identity_certificate);
    set(pki + "private_key", "file://" + f.private_key);
    set("dds.sec.access.plugin", "builtin.Access-Permissions");
    set(ac + "permissions_ca", "file://" + f.permissions_ca);
    set(ac + "governance", "file://" + f.governance);
    set(ac + "permissions", "file://" + f.permissions);
    set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

using Partitions = std::shared_ptr<const std::vector<std::string>>;

// Every writer's partitions as discovery announced them, by GUID (SampleInfo::writer_partitions).
class WriterPartitions final : public dds::DomainParticipantListener {
  public:
    void on_publisher_discovery(dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
        using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
        if (info.status == Status::REMOVED_WRITER) {
            std::lock_guard lock(m_);
            by_guid_.erase(info.info.guid());
            return;
        }
        note(info.info.guid(), info.info.m_qos.m_partition.names());
    }
    void note(const eprosima::fastrtps::rtps::GUID_t& guid, std::vector<std::string> names) {
        auto p = std::make_shared<const std::vector<std::string>>(std::move(names));
        std::lock_guard lock(m_);
        by_guid_[guid] = std::move(p);
    }
    Partitions find(const eprosima::fastrtps::rtps::GUID_t& guid) const {
        std::lock_guard lock(m_);
        const auto it = by_guid_.find(guid);
        return it == by_guid_.end() ? nullptr : it->second;
    }

  private:
    mutable std::mutex m_;
    std::map<eprosima::fastrtps::rtps::GUID_t, Partitions> by_guid_;
};

class Core {
  public:
    explicit Core(const ParticipantConfig& config) {
        const std::string path = config.network_config.empty()
                                     ? qos::config_file(qos::kFastDdsConfigFile)
                                     : config.network_config;
        load_profiles_once(path);
        auto* factory = dds::DomainParticipantFactory::get_instance();
        dds::DomainParticipantQos pqos;
        if (factory->get_participant_qos_from_profile(std::string(qos::kFastDdsParticipantProfile),
                                                      pqos) != ReturnCode::RETCODE_OK) {
            throw ConfigError("Fast DDS profiles XML '" + path + "' has no participant profile '" +
                              std::string(qos::kFastDdsParticipantProfile) + "'");
        }
        pqos.name(config.name);
        if (config.security) add_security(pqos, *config.security);
        // Discovery callbacks are not masked by the status mask: none() leaves the data
        // callbacks to the readers' own listeners.
        participant_ = factory->create_participant(static_cast<dds::DomainId_t>(config.domain),
                                                   pqos, &partitions_, dds::StatusMask::none());
        if (participant_ == nullptr) {
            throw RuntimeError("Fast DDS could not create a participant on domain " +
                               std::to_string(config.domain) +
                               (config.security
                                    ? " with security identity '" + config.security->identity +
                                          "' (see the Fast DDS log above: certificate, governance "
                                          "or permissions rejected)"
                                    : std::string()));
        }
        publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
        subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
        if (publisher_ == nullptr || subscriber_ == nullptr) {
            destroy();
            throw RuntimeError("Fast DDS could not create a publisher/subscriber");
        }
    }
    ~Core() { destroy(); }
    Core(const Core&) = delete;
    Core& operator=(const Core&) = delete;

    dds::Topic* topic(const std::string& name, const mw::detail::TypeSupport& ts) {
        std::lock_guard lock(m_);
        dds::TypeSupport type(new CodecType(ts));
        const std::string& type_name = type.get_type_name();
        if (participant_->find_type(type_name).empty() &&
            type.register_type(participant_) != ReturnCode::RETCODE_OK) {
            throw RuntimeError("Fast DDS could not register type " + type_name);
        }
        if (auto it = topics_.find(name); it != topics_.end()) {
            if (it->second->get_type_name() != type_name) {
                throw ConfigError("topic '" + name + "' already has type " +
                                  it->second->get_type_name() + ", not " + type_name);
            }
            return it->second;
        }
        dds::Topic* t = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
        if (t == nullptr) throw RuntimeError("Fast DDS could not create topic " + name);
        topics_.emplace(name, t);
        return t;
    }

    /// The shared publisher / subscriber, or for an endpoint with partitions one of its own
    /// (released with release()). Fast DDS 2.9 can change a partition in place, but a Cyclone
    /// writer never re-matched a Fast DDS reader that did (docs/middleware.md): endpoints are
    /// re-created instead, on both vendors.
    dds::Publisher* publisher(const std::vector<std::string>& partitions) {
        if (partitions.empty()) return publisher_;
        dds::PublisherQos q = dds::PUBLISHER_QOS_DEFAULT;
        for (const auto& p : partitions) q.partition().push_back(p.c_str());
        std::lock_guard lock(m_);
        dds::Publisher* pub = participant_->create_publisher(q);
        if (pub == nullptr) throw RuntimeError("Fast DDS could not create a partitioned publisher");
        return pub;
    }
    dds::Subscriber* subscriber(const std::vector<std::string>& partitions) {
        if (partitions.empty()) return subscriber_;
        dds::SubscriberQos q = dds::SUBSCRIBER_QOS_DEFAULT;
        for (const auto& p : partitions) q.partition().push_back(p.c_str());
        std::lock_guard lock(m_);
        dds::Subscriber* sub = participant_->create_subscriber(q);
        if (sub == nullptr) {
            throw RuntimeError("Fast DDS could not create a partitioned subscriber");
        }
        return sub;
    }
    void release(dds::Publisher* p) {
        if (p == publisher_) return;
        std::lock_guard lock(m_);
        participant_->delete_publisher(p);
    }
    void release(dds::Subscriber* s) {
        if (s == subscriber_) return;
        std::lock_guard lock(m_);
        participant_->delete_subscriber(s);
    }
    [[nodiscard]] eprosima::fastrtps::rtps::GuidPrefix_t guid_prefix() const {
        return participant_->guid().guidPrefix;
    }
    WriterPartitions& writer_partitions() { return partitions_; }

  private:
    void destroy() {
        if (participant_ == nullptr) return;
        (void)participant_->set_listener(nullptr);
        participant_->delete_contained_entities();
        dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
        participant_ = nullptr;
    }

    WriterPartitions partitions_;  // declared before participant_: outlives its callbacks
    std::mutex m_;
    dds::DomainParticipant* participant_ = nullptr;
    dds::Publisher* publisher_ = nullptr;
    dds::Subscriber* subscriber_ = nullptr;
    std::map<std::string, dds::Topic*> topics_;
};

class FastWriter final : public mw::detail::UntypedWriter {
  public:
    FastWriter(std::shared_ptr<Core> core, const mw::detail::TypeSupport& ts,
               const std::string& topic, const qos::Profile& p)
        : core_(std::move(core)), profile_(p.name) {
        publisher_ = core_->publisher(p.partitions);
        writer_ = publisher_->create_datawriter(core_->topic(topic, ts), writer_qos(p));
        if (writer_ == nullptr) {
            core_->release(publisher_);
            throw RuntimeError("Fast DDS could not create a writer on " + topic + " (QoS " +
                               qos::describe(p) + "; with security: not in the permissions?)");
        }
        core_->writer_partitions().note(writer_->guid(), p.partitions);  // local readers
    }
    ~FastWriter() override {
        publisher_->delete_datawriter(writer_);
        core_->release(publisher_);
    }
    FastWriter(const FastWriter&) = delete;
    FastWriter& operator=(const FastWriter&) = delete;

    bool write(const void* sample) noexcept override {
        try {
            return writer_->write(const_cast<void*>(sample));  // write() only reads it
        } catch (...) {
            return false;
        }
    }
    int matched() const noexcept override {
        dds::PublicationMatchedStatus st;
        if (writer_->get_publication_matched_status(st) != ReturnCode::RETCODE_OK) return 0;
        return st.current_count;
    }
    bool wait_for_acks(std::chrono::milliseconds timeout) noexcept override {
        try {
            const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
            const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ns / 1000000000),
                                                   static_cast<std::uint32_t>(ns % 1000000000));
            return writer_->wait_for_acknowledgments(d) == ReturnCode::RETCODE_OK;
        } catch (...) {
            return false;
        }
    }
    std::optional<qos::Profile> effective_qos() const override {
        return read_back(writer_->get_qos(), profile_);
    }

  private:
    std::shared_ptr<Core> core_;
    std::string profile_;
    dds::Publisher* publisher_ = nullptr;  ///< shared, or the endpoint's own (partitions)
    dds::DataWriter* writer_ = nullptr;
};

class FastReader final : public mw::detail::UntypedReader {
  public:
    FastReader(std::shared_ptr<Core> core, const mw::detail::TypeSupport& ts,
               const std::string& topic, const qos::Profile& p)
        : core_(std::move(core)),
          profile_(p.name),
          ignore_local_(p.ignore_local),
          own_prefix_(core_->guid_prefix()),
          ts_(ts),
          sample_(ts.create()) {
        subscriber_ = core_->subscriber(p.partitions);
        reader_ = subscriber_->create_datareader(core_->topic(topic, ts), reader_qos(p));
        if (reader_ == nullptr) {
            core_->release(subscriber_);
            throw RuntimeError("Fast DDS could not create a reader on " + topic + " (QoS " +
                               qos::describe(p) + "; with security: not in the permissions?)");
        }
    }
    ~FastReader() override {
        if (on_data_) {
            (void)reader_->set_listener(nullptr);
            {
                std::lock_guard<std::mutex> lock(dispatch_mu_);
                stopping_ = true;
            }
            dispatch_cv_.notify_one();
            if (dispatcher_.joinable()) dispatcher_.join();
        }
        subscriber_->delete_datareader(reader_);
        core_->release(subscriber_);
        ts_.destroy(sample_);
    }
    FastReader(const FastReader&) = delete;
    FastReader& operator=(const FastReader&) = delete;

    std::size_t take(mw::detail::SampleSink sink) noexcept override {
        std::size_t n = 0;
        try {
            dds::SampleInfo info;
            // Samples that fail to deserialize (CodecType) are dropped by Fast DDS; an
            // error return is skipped rather than ending the take, and the loop is bounded so
            // that no vendor behaviour can spin it forever.
            for (std::size_t guard = 0; guard < kMaxTakePerCall; ++guard) {
                const ReturnCode rc = reader_->take_next_sample(sample_, &info);
                if (rc == ReturnCode::RETCODE_NO_DATA) break;
                if (rc != ReturnCode::RETCODE_OK) continue;
                if (!info.valid_data) continue;  // dispose/unregister notifications
                const auto& guid = info.sample_identity.writer_guid();
                if (ignore_local_ && guid.guidPrefix == own_prefix_) continue;  // qos ignore_local
                SampleInfo si;
                si.source_timestamp_ns = to_ns(info.source_timestamp);
                si.reception_timestamp_ns = realtime_ns();
                std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value),
                          si.writer_guid.begin());
                std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value),
                          si.writer_guid.begin() + 12);
                si.writer_seq =
                    static_cast<std::uint64_t>(info.sample_identity.sequence_number().to64long());
                si.writer_partitions = core_->writer_partitions().find(guid);
                sink.accept(sink.context, sample_, si);
                ++n;
            }
        } catch (...) {
            // Never let a vendor or allocation failure escape into the agent's step loop.
        }
        return n;
    }
    bool wait(std::chrono::milliseconds timeout) noexcept override {
        try {
            const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
            return reader_->wait_for_unread_message(
                eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                                               static_cast<std::uint32_t>(ns % 1'000'000'000)));
        } catch (...) {
            return false;
        }
    }
    // Fast DDS calls the listener on its UDP receive thread, holding the reader's lock. `fn`
    // runs there directly (issue 15: the hand-off to a thread of this reader cost a futex
    // wake-up per notification; removing it made 9-agent lockstep 10-27 % faster, and 30-agent
    // lockstep, whose stalls were why the hand-off existed, ran 500 steps to the same hash).
    // SWARM_FASTDDS_DISPATCH_THREAD=1 restores the hand-off (for comparison runs).
    void on_data(std::function<void()> fn) override {
        if (on_data_) throw RuntimeError("on_data() set twice on a reader of " + profile_);
        on_data_ = std::move(fn);
        listener_.owner = this;
        static const bool dispatch_thread = env_flag("SWARM_FASTDDS_DISPATCH_THREAD");
        if (!dispatch_thread) {
            direct_ = true;
        } else {
            dispatcher_ = std::thread([this] {
                std::unique_lock<std::mutex> lock(dispatch_mu_);
                while (true) {
                    dispatch_cv_.wait(lock, [this] { return pending_ || stopping_; });
                    if (stopping_) return;
                    pending_ = false;
                    lock.unlock();
                    on_data_();
                    lock.lock();
                }
            });
        }
        if (reader_->set_listener(&listener_, dds::StatusMask::data_available()) !=
            ReturnCode::RETCODE_OK) {
            throw RuntimeError("Fast DDS could not set a data listener on a reader of " + profile_);
        }
    }
    int matched() const noexcept override {
        dds::SubscriptionMatchedStatus st;
        if (reader_->get_subscription_matched_status(st) != ReturnCode::RETCODE_OK) return 0;
        return st.current_count;
    }
    std::optional<qos::Profile> effective_qos() const override {
        return read_back(reader_->get_qos(), profile_);
    }

  private:
    std::shared_ptr<Core> core_;
    std::string profile_;
    void raise() {
        if (direct_) {
            on_data_();
            return;
        }
        {
            std::lock_guard<std::mutex> lock(dispatch_mu_);
            pending_ = true;
        }
        dispatch_cv_.notify_one();
    }
    struct Listener final : dds::DataReaderListener {
        FastReader* owner = nullptr;
        void on_data_available(dds::DataReader*) override {
            if (owner != nullptr) owner->raise();
        }
    };
    dds::Subscriber* subscriber_ = nullptr;  ///< shared, or the endpoint's own (partitions)
    dds::DataReader* reader_ = nullptr;
    bool ignore_local_ = false;
    eprosima::fastrtps::rtps::GuidPrefix_t own_prefix_;
    const mw::detail::TypeSupport& ts_;
    void* sample_;  // a T of ts_, reused by every take
    std::function<void()> on_data_;
    Listener listener_;
    std::mutex dispatch_mu_;
    std::condition_variable dispatch_cv_;
    bool pending_ = false;
    bool stopping_ = false;
    bool direct_ = false;
    std::thread dispatcher_;
};

class FastParticipant final : public Participant {
  public:
    explicit FastParticipant(const ParticipantConfig& config)
        : core_(std::make_shared<Core>(config)) {}

    Vendor vendor() const noexcept override { return Vendor::kFastDds; }

  protected:
    std::unique_ptr<mw::detail::UntypedWriter> open_writer(const mw::detail::TypeSupport& ts,
                                                           const std::string& topic,
                                                           const qos::Profile& q) override {
        return std::make_unique<FastWriter>(core_, ts, topic, q);
    }
    std::unique_ptr<mw::detail::UntypedReader> open_reader(const mw::detail::TypeSupport& ts,
                                                           const std::string& topic,
                                                           const qos::Profile& q) override {
        return std::make_unique<FastReader>(core_, ts, topic, q);
    }

  private:
    std::shared_ptr<Core> core_;
};

}  // namespace

std::unique_ptr<Participant> make_participant(const ParticipantConfig& config) {
    return std::make_unique<FastParticipant>(config);
}

}  // namespace swarm::mw::fastdds

#if defined(__SANITIZE_ADDRESS__)
// Debian's libfastrtps 2.9 deletes RTPSWriter objects with a mismatched sized delete (inside the
// library, ~RTPSWriter), which AddressSanitizer reports as new-delete-type-mismatch and aborts on
// the first writer deletion. Every executable that links this backend gets this default in
// sanitizer builds (ASAN_OPTIONS in the environment still overrides it).
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif
