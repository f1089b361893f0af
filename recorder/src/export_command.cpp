// `swarm export FILE --csv DIR [--topics ...]`: one CSV per topic (DIR/<topic>.csv), decoded to
// named columns, rows in reception order. `--mcap OUT.mcap`: the recording as MCAP
// (mcap_export.hpp), with a 3D scene whose rings come from the recording's analysis.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "csv.hpp"
#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/log.hpp"
#include "swarm/recorder/analysis.hpp"
#include "swarm/recorder/info.hpp"
#include "swarm/recorder/mcap_export.hpp"
#include "swarm/recorder/storage.hpp"
#include "typed.hpp"

namespace {

using namespace swarm;
using recorder::detail::Kind;

struct ExportOptions {
    std::string file;
    std::string csv_dir;
    std::string mcap;
    bool no_scene = false;
    double scene_dt = 0.1;
    std::uint64_t chunk_size = 1u << 20;
    std::string compression = "none";
    std::vector<std::string> topics;
};

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("recorder");
    return log;
}

struct TopicCsv {
    std::ofstream out;
    std::string path;
    std::optional<Kind> kind;
    std::uint64_t rows = 0;
};

// The phases of the run with their expected ring radii (summary.json of `swarm analyze`), for
// the scene's rings. Empty (with a warning) when the recording cannot be analysed (no
// scenario stored, no states).
std::vector<recorder::ScenePhase> scene_phases(const std::string& file) {
    auto log = logger();
    std::vector<recorder::ScenePhase> phases;
    const auto tmp = std::filesystem::temp_directory_path() /
                     ("swarm-export-" + std::to_string(::getpid()) + "-" +
                      std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    try {
        const auto r = recorder::analyze_recording(file, tmp);
        const auto& s = r.summary;
        const auto& params = s.at("parameters").at("phases");
        const auto& windows = s.at("phases");
        for (std::size_t i = 0; i < windows.size(); ++i) {
            recorder::ScenePhase p;
            p.name = windows[i].value("name", "");
            p.t_start = windows[i].at("t_start").get<double>();
            p.t_end = windows[i].at("t_end").get<double>();
            if (windows[i].contains("expected_radii")) {
                p.expected_radii = windows[i]["expected_radii"].get<std::vector<double>>();
            }
            if (i < params.size() && params[i].contains("k")) {
                const auto k = params[i]["k"].get<std::vector<double>>();
                if (k.size() == 3) p.k = {k[0], k[1], k[2]};
            }
            phases.push_back(std::move(p));
        }
    } catch (const recorder::RecordingFormatError&) {
        std::filesystem::remove_all(tmp);
        throw;
    } catch (const std::exception& e) {
        log->warn("no expected rings in the scene: the recording could not be analysed ({})",
                  e.what());
    }
    std::error_code ec;
    std::filesystem::remove_all(tmp, ec);
    return phases;
}

int run_mcap(const ExportOptions& o) {
    auto log = logger();
    auto reader = recorder::open_reader(o.file);
    recorder::require_topics(*reader, o.topics, o.file);
    recorder::McapExportOptions mo;
    mo.topics = o.topics;
    mo.scene = !o.no_scene;
    mo.scene_dt = o.scene_dt;
    mo.chunk_size = o.chunk_size;
    mo.compression = o.compression == "none" ? "" : o.compression;
    if (!recorder::mcap::compression_available(mo.compression)) {
        throw ConfigError("--mcap-compression " + o.compression +
                          ": not in this build (libzstd-dev / liblz4-dev were missing)");
    }
    if (mo.scene) mo.phases = scene_phases(o.file);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = recorder::export_mcap(*reader, o.file, o.mcap, mo);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& t : r.skipped_topics) {
        log->warn("topic '{}' is not a swarm type: skipped", t);
    }
    for (const auto& [name, n] : r.per_topic) log->info("{}: {} messages", name, n);
    log->info("{}: {} messages ({} scene updates) in {} chunks, {} bytes, {:.3f} s ({:.0f} msg/s)",
              o.mcap, r.stats.messages, r.scene_updates, r.stats.chunks, r.stats.bytes, s,
              s > 0 ? static_cast<double>(r.stats.messages) / s : 0.0);
    if (!mo.compression.empty() && r.stats.chunk_bytes_stored > 0) {
        log->info("{}: chunks {} -> {} bytes ({}, ratio {:.2f})", o.mcap,
                  r.stats.chunk_bytes_uncompressed, r.stats.chunk_bytes_stored, mo.compression,
                  static_cast<double>(r.stats.chunk_bytes_uncompressed) /
                      static_cast<double>(r.stats.chunk_bytes_stored));
    }
    return kExitOk;
}

int run_export(const ExportOptions& o) {
    auto log = logger();
    if (o.csv_dir.empty() && o.mcap.empty())
        throw ConfigError("export: give --csv DIR and/or --mcap FILE");
    if (!o.mcap.empty()) {
        run_mcap(o);
        if (o.csv_dir.empty()) return kExitOk;
    }
    auto reader = recorder::open_reader(o.file);
    recorder::require_topics(*reader, o.topics, o.file);
    const auto topics = reader->topics();
    std::error_code ec;
    std::filesystem::create_directories(o.csv_dir, ec);
    if (ec) throw RuntimeError("--csv '" + o.csv_dir + "': cannot create: " + ec.message());

    std::map<std::string, TopicCsv> files;
    std::set<std::string> stems;
    for (const auto& t : topics) {
        if (!o.topics.empty() &&
            std::find(o.topics.begin(), o.topics.end(), t.name) == o.topics.end()) {
            continue;
        }
        auto kind = recorder::detail::kind_of_type(t.type);
        if (!kind) kind = recorder::detail::kind_of_topic(t.name);
        if (!kind) {
            log->warn("topic '{}' has type '{}', not a swarm type: skipped", t.name, t.type);
            continue;
        }
        TopicCsv& f = files[t.name];
        f.kind = kind;
        // The file name comes from the topic name in the file: sanitised, and distinct per topic.
        std::string stem = recorder::detail::csv_file_stem(t.name);
        for (int i = 2; !stems.insert(stem).second; ++i) {
            stem = recorder::detail::csv_file_stem(t.name) + "_" + std::to_string(i);
        }
        if (stem != t.name) log->warn("topic '{}' is exported as {}.csv", t.name, stem);
        f.path = (std::filesystem::path(o.csv_dir) / (stem + ".csv")).string();
        f.out.open(f.path, std::ios::binary | std::ios::trunc);
        if (!f.out) throw RuntimeError("cannot write '" + f.path + "'");
        f.out << "reception_ns,source_ns,writer_guid,writer_seq,";
        recorder::detail::visit_kind(*kind, [&](auto tag) {
            using T = typename decltype(tag)::type;
            f.out << recorder::detail::csv_header<T>() << '\n';
        });
    }

    recorder::MessageFilter filter;
    filter.topics = o.topics;
    auto cursor = reader->read(filter);
    recorder::SerializedMessage m;
    std::string line;
    while (cursor->next(m)) {
        auto it = files.find(m.topic);
        if (it == files.end()) continue;
        TopicCsv& f = it->second;
        line.clear();
        line += std::to_string(m.reception_timestamp_ns) + ',' +
                std::to_string(m.source_timestamp_ns) + ',' + recorder::guid_to_hex(m.writer_guid) +
                ',' + std::to_string(m.writer_seq) + ',';
        recorder::detail::visit_kind(*f.kind, [&](auto tag) {
            using T = typename decltype(tag)::type;
            T sample{};
            if (!recorder::detail::decode(m.payload, sample)) {
                throw recorder::RecordingFormatError(
                    "recording '" + o.file + "': message " + std::to_string(m.writer_seq) +
                    " of writer " + recorder::guid_to_hex(m.writer_guid) + " on '" + m.topic +
                    "' does not decode as " + m.type + " (corrupt payload)");
            }
            recorder::detail::csv_fields(line, sample);
        });
        line += '\n';
        f.out << line;
        ++f.rows;
    }
    for (auto& [name, f] : files) {
        f.out.close();
        if (!f.out) throw RuntimeError("writing '" + f.path + "' failed");
        log->info("{}: {} rows", f.path, f.rows);
    }
    return kExitOk;
}

const app::CommandRegistrar kExport{
    "export", "Export a recording to one CSV per topic (--csv) and/or to MCAP (--mcap)",
    [](CLI::App& cmd) {
        auto o = std::make_shared<ExportOptions>();
        cmd.add_option("file", o->file, "Recording file")->required();
        cmd.add_option("--csv", o->csv_dir, "CSV output directory (created)");
        cmd.add_option("--mcap", o->mcap, "MCAP output file (replaced)");
        cmd.add_flag("--no-scene", o->no_scene, "MCAP: no /swarm/scene and formation frame");
        cmd.add_option("--scene-dt", o->scene_dt, "MCAP: scene update interval [s sim time]")
            ->check(CLI::Range(0.001, 10.0));
        cmd.add_option("--chunk-size", o->chunk_size, "MCAP: chunk size [B]")
            ->check(CLI::Range(std::uint64_t{1024}, std::uint64_t{1} << 30))
            ->capture_default_str();
        cmd.add_option("--mcap-compression", o->compression,
                       "MCAP: chunk compression none | zstd | lz4")
            ->check(CLI::IsMember({"none", "zstd", "lz4"}))
            ->capture_default_str();
        cmd.add_option("--topics", o->topics, "Topics to export (default: all recorded)");
        return [o] { return run_export(*o); };
    }};

}  // namespace
