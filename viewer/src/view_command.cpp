// `swarm view RUN.swrec|RUN_DIR [-o viewer.html]`: one self-contained HTML page (three.js and
// the run inlined, no network) showing the swarm in 3D in the formation frame, with trails, the
// expected rings of each phase, a phase timeline, a time slider, play/pause and speed.
// A run directory is what `swarm sim`, `swarm launch`, `swarm analyze` or a sweep run leaves
// (trajectory.csv + summary.json); a recording is analysed first (recorder/analysis.hpp).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/app/command.hpp"
#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/common/log.hpp"
#include "swarm/mw/participant.hpp"
#include "swarm/recorder/analysis.hpp"
#include "swarm/recorder/live_view.hpp"
#include "swarm/recorder/recorder.hpp"
#include "swarm/recorder/storage.hpp"
#include "swarm/sim/output.hpp"
#include "viewer_assets.hpp"

namespace {

using namespace swarm;
namespace fs = std::filesystem;
using nlohmann::json;

struct ViewOptions {
    std::string input;
    std::string out;
    // --live: Foxglove WebSocket server fed from DDS
    bool live = false;
    std::string dds = "cyclonedds";
    std::uint32_t domain = 0;
    std::string host = "127.0.0.1";
    int port = 8765;
    std::string ready_file;
    std::string network_config;
    std::string security_dir;
    bool no_scene = false;
    double scene_dt = 0.1;
    double duration = 0.0;
    std::size_t client_buffer_kib = 4096;
};

std::shared_ptr<spdlog::logger> logger() {
    static const auto log = swarm::named_logger("viewer");
    return log;
}

json read_json_file(const fs::path& p) {
    std::ifstream in(p);
    if (!in) throw ConfigError("'" + p.string() + "': cannot open");
    try {
        return json::parse(in);
    } catch (const json::exception& e) {
        throw ConfigError("'" + p.string() + "': not valid JSON: " + e.what());
    }
}

// '<' is written as \u003c so that no text in the data can close the <script> element.
std::string script_safe(const std::string& s) {
    std::string out;
    out.reserve(s.size() + s.size() / 50);
    for (const char c : s) {
        if (c == '<') {
            out += "\\u003c";
        } else {
            out += c;
        }
    }
    return out;
}

double round4(double v) { return std::round(v * 1e4) / 1e4; }

// The page's data: frames in the formation frame (x minus the origin x_o(t) = integral of u_x
// over the phase schedule, as scripts/plot.py), phases with their expected radii.
json page_data(const std::vector<guidance::Frame>& frames, const json& summary,
               const std::string& source) {
    const json& params = summary.at("parameters").at("phases");
    std::vector<std::pair<double, double>> speeds;  // (t_start, u_x)
    for (const auto& p : params) {
        speeds.emplace_back(p.at("t_start").get<double>(), p.value("u_x", 0.0));
    }
    auto origin_x = [&](double t) {
        double x = 0.0;
        for (std::size_t i = 0; i < speeds.size(); ++i) {
            const double t1 = i + 1 < speeds.size() ? speeds[i + 1].first
                                                    : std::numeric_limits<double>::infinity();
            const double d = std::min(t, t1) - speeds[i].first;
            if (d > 0) x += speeds[i].second * d;
        }
        return x;
    };
    std::set<std::uint32_t> ids;
    for (const auto& f : frames) ids.insert(f.ids.begin(), f.ids.end());
    std::map<std::uint32_t, std::size_t> column;
    for (const auto id : ids) column.emplace(id, column.size());

    json d;
    d["title"] = summary.value("scenario", std::string("run")) + ", seed " +
                 summary.value("seed", json(0)).dump() + " (" +
                 summary.value("engine", std::string("?")) + ")";
    d["source"] = source;
    d["agents"] = std::vector<std::uint32_t>(ids.begin(), ids.end());
    json t = json::array(), x = json::array();
    for (const auto& f : frames) {
        t.push_back(f.t);
        json row = json::array();
        for (std::size_t i = 0; i < 3 * ids.size(); ++i) row.push_back(nullptr);
        const double ox = origin_x(f.t);
        for (std::size_t i = 0; i < f.ids.size(); ++i) {
            const std::size_t c = column.at(f.ids[i]);
            const auto& p = f.position[i];
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) continue;
            row[3 * c] = round4(p.x() - ox);
            row[3 * c + 1] = round4(p.y());
            row[3 * c + 2] = round4(p.z());
        }
        x.push_back(std::move(row));
    }
    d["t"] = std::move(t);
    d["x"] = std::move(x);
    json phases = json::array();
    const json& windows = summary.at("phases");
    for (std::size_t i = 0; i < windows.size(); ++i) {
        const json& w = windows[i];
        json p;
        p["name"] = w.value("name", std::to_string(i));
        p["t_start"] = w.at("t_start");
        p["t_end"] = w.at("t_end");
        p["expected_radii"] = w.value("expected_radii", json::array());
        p["rings"] = w.value("rings", json::array());
        p["k"] = i < params.size() ? params[i].value("k", json::array({1, 0, 0}))
                                   : json::array({1, 0, 0});
        phases.push_back(std::move(p));
    }
    d["phases"] = std::move(phases);
    return d;
}

std::string replace_once(std::string page, const std::string& marker, const std::string& with) {
    const auto at = page.find(marker);
    if (at == std::string::npos) throw RuntimeError("viewer template lacks " + marker);
    page.replace(at, marker.size(), with);
    return page;
}

// `swarm view --live`: a Recorder (every swarm topic from DDS, as `swarm record`) feeding a
// LiveView (the Foxglove WebSocket server) instead of a file.
int run_live(const ViewOptions& o) {
    auto log = logger();
    if (!o.input.empty()) throw ConfigError("--live takes no input file (it reads DDS)");
    if (o.duration < 0.0) throw ConfigError("--duration must be >= 0 s (0 = until stopped)");
    const auto pc = mw::participant_config(o, "swarm_view_live", mw::kRecorderIdentity);

    recorder::LiveViewOptions lo;
    lo.server.host = o.host;
    lo.server.port = static_cast<std::uint16_t>(o.port);
    lo.server.client_buffer_bytes = o.client_buffer_kib * 1024;
    lo.server.log = [log](int level, const std::string& line) {
        if (level > 0) {
            log->warn("{}", line);
        } else {
            log->info("{}", line);
        }
    };
    lo.scene = !o.no_scene;
    lo.scene_dt = o.scene_dt;
    recorder::LiveView live(lo);  // listens now: a taken port fails before any DDS work
    auto participant = mw::make_participant(pc);
    recorder::RecorderOptions ro;
    ro.flush_interval_ms = 10;  // the hand-over period from the DDS readers: latency, not I/O
    ro.on_error = [log](const std::string& e) { log->error("live view: {}", e); };
    recorder::Recorder rec(*participant, live, ro);
    rec.start();
    log->info(
        "live view on ws://{}:{} (Foxglove: Open connection -> Foxglove WebSocket), DDS {} "
        "domain {}",
        o.host, live.port(), mw::vendor_name(pc.vendor), o.domain);
    if (!o.ready_file.empty() &&
        !write_file_atomic(o.ready_file, std::to_string(live.port()) + '\n')) {
        throw RuntimeError("--ready-file " + o.ready_file + ": cannot be written");
    }
    const auto t0 = std::chrono::steady_clock::now();
    live.run([&] {
        return app::stop_requested() ||
               (o.duration > 0.0 &&
                std::chrono::steady_clock::now() - t0 >= std::chrono::duration<double>(o.duration));
    });
    rec.stop();
    const auto st = live.server_stats();
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& [topic, n] : live.published()) log->info("  {}: {} messages", topic, n);
    log->info(
        "stopped after {:.1f} s: {} messages from DDS ({} skipped), {} frames to clients, {} "
        "dropped (slow clients), {} clients ({} refused, {} closed for bad input), {} bytes",
        secs, live.message_count(), live.skipped(), st.frames_queued, st.frames_dropped,
        st.clients_accepted, st.clients_refused, st.clients_closed_bad_input, st.bytes_sent);
    return kExitOk;
}

int run_view(const ViewOptions& o) {
    auto log = logger();
    if (o.live) return run_live(o);
    if (o.input.empty())
        throw ConfigError("swarm view: give a recording or run directory, or --live");
    if (!viewer::kHaveThree) {
        throw RuntimeError(
            "swarm view: this build has no three.js inlined (tools/node/node_modules was missing "
            "at build time): run scripts/setup.sh (npm ci in tools/node), then rebuild");
    }
    const fs::path in(o.input);
    std::error_code ec;
    if (!fs::exists(in, ec)) throw ConfigError("'" + o.input + "': no such file or directory");
    fs::path run_dir = in;
    fs::path tmp;
    std::string out = o.out;
    if (fs::is_regular_file(in)) {  // a recording: analyse it into a temporary run directory
        tmp = fs::temp_directory_path() /
              ("swarm-view-" + std::to_string(::getpid()) + "-" +
               std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
        recorder::analyze_recording(o.input, tmp);
        run_dir = tmp;
        if (out.empty()) out = (in.parent_path() / in.stem()).string() + "_view.html";
    } else if (out.empty()) {
        out = (in / "viewer.html").string();
    }
    struct Cleanup {
        fs::path p;
        ~Cleanup() {
            std::error_code e;
            if (!p.empty()) fs::remove_all(p, e);
        }
    } cleanup{tmp};
    const fs::path traj = run_dir / "trajectory.csv";
    const fs::path summ = run_dir / "summary.json";
    for (const auto& p : {traj, summ}) {
        if (!fs::is_regular_file(p, ec)) {
            throw ConfigError("'" + o.input + "': not a run directory (no " +
                              p.filename().string() +
                              "; expected the output of swarm sim, "
                              "launch, analyze or a sweep run) and not a recording");
        }
    }
    std::vector<guidance::Frame> frames;
    try {
        frames = sim::read_trajectory_csv(traj);
    } catch (const RuntimeError& e) {
        throw ConfigError(e.what());  // bad input, exit 2
    }
    if (frames.empty()) throw ConfigError("'" + traj.string() + "': no frames");
    const json summary = read_json_file(summ);
    json data;
    try {
        data = page_data(frames, summary, o.input);
        if (!tmp.empty()) {  // the analysis of a recording says engine "sim": name the file
            data["title"] = summary.value("scenario", std::string("run")) + ", seed " +
                            summary.value("seed", json(0)).dump() + " (recording " +
                            in.filename().string() + ")";
        }
    } catch (const json::exception& e) {
        throw ConfigError("'" + summ.string() + "': not a swarm summary.json: " + e.what());
    }

    const json three = {{"core", viewer::three_core()},
                        {"module", viewer::three_module()},
                        {"orbit", viewer::three_orbit_controls()}};
    std::string page = viewer::page_html();
    page = replace_once(page, "/*SWARM_DATA*/", script_safe(data.dump()));
    page = replace_once(page, "/*SWARM_THREE*/",
                        "window.SWARM_THREE = " + script_safe(three.dump()) + ";");
    const std::string js = viewer::page_js();
    if (js.find("</script") != std::string::npos) throw RuntimeError("viewer.js contains </script");
    page = replace_once(page, "/*SWARM_VIEWER_JS*/", js);

    std::ofstream f(out, std::ios::binary | std::ios::trunc);
    if (!f) throw RuntimeError("cannot write '" + out + "'");
    f << page;
    f.close();
    if (!f) throw RuntimeError("writing '" + out + "' failed");
    log->info("{}: {} agents, {} frames, {} phases, {} bytes (self-contained; open in a browser)",
              out, data["agents"].size(), frames.size(), data["phases"].size(), page.size());
    return kExitOk;
}

const app::CommandRegistrar kView{
    "view", "Write a self-contained 3D viewer page (HTML, three.js inlined) of a run or recording",
    [](CLI::App& cmd) {
        auto o = std::make_shared<ViewOptions>();
        cmd.add_option("input", o->input,
                       "Recording (.swrec) or run directory (trajectory.csv + summary.json)");
        cmd.add_option("-o,--out", o->out,
                       "Output HTML (default: RUN_DIR/viewer.html, RECORDING_view.html)");
        cmd.add_flag("--live", o->live,
                     "Serve the running swarm live over Foxglove's WebSocket protocol "
                     "(foxglove.websocket.v1) from DDS");
        cmd.add_option("--dds", o->dds, "--live: middleware vendor: fastdds | cyclonedds")
            ->capture_default_str();
        cmd.add_option("--domain", o->domain, "--live: DDS domain id")->capture_default_str();
        cmd.add_option("--host", o->host, "--live: IPv4 address to listen on")
            ->capture_default_str();
        cmd.add_option("--port", o->port, "--live: TCP port (0 = any free port)")
            ->check(CLI::Range(0, 65535))
            ->capture_default_str();
        cmd.add_option("--ready-file", o->ready_file,
                       "--live: write the listening port to this file once serving");
        cmd.add_option("--duration", o->duration,
                       "--live: stop after this long [s] (0 = until "
                       "SIGINT/SIGTERM)")
            ->capture_default_str();
        cmd.add_flag("--no-scene", o->no_scene,
                     "--live: no /swarm/scene and /swarm/formation_frame channels");
        cmd.add_option("--scene-dt", o->scene_dt,
                       "--live: one scene update per this much simulation time [s]")
            ->check(swarm::app::finite_range(0.01, 10.0))
            ->capture_default_str();
        cmd.add_option("--client-buffer", o->client_buffer_kib,
                       "--live: output buffer per client [KiB]; a message that does not fit is "
                       "dropped for that client (counted)")
            ->check(CLI::Range(std::size_t{64}, std::size_t{1} << 20))
            ->capture_default_str();
        cmd.add_option("--network-config", o->network_config,
                       "--live: vendor network XML (default: loopback only)");
        cmd.add_option("--security", o->security_dir,
                       "--live: DDS Security keystore made by `swarm keys` (identity: recorder)");
        return [o] { return run_view(*o); };
    }};

}  // namespace
