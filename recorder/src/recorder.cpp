#include "swarm/recorder/recorder.hpp"

#include <chrono>
#include <condition_variable>
#include <set>
#include <type_traits>

#include "swarm/common/clock.hpp"
#include "swarm/common/error.hpp"
#include "typed.hpp"

namespace swarm::recorder {

using detail::Kind;

std::vector<TopicSpec> default_topics() {
    std::vector<TopicSpec> v;
    for (Kind k = 0; k < detail::kKindCount; ++k) {
        v.push_back({std::string(detail::default_topic(k)), std::string(detail::record_qos(k))});
    }
    return v;
}

std::vector<TopicSpec> select_topics(const std::vector<std::string>& names) {
    const auto all = default_topics();
    if (names.empty()) return all;
    std::vector<TopicSpec> out;
    for (const auto& n : names) {
        bool found = false;
        for (const auto& t : all) {
            if (t.name == n) {
                found = true;
                bool dup = false;
                for (const auto& o : out) dup = dup || o.name == n;
                if (!dup) out.push_back(t);
            }
        }
        if (!found) {
            std::string allowed;
            for (const auto& t : all) allowed += (allowed.empty() ? "" : ", ") + t.name;
            throw ConfigError("unknown topic '" + n + "' (allowed: " + allowed + ")");
        }
    }
    return out;
}

/// One topic's reader behind a type-erased poll.
struct Recorder::TopicReader {
    virtual ~TopicReader() = default;
    /// Wait up to `timeout` for data, take it and append it encoded. Sets run_stop on a stop.
    virtual void poll(std::chrono::milliseconds timeout, std::vector<SerializedMessage>& out,
                      bool& run_stop) = 0;
    [[nodiscard]] virtual int matched() const = 0;
    /// Distinct writers a sample was taken from (written by poll's thread, read by any).
    std::atomic<int> heard{0};
    std::string topic;
};

namespace {

template <class T>
struct TypedReader final : Recorder::TopicReader {
    std::unique_ptr<mw::Reader<T>> reader;
    std::string type = detail::type_name_of<T>();
    std::vector<mw::Received<T>> buf;
    std::map<WriterGuid, std::uint64_t> arrivals;  // fallback sequence per writer
    std::set<WriterGuid> writers;                  // every writer a sample was taken from

    void poll(std::chrono::milliseconds timeout, std::vector<SerializedMessage>& out,
              bool& run_stop) override {
        if (!reader->wait(timeout)) return;
        buf.clear();
        reader->take(buf);
        for (auto& r : buf) {
            SerializedMessage m;
            m.topic = topic;
            m.type = type;
            m.payload = detail::encode(r.data);
            std::copy(r.info.writer_guid.begin(), r.info.writer_guid.end(), m.writer_guid.begin());
            if (writers.insert(m.writer_guid).second) heard.store(static_cast<int>(writers.size()));
            m.writer_seq = r.info.writer_seq;
            if (m.writer_seq == 0) {
                // The vendor does not expose the RTPS number (Cyclone 0.10): use the message's
                // own sequence, else count arrivals (then gaps are not detectable).
                const auto app = detail::app_sequence(r.data);
                const std::uint64_t n = ++arrivals[m.writer_guid];
                m.writer_seq = app ? *app : n;
            }
            m.source_timestamp_ns = r.info.source_timestamp_ns;
            m.reception_timestamp_ns =
                r.info.reception_timestamp_ns != 0 ? r.info.reception_timestamp_ns : realtime_ns();
            if constexpr (std::is_same_v<T, msg::RunControl>) {
                if (r.data.state == 1) run_stop = true;
            }
            out.push_back(std::move(m));
        }
    }
    [[nodiscard]] int matched() const override { return reader->matched(); }
};

}  // namespace

Recorder::Recorder(mw::Participant& participant, StorageWriter& storage, RecorderOptions options)
    : participant_(participant), storage_(storage), options_(std::move(options)) {}

Recorder::~Recorder() {
    try {
        stop();
    } catch (...) {  // NOLINT(bugprone-empty-catch): the destructor must not throw
    }
}

void Recorder::start() {
    if (started_.exchange(true)) return;
    for (const auto& spec : select_topics(options_.topics)) {
        const Kind kind = *detail::kind_of_topic(spec.name);
        std::unique_ptr<TopicReader> r = detail::visit_kind(kind, [&](auto tag) {
            using T = typename decltype(tag)::type;
            auto typed = std::make_unique<TypedReader<T>>();
            const std::string& qos =
                std::is_same_v<T, msg::AgentState> && !options_.state_qos.empty()
                    ? options_.state_qos
                    : spec.qos;
            typed->reader =
                participant_.reader<T>(spec.name, qos, mw::kAllPartitions);  // every partition
            if (!typed->reader) {
                throw RuntimeError("cannot create a reader for topic '" + spec.name + "'");
            }
            return std::unique_ptr<TopicReader>(std::move(typed));
        });
        r->topic = spec.name;
        counters_[spec.name];
        readers_.push_back(std::move(r));
    }
    for (auto& r : readers_) {
        threads_.emplace_back([this, reader = r.get()] {
            std::vector<SerializedMessage> local;
            for (;;) {
                const bool last = stopping_.load();
                bool run_stop = false;
                reader->poll(std::chrono::milliseconds(last ? 0 : 50), local, run_stop);
                if (run_stop) run_stop_.store(true);
                if (!local.empty()) push(std::move(local), reader->topic);
                local.clear();
                if (last) break;  // one final non-blocking take after the stop request
            }
        });
    }
    storage_thread_ = std::thread([this] { storage_loop(); });
}

void Recorder::push(std::vector<SerializedMessage>&& batch, const std::string& topic) {
    std::lock_guard lock(mutex_);
    counters_[topic].received += batch.size();
    if (pending_.empty()) {
        pending_ = std::move(batch);
    } else {
        pending_.insert(pending_.end(), std::make_move_iterator(batch.begin()),
                        std::make_move_iterator(batch.end()));
    }
}

void Recorder::write_pending() {
    std::vector<SerializedMessage> batch;
    {
        std::lock_guard lock(mutex_);
        batch.swap(pending_);
        if (!storage_error_.empty()) return;
    }
    try {
        storage_.write(batch);
        storage_.flush();
        std::lock_guard lock(mutex_);
        for (const auto& m : batch) ++counters_[m.topic].stored;
    } catch (const std::exception& e) {
        std::lock_guard lock(mutex_);
        storage_error_ = e.what();
        if (options_.on_error) options_.on_error(storage_error_);
    }
}

void Recorder::storage_loop() {
    const auto period = std::chrono::milliseconds(options_.flush_interval_ms);
    auto next = std::chrono::steady_clock::now() + period;
    while (!stopping_.load()) {
        std::this_thread::sleep_until(
            std::min(next, std::chrono::steady_clock::now() + std::chrono::milliseconds(20)));
        if (std::chrono::steady_clock::now() >= next) {
            write_pending();
            next += period;
            if (next < std::chrono::steady_clock::now())
                next = std::chrono::steady_clock::now() + period;
        }
    }
}

void Recorder::stop() {
    if (!started_.load() || stopping_.exchange(true)) return;
    for (auto& t : threads_) t.join();
    threads_.clear();
    if (storage_thread_.joinable()) storage_thread_.join();
    write_pending();  // everything the readers took before they stopped
    std::lock_guard lock(mutex_);
    if (!storage_error_.empty()) throw StorageWriteError(storage_error_);
}

std::string Recorder::storage_error() const {
    std::lock_guard lock(mutex_);
    return storage_error_;
}

std::map<std::string, TopicCounters> Recorder::counters() const {
    std::lock_guard lock(mutex_);
    return counters_;
}

int Recorder::matched(std::string_view topic) const {
    int n = 0;
    for (const auto& r : readers_) {
        if (r->topic == topic) n += r->matched();
    }
    return n;
}

int Recorder::heard(std::string_view topic) const {
    int n = 0;
    for (const auto& r : readers_) {
        if (r->topic == topic) n += r->heard.load();
    }
    return n;
}

int Recorder::matched() const {
    int n = 0;
    for (const auto& r : readers_) n += r->matched();
    return n;
}

}  // namespace swarm::recorder
