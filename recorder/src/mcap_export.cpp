// Recording -> MCAP (mcap_export.hpp). Two passes over the storage: the FormationCommands first
// (they fix the formation origin for the scene), then every message in reception order.
#include "swarm/recorder/mcap_export.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>

#include "json_fields.hpp"
#include "scene.hpp"
#include "swarm/recorder/info.hpp"
#include "typed.hpp"

namespace swarm::recorder {

namespace {

using detail::kFrameTopic;
using detail::kSceneTopic;
using detail::OriginTrack;
using detail::SceneBuilder;

std::string decode_error(const std::string& source, const SerializedMessage& m) {
    return "recording '" + source + "': message " + std::to_string(m.writer_seq) + " of writer " +
           guid_to_hex(m.writer_guid) + " on '" + m.topic + "' does not decode as " + m.type +
           " (corrupt payload)";
}

}  // namespace

std::string scene_update_schema() {
    // Foxglove's foxglove.SceneUpdate, restricted to what the export writes (JSON encoding).
    const std::string num = R"({"type":"number"})";
    const std::string vec3 =
        R"({"type":"object","properties":{"x":)" + num + R"(,"y":)" + num + R"(,"z":)" + num + "}}";
    const std::string quat = R"({"type":"object","properties":{"x":)" + num + R"(,"y":)" + num +
                             R"(,"z":)" + num + R"(,"w":)" + num + "}}";
    const std::string pose =
        R"({"type":"object","properties":{"position":)" + vec3 + R"(,"orientation":)" + quat + "}}";
    const std::string color = R"({"type":"object","properties":{"r":)" + num + R"(,"g":)" + num +
                              R"(,"b":)" + num + R"(,"a":)" + num + "}}";
    const std::string time =
        R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},)"
        R"("nsec":{"type":"integer","minimum":0,"maximum":999999999}}})";
    const std::string arr_any = R"({"type":"array","items":{"type":"object"}})";
    const std::string sphere = R"({"type":"object","title":"foxglove.SpherePrimitive",)"
                               R"("properties":{"pose":)" +
                               pose + R"(,"size":)" + vec3 + R"(,"color":)" + color + "}}";
    const std::string line =
        R"({"type":"object","title":"foxglove.LinePrimitive","properties":{)"
        R"("type":{"type":"integer","description":"0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"},)"
        R"("pose":)" +
        pose + R"(,"thickness":)" + num + R"(,"scale_invariant":{"type":"boolean"},"points":)" +
        R"({"type":"array","items":)" + vec3 + R"(},"color":)" + color +
        R"(,"colors":{"type":"array","items":)" + color +
        R"(},"indices":{"type":"array","items":{"type":"integer","minimum":0}}}})";
    const std::string text = R"({"type":"object","title":"foxglove.TextPrimitive","properties":{)"
                             R"("pose":)" +
                             pose + R"(,"billboard":{"type":"boolean"},"font_size":)" + num +
                             R"(,"scale_invariant":{"type":"boolean"},"color":)" + color +
                             R"(,"text":{"type":"string"}}})";
    const std::string entity =
        R"({"type":"object","title":"foxglove.SceneEntity","properties":{"timestamp":)" + time +
        R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + time +
        R"(,"frame_locked":{"type":"boolean"},"metadata":)" + arr_any + R"(,"arrows":)" + arr_any +
        R"(,"cubes":)" + arr_any + R"(,"spheres":{"type":"array","items":)" + sphere +
        R"(},"cylinders":)" + arr_any + R"(,"lines":{"type":"array","items":)" + line +
        R"(},"triangles":)" + arr_any + R"(,"texts":{"type":"array","items":)" + text +
        R"(},"models":)" + arr_any + "}}";
    return R"({"$schema":"https://json-schema.org/draft/2020-12/schema",)"
           R"("title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":)" +
           arr_any + R"(,"entities":{"type":"array","items":)" + entity + "}}}";
}

std::string frame_transform_schema() {
    const std::string num = R"({"type":"number"})";
    return R"({"$schema":"https://json-schema.org/draft/2020-12/schema",)"
           R"("title":"foxglove.FrameTransform","type":"object","properties":{)"
           R"("timestamp":{"type":"object","properties":{"sec":{"type":"integer","minimum":0},)"
           R"("nsec":{"type":"integer","minimum":0,"maximum":999999999}}},)"
           R"("parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},)"
           R"("translation":{"type":"object","properties":{"x":)" +
           num + R"(,"y":)" + num + R"(,"z":)" + num +
           R"(}},"rotation":{"type":"object","properties":{"x":)" + num + R"(,"y":)" + num +
           R"(,"z":)" + num + R"(,"w":)" + num + "}}}}";
}

McapExportResult export_mcap(const StorageReader& reader, const std::string& source,
                             const std::string& out, const McapExportOptions& o) {
    McapExportResult result;
    const auto topics = reader.topics();

    // Pass 1: the phase schedule's speeds, for the formation origin.
    OriginTrack origin;
    std::optional<detail::Kind> command_kind =
        detail::kind_of_type(mw::codec::type_name<msg::FormationCommand>());
    if (o.scene && command_kind) {
        MessageFilter f;
        for (const auto& t : topics) {
            if (t.type == mw::codec::type_name<msg::FormationCommand>()) f.topics.push_back(t.name);
        }
        if (!f.topics.empty()) {
            std::map<double, double> by_t;
            auto cursor = reader.read(f);
            SerializedMessage m;
            while (cursor->next(m)) {
                msg::FormationCommand c;
                if (!detail::decode(m.payload, c)) {
                    throw RecordingFormatError(decode_error(source, m));
                }
                if (std::isfinite(c.t_effective) && std::isfinite(c.u_x)) {
                    by_t[c.t_effective] = c.u_x;
                }
            }
            origin.segments.assign(by_t.begin(), by_t.end());
        }
    }

    mcap::WriterOptions wo;
    wo.chunk_size = o.chunk_size;
    wo.compression = o.compression;
    mcap::Writer w(out, wo);
    {
        const auto md = reader.metadata();
        w.add_metadata("swarm.recording", std::map<std::string, std::string>(md.begin(), md.end()));
    }

    struct Out {
        std::uint16_t channel;
        detail::Kind kind;
        std::uint64_t count = 0;
    };
    std::map<std::string, Out> channels;
    std::map<detail::Kind, std::uint16_t> schema_of_kind;
    for (const auto& t : topics) {
        if (!o.topics.empty() &&
            std::find(o.topics.begin(), o.topics.end(), t.name) == o.topics.end()) {
            continue;
        }
        auto kind = detail::kind_of_type(t.type);
        if (!kind) kind = detail::kind_of_topic(t.name);
        if (!kind) {
            result.skipped_topics.push_back(t.name);
            continue;
        }
        auto it = schema_of_kind.find(*kind);
        if (it == schema_of_kind.end()) {
            const std::string schema = detail::visit_kind(*kind, [](auto tag) {
                return detail::json_schema<typename decltype(tag)::type>();
            });
            it = schema_of_kind.emplace(*kind, w.add_schema(t.type, "jsonschema", schema)).first;
        }
        const std::map<std::string, std::string> meta{
            {"dds_type", t.type},
            {"dds_payload_encoding", t.encoding},
            {"qos_profile", std::string(detail::default_qos(*kind))}};
        channels[t.name] = Out{w.add_channel(it->second, t.name, "json", meta), *kind};
    }

    const auto state_kind = detail::kind_of_type(mw::codec::type_name<msg::AgentState>());
    std::optional<SceneBuilder> scene;
    std::uint16_t scene_channel = 0, frame_channel = 0;
    if (o.scene) {
        scene.emplace(o, origin);
        const auto ss = w.add_schema("foxglove.SceneUpdate", "jsonschema", scene_update_schema());
        scene_channel = w.add_channel(ss, kSceneTopic, "json");
        const auto fs =
            w.add_schema("foxglove.FrameTransform", "jsonschema", frame_transform_schema());
        frame_channel = w.add_channel(fs, kFrameTopic, "json");
    }

    MessageFilter filter;
    for (const auto& [name, c] : channels) filter.topics.push_back(name);
    if (filter.topics.empty()) {
        result.stats = w.close();
        return result;
    }
    auto cursor = reader.read(filter);
    SerializedMessage m;
    std::string json;
    json.reserve(1024);
    std::uint32_t scene_seq = 0;
    while (cursor->next(m)) {
        auto it = channels.find(m.topic);
        if (it == channels.end()) continue;
        Out& c = it->second;
        json.clear();
        const auto log_ns =
            static_cast<std::uint64_t>(std::max<std::int64_t>(0, m.reception_timestamp_ns));
        bool scene_due = false;
        detail::visit_kind(c.kind, [&](auto tag) {
            using T = typename decltype(tag)::type;
            T sample{};
            if (!detail::decode(m.payload, sample)) {
                throw RecordingFormatError(decode_error(source, m));
            }
            detail::json_message(json, sample);
            if constexpr (std::is_same_v<T, msg::AgentState>) {
                if (scene && state_kind && c.kind == *state_kind) scene_due = scene->add(sample);
            }
        });
        w.write_message(
            c.channel, static_cast<std::uint32_t>(m.writer_seq), log_ns,
            static_cast<std::uint64_t>(std::max<std::int64_t>(0, m.source_timestamp_ns)), json);
        ++c.count;
        if (scene_due) {
            ++scene_seq;
            w.write_message(frame_channel, scene_seq, log_ns, log_ns, scene->frame(log_ns));
            w.write_message(scene_channel, scene_seq, log_ns, log_ns, scene->scene(log_ns));
            ++result.scene_updates;
        }
    }
    for (const auto& [name, c] : channels) result.per_topic[name] = c.count;
    result.stats = w.close();
    return result;
}

}  // namespace swarm::recorder
