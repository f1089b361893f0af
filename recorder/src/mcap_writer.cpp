// MCAP writer: record encoding per the specification's "Serialization" section (little-endian
// integers; String = uint32 length + UTF-8; Map and Array = uint32 byte length + entries).
#include "swarm/recorder/mcap_writer.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "swarm/recorder/storage.hpp"

#ifdef SWARM_MCAP_ZSTD
#include <zstd.h>
#endif
#ifdef SWARM_MCAP_LZ4
#include <lz4frame.h>
#endif

namespace swarm::recorder::mcap {

namespace {

// CRC-32 tables for slicing by 8 (8 bytes per step): kCrc[0] is the byte-wise table of the
// reflected polynomial; kCrc[k][i] is the CRC of byte i followed by k zero bytes.
using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;
constexpr CrcTables make_crc_tables() {
    CrcTables t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
        t[0][i] = c;
    }
    for (std::size_t k = 1; k < 8; ++k) {
        for (std::size_t i = 0; i < 256; ++i)
            t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
    }
    return t;
}
constexpr CrcTables kCrc = make_crc_tables();

// Little-endian appenders onto a byte buffer.
void u8(std::vector<std::uint8_t>& b, std::uint8_t v) { b.push_back(v); }
void u16(std::vector<std::uint8_t>& b, std::uint16_t v) {
    b.push_back(static_cast<std::uint8_t>(v));
    b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void u32(std::vector<std::uint8_t>& b, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void u64(std::vector<std::uint8_t>& b, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u32_at(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64_at(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void bytes(std::vector<std::uint8_t>& b, std::string_view s) {
    b.insert(b.end(), s.begin(), s.end());
}
void str(std::vector<std::uint8_t>& b, std::string_view s) {
    if (s.size() > 0xFFFFFFFFu) throw std::invalid_argument("mcap: string longer than 4 GiB");
    u32(b, static_cast<std::uint32_t>(s.size()));
    bytes(b, s);
}
void string_map(std::vector<std::uint8_t>& b, const std::map<std::string, std::string>& m) {
    const std::size_t at = b.size();
    u32(b, 0);
    for (const auto& [k, v] : m) {
        str(b, k);
        str(b, v);
    }
    put_u32_at(b, at, static_cast<std::uint32_t>(b.size() - at - 4));
}

/// Starts a record: opcode and a length placeholder; returns where the content begins.
std::size_t begin_record(std::vector<std::uint8_t>& b, Op op) {
    u8(b, static_cast<std::uint8_t>(op));
    u64(b, 0);
    return b.size();
}
void end_record(std::vector<std::uint8_t>& b, std::size_t content_at) {
    put_u64_at(b, content_at - 8, b.size() - content_at);
}

void schema_record(std::vector<std::uint8_t>& b, std::uint16_t id, std::string_view name,
                   std::string_view encoding, std::string_view data) {
    const auto at = begin_record(b, Op::kSchema);
    u16(b, id);
    str(b, name);
    str(b, encoding);
    str(b, data);  // uint32 length-prefixed bytes: the same layout as a String
    end_record(b, at);
}

void channel_record(std::vector<std::uint8_t>& b, std::uint16_t id, std::uint16_t schema_id,
                    std::string_view topic, std::string_view encoding,
                    const std::map<std::string, std::string>& metadata) {
    const auto at = begin_record(b, Op::kChannel);
    u16(b, id);
    u16(b, schema_id);
    str(b, topic);
    str(b, encoding);
    string_map(b, metadata);
    end_record(b, at);
}

std::string available_compressions() {
    std::string s = "none";
#ifdef SWARM_MCAP_ZSTD
    s += ", zstd";
#endif
#ifdef SWARM_MCAP_LZ4
    s += ", lz4";
#endif
    return s;
}

// Compresses `in` into `out` (replaced) as one zstd or lz4 frame (the spec's chunk encodings).
void compress(std::string_view name, const std::vector<std::uint8_t>& in,
              std::vector<std::uint8_t>& out) {
#ifdef SWARM_MCAP_ZSTD
    if (name == "zstd") {
        out.resize(ZSTD_compressBound(in.size()));
        const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
        if (ZSTD_isError(n)) {
            throw StorageWriteError(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
        }
        out.resize(n);
        return;
    }
#endif
#ifdef SWARM_MCAP_LZ4
    if (name == "lz4") {
        out.resize(LZ4F_compressFrameBound(in.size(), nullptr));
        const std::size_t n =
            LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr);
        if (LZ4F_isError(n)) {
            throw StorageWriteError(std::string("mcap: lz4: ") + LZ4F_getErrorName(n));
        }
        out.resize(n);
        return;
    }
#endif
    throw std::invalid_argument("mcap: unknown compression '" + std::string(name) + "'");
}

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc) {
    std::uint32_t c = crc ^ 0xFFFFFFFFu;
    const std::uint8_t* p = data.data();
    std::size_t n = data.size();
    auto le32 = [](const std::uint8_t* q) {
        return std::uint32_t{q[0]} | (std::uint32_t{q[1]} << 8) | (std::uint32_t{q[2]} << 16) |
               (std::uint32_t{q[3]} << 24);
    };
    for (; n >= 8; n -= 8, p += 8) {
        const std::uint32_t lo = c ^ le32(p);
        const std::uint32_t hi = le32(p + 4);
        c = kCrc[7][lo & 0xFFu] ^ kCrc[6][(lo >> 8) & 0xFFu] ^ kCrc[5][(lo >> 16) & 0xFFu] ^
            kCrc[4][lo >> 24] ^ kCrc[3][hi & 0xFFu] ^ kCrc[2][(hi >> 8) & 0xFFu] ^
            kCrc[1][(hi >> 16) & 0xFFu] ^ kCrc[0][hi >> 24];
    }
    for (; n > 0; --n, ++p) c = kCrc[0][(c ^ *p) & 0xFFu] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

std::uint32_t crc32(std::string_view data, std::uint32_t crc) {
    return crc32(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(data.data()),
                                               data.size()),
                 crc);
}

bool compression_available(std::string_view name) {
    if (name.empty()) return true;
#ifdef SWARM_MCAP_ZSTD
    if (name == "zstd") return true;
#endif
#ifdef SWARM_MCAP_LZ4
    if (name == "lz4") return true;
#endif
    return false;
}

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)) {
    if (options_.chunk_size == 0) options_.chunk_size = 1;
    if (!compression_available(options_.compression)) {
        throw std::invalid_argument(
            "mcap: chunk compression '" + options_.compression +
            "' is not available (this build has: " + available_compressions() + ")");
    }
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) {
        throw StorageWriteError("cannot create '" + path + "': " + std::strerror(errno));
    }
    std::setvbuf(file_, nullptr, _IOFBF, 1u << 20);
    std::vector<std::uint8_t> b(std::begin(kMagic), std::end(kMagic));
    const auto at = begin_record(b, Op::kHeader);
    str(b, options_.profile);
    str(b, options_.library);
    end_record(b, at);
    out(b);
}

Writer::~Writer() {
    try {
        close();
    } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
    }
    if (file_) std::fclose(file_);
}

void Writer::out(const std::uint8_t* p, std::size_t n) {
    if (n == 0) return;
    if (std::fwrite(p, 1, n, file_) != n) {
        throw StorageWriteError("writing '" + path_ + "' failed: " + std::strerror(errno));
    }
    if (data_crc_on_) data_crc_ = crc32(std::span<const std::uint8_t>(p, n), data_crc_);
    offset_ += n;
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding,
                                 std::string_view data) {
    if (schemas_.size() >= 0xFFFFu) throw std::invalid_argument("mcap: more than 65535 schemas");
    schemas_.push_back({std::string(name), std::string(encoding), std::string(data)});
    return static_cast<std::uint16_t>(schemas_.size());
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic,
                                  std::string_view message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
    if (channels_.size() >= 0xFFFFu) throw std::invalid_argument("mcap: more than 65535 channels");
    if (schema_id > schemas_.size()) {
        throw std::invalid_argument("mcap: channel '" + std::string(topic) +
                                    "' names unknown schema " + std::to_string(schema_id));
    }
    channels_.push_back(
        {schema_id, std::string(topic), std::string(message_encoding), metadata, false});
    return static_cast<std::uint16_t>(channels_.size() - 1);
}

void Writer::add_metadata(std::string_view name,
                          const std::map<std::string, std::string>& metadata) {
    if (closed_) throw std::invalid_argument("mcap: add_metadata after close");
    flush_chunk();  // metadata records live outside chunks
    std::vector<std::uint8_t> b;
    const auto at = begin_record(b, Op::kMetadata);
    str(b, name);
    string_map(b, metadata);
    end_record(b, at);
    metadata_indexes_.push_back({offset_, b.size(), std::string(name)});
    out(b);
    ++stats_.metadata;
}

void Writer::ensure_in_chunk(std::uint16_t channel_id) {
    ChannelRec& c = channels_[channel_id];
    if (c.in_chunk) return;
    if (c.schema_id != 0) {
        SchemaRec& s = schemas_[c.schema_id - 1];
        if (!s.in_chunk) {
            schema_record(chunk_, c.schema_id, s.name, s.encoding, s.data);
            s.in_chunk = true;
        }
    }
    channel_record(chunk_, channel_id, c.schema_id, c.topic, c.encoding, c.metadata);
    c.in_chunk = true;
}

void Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                           std::uint64_t publish_time, std::span<const std::uint8_t> data) {
    if (closed_) throw std::invalid_argument("mcap: write_message after close");
    if (channel_id >= channels_.size()) {
        throw std::invalid_argument("mcap: unknown channel " + std::to_string(channel_id));
    }
    ensure_in_chunk(channel_id);
    const std::uint64_t at_in_chunk = chunk_.size();
    u8(chunk_, static_cast<std::uint8_t>(Op::kMessage));
    u64(chunk_, 2 + 4 + 8 + 8 + data.size());
    u16(chunk_, channel_id);
    u32(chunk_, sequence);
    u64(chunk_, log_time);
    u64(chunk_, publish_time);
    chunk_.insert(chunk_.end(), data.begin(), data.end());
    chunk_index_[channel_id].emplace_back(log_time, at_in_chunk);
    if (chunk_messages_ == 0) {
        chunk_start_ = chunk_end_ = log_time;
    } else {
        chunk_start_ = std::min(chunk_start_, log_time);
        chunk_end_ = std::max(chunk_end_, log_time);
    }
    if (stats_.messages == 0) {
        first_time_ = last_time_ = log_time;
    } else {
        first_time_ = std::min(first_time_, log_time);
        last_time_ = std::max(last_time_, log_time);
    }
    ++chunk_messages_;
    ++stats_.messages;
    ++stats_.per_channel[channel_id];
    if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                           std::uint64_t publish_time, std::string_view data) {
    write_message(channel_id, sequence, log_time, publish_time,
                  std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(data.data()),
                                                data.size()));
}

void Writer::flush_chunk() {
    if (chunk_.empty()) return;
    const std::string_view compression = options_.compression;
    const std::vector<std::uint8_t>* records = &chunk_;
    if (!compression.empty()) {
        compress(compression, chunk_, packed_);
        records = &packed_;
    }
    // Chunk header; its records follow straight from chunk_ / packed_ (no copy).
    std::vector<std::uint8_t> h;
    u8(h, static_cast<std::uint8_t>(Op::kChunk));
    const std::uint64_t content = 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + records->size();
    u64(h, content);
    u64(h, chunk_messages_ ? chunk_start_ : 0);
    u64(h, chunk_messages_ ? chunk_end_ : 0);
    u64(h, chunk_.size());
    u32(h, crc32(chunk_));  // of the uncompressed records
    str(h, compression);
    u64(h, records->size());
    stats_.chunk_bytes_uncompressed += chunk_.size();
    stats_.chunk_bytes_stored += records->size();

    ChunkIndexRec ci{};
    ci.start_time = chunk_messages_ ? chunk_start_ : 0;
    ci.end_time = chunk_messages_ ? chunk_end_ : 0;
    ci.offset = offset_;
    ci.length = 1 + 8 + content;
    ci.size = chunk_.size();
    ci.stored_size = records->size();
    out(h);
    out(*records);

    std::vector<std::uint8_t> idx;
    const std::uint64_t idx_start = offset_;
    for (const auto& [channel, entries] : chunk_index_) {
        ci.index_offsets.emplace_back(channel, idx_start + idx.size());
        const auto at = begin_record(idx, Op::kMessageIndex);
        u16(idx, channel);
        u32(idx, static_cast<std::uint32_t>(entries.size() * 16));
        for (const auto& [t, off] : entries) {
            u64(idx, t);
            u64(idx, off);
        }
        end_record(idx, at);
    }
    ci.index_length = idx.size();
    out(idx);
    chunk_indexes_.push_back(std::move(ci));
    ++stats_.chunks;
    chunk_.clear();
    chunk_index_.clear();
    chunk_messages_ = 0;
}

WriterStats Writer::close() {
    if (closed_) return stats_;
    closed_ = true;
    flush_chunk();
    {
        std::vector<std::uint8_t> b;
        const auto at = begin_record(b, Op::kDataEnd);
        u32(b, data_crc_);  // CRC of everything before this record
        end_record(b, at);
        data_crc_on_ = false;
        out(b);
    }

    const std::uint64_t summary_start = offset_;
    std::vector<std::uint8_t> s;
    struct Group {
        Op op;
        std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](Op op, auto&& fill) {
        const std::size_t before = s.size();
        fill();
        if (s.size() > before) groups.push_back({op, summary_start + before, s.size() - before});
    };
    group(Op::kSchema, [&] {
        for (std::size_t i = 0; i < schemas_.size(); ++i) {
            const auto& sc = schemas_[i];
            schema_record(s, static_cast<std::uint16_t>(i + 1), sc.name, sc.encoding, sc.data);
        }
    });
    group(Op::kChannel, [&] {
        for (std::size_t i = 0; i < channels_.size(); ++i) {
            const auto& c = channels_[i];
            channel_record(s, static_cast<std::uint16_t>(i), c.schema_id, c.topic, c.encoding,
                           c.metadata);
        }
    });
    stats_.schemas = static_cast<std::uint16_t>(schemas_.size());
    stats_.channels = static_cast<std::uint32_t>(channels_.size());
    group(Op::kStatistics, [&] {
        const auto at = begin_record(s, Op::kStatistics);
        u64(s, stats_.messages);
        u16(s, stats_.schemas);
        u32(s, stats_.channels);
        u32(s, 0);  // attachments
        u32(s, stats_.metadata);
        u32(s, stats_.chunks);
        u64(s, stats_.messages ? first_time_ : 0);
        u64(s, stats_.messages ? last_time_ : 0);
        u32(s, static_cast<std::uint32_t>(stats_.per_channel.size() * 10));
        for (const auto& [channel, count] : stats_.per_channel) {
            u16(s, channel);
            u64(s, count);
        }
        end_record(s, at);
    });
    group(Op::kChunkIndex, [&] {
        for (const auto& ci : chunk_indexes_) {
            const auto at = begin_record(s, Op::kChunkIndex);
            u64(s, ci.start_time);
            u64(s, ci.end_time);
            u64(s, ci.offset);
            u64(s, ci.length);
            u32(s, static_cast<std::uint32_t>(ci.index_offsets.size() * 10));
            for (const auto& [channel, off] : ci.index_offsets) {
                u16(s, channel);
                u64(s, off);
            }
            u64(s, ci.index_length);
            str(s, options_.compression);
            u64(s, ci.stored_size);
            u64(s, ci.size);
            end_record(s, at);
        }
    });
    group(Op::kMetadataIndex, [&] {
        for (const auto& mi : metadata_indexes_) {
            const auto at = begin_record(s, Op::kMetadataIndex);
            u64(s, mi.offset);
            u64(s, mi.length);
            str(s, mi.name);
            end_record(s, at);
        }
    });
    const std::uint64_t summary_offset_start = summary_start + s.size();
    for (const auto& g : groups) {
        const auto at = begin_record(s, Op::kSummaryOffset);
        u8(s, static_cast<std::uint8_t>(g.op));
        u64(s, g.start);
        u64(s, g.length);
        end_record(s, at);
    }
    u8(s, static_cast<std::uint8_t>(Op::kFooter));
    u64(s, 8 + 8 + 4);  // the length is known up front: it is part of the CRC below
    u64(s, summary_start);
    u64(s, summary_offset_start);
    u32(s, crc32(s));  // everything from the summary start through summary_offset_start
    bytes(s, std::string_view(reinterpret_cast<const char*>(kMagic), sizeof kMagic));
    out(s);
    if (std::fclose(file_) != 0) {
        file_ = nullptr;
        throw StorageWriteError("closing '" + path_ + "' failed: " + std::strerror(errno));
    }
    file_ = nullptr;
    stats_.bytes = offset_;
    return stats_;
}

}  // namespace swarm::recorder::mcap
