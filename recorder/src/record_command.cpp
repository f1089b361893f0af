// `swarm record --out FILE [--topics ...] --dds VENDOR [--domain D] [--duration T]
//               [--scenario FILE] [--set FIELD=VALUE ...] [--seed S]`
// Records the swarm topics until SIGINT/SIGTERM, the run's RunControl stop, or the duration.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/common/log.hpp"
#include "swarm/common/version.hpp"
#include "swarm/mw/participant.hpp"
#include "swarm/recorder/json_channels.hpp"
#include "swarm/recorder/mcap_writer.hpp"
#include "swarm/recorder/recorder.hpp"
#include "swarm/recorder/storage.hpp"
#include "swarm/sim/scenario.hpp"

#ifndef SWARM_MW_VERSIONS
#define SWARM_MW_VERSIONS "unknown"
#endif

namespace {

struct RecordOptions {
    std::string out;
    std::vector<std::string> topics;
    std::string state_qos;
    std::string ready_file;
    int ready_writers = 0;
    std::string dds = "cyclonedds";
    std::uint32_t domain = 0;
    double duration = 0.0;
    std::string scenario;
    std::vector<std::string> overrides;
    std::string seed;
    std::string network_config;
    std::string security_dir;  // DDS Security keystore; empty = off
    std::string identity;
    std::string format = "sqlite";  // sqlite | mcap
    std::uint64_t mcap_chunk_size = 1u << 20;
    std::string mcap_compression = "none";
    bool overwrite = false;
    bool append = false;
    bool ignore_run_stop = false;
    double run_stop_grace = 0.5;
};

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("recorder");
    return log;
}

std::string read_file(const std::string& path) {
    return swarm::read_config_file(path, "--scenario file");
}

int run_record(const RecordOptions& o) {
    using namespace swarm;
    auto log = logger();
    if (o.duration < 0.0) throw ConfigError("--duration must be >= 0 s (0 = until stopped)");
    if (o.run_stop_grace < 0.0) throw ConfigError("--run-stop-grace must be >= 0 s");
    const auto pc = mw::participant_config(o, "swarm_record",
                                           o.identity.empty() ? mw::kRecorderIdentity : o.identity);
    (void)recorder::select_topics(o.topics);  // bad names are a usage error before any I/O
    const std::string scenario = o.scenario.empty() ? std::string() : read_file(o.scenario);
    if (!o.overrides.empty() && o.scenario.empty()) throw ConfigError("--set needs --scenario");
    // A scenario the analysis could not load is a usage error now, not after the run.
    if (!o.scenario.empty()) {
        (void)sim::parse_scenario(scenario, o.scenario, o.overrides,
                                  std::filesystem::path(o.scenario).parent_path());
    }

    auto participant = mw::make_participant(pc);
    recorder::StorageWriterOptions so;
    so.overwrite = o.overwrite;
    so.append = o.append;
    if (o.append && o.format != "sqlite") {
        throw ConfigError("--append is for --format sqlite (an MCAP file ends with its index)");
    }
    if (o.append && o.overwrite) throw ConfigError("--append and --overwrite exclude each other");
    // MCAP straight from DDS: the same channels and JSON as `swarm export --mcap` (no scene).
    std::unique_ptr<recorder::StorageWriter> storage;
    recorder::McapStorageWriter* mcap = nullptr;
    if (o.format == "mcap") {
        recorder::McapRecordOptions mo;
        mo.chunk_size = o.mcap_chunk_size;
        mo.compression = o.mcap_compression == "none" ? "" : o.mcap_compression;
        if (!recorder::mcap::compression_available(mo.compression)) {
            throw ConfigError("--mcap-compression " + o.mcap_compression +
                              ": not in this build (libzstd-dev / liblz4-dev were missing)");
        }
        auto w = std::make_unique<recorder::McapStorageWriter>(o.out, so, mo);
        mcap = w.get();
        storage = std::move(w);
    } else {
        storage = recorder::open_writer(o.out, so, o.format);
    }
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    storage->set_metadata(recorder::meta::kVendor, std::string(mw::vendor_name(pc.vendor)));
    storage->set_metadata(recorder::meta::kDomain, std::to_string(o.domain));
    storage->set_metadata(recorder::meta::kVersion, std::string(kVersion));
    storage->set_metadata(recorder::meta::kMwVersions, SWARM_MW_VERSIONS);
    storage->set_metadata(recorder::meta::kCommandLine, app::command_line());
    storage->set_metadata(recorder::meta::kHost, host);
    if (!o.seed.empty()) storage->set_metadata(recorder::meta::kSeed, o.seed);
    if (!o.scenario.empty()) {
        storage->set_metadata(recorder::meta::kScenarioPath, o.scenario);
        storage->set_metadata(recorder::meta::kScenario, scenario);
        std::string lines;
        for (const auto& s : o.overrides) lines += s + '\n';
        storage->set_metadata(recorder::meta::kScenarioOverrides, lines);
    }
    storage->flush();

    recorder::RecorderOptions ro;
    ro.topics = o.topics;
    ro.state_qos = o.state_qos;
    ro.on_error = [log](const std::string& e) { log->error("storage failed: {}", e); };
    recorder::Recorder rec(*participant, *storage, ro);
    rec.start();
    log->info("recording to {} over {} domain {}", o.out, mw::vendor_name(pc.vendor), o.domain);

    const auto t0 = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point stop_seen_at{};
    const char* reason = "signal";
    bool ready = o.ready_file.empty();
    while (!app::stop_requested()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto now = std::chrono::steady_clock::now();
        // A storage error (disk full) ends the recording now: what was committed stays
        // readable, and whoever runs us (a launcher) sees the exit code at once instead of a
        // recorder that runs on without storing anything.
        if (!rec.storage_error().empty()) {
            reason = "storage error";
            break;
        }
        // Ready once a state was taken from every writer, not only once our reader matched
        // them: a match is seen on each side separately (Fast DDS learns the reader's side and
        // the writer's side from two discovery messages), and a VOLATILE writer that has not
        // matched us yet does not send us what it writes now. A lockstep agent announces its
        // x_0 until the first grant, which comes only after this file: its first state taken
        // here is that x_0, and the writer sends us every later one.
        if (!ready && rec.matched(mw::kStateTopic) >= o.ready_writers &&
            rec.heard(mw::kStateTopic) >= o.ready_writers) {
            // Tells a launcher that the first states of a run will not be missed.
            if (!write_file_atomic(o.ready_file,
                                   std::to_string(rec.heard(mw::kStateTopic)) + '\n')) {
                throw RuntimeError("--ready-file " + o.ready_file + ": cannot be written");
            }
            log->info("ready: {} state writers matched, a state taken from each",
                      rec.heard(mw::kStateTopic));
            ready = true;
        }
        if (o.duration > 0.0 && now - t0 >= std::chrono::duration<double>(o.duration)) {
            reason = "duration";
            break;
        }
        if (!o.ignore_run_stop && rec.run_stop_seen()) {
            if (stop_seen_at == std::chrono::steady_clock::time_point{}) stop_seen_at = now;
            // Give the agents' final states and statistics a moment to arrive.
            if (now - stop_seen_at >= std::chrono::duration<double>(o.run_stop_grace)) {
                reason = "run stop";
                break;
            }
        }
    }
    rec.stop();
    storage->close();
    std::uint64_t total = 0;
    for (const auto& [topic, c] : rec.counters()) {
        log->info("  {}: {} samples", topic, c.stored);
        total += c.stored;
    }
    log->info("stopped ({}): {} samples in {}", reason, total, o.out);
    if (mcap) {
        const auto secs =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        log->info(
            "mcap: {} messages written, {} skipped (not decodable), {} bytes, {:.1f} s; "
            "chunks {} -> {} bytes ({})",
            mcap->message_count(), mcap->skipped_messages(), mcap->bytes(), secs,
            mcap->chunk_bytes_uncompressed(), mcap->chunk_bytes_stored(), o.mcap_compression);
    }
    return kExitOk;
}

const swarm::app::CommandRegistrar kRecord{
    "record", "Record the swarm topics (serialized, with writer identity and timestamps)",
    [](CLI::App& cmd) {
        auto o = std::make_shared<RecordOptions>();
        cmd.add_option("--out", o->out, "Recording file to create")->required();
        cmd.add_option("--state-qos", o->state_qos,
                       "QoS profile of the state reader (default state_record: BEST_EFFORT; "
                       "state_lockstep for a lockstep run: RELIABLE, nothing lost)")
            ->check([](const std::string& name) {
                try {
                    (void)swarm::qos::profile(name);
                    return std::string();
                } catch (const std::exception& e) {
                    return std::string(e.what());
                }
            });
        cmd.add_option(
            "--ready-file", o->ready_file,
            "Create this file once --ready-writers state writers are matched and a state was "
            "taken from each");
        cmd.add_option("--ready-writers", o->ready_writers,
                       "State writers to match before creating --ready-file")
            ->check(CLI::NonNegativeNumber);
        cmd.add_option("--topics", o->topics,
                       "Topics to record (default: swarm_state swarm_command swarm_run "
                       "swarm_clock swarm_link_stats)");
        cmd.add_option("--dds", o->dds, "Middleware vendor: fastdds | cyclonedds")
            ->capture_default_str();
        cmd.add_option("--domain", o->domain, "DDS domain id")->capture_default_str();
        cmd.add_option("--duration", o->duration, "Stop after this long [s] (0 = until stopped)")
            ->capture_default_str();
        cmd.add_option("--scenario", o->scenario,
                       "Scenario file of the run (stored in the record)");
        cmd.add_option("--set", o->overrides,
                       "Scenario override FIELD=VALUE of the run (repeatable, stored with the "
                       "scenario; swarm analyze applies them)");
        cmd.add_option("--seed", o->seed, "Seed of the run (stored in the record)");
        swarm::app::add_security_options(cmd, *o, "recorder");
        cmd.add_option("--format", o->format,
                       "Storage format: sqlite (a .swrec that swarm info/replay/analyze read) | "
                       "mcap (MCAP with JSON channels, as swarm export --mcap; read by Foxglove "
                       "and the MCAP tools, not by swarm info/replay/analyze)")
            ->check(CLI::IsMember({"sqlite", "mcap"}))
            ->capture_default_str();
        cmd.add_option("--mcap-chunk-size", o->mcap_chunk_size,
                       "MCAP chunk size [B] (--format mcap)")
            ->check(CLI::Range(std::uint64_t{1024}, std::uint64_t{1} << 30))
            ->capture_default_str();
        cmd.add_option("--mcap-compression", o->mcap_compression,
                       "MCAP chunk compression (--format mcap): none | zstd | lz4")
            ->check(CLI::IsMember({"none", "zstd", "lz4"}))
            ->capture_default_str();
        cmd.add_flag("--overwrite", o->overwrite, "Replace an existing --out file");
        cmd.add_flag("--append", o->append,
                     "Continue an existing --out recording (a restarted recorder: its messages "
                     "follow the old ones; created if missing; sqlite only)");
        cmd.add_flag("--ignore-run-stop", o->ignore_run_stop,
                     "Keep recording after the run's RunControl stop");
        cmd.add_option("--run-stop-grace", o->run_stop_grace,
                       "Keep recording this long after the RunControl stop [s]")
            ->capture_default_str();
        return [o] { return run_record(*o); };
    }};

}  // namespace
