// The swarm topics as JSON channels (json_channels.hpp) and the MCAP storage backend of
// `swarm record --format mcap`.
#include "swarm/recorder/json_channels.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "json_fields.hpp"
#include "swarm/common/clock.hpp"
#include "swarm/recorder/mcap_writer.hpp"
#include "typed.hpp"

namespace swarm::recorder {

std::optional<JsonChannel> json_channel(const std::string& topic, const std::string& type,
                                        const std::string& payload_encoding) {
    auto kind = detail::kind_of_type(type);
    if (!kind) kind = detail::kind_of_topic(topic);
    if (!kind) return std::nullopt;
    JsonChannel c;
    c.topic = topic;
    c.schema_name =
        type.empty()
            ? detail::visit_kind(
                  *kind,
                  [](auto tag) { return detail::type_name_of<typename decltype(tag)::type>(); })
            : type;
    c.schema = detail::visit_kind(
        *kind, [](auto tag) { return detail::json_schema<typename decltype(tag)::type>(); });
    c.metadata = {{"dds_type", c.schema_name},
                  {"dds_payload_encoding", payload_encoding},
                  {"qos_profile", std::string(detail::default_qos(*kind))}};
    return c;
}

std::vector<JsonChannel> default_json_channels() {
    std::vector<JsonChannel> out;
    for (detail::Kind k = 0; k < detail::kKindCount; ++k) {
        const std::string type = detail::visit_kind(
            k, [](auto tag) { return detail::type_name_of<typename decltype(tag)::type>(); });
        out.push_back(*json_channel(std::string(detail::default_topic(k)), type));
    }
    return out;
}

bool message_json(const SerializedMessage& m, std::string& out) {
    auto kind = detail::kind_of_type(m.type);
    if (!kind) kind = detail::kind_of_topic(m.topic);
    if (!kind) return false;
    return detail::visit_kind(*kind, [&](auto tag) {
        using T = typename decltype(tag)::type;
        T sample{};
        if (!detail::decode(m.payload, sample)) return false;
        detail::json_message(out, sample);
        return true;
    });
}

// ---- MCAP storage backend -------------------------------------------------------------------
struct McapStorageWriter::Impl {
    std::string path;
    mcap::Writer writer;
    std::map<std::string, std::string> metadata;
    std::map<std::string, std::uint16_t> channels;  // topic -> channel id (0xFFFF: not swarm)
    std::map<std::string, std::uint16_t> schemas;   // type -> schema id
    bool closed = false;
    std::string json;

    Impl(const std::string& p, const McapRecordOptions& o)
        : path(p),
          writer(p,
                 mcap::WriterOptions{o.chunk_size, o.compression, "", "swarmfield mcap_writer"}) {}

    std::uint16_t channel(const SerializedMessage& m) {
        const auto it = channels.find(m.topic);
        if (it != channels.end()) return it->second;
        const auto c = json_channel(m.topic, m.type);
        std::uint16_t id = 0xFFFF;
        if (c) {
            auto s = schemas.find(c->schema_name);
            if (s == schemas.end()) {
                s = schemas
                        .emplace(c->schema_name,
                                 writer.add_schema(c->schema_name, c->schema_encoding, c->schema))
                        .first;
            }
            id = writer.add_channel(s->second, c->topic, c->message_encoding, c->metadata);
        }
        channels.emplace(m.topic, id);
        return id;
    }
};

McapStorageWriter::McapStorageWriter(const std::string& path, const StorageWriterOptions& options,
                                     const McapRecordOptions& mcap) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !options.overwrite) {
        throw StorageWriteError("recording '" + path +
                                "' already exists (choose another --out or remove it)");
    }
    impl_ = std::make_unique<Impl>(path, mcap);
    impl_->metadata[meta::kCreatedNs] = std::to_string(realtime_ns());
}

McapStorageWriter::~McapStorageWriter() {
    try {
        close();
    } catch (...) {  // NOLINT(bugprone-empty-catch): the destructor must not throw
    }
}

void McapStorageWriter::set_metadata(const std::string& key, const std::string& value) {
    impl_->metadata[key] = value;
}

void McapStorageWriter::write(std::span<const SerializedMessage> batch) {
    if (impl_->closed) throw StorageWriteError("recording '" + impl_->path + "' is closed");
    // The recorder hands over one batch per flush, topic after topic: write it in reception
    // order so that chunk time ranges (and seeking readers) stay right.
    std::vector<std::size_t> order(batch.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return batch[a].reception_timestamp_ns < batch[b].reception_timestamp_ns;
    });
    for (const std::size_t i : order) {
        const SerializedMessage& m = batch[i];
        const std::uint16_t ch = impl_->channel(m);
        impl_->json.clear();
        if (ch == 0xFFFF || !message_json(m, impl_->json)) {
            ++skipped_;
            continue;
        }
        impl_->writer.write_message(
            ch, static_cast<std::uint32_t>(m.writer_seq),
            static_cast<std::uint64_t>(std::max<std::int64_t>(0, m.reception_timestamp_ns)),
            static_cast<std::uint64_t>(std::max<std::int64_t>(0, m.source_timestamp_ns)),
            impl_->json);
        ++count_;
    }
}

void McapStorageWriter::flush() {
    // Chunks go to the file as they fill; the index and summary only exist after close().
}

void McapStorageWriter::close() {
    if (!impl_ || impl_->closed) return;
    impl_->closed = true;
    impl_->metadata[meta::kFormat] = "swarmfield-recording (mcap)";
    impl_->metadata[meta::kClosed] = "1";
    impl_->metadata[meta::kClosedNs] = std::to_string(realtime_ns());
    impl_->writer.add_metadata("swarm.recording", impl_->metadata);
    const auto st = impl_->writer.close();
    bytes_ = st.bytes;
    raw_ = st.chunk_bytes_uncompressed;
    stored_ = st.chunk_bytes_stored;
}

}  // namespace swarm::recorder
