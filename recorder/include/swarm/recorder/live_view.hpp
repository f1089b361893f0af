#pragma once
// The live view (`swarm view --live`): what a Recorder takes from DDS, streamed to Foxglove
// WebSocket clients (foxglove_server.hpp) instead of a file. It is a StorageWriter, so the
// Recorder's readers (every swarm topic, every partition, the record QoS) feed it unchanged.
// Channels: the swarm topics exactly as the MCAP export declares them (json_channels.hpp), plus
// the 3D scene ("/swarm/scene", foxglove.SceneUpdate, and "/swarm/formation_frame",
// foxglove.FrameTransform; without the expected rings, which need the run's analysis).
// No printing (the server's log callback reports).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "swarm/recorder/foxglove_server.hpp"
#include "swarm/recorder/storage.hpp"

namespace swarm::recorder {

struct LiveViewOptions {
    foxglove::ServerOptions server;
    bool scene = true;      ///< stream the scene and formation-frame channels
    double scene_dt = 0.1;  ///< one scene update per this much simulation time [s]
};

class LiveView final : public StorageWriter {
  public:
    /// Listens at once (throws as foxglove::Server does).
    explicit LiveView(LiveViewOptions options);
    ~LiveView() override;

    [[nodiscard]] std::uint16_t port() const noexcept;
    /// Serves clients until stop() is true (see foxglove::Server::run).
    void run(const std::function<bool()>& stop);
    [[nodiscard]] foxglove::ServerStats server_stats() const;
    /// Messages published per channel topic so far (scene channels included).
    [[nodiscard]] std::map<std::string, std::uint64_t> published() const;
    /// Samples that did not decode or whose topic is not a swarm channel.
    [[nodiscard]] std::uint64_t skipped() const noexcept;

    // StorageWriter (called from the Recorder's storage thread).
    void set_metadata(const std::string&, const std::string&) override {}
    void write(std::span<const SerializedMessage> batch) override;
    void flush() override {}
    void close() override {}
    [[nodiscard]] std::uint64_t message_count() const noexcept override;

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::recorder
