#pragma once
// A small MCAP writer (https://mcap.dev/spec, major version 0), written from the public
// specification: chunked (uncompressed, or zstd / lz4 compressed), with a Message Index per channel
// after every chunk, a summary section (Schema, Channel, Statistics, Chunk Index, Metadata Index
// records, grouped by opcode), Summary Offset records, the Data End record with the data section's
// CRC-32 and a Footer with the summary's CRC-32. Every Chunk carries the CRC-32 of its records.
//
// Pure: no DDS, no JSON, no printing; knows only bytes. Errors are StorageWriteError (I/O) and
// std::invalid_argument (misuse: unknown channel, more than 65535 channels or schemas).
//
// Layout written (offsets from the start of the file):
//   magic, Header,
//   { Chunk[ (Schema, Channel on first use) Message ... ], Message Index per channel }*,
//   Metadata*, Data End,
//   Schema*, Channel*, Statistics, Chunk Index*, Metadata Index*,   <- summary section
//   Summary Offset per group,                                       <- summary offset section
//   Footer, magic.
// The Data End CRC covers every byte from the start of the file (leading magic included) up to
// the Data End record; the Footer CRC covers the summary and summary offset sections and the
// Footer's opcode, length, summary_start and summary_offset_start.

#include <cstdint>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::recorder::mcap {

/// The 8 magic bytes that begin and end every MCAP file: 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n'.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

/// Record opcodes (spec "Records").
enum class Op : std::uint8_t {
    kHeader = 0x01,
    kFooter = 0x02,
    kSchema = 0x03,
    kChannel = 0x04,
    kMessage = 0x05,
    kChunk = 0x06,
    kMessageIndex = 0x07,
    kChunkIndex = 0x08,
    kAttachment = 0x09,
    kAttachmentIndex = 0x0A,
    kStatistics = 0x0B,
    kMetadata = 0x0C,
    kMetadataIndex = 0x0D,
    kSummaryOffset = 0x0E,
    kDataEnd = 0x0F,
};

/// CRC-32 (ISO-HDLC / IEEE 802.3 / zlib: reflected polynomial 0xEDB88320, initial value and
/// final xor 0xFFFFFFFF). crc32("123456789") == 0xCBF43926. Incremental: pass the previous
/// result as `crc` to continue over more bytes.
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);
[[nodiscard]] std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

/// True if this build can compress chunks with `name` ("" always; "zstd", "lz4" with libzstd /
/// liblz4 found at build time).
[[nodiscard]] bool compression_available(std::string_view name);

struct WriterOptions {
    /// A chunk is closed once its records reach this many bytes (uncompressed) [B].
    std::uint64_t chunk_size = 1u << 20;
    /// Chunk compression: "" (none), "zstd" (Zstandard frame, level 3) or "lz4" (LZ4 frame), the
    /// spec's well-known names. Unknown or not built in (see compression_available()):
    /// std::invalid_argument from the constructor.
    std::string compression;
    std::string profile;  ///< Header.profile ("" = none of the well-known profiles)
    std::string library = "swarmfield mcap_writer";
};

/// What close() wrote (also what the Statistics record says).
struct WriterStats {
    std::uint64_t messages = 0;
    std::uint32_t chunks = 0;
    std::uint16_t schemas = 0;
    std::uint32_t channels = 0;
    std::uint32_t metadata = 0;
    std::uint64_t bytes = 0;                     ///< file size after close() [B]
    std::uint64_t chunk_bytes_uncompressed = 0;  ///< records in chunks, before compression [B]
    std::uint64_t chunk_bytes_stored = 0;        ///< ... as stored (compressed) [B]
    std::map<std::uint16_t, std::uint64_t> per_channel;
};

/// Writes one MCAP file. Not thread-safe. Messages must be written in non-decreasing log time
/// for the chunk indexes to be useful to seeking readers (the writer does not reorder).
class Writer {
  public:
    /// Creates (truncates) `path`. Throws StorageWriteError if it cannot be opened.
    Writer(const std::string& path, WriterOptions options = {});
    ~Writer();  ///< close()s, swallowing errors
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    /// Registers a schema; returns its id (1, 2, ...). `encoding` e.g. "jsonschema".
    std::uint16_t add_schema(std::string_view name, std::string_view encoding,
                             std::string_view data);
    /// Registers a channel; returns its id (0, 1, ...). schema_id 0 = no schema.
    std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                              std::string_view message_encoding,
                              const std::map<std::string, std::string>& metadata = {});
    /// A Metadata record (written in the data section, outside chunks, indexed in the summary).
    void add_metadata(std::string_view name, const std::map<std::string, std::string>& metadata);
    /// Appends one Message record to the open chunk [log/publish time: ns].
    void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                       std::uint64_t publish_time, std::span<const std::uint8_t> data);
    void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                       std::uint64_t publish_time, std::string_view data);
    /// Writes the last chunk, Data End, summary, summary offsets, Footer and magic; closes the
    /// file. Idempotent. Throws StorageWriteError on an I/O failure.
    WriterStats close();

  private:
    struct SchemaRec {
        std::string name, encoding, data;
        bool in_chunk = false;  ///< already written into the data section
    };
    struct ChannelRec {
        std::uint16_t schema_id;
        std::string topic, encoding;
        std::map<std::string, std::string> metadata;
        bool in_chunk = false;
    };
    struct ChunkIndexRec {
        std::uint64_t start_time, end_time, offset, length, index_length, size, stored_size;
        std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
    };
    struct MetadataIndexRec {
        std::uint64_t offset, length;
        std::string name;
    };

    void out(const std::uint8_t* p, std::size_t n);  // to the file, into the data CRC if open
    void out(const std::vector<std::uint8_t>& b) { out(b.data(), b.size()); }
    void flush_chunk();
    void ensure_in_chunk(std::uint16_t channel_id);

    std::string path_;
    WriterOptions options_;
    std::FILE* file_ = nullptr;
    bool closed_ = false;
    std::uint64_t offset_ = 0;  ///< bytes written to the file so far
    std::uint32_t data_crc_ = 0;
    bool data_crc_on_ = true;

    std::vector<SchemaRec> schemas_;    // id = index + 1
    std::vector<ChannelRec> channels_;  // id = index
    std::vector<std::uint8_t> chunk_;   // records of the open chunk
    std::vector<std::uint8_t> packed_;  // the open chunk compressed
    std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
    std::uint64_t chunk_messages_ = 0;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
    std::vector<ChunkIndexRec> chunk_indexes_;
    std::vector<MetadataIndexRec> metadata_indexes_;
    WriterStats stats_;
    std::uint64_t first_time_ = 0, last_time_ = 0;
};

}  // namespace swarm::recorder::mcap
