// `swarm replay FILE [--rate X] [--begin T] [--end T] [--topics ...] [--loop] --dds VENDOR
//               [--domain D]`
// Decodes the recorded samples and republishes them with their original timing scaled by the
// rate, one DataWriter per recorded writer (so per-writer order and keyed instances survive),
// on either vendor.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/log.hpp"
#include "swarm/mw/participant.hpp"
#include "swarm/recorder/info.hpp"
#include "swarm/recorder/player.hpp"
#include "swarm/recorder/recorder.hpp"
#include "swarm/recorder/storage.hpp"
#include "typed.hpp"

namespace {

using namespace swarm;
using recorder::detail::Kind;

/// The default --max-rate [messages/s]. A lockstep recording holds bursts (a run at 30x real
/// time: 400 states in 28 ms, 57 000/s at --rate 4) that a best-effort reader cannot absorb
/// at once: with DDS Security a recorder lost 85 of 643 states, a contiguous block inside the
/// densest burst (docs/robustness.md). 20 000/s (50 us apart) is 4x a 100-agent realtime
/// swarm at 50 Hz.
constexpr double kDefaultMaxRate = 20000.0;

struct ReplayOptions {
    std::string file;
    double rate = 1.0;
    std::optional<double> begin;
    std::optional<double> end;
    std::vector<std::string> topics;
    bool loop = false;
    std::string dds = "cyclonedds";
    std::uint32_t domain = 0;
    std::string network_config;
    std::string security_dir;  // DDS Security keystore; empty = off
    std::string identity;
    double match_timeout = 3.0;
    double linger = 1.0;
    double max_rate = kDefaultMaxRate;
};

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("recorder");
    return log;
}

/// A DataWriter for one recorded writer, publishing decoded payloads.
struct ReplayWriter {
    virtual ~ReplayWriter() = default;
    virtual bool publish(const recorder::SerializedMessage& m) = 0;
    [[nodiscard]] virtual int matched() const = 0;
};

template <class T>
struct TypedReplayWriter final : ReplayWriter {
    std::unique_ptr<mw::Writer<T>> writer;
    T sample{};
    bool publish(const recorder::SerializedMessage& m) override {
        if (!recorder::detail::decode(m.payload, sample)) {
            throw recorder::RecordingFormatError(
                "message " + std::to_string(m.writer_seq) + " of writer " +
                recorder::guid_to_hex(m.writer_guid) + " on topic '" + m.topic +
                "' does not decode as " + m.type + " (corrupt payload)");
        }
        return writer->write(sample);
    }
    [[nodiscard]] int matched() const override { return writer->matched(); }
};

std::optional<Kind> kind_for(const std::string& topic, const std::string& type) {
    if (auto k = recorder::detail::kind_of_type(type)) return k;
    return recorder::detail::kind_of_topic(topic);
}

int run_replay(const ReplayOptions& o) {
    auto log = logger();
    recorder::PlayOptions po;
    po.rate = o.rate;
    po.begin_s = o.begin;
    po.end_s = o.end;
    po.topics = o.topics;
    po.loop = o.loop;
    po.max_rate = o.max_rate;
    po.stop = [] { return app::stop_requested(); };
    recorder::validate(po);
    if (o.match_timeout < 0.0) throw ConfigError("--match-timeout must be >= 0 s");

    const auto pc = mw::participant_config(o, "swarm_replay",
                                           o.identity.empty() ? mw::kReplayIdentity : o.identity);

    auto reader = recorder::open_reader(o.file);
    recorder::require_topics(*reader, o.topics, o.file);
    const auto topics = reader->topics();
    const auto summary = recorder::summarize(*reader, o.file);

    auto participant = mw::make_participant(pc);
    std::map<std::pair<std::string, recorder::WriterGuid>, std::unique_ptr<ReplayWriter>> writers;
    for (const auto& w : summary.writers) {
        if (!o.topics.empty() &&
            std::find(o.topics.begin(), o.topics.end(), w.topic) == o.topics.end()) {
            continue;
        }
        std::string type;
        for (const auto& t : topics) {
            if (t.name == w.topic) type = t.type;
        }
        const auto kind = kind_for(w.topic, type);
        if (!kind) {
            log->warn("topic '{}' (type '{}') is not a swarm type: not replayed", w.topic, type);
            continue;
        }
        writers[{w.topic, w.guid}] = recorder::detail::visit_kind(*kind, [&](auto tag) {
            using T = typename decltype(tag)::type;
            auto tw = std::make_unique<TypedReplayWriter<T>>();
            tw->writer = participant->writer<T>(w.topic);  // the swarm's own QoS for T
            return std::unique_ptr<ReplayWriter>(std::move(tw));
        });
    }
    // Wait (bounded) until every writer sees a reader, so the first samples are not lost.
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                               std::chrono::duration<double>(o.match_timeout));
    for (;;) {
        bool all = true;
        for (const auto& [key, w] : writers) all = all && w->matched() > 0;
        if (all || app::stop_requested() || std::chrono::steady_clock::now() >= deadline) {
            if (!all) log->warn("not every writer matched a reader within {} s", o.match_timeout);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    log->info("replaying {} ({} writers) at rate {} over {} domain {}", o.file, writers.size(),
              o.rate, mw::vendor_name(pc.vendor), o.domain);

    recorder::SteadyClock clock;
    const auto stats =
        recorder::play(*reader, po, clock, [&](const recorder::SerializedMessage& m) {
            auto it = writers.find({m.topic, m.writer_guid});
            return it != writers.end() && it->second->publish(m);
        });
    // Let reliable samples reach late acknowledgers before the writers go away.
    const auto linger_end =
        std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                               std::chrono::duration<double>(o.linger));
    while (!app::stop_requested() && std::chrono::steady_clock::now() < linger_end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    log->info("replayed {} samples ({} refused, {} passes, {} held back by --max-rate {}/s){}",
              stats.published, stats.failed, stats.loops, stats.paced, o.max_rate,
              stats.stopped ? ", stopped" : "");
    return stats.failed == 0 ? kExitOk : kExitFailure;
}

const app::CommandRegistrar kReplay{
    "replay", "Republish a recording onto DDS with its original timing (scaled by --rate)",
    [](CLI::App& cmd) {
        auto o = std::make_shared<ReplayOptions>();
        cmd.add_option("file", o->file, "Recording file")->required();
        cmd.add_option("--rate", o->rate, "Playback speed factor (> 0)")->capture_default_str();
        cmd.add_option("--begin", o->begin, "Start at this offset from the first message [s]");
        cmd.add_option("--end", o->end, "Stop at this offset from the first message [s]");
        cmd.add_option("--topics", o->topics, "Topics to replay (default: all recorded)");
        cmd.add_flag("--loop", o->loop, "Start over at the end until stopped");
        cmd.add_option("--dds", o->dds, "Middleware vendor: fastdds | cyclonedds")
            ->capture_default_str();
        cmd.add_option("--domain", o->domain, "DDS domain id")->capture_default_str();
        swarm::app::add_security_options(cmd, *o, "replay");
        cmd.add_option("--match-timeout", o->match_timeout,
                       "Wait at most this long for readers before playing [s]")
            ->capture_default_str();
        cmd.add_option("--max-rate", o->max_rate,
                       "Publish at most this many messages per second: a burst of the recording "
                       "is spread out so that a best-effort reader can take it (0: no limit)")
            ->capture_default_str();
        cmd.add_option("--linger", o->linger,
                       "Keep the writers this long after the last sample [s]")
            ->capture_default_str();
        return [o] { return run_replay(*o); };
    }};

}  // namespace
