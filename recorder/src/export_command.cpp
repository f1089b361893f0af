// `swarm export FILE --csv DIR [--topics ...]`: one CSV per topic (DIR/<topic>.csv), decoded to
// named columns, rows in reception order.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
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
#include "swarm/recorder/info.hpp"
#include "swarm/recorder/storage.hpp"
#include "typed.hpp"

namespace {

using namespace swarm;
using recorder::detail::Kind;

struct ExportOptions {
    std::string file;
    std::string csv_dir;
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

int run_export(const ExportOptions& o) {
    auto log = logger();
    auto reader = recorder::open_reader(o.file);
    const auto topics = reader->topics();
    for (const auto& want : o.topics) {
        bool found = false;
        for (const auto& t : topics) found = found || t.name == want;
        if (!found) throw ConfigError("--topics: '" + want + "' is not in " + o.file);
    }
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
    "export", "Export a recording to one CSV per topic, decoded to named columns",
    [](CLI::App& cmd) {
        auto o = std::make_shared<ExportOptions>();
        cmd.add_option("file", o->file, "Recording file")->required();
        cmd.add_option("--csv", o->csv_dir, "Output directory (created)")->required();
        cmd.add_option("--topics", o->topics, "Topics to export (default: all recorded)");
        return [o] { return run_export(*o); };
    }};

}  // namespace
