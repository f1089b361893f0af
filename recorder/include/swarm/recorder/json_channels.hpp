#pragma once
// The swarm's topics as JSON channels, the one mapping shared by the MCAP export, `swarm record
// --format mcap` and the live view (Foxglove WebSocket): message encoding "json", schema
// encoding "jsonschema" (JSON Schema 2020-12 generated from the message descriptions), schema
// name = the DDS type name (docs/recording.md, "MCAP export").
//
// Pure: codec only; no DDS, no printing.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swarm/recorder/storage.hpp"

namespace swarm::recorder {

struct JsonChannel {
    std::string topic;        ///< DDS topic name = channel topic
    std::string schema_name;  ///< DDS type name, e.g. "swarm::State"
    std::string schema;       ///< JSON Schema text
    std::string schema_encoding = "jsonschema";
    std::string message_encoding = "json";
    std::map<std::string, std::string> metadata;  ///< dds_type, dds_payload_encoding, qos_profile
};

/// The channel of a recorded topic of this type; nullopt if the type (or, failing that, the
/// topic name) is not a swarm message.
[[nodiscard]] std::optional<JsonChannel> json_channel(
    const std::string& topic, const std::string& type,
    const std::string& payload_encoding = "xcdr1");
/// The channels of the swarm's default topics (recorder::default_topics(), in that order).
[[nodiscard]] std::vector<JsonChannel> default_json_channels();

/// Decodes a serialized swarm message (by its type, else its topic) into JSON. false if the type
/// is not a swarm message or the payload does not decode.
[[nodiscard]] bool message_json(const SerializedMessage& m, std::string& out);

struct McapRecordOptions {
    std::uint64_t chunk_size = 1u << 20;  ///< [B]
    std::string compression;              ///< "" | "zstd" | "lz4" (mcap::WriterOptions)
};

/// A StorageWriter that writes an MCAP file directly (`swarm record --format mcap`): the same
/// channels, JSON and timing as `swarm export --mcap` (without the 3D scene). Metadata is written
/// as the Metadata record "swarm.recording" at close(); the summary section and the chunk index
/// are written at close() too, so a recorder killed with SIGKILL leaves a file without them.
/// Messages of a batch are written in reception order. Payloads that do not decode are counted
/// (skipped_messages()), never written.
class McapStorageWriter : public StorageWriter {
  public:
    McapStorageWriter(const std::string& path, const StorageWriterOptions& options,
                      const McapRecordOptions& mcap = {});
    ~McapStorageWriter() override;
    void set_metadata(const std::string& key, const std::string& value) override;
    void write(std::span<const SerializedMessage> batch) override;
    void flush() override;
    void close() override;
    [[nodiscard]] std::uint64_t message_count() const noexcept override { return count_; }
    [[nodiscard]] std::uint64_t skipped_messages() const noexcept { return skipped_; }
    [[nodiscard]] std::uint64_t bytes() const noexcept { return bytes_; }
    /// Chunk records before / after compression (after close()) [B].
    [[nodiscard]] std::uint64_t chunk_bytes_uncompressed() const noexcept { return raw_; }
    [[nodiscard]] std::uint64_t chunk_bytes_stored() const noexcept { return stored_; }

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    std::uint64_t count_ = 0, skipped_ = 0, bytes_ = 0, raw_ = 0, stored_ = 0;
};

}  // namespace swarm::recorder
