#include "swarm/recorder/live_view.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <optional>

#include "json_fields.hpp"
#include "scene.hpp"
#include "swarm/recorder/json_channels.hpp"
#include "typed.hpp"

namespace swarm::recorder {

struct LiveView::Impl {
    LiveViewOptions o;
    McapExportOptions scene_options;  // referenced by the scene builder: declared before it
    std::optional<detail::SceneBuilder> scene;
    std::map<double, double> commands;  // t_effective -> u_x, for the formation origin
    std::map<std::string, std::uint32_t> channel_of_topic;
    std::uint32_t scene_channel = 0, frame_channel = 0;
    std::unique_ptr<foxglove::Server> server;
    mutable std::mutex mutex;  // the counters below
    std::map<std::string, std::uint64_t> published;
    std::uint64_t count = 0, skipped = 0;
    std::string json;
};

LiveView::LiveView(LiveViewOptions options) : impl_(std::make_unique<Impl>()) {
    Impl& s = *impl_;
    s.o = std::move(options);
    std::vector<foxglove::Channel> channels;
    for (const auto& c : default_json_channels()) {
        const auto id = static_cast<std::uint32_t>(channels.size() + 1);
        channels.push_back(
            {id, c.topic, c.message_encoding, c.schema_name, c.schema, c.schema_encoding});
        s.channel_of_topic[c.topic] = id;
    }
    if (s.o.scene) {
        s.scene_options.scene_dt = s.o.scene_dt;
        s.scene.emplace(s.scene_options, detail::OriginTrack{});
        s.scene_channel = static_cast<std::uint32_t>(channels.size() + 1);
        channels.push_back({s.scene_channel, detail::kSceneTopic, "json", "foxglove.SceneUpdate",
                            scene_update_schema(), "jsonschema"});
        s.frame_channel = static_cast<std::uint32_t>(channels.size() + 1);
        channels.push_back({s.frame_channel, detail::kFrameTopic, "json", "foxglove.FrameTransform",
                            frame_transform_schema(), "jsonschema"});
    }
    s.server = std::make_unique<foxglove::Server>(s.o.server, std::move(channels));
}

LiveView::~LiveView() = default;

std::uint16_t LiveView::port() const noexcept { return impl_->server->port(); }

void LiveView::run(const std::function<bool()>& stop) { impl_->server->run(stop); }

foxglove::ServerStats LiveView::server_stats() const { return impl_->server->stats(); }

std::map<std::string, std::uint64_t> LiveView::published() const {
    std::lock_guard lock(impl_->mutex);
    return impl_->published;
}

std::uint64_t LiveView::skipped() const noexcept {
    std::lock_guard lock(impl_->mutex);
    return impl_->skipped;
}

std::uint64_t LiveView::message_count() const noexcept {
    std::lock_guard lock(impl_->mutex);
    return impl_->count;
}

void LiveView::write(std::span<const SerializedMessage> batch) {
    Impl& s = *impl_;
    std::vector<std::size_t> order(batch.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return batch[a].reception_timestamp_ns < batch[b].reception_timestamp_ns;
    });
    std::uint64_t done = 0, bad = 0;
    std::map<std::string, std::uint64_t> per;
    for (const std::size_t i : order) {
        const SerializedMessage& m = batch[i];
        const auto ch = s.channel_of_topic.find(m.topic);
        auto kind = detail::kind_of_type(m.type);
        if (ch == s.channel_of_topic.end() || !kind) {
            ++bad;
            continue;
        }
        const auto log_ns =
            static_cast<std::uint64_t>(std::max<std::int64_t>(0, m.reception_timestamp_ns));
        bool scene_due = false, ok = true;
        s.json.clear();
        detail::visit_kind(*kind, [&](auto tag) {
            using T = typename decltype(tag)::type;
            T sample{};
            if (!detail::decode(m.payload, sample)) {
                ok = false;
                return;
            }
            detail::json_message(s.json, sample);
            if constexpr (std::is_same_v<T, msg::AgentState>) {
                if (s.scene) scene_due = s.scene->add(sample);
            } else if constexpr (std::is_same_v<T, msg::FormationCommand>) {
                if (s.scene && std::isfinite(sample.t_effective) && std::isfinite(sample.u_x)) {
                    s.commands[sample.t_effective] = sample.u_x;
                    detail::OriginTrack origin;
                    origin.segments.assign(s.commands.begin(), s.commands.end());
                    s.scene->set_origin(std::move(origin));
                }
            }
        });
        if (!ok) {
            ++bad;
            continue;
        }
        s.server->publish(ch->second, log_ns, s.json);
        ++per[m.topic];
        ++done;
        if (scene_due) {
            s.server->publish(s.frame_channel, log_ns, s.scene->frame(log_ns));
            s.server->publish(s.scene_channel, log_ns, s.scene->scene(log_ns));
            ++per[detail::kFrameTopic];
            ++per[detail::kSceneTopic];
        }
    }
    std::lock_guard lock(s.mutex);
    s.count += done;
    s.skipped += bad;
    for (const auto& [t, n] : per) s.published[t] += n;
}

}  // namespace swarm::recorder
