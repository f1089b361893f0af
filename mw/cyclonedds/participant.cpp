// Cyclone DDS participant, writers and readers over the C API: typed per message (the generated
// C type and its topic descriptor, WireOf below), found by type name from the hook. Entities hold
// a shared_ptr to the participant core, so a writer or reader outliving its Participant is safe.

#include <dds/dds.h>

#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "backend.hpp"
#include "convert.hpp"
#include "qos_map.hpp"
#include "swarm/common/clock.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"

namespace swarm::mw::cyclonedds {
namespace {

std::string error_text(dds_return_t rc) { return dds_strretcode(rc); }

// A Cyclone domain can be configured only once per process: the first participant on a domain
// id creates it with its configuration, later ones share it (their configuration is ignored).
class DomainRegistry {
  public:
    static DomainRegistry& instance() {
        static DomainRegistry r;
        return r;
    }
    void acquire(std::uint32_t id, const std::string& config_path) {
        std::lock_guard lock(m_);
        auto& d = domains_[id];
        if (d.refs++ > 0) return;
        const std::string xml = read_config_file(config_path, "Cyclone DDS configuration");
        d.handle = dds_create_domain(id, xml.c_str());
        if (d.handle < 0) {
            const auto rc = d.handle;
            domains_.erase(id);
            throw RuntimeError("Cyclone could not create domain " + std::to_string(id) + " from '" +
                               config_path + "': " + error_text(rc));
        }
    }
    void release(std::uint32_t id) noexcept {
        std::lock_guard lock(m_);
        auto it = domains_.find(id);
        if (it == domains_.end() || --it->second.refs > 0) return;
        dds_delete(it->second.handle);
        domains_.erase(it);
    }

  private:
    struct Domain {
        dds_entity_t handle = 0;
        int refs = 0;
    };
    std::mutex m_;
    std::map<std::uint32_t, Domain> domains_;
};

// The OMG builtin plugins as Cyclone 0.10 loads them: libdds_security_{auth,ac,crypto}.so from
// libddsc's built-in search path (Debian: the libddsc0debian directory), configured by
// participant QoS properties (they take precedence over a <Security> section in the XML).
void add_security(dds_qos_t* q, const SecurityFiles& f) {
    const auto set = [q](const char* name, const std::string& value) {
        dds_qset_prop(q, name, value.c_str());
    };
    set("dds.sec.auth.library.path", "dds_security_auth");
    set("dds.sec.auth.library.init", "init_authentication");
    set("dds.sec.auth.library.finalize", "finalize_authentication");
    set("dds.sec.crypto.library.path", "dds_security_crypto");
    set("dds.sec.crypto.library.init", "init_crypto");
    set("dds.sec.crypto.library.finalize", "finalize_crypto");
    set("dds.sec.access.library.path", "dds_security_ac");
    set("dds.sec.access.library.init", "init_access_control");
    set("dds.sec.access.library.finalize", "finalize_access_control");
    set("dds.sec.auth.identity_ca", "file:" + f.identity_ca);
    set("dds.sec.auth.identity_certificate", "file:" + f.identity_certificate);
    set("dds.sec.auth.private_key", "file:" + f.private_key);
    set("dds.sec.access.permissions_ca", "file:" + f.permissions_ca);
    set("dds.sec.access.governance", "file:" + f.governance);
    set("dds.sec.access.permissions", "file:" + f.permissions);
}

class Core {
  public:
    explicit Core(const ParticipantConfig& config) : domain_(config.domain) {
        const std::string path = config.network_config.empty()
                                     ? qos::config_file(qos::kCycloneConfigFile)
                                     : config.network_config;
        DomainRegistry::instance().acquire(domain_, path);
        QosPtr pqos(dds_create_qos());
        dds_qset_entity_name(pqos.get(), config.name.c_str());
        if (config.security) add_security(pqos.get(), *config.security);
        participant_ = dds_create_participant(domain_, pqos.get(), nullptr);
        if (participant_ < 0) {
            DomainRegistry::instance().release(domain_);
            throw RuntimeError("Cyclone could not create a participant on domain " +
                               std::to_string(domain_) + ": " + error_text(participant_) +
                               (config.security
                                    ? " (security identity '" + config.security->identity +
                                          "': certificate, governance or permissions rejected, "
                                          "see the Cyclone log)"
                                    : std::string()));
        }
    }
    ~Core() {
        dds_delete(participant_);
        DomainRegistry::instance().release(domain_);
    }
    Core(const Core&) = delete;
    Core& operator=(const Core&) = delete;

    dds_entity_t topic(const std::string& name, const dds_topic_descriptor_t* desc) {
        std::lock_guard lock(m_);
        if (auto it = topics_.find(name); it != topics_.end()) {
            if (it->second.first != desc) {
                throw ConfigError("topic '" + name + "' already has type " +
                                  it->second.first->m_typename + ", not " + desc->m_typename);
            }
            return it->second.second;
        }
        const dds_entity_t t = dds_create_topic(participant_, desc, name.c_str(), nullptr, nullptr);
        if (t < 0)
            throw RuntimeError("Cyclone could not create topic " + name + ": " + error_text(t));
        topics_.emplace(name, std::make_pair(desc, t));
        return t;
    }
    dds_entity_t participant() const { return participant_; }

  private:
    std::uint32_t domain_;
    dds_entity_t participant_ = 0;
    std::mutex m_;
    std::map<std::string, std::pair<const dds_topic_descriptor_t*, dds_entity_t>> topics_;
};

// The generated C type of each message: the one line per message this backend needs.
template <class Msg>
struct WireOf;
template <class W, const dds_topic_descriptor_t* D>
struct Wire {
    using type = W;
    static const dds_topic_descriptor_t* desc() { return D; }
};
template <>
struct WireOf<msg::AgentState> : Wire<swarm_State, &swarm_State_desc> {};
template <>
struct WireOf<msg::FormationCommand> : Wire<swarm_FormationCommand, &swarm_FormationCommand_desc> {
};
template <>
struct WireOf<msg::RunControl> : Wire<swarm_RunControl, &swarm_RunControl_desc> {};
template <>
struct WireOf<msg::ClockGrant> : Wire<swarm_ClockGrant, &swarm_ClockGrant_desc> {};
template <>
struct WireOf<msg::LinkStats> : Wire<swarm_LinkStats, &swarm_LinkStats_desc> {};
template <>
struct WireOf<msg::Beacon> : Wire<swarm_Beacon, &swarm_Beacon_desc> {};

/// The entity to create an endpoint in: the participant, or for an endpoint with partitions a
/// publisher / subscriber of its own carrying them (Cyclone 0.10 cannot change a partition in
/// place: dds_set_qos returns UNSUPPORTED, so a new list means a new endpoint).
template <class Create>
dds_entity_t partitioned(dds_entity_t participant, const qos::Profile& p, Create create) {
    if (p.partitions.empty()) return participant;
    std::vector<const char*> names;
    for (const auto& s : p.partitions) names.push_back(s.c_str());
    dds_qos_t* q = dds_create_qos();
    dds_qset_partition(q, static_cast<uint32_t>(names.size()), names.data());
    const dds_entity_t e = create(participant, q, nullptr);
    dds_delete_qos(q);
    if (e < 0) {
        throw RuntimeError("Cyclone could not create a publisher/subscriber for partitions of " +
                           p.name + ": " + error_text(e));
    }
    return e;
}

template <class Msg>
class CycloneWriter final : public mw::detail::UntypedWriter {
  public:
    CycloneWriter(std::shared_ptr<Core> core, const std::string& topic, const qos::Profile& p)
        : core_(std::move(core)), profile_(p.name) {
        const dds_entity_t t = core_->topic(topic, WireOf<Msg>::desc());
        parent_ = partitioned(core_->participant(), p, dds_create_publisher);
        writer_ = dds_create_writer(parent_, t, to_qos(p).get(), nullptr);
        if (writer_ < 0) {
            if (parent_ != core_->participant()) dds_delete(parent_);
            throw RuntimeError("Cyclone could not create a writer on " + topic + ": " +
                               error_text(writer_) + " (QoS " + qos::describe(p) +
                               "; with security: not in the permissions?)");
        }
    }
    ~CycloneWriter() override { dds_delete(parent_ == core_->participant() ? writer_ : parent_); }
    CycloneWriter(const CycloneWriter&) = delete;
    CycloneWriter& operator=(const CycloneWriter&) = delete;

    bool write(const void* sample) noexcept override {
        typename WireOf<Msg>::type wire{};
        to_wire(*static_cast<const Msg*>(sample), wire);
        return dds_write(writer_, &wire) == DDS_RETCODE_OK;
    }
    int matched() const noexcept override {
        dds_publication_matched_status_t st{};
        if (dds_get_publication_matched_status(writer_, &st) != DDS_RETCODE_OK) return 0;
        return static_cast<int>(st.current_count);
    }
    bool wait_for_acks(std::chrono::milliseconds timeout) noexcept override {
        return dds_wait_for_acks(writer_, DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
    }
    std::optional<qos::Profile> effective_qos() const override {
        return read_back(writer_, profile_);
    }

  private:
    std::shared_ptr<Core> core_;
    std::string profile_;
    dds_entity_t parent_ = 0;  ///< the participant, or the endpoint's own partitioned publisher
    dds_entity_t writer_ = 0;
};

template <class Msg>
class CycloneReader final : public mw::detail::UntypedReader {
  public:
    CycloneReader(std::shared_ptr<Core> core, const std::string& topic, const qos::Profile& p)
        : core_(std::move(core)), profile_(p.name) {
        const dds_entity_t t = core_->topic(topic, WireOf<Msg>::desc());
        parent_ = partitioned(core_->participant(), p, dds_create_subscriber);
        reader_ = dds_create_reader(parent_, t, to_qos(p).get(), nullptr);
        if (reader_ < 0) {
            if (parent_ != core_->participant()) dds_delete(parent_);
            throw RuntimeError("Cyclone could not create a reader on " + topic + ": " +
                               error_text(reader_) + " (QoS " + qos::describe(p) +
                               "; with security: not in the permissions?)");
        }
        waitset_ = dds_create_waitset(core_->participant());
        condition_ = dds_create_readcondition(reader_, DDS_ANY_STATE);
        if (waitset_ < 0 || condition_ < 0 ||
            dds_waitset_attach(waitset_, condition_, condition_) != DDS_RETCODE_OK) {
            dds_delete(reader_);
            throw RuntimeError("Cyclone could not create a waitset for " + topic);
        }
    }
    ~CycloneReader() override {
        (void)dds_set_listener(reader_, nullptr);
        dds_delete(waitset_);
        // The reader (and its read condition), or its own subscriber with it.
        dds_delete(parent_ == core_->participant() ? reader_ : parent_);
    }
    CycloneReader(const CycloneReader&) = delete;
    CycloneReader& operator=(const CycloneReader&) = delete;

    std::size_t take(mw::detail::SampleSink sink) noexcept override {
        constexpr std::size_t kBatch = 64;
        std::size_t total = 0;
        try {
            for (;;) {
                void* samples[kBatch] = {nullptr};  // null first entry: Cyclone loans the buffers
                dds_sample_info_t infos[kBatch];
                const dds_return_t n = dds_take(reader_, samples, infos, kBatch, kBatch);
                if (n <= 0) break;
                const std::int64_t now = realtime_ns();
                for (dds_return_t i = 0; i < n; ++i) {
                    if (!infos[i].valid_data) continue;
                    Msg m{};
                    from_wire(*static_cast<const typename WireOf<Msg>::type*>(samples[i]), m);
                    SampleInfo si;
                    si.source_timestamp_ns = infos[i].source_timestamp;
                    si.reception_timestamp_ns = now;
                    const Writer& w = writer(infos[i].publication_handle);
                    si.writer_guid = w.guid;
                    si.writer_partitions = w.partitions;
                    si.writer_seq = 0;  // Cyclone 0.10 does not expose the RTPS number
                    sink.accept(sink.context, &m, si);
                    ++total;
                }
                dds_return_loan(reader_, samples, n);
                if (static_cast<std::size_t>(n) < kBatch) break;
            }
        } catch (...) {
            // Never let an allocation failure escape into the caller's step loop.
        }
        return total;
    }
    bool wait(std::chrono::milliseconds timeout) noexcept override {
        const dds_return_t rc =
            dds_waitset_wait(waitset_, nullptr, 0,
                             std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count());
        return rc > 0;
    }
    void on_data(std::function<void()> fn) override {
        if (on_data_) throw RuntimeError("on_data() set twice on a reader of " + profile_);
        on_data_ = std::move(fn);
        dds_listener_t* l = dds_create_listener(this);
        dds_lset_data_available(
            l, [](dds_entity_t, void* self) { static_cast<CycloneReader*>(self)->on_data_(); });
        const dds_return_t rc = dds_set_listener(reader_, l);
        dds_delete_listener(l);
        if (rc != DDS_RETCODE_OK) {
            throw RuntimeError("Cyclone could not set a data listener: " + error_text(rc));
        }
    }
    int matched() const noexcept override {
        dds_subscription_matched_status_t st{};
        if (dds_get_subscription_matched_status(reader_, &st) != DDS_RETCODE_OK) return 0;
        return static_cast<int>(st.current_count);
    }
    std::optional<qos::Profile> effective_qos() const override {
        return read_back(reader_, profile_);
    }

  private:
    struct Writer {
        std::array<std::uint8_t, 16> guid{};
        std::shared_ptr<const std::vector<std::string>> partitions;
    };
    // The writer's GUID and partitions from discovery data, cached per publication handle.
    const Writer& writer(dds_instance_handle_t h) {
        if (auto it = writers_.find(h); it != writers_.end()) return it->second;
        static const Writer kUnknown{};
        dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_, h);
        if (ep == nullptr) return kUnknown;
        Writer w;
        std::copy(std::begin(ep->key.v), std::end(ep->key.v), w.guid.begin());
        std::vector<std::string> names;
        uint32_t n = 0;
        char** ps = nullptr;
        if (ep->qos != nullptr && dds_qget_partition(ep->qos, &n, &ps)) {
            for (uint32_t i = 0; i < n; ++i) {
                names.emplace_back(ps[i]);
                dds_free(ps[i]);
            }
            dds_free(ps);
        }
        w.partitions = std::make_shared<const std::vector<std::string>>(std::move(names));
        dds_builtintopic_free_endpoint(ep);
        return writers_.emplace(h, std::move(w)).first->second;  // only what discovery knew
    }

    std::shared_ptr<Core> core_;
    std::string profile_;
    dds_entity_t parent_ = 0;  ///< the participant, or the endpoint's own partitioned subscriber
    dds_entity_t reader_ = 0;
    dds_entity_t waitset_ = 0;
    dds_entity_t condition_ = 0;
    std::function<void()> on_data_;
    std::map<dds_instance_handle_t, Writer> writers_;
};

// The typed endpoints of every message in mw::Messages, by DDS type name.
struct Endpoints {
    std::unique_ptr<mw::detail::UntypedWriter> (*writer)(std::shared_ptr<Core>, const std::string&,
                                                         const qos::Profile&);
    std::unique_ptr<mw::detail::UntypedReader> (*reader)(std::shared_ptr<Core>, const std::string&,
                                                         const qos::Profile&);
};

const Endpoints& endpoints_of(const mw::detail::TypeSupport& ts) {
    static const std::map<std::string_view, Endpoints> table = [] {
        std::map<std::string_view, Endpoints> m;
        Messages::for_each([&](auto tag) {
            using T = typename decltype(tag)::type;
            m.emplace(
                Description<T>::kType,
                Endpoints{[](std::shared_ptr<Core> c, const std::string& topic,
                             const qos::Profile& p) -> std::unique_ptr<mw::detail::UntypedWriter> {
                              return std::make_unique<CycloneWriter<T>>(std::move(c), topic, p);
                          },
                          [](std::shared_ptr<Core> c, const std::string& topic,
                             const qos::Profile& p) -> std::unique_ptr<mw::detail::UntypedReader> {
                              return std::make_unique<CycloneReader<T>>(std::move(c), topic, p);
                          }});
        });
        return m;
    }();
    const auto it = table.find(ts.type_name);
    if (it == table.end()) {
        throw ConfigError("the Cyclone backend has no generated type for " +
                          std::string(ts.type_name) + " (mw::Messages in messages.hpp)");
    }
    return it->second;
}

class CycloneParticipant final : public Participant {
  public:
    explicit CycloneParticipant(const ParticipantConfig& config)
        : core_(std::make_shared<Core>(config)) {}

    Vendor vendor() const noexcept override { return Vendor::kCycloneDds; }

  protected:
    std::unique_ptr<mw::detail::UntypedWriter> open_writer(const mw::detail::TypeSupport& ts,
                                                           const std::string& topic,
                                                           const qos::Profile& q) override {
        return endpoints_of(ts).writer(core_, topic, q);
    }
    std::unique_ptr<mw::detail::UntypedReader> open_reader(const mw::detail::TypeSupport& ts,
                                                           const std::string& topic,
                                                           const qos::Profile& q) override {
        return endpoints_of(ts).reader(core_, topic, q);
    }

  private:
    std::shared_ptr<Core> core_;
};

}  // namespace

std::unique_ptr<Participant> make_participant(const ParticipantConfig& config) {
    return std::make_unique<CycloneParticipant>(config);
}

}  // namespace swarm::mw::cyclonedds
