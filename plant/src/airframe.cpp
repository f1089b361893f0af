#include "swarm/plant/airframe.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "swarm/common/error.hpp"
#include "swarm/common/file.hpp"
#include "swarm/common/yaml.hpp"

#ifndef SWARM_PLANT_AIRFRAME_DIR
#define SWARM_PLANT_AIRFRAME_DIR "plant/airframes"
#endif

namespace swarm::plant {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Errors read "file:line:col: field: message" (line and column 1-based, as editors show them).
class Reader {
  public:
    explicit Reader(std::string origin) : origin_(std::move(origin)) {}

    [[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                           const std::string& message) const {
        std::ostringstream os;
        os << origin_;
        if (node.IsDefined() && node.Mark().line >= 0) {
            os << ':' << node.Mark().line + 1 << ':' << node.Mark().column + 1;
        }
        os << ": " << field << ": " << message;
        throw ConfigError(os.str());
    }

    // A mapping whose keys must all be in `allowed`.
    YAML::Node map(const YAML::Node& parent, const std::string& key, const std::string& field,
                   const std::set<std::string>& allowed) const {
        const YAML::Node node = parent[key];
        if (!node) fail(parent, field, "missing section");
        if (!node.IsMap()) fail(node, field, "must be a mapping");
        check_keys(node, field, allowed);
        return node;
    }

    void check_keys(const YAML::Node& node, const std::string& field,
                    const std::set<std::string>& allowed) const {
        for (const auto& kv : node) {
            const std::string k = kv.first.as<std::string>();
            if (!allowed.contains(k)) {
                std::string list;
                for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
                fail(kv.first, field + "." + k, "unknown key (allowed: " + list + ")");
            }
        }
    }

    double number(const YAML::Node& parent, const std::string& key, const std::string& field,
                  double lo, double hi) const {
        const YAML::Node node = parent[key];
        if (!node) fail(parent, field, "missing (range [" + fmt(lo) + ", " + fmt(hi) + "])");
        double value = 0.0;
        if (yaml_quoted(node)) fail(node, field, "is quoted: a string, not a number");
        try {
            value = node.as<double>();
        } catch (const YAML::Exception&) {
            fail(node, field, "must be a number");
        }
        if (!std::isfinite(value) || value < lo || value > hi) {
            fail(node, field,
                 "value " + fmt(value) + " out of range [" + fmt(lo) + ", " + fmt(hi) + "]");
        }
        return value;
    }

    std::string text(const YAML::Node& parent, const std::string& key,
                     const std::string& field) const {
        const YAML::Node node = parent[key];
        if (!node || !node.IsScalar()) fail(parent, field, "missing string");
        return node.as<std::string>();
    }

    std::vector<std::complex<double>> poles(const YAML::Node& parent, const std::string& key,
                                            const std::string& field, std::size_t count) const {
        const YAML::Node node = parent[key];
        if (!node) fail(parent, field, "missing list of [re, im] poles");
        if (!node.IsSequence()) fail(node, field, "must be a list of [re, im] pairs");
        std::vector<std::complex<double>> out;
        for (std::size_t i = 0; i < node.size(); ++i) {
            const YAML::Node p = node[i];
            const std::string f = field + "[" + std::to_string(i) + "]";
            if (!p.IsSequence() || p.size() != 2) fail(p, f, "must be [re, im]");
            double re = 0.0, im = 0.0;
            if (yaml_quoted(p[0]) || yaml_quoted(p[1])) fail(p, f, "quoted: strings, not numbers");
            try {
                re = p[0].as<double>();
                im = p[1].as<double>();
            } catch (const YAML::Exception&) {
                fail(p, f, "must be two numbers [re, im]");
            }
            if (!std::isfinite(re) || !std::isfinite(im) || re >= 0.0 || re < -1000.0) {
                fail(p, f, "real part must be in [-1000, 0) rad/s (stable pole)");
            }
            out.emplace_back(re, std::abs(im));
            if (im != 0.0) out.emplace_back(re, -std::abs(im));
        }
        if (out.size() != count) {
            fail(node, field,
                 "gives " + std::to_string(out.size()) +
                     " poles (complex ones count twice); need " + std::to_string(count));
        }
        return out;
    }

    static std::string fmt(double v) {
        std::ostringstream os;
        os << v;
        return os.str();
    }

  private:
    std::string origin_;
};

}  // namespace

const char* effector_name(int effector) noexcept {
    switch (effector) {
        case kElevator:
            return "elevator";
        case kAileron:
            return "aileron";
        case kRudder:
            return "rudder";
        case kThrust:
            return "thrust";
        default:
            return "?";
    }
}

Airframe parse_airframe(const std::string& yaml_text, const std::string& origin) {
    const Reader rd(origin);
    YAML::Node root;
    try {
        root = load_yaml_strict(yaml_text, origin);
    } catch (const YAML::Exception& e) {
        throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ":" +
                          std::to_string(e.mark.column + 1) + ": YAML syntax: " + e.msg);
    }
    if (!root.IsMap()) rd.fail(root, "(top level)", "must be a mapping");
    rd.check_keys(root, "(top level)",
                  {"name", "source", "mass", "inertia", "geometry", "environment", "propulsion",
                   "aero", "actuators", "trim", "controller"});

    Airframe af;
    af.file = origin;
    af.name = rd.text(root, "name", "name");
    af.source = rd.text(root, "source", "source");
    af.mass = rd.number(root, "mass", "mass", 0.01, 1000.0);

    const auto in = rd.map(root, "inertia", "inertia", {"ixx", "iyy", "izz", "ixz"});
    af.ixx = rd.number(in, "ixx", "inertia.ixx", 1e-6, 1e4);
    af.iyy = rd.number(in, "iyy", "inertia.iyy", 1e-6, 1e4);
    af.izz = rd.number(in, "izz", "inertia.izz", 1e-6, 1e4);
    af.ixz = rd.number(in, "ixz", "inertia.ixz", -1e4, 1e4);
    if (af.ixx * af.izz - af.ixz * af.ixz <= 0.0) {
        rd.fail(in, "inertia", "tensor not positive definite (need ixx izz > ixz^2)");
    }

    const auto geo = rd.map(root, "geometry", "geometry", {"wing_area", "span", "chord"});
    af.wing_area = rd.number(geo, "wing_area", "geometry.wing_area", 1e-4, 1e3);
    af.span = rd.number(geo, "span", "geometry.span", 1e-3, 100.0);
    af.chord = rd.number(geo, "chord", "geometry.chord", 1e-3, 100.0);

    const auto env = rd.map(root, "environment", "environment", {"air_density", "gravity"});
    af.air_density = rd.number(env, "air_density", "environment.air_density", 0.01, 2.0);
    af.gravity = rd.number(env, "gravity", "environment.gravity", 0.1, 30.0);

    const auto prop = rd.map(root, "propulsion", "propulsion", {"thrust_offset_z"});
    af.thrust_offset_z =
        rd.number(prop, "thrust_offset_z", "propulsion.thrust_offset_z", -10.0, 10.0);

    const auto aero =
        rd.map(root, "aero", "aero", {"lift", "drag", "pitch", "side", "roll", "yaw"});
    auto& c = af.aero;
    constexpr double kBig = 1000.0;
    {
        const auto s =
            rd.map(aero, "lift", "aero.lift", {"cl0", "cl_alpha", "cl_alphadot", "cl_q", "cl_de"});
        c.cl0 = rd.number(s, "cl0", "aero.lift.cl0", -kBig, kBig);
        c.cl_alpha = rd.number(s, "cl_alpha", "aero.lift.cl_alpha", 0.0, kBig);
        c.cl_alphadot = rd.number(s, "cl_alphadot", "aero.lift.cl_alphadot", -kBig, kBig);
        c.cl_q = rd.number(s, "cl_q", "aero.lift.cl_q", -kBig, kBig);
        c.cl_de = rd.number(s, "cl_de", "aero.lift.cl_de", -kBig, kBig);
    }
    {
        const auto s = rd.map(aero, "drag", "aero.drag", {"cd0", "cd_k", "cd_cl_min"});
        c.cd0 = rd.number(s, "cd0", "aero.drag.cd0", 0.0, kBig);
        c.cd_k = rd.number(s, "cd_k", "aero.drag.cd_k", 0.0, kBig);
        c.cd_cl_min = rd.number(s, "cd_cl_min", "aero.drag.cd_cl_min", -kBig, kBig);
    }
    {
        const auto s = rd.map(aero, "pitch", "aero.pitch", {"cm0", "cm_alpha", "cm_q", "cm_de"});
        c.cm0 = rd.number(s, "cm0", "aero.pitch.cm0", -kBig, kBig);
        c.cm_alpha = rd.number(s, "cm_alpha", "aero.pitch.cm_alpha", -kBig, kBig);
        c.cm_q = rd.number(s, "cm_q", "aero.pitch.cm_q", -kBig, kBig);
        c.cm_de = rd.number(s, "cm_de", "aero.pitch.cm_de", -kBig, kBig);
    }
    {
        const auto s = rd.map(aero, "side", "aero.side", {"cy_beta", "cy_p", "cy_r", "cy_dr"});
        c.cy_beta = rd.number(s, "cy_beta", "aero.side.cy_beta", -kBig, kBig);
        c.cy_p = rd.number(s, "cy_p", "aero.side.cy_p", -kBig, kBig);
        c.cy_r = rd.number(s, "cy_r", "aero.side.cy_r", -kBig, kBig);
        c.cy_dr = rd.number(s, "cy_dr", "aero.side.cy_dr", -kBig, kBig);
    }
    {
        const auto s = rd.map(aero, "roll", "aero.roll", {"cl_beta", "cl_p", "cl_r", "cl_da"});
        c.cl_beta = rd.number(s, "cl_beta", "aero.roll.cl_beta", -kBig, kBig);
        c.cl_p = rd.number(s, "cl_p", "aero.roll.cl_p", -kBig, kBig);
        c.cl_r = rd.number(s, "cl_r", "aero.roll.cl_r", -kBig, kBig);
        c.cl_da = rd.number(s, "cl_da", "aero.roll.cl_da", -kBig, kBig);
    }
    {
        const auto s = rd.map(aero, "yaw", "aero.yaw", {"cn_beta", "cn_p", "cn_r", "cn_dr"});
        c.cn_beta = rd.number(s, "cn_beta", "aero.yaw.cn_beta", -kBig, kBig);
        c.cn_p = rd.number(s, "cn_p", "aero.yaw.cn_p", -kBig, kBig);
        c.cn_r = rd.number(s, "cn_r", "aero.yaw.cn_r", -kBig, kBig);
        c.cn_dr = rd.number(s, "cn_dr", "aero.yaw.cn_dr", -kBig, kBig);
    }

    const auto act =
        rd.map(root, "actuators", "actuators", {"elevator", "aileron", "rudder", "thrust"});
    for (int e = 0; e < kNumEffectors; ++e) {
        const std::string name = effector_name(e);
        const std::string field = "actuators." + name;
        const bool thrust = e == kThrust;
        const auto s = rd.map(act, name, field, {"bandwidth", thrust ? "limit" : "limit_deg"});
        af.actuators[e].bandwidth = rd.number(s, "bandwidth", field + ".bandwidth", 0.1, 1000.0);
        af.actuators[e].limit =
            thrust ? rd.number(s, "limit", field + ".limit", 1e-3, 1e4)
                   : rd.number(s, "limit_deg", field + ".limit_deg", 0.1, 90.0) * kDeg;
    }

    const auto trim = rd.map(root, "trim", "trim", {"speed"});
    af.trim_speed = rd.number(trim, "speed", "trim.speed", 1.0, 200.0);

    const auto ctl =
        rd.map(root, "controller", "controller", {"longitudinal_poles", "lateral_poles"});
    af.longitudinal_poles = rd.poles(ctl, "longitudinal_poles", "controller.longitudinal_poles", 8);
    af.lateral_poles = rd.poles(ctl, "lateral_poles", "controller.lateral_poles", 9);
    return af;
}

Airframe load_airframe(const std::string& path) {
    return parse_airframe(read_config_file(path, "airframe file"), path);
}

std::string default_airframe_path() {
    return std::string(SWARM_PLANT_AIRFRAME_DIR) + "/ultrastick25e.yaml";
}

}  // namespace swarm::plant
