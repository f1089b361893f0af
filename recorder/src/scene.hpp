#pragma once
// Internal: the 3D scene of the swarm as Foxglove messages (foxglove.SceneUpdate: a sphere, a
// label and a trail per UAV, the expected rings of the current phase; foxglove.FrameTransform:
// the formation frame as the root). Shared by the MCAP export (mcap_export.cpp) and the live
// view (live_view.cpp). Pure: JSON text only.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "json_fields.hpp"
#include "swarm/mw/messages.hpp"
#include "swarm/recorder/mcap_export.hpp"

namespace swarm::recorder::detail {

inline constexpr const char* kSceneTopic = "/swarm/scene";
inline constexpr const char* kFrameTopic = "/swarm/formation_frame";
inline constexpr const char* kFormationFrame = "formation";
inline constexpr const char* kWorldFrame = "world";

// Formation origin x_o(t) = integral over the phase schedule of u_x (world x) [m].
struct OriginTrack {
    std::vector<std::pair<double, double>> segments;  // (t_effective, u_x), sorted
    [[nodiscard]] double at(double t) const {
        double x = 0.0;
        for (std::size_t i = 0; i < segments.size(); ++i) {
            const double t0 = segments[i].first;
            const double t1 = i + 1 < segments.size() ? segments[i + 1].first
                                                      : std::numeric_limits<double>::infinity();
            const double dt = std::min(t, t1) - t0;
            if (dt > 0) x += segments[i].second * dt;
        }
        return x;
    }
};

struct Colour {
    double r, g, b;
};
// Ten well-separated hues (the matplotlib tab10 palette's values), the same order as plot.py.
constexpr Colour kPalette[10] = {
    {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
    {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
    {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}};

// Scene coordinates to 1 mm (the scene is for the eye; the states keep full precision).
inline void mm(std::string& s, double v) {
    if (!std::isfinite(v)) {
        s += "null";
        return;
    }
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 3);
    s.append(buf, r.ptr);
}
inline void xyz(std::string& s, double x, double y, double z) {
    s += "{\"x\":";
    mm(s, x);
    s += ",\"y\":";
    mm(s, y);
    s += ",\"z\":";
    mm(s, z);
    s += '}';
}
inline void colour(std::string& s, const Colour& c, double a) {
    s += "{\"r\":";
    json_number(s, c.r);
    s += ",\"g\":";
    json_number(s, c.g);
    s += ",\"b\":";
    json_number(s, c.b);
    s += ",\"a\":";
    json_number(s, a);
    s += '}';
}
inline void stamp(std::string& s, std::uint64_t ns) {
    s += "{\"sec\":" + std::to_string(ns / 1000000000u) +
         ",\"nsec\":" + std::to_string(ns % 1000000000u) + '}';
}
constexpr const char* kIdentityPose =
    R"({"position":{"x":0,"y":0,"z":0},"orientation":{"x":0,"y":0,"z":0,"w":1}})";

struct AgentTrack {
    double t = -std::numeric_limits<double>::infinity();
    msg::Vec3 position{};
    std::deque<msg::Vec3> trail;  // formation-frame positions at scene updates
};

// Builds SceneUpdate and FrameTransform messages from the stream of states.
class SceneBuilder {
  public:
    SceneBuilder(const McapExportOptions& o, OriginTrack origin)
        : o_(o), origin_(std::move(origin)) {
        // A trail point every trail_dt_ (at most 40 per trail, so that a scene update of a big
        // swarm stays small), plus the current position.
        trail_dt_ = std::max(o.scene_dt, o.trail_s / 40.0);
        trail_points_ = std::max<std::size_t>(
            2, static_cast<std::size_t>(std::ceil(o.trail_s / std::max(trail_dt_, 1e-6))));
    }

    /// Replaces the formation origin's schedule (the live view learns it as commands arrive).
    void set_origin(OriginTrack origin) { origin_ = std::move(origin); }

    /// Feeds a state; returns true when a scene update is due (then call scene()/frame()).
    bool add(const msg::AgentState& s) {
        if (!std::isfinite(s.t) || std::abs(s.t) > 1e7) return false;
        for (double v : s.position) {
            if (!std::isfinite(v) || std::abs(v) > 1e6) return false;
        }
        AgentTrack& a = agents_[s.id];
        if (s.t < a.t) return false;  // an older sample (replayed or reordered): keep the newest
        a.t = s.t;
        a.position = s.position;
        max_t_ = std::max(max_t_, s.t);
        if (!next_k_) next_k_ = static_cast<std::int64_t>(std::ceil(s.t / o_.scene_dt - 1e-9));
        const double due = static_cast<double>(*next_k_) * o_.scene_dt;
        if (max_t_ + 1e-9 < due) return false;
        bool all = true;
        for (const auto& [id, t] : agents_) all = all && t.t + 1e-9 >= due;
        if (!all && max_t_ < due + 1.0) return false;  // wait up to 1 s for stragglers
        now_t_ = due;
        next_k_ = static_cast<std::int64_t>(std::floor(max_t_ / o_.scene_dt + 1e-9)) + 1;
        if (now_t_ + 1e-9 >= last_trail_t_ + trail_dt_) {
            last_trail_t_ = now_t_;
            const double ox = origin_.at(now_t_);
            for (auto& [id, t] : agents_) {
                t.trail.push_back({t.position[0] - ox, t.position[1], t.position[2]});
                while (t.trail.size() > trail_points_) t.trail.pop_front();
            }
        }
        return true;
    }

    std::string scene(std::uint64_t log_ns) const {
        const double ox = origin_.at(now_t_);
        std::string s = R"({"deletions":[],"entities":[)";
        bool first = true;
        auto entity = [&](const std::string& id) {
            if (!first) s += ',';
            first = false;
            s += R"({"timestamp":)";
            stamp(s, log_ns);
            s += R"(,"frame_id":")";
            s += kFormationFrame;
            s += R"(","id":)";
            json_string(s, id);
            s += R"(,"lifetime":{"sec":0,"nsec":0},"frame_locked":true,"metadata":[],)";
            s += R"("arrows":[],"cubes":[],"cylinders":[],"triangles":[],"models":[],)";
        };
        for (const auto& [id, a] : agents_) {
            const Colour& c = kPalette[id % 10];
            entity("uav/" + std::to_string(id));
            s += R"("spheres":[{"pose":{"position":)";
            xyz(s, a.position[0] - ox, a.position[1], a.position[2]);
            s += R"(,"orientation":{"x":0,"y":0,"z":0,"w":1}},"size":)";
            xyz(s, 0.5, 0.5, 0.5);
            s += R"(,"color":)";
            colour(s, c, 1.0);
            s += R"(}],"lines":[{"type":0,"pose":)";
            s += kIdentityPose;
            s += R"(,"thickness":2,"scale_invariant":true,"points":[)";
            for (std::size_t i = 0; i < a.trail.size(); ++i) {
                xyz(s, a.trail[i][0], a.trail[i][1], a.trail[i][2]);
                s += ',';
            }
            xyz(s, a.position[0] - ox, a.position[1], a.position[2]);
            s += R"(],"color":)";
            colour(s, c, 0.8);
            s += R"(,"colors":[],"indices":[]}],"texts":[{"pose":{"position":)";
            xyz(s, a.position[0] - ox, a.position[1], a.position[2] + 0.6);
            s += R"(,"orientation":{"x":0,"y":0,"z":0,"w":1}},"billboard":true,"font_size":14,)";
            s += R"("scale_invariant":true,"color":)";
            colour(s, c, 1.0);
            s += R"(,"text":)";
            json_string(s, std::to_string(id));
            s += "}]}";
        }
        // The expected rings of the phase at now_t_, as circles normal to k about the origin.
        const ScenePhase* phase = nullptr;
        for (const auto& p : o_.phases) {
            if (now_t_ + 1e-9 >= p.t_start) phase = &p;
        }
        entity("rings");
        s += R"("spheres":[],"texts":[],"lines":[)";
        if (phase) {
            auto [e1, e2] = plane_basis(phase->k);
            bool first_ring = true;
            for (double r : phase->expected_radii) {
                if (!std::isfinite(r) || r <= 0) continue;
                if (!first_ring) s += ',';
                first_ring = false;
                s += R"({"type":1,"pose":)";
                s += kIdentityPose;
                s += R"(,"thickness":1.5,"scale_invariant":true,"points":[)";
                constexpr int kSegments = 72;
                for (int i = 0; i < kSegments; ++i) {
                    const double a = 2.0 * M_PI * i / kSegments;
                    const double ca = r * std::cos(a), sa = r * std::sin(a);
                    if (i) s += ',';
                    xyz(s, ca * e1[0] + sa * e2[0], ca * e1[1] + sa * e2[1],
                        ca * e1[2] + sa * e2[2]);
                }
                s += R"(],"color":{"r":0.2,"g":0.2,"b":0.2,"a":0.9},"colors":[],"indices":[]})";
            }
        }
        s += "]}]}";
        return s;
    }

    std::string frame(std::uint64_t log_ns) const {
        std::string s = R"({"timestamp":)";
        stamp(s, log_ns);
        s += R"(,"parent_frame_id":")";
        s += kFormationFrame;
        s += R"(","child_frame_id":")";
        s += kWorldFrame;
        s += R"(","translation":)";
        xyz(s, -origin_.at(now_t_), 0, 0);
        s += R"(,"rotation":{"x":0,"y":0,"z":0,"w":1}})";
        return s;
    }

  private:
    static std::pair<msg::Vec3, msg::Vec3> plane_basis(const msg::Vec3& k) {
        double n = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
        msg::Vec3 u = n > 0 ? msg::Vec3{k[0] / n, k[1] / n, k[2] / n} : msg::Vec3{0, 0, 1};
        // Helper axis: the world axis least aligned with u.
        int m = 0;
        for (int i = 1; i < 3; ++i) {
            if (std::abs(u[i]) < std::abs(u[m])) m = i;
        }
        msg::Vec3 h{0, 0, 0};
        h[m] = 1;
        msg::Vec3 e1{u[1] * h[2] - u[2] * h[1], u[2] * h[0] - u[0] * h[2],
                     u[0] * h[1] - u[1] * h[0]};
        n = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
        for (double& v : e1) v /= n;
        msg::Vec3 e2{u[1] * e1[2] - u[2] * e1[1], u[2] * e1[0] - u[0] * e1[2],
                     u[0] * e1[1] - u[1] * e1[0]};
        return {e1, e2};
    }

    const McapExportOptions& o_;
    OriginTrack origin_;
    double trail_dt_ = 0.1;
    double last_trail_t_ = -std::numeric_limits<double>::infinity();
    std::size_t trail_points_;
    std::map<std::uint32_t, AgentTrack> agents_;
    std::optional<std::int64_t> next_k_;
    double max_t_ = -std::numeric_limits<double>::infinity();
    double now_t_ = 0.0;
};

}  // namespace swarm::recorder::detail
