// The MCAP writer against the specification, read back by an independent little parser here:
// CRC-32 check values, record framing, chunk/message indexes pointing at the right records,
// statistics, summary offsets, the Data End and Footer CRCs. (The official TypeScript reader
// checks the exported files in the integration test recorder.mcap.*.)
#include "swarm/recorder/mcap_writer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "json_fields.hpp"
#include "swarm/mw/messages.hpp"
#include "swarm/recorder/storage.hpp"

namespace {

using namespace swarm::recorder;
using Bytes = std::vector<std::uint8_t>;

TEST(Crc32, CheckValues) {
    // The standard check value of CRC-32/ISO-HDLC, and two more from the zlib implementation.
    EXPECT_EQ(mcap::crc32(std::string_view("123456789")), 0xCBF43926u);
    EXPECT_EQ(mcap::crc32(std::string_view("")), 0u);
    EXPECT_EQ(mcap::crc32(std::string_view("a")), 0xE8B7BE43u);
    EXPECT_EQ(mcap::crc32(std::string_view("The quick brown fox jumps over the lazy dog")),
              0x414FA339u);
}

TEST(Crc32, IncrementalEqualsWhole) {
    const std::string s = "swarmfield writes MCAP from the specification";
    for (std::size_t cut = 0; cut <= s.size(); cut += 7) {
        const auto a = mcap::crc32(std::string_view(s).substr(0, cut));
        EXPECT_EQ(mcap::crc32(std::string_view(s).substr(cut), a), mcap::crc32(s)) << cut;
    }
}

// ---- an independent reader of the bytes -------------------------------------------------
std::uint64_t le(const Bytes& b, std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | b.at(at + i);
    return v;
}
std::string str_at(const Bytes& b, std::size_t& at) {
    const auto n = le(b, at, 4);
    std::string s(b.begin() + at + 4, b.begin() + at + 4 + n);
    at += 4 + n;
    return s;
}
struct Rec {
    std::uint8_t op;
    std::size_t at;       // offset of the opcode
    std::size_t content;  // offset of the content
    std::uint64_t len;
};
std::vector<Rec> records(const Bytes& b, std::size_t from, std::size_t to) {
    std::vector<Rec> out;
    std::size_t at = from;
    while (at < to) {
        Rec r{b.at(at), at, at + 9, le(b, at + 1, 8)};
        out.push_back(r);
        at = r.content + r.len;
    }
    EXPECT_EQ(at, to) << "records overrun their section";
    return out;
}

Bytes read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
}

class McapWriterTest : public ::testing::Test {
  protected:
    void SetUp() override {
        path_ = (std::filesystem::temp_directory_path() /
                 ("mcap_writer_test_" + std::to_string(::getpid()) + ".mcap"))
                    .string();
    }
    void TearDown() override { std::filesystem::remove(path_); }
    std::string path_;
};

TEST_F(McapWriterTest, EmptyFileIsMagicHeaderDataEndSummaryFooterMagic) {
    { mcap::Writer w(path_); }
    const Bytes b = read_all(path_);
    ASSERT_GE(b.size(), 16u);
    EXPECT_EQ(std::memcmp(b.data(), mcap::kMagic, 8), 0);
    EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, mcap::kMagic, 8), 0);
    const auto recs = records(b, 8, b.size() - 8);
    ASSERT_GE(recs.size(), 3u);
    EXPECT_EQ(recs.front().op, 0x01);
    EXPECT_EQ(recs.back().op, 0x02);
    EXPECT_EQ(recs[1].op, 0x0F);  // Data End right after the header: no chunk without messages
}

TEST_F(McapWriterTest, ChunksIndexesStatisticsAndCrcsAreConsistent) {
    std::map<std::uint16_t, std::vector<std::uint64_t>> sent;  // channel -> log times
    mcap::WriterStats stats;
    {
        mcap::WriterOptions o;
        o.chunk_size = 600;  // several chunks
        mcap::Writer w(path_, o);
        const auto s1 = w.add_schema("swarm::State", "jsonschema", R"({"type":"object"})");
        const auto s2 = w.add_schema("swarm::Beacon", "jsonschema", R"({"type":"object"})");
        EXPECT_EQ(s1, 1);
        EXPECT_EQ(s2, 2);
        const auto a = w.add_channel(s1, "swarm_state", "json", {{"k", "v"}});
        const auto c = w.add_channel(s2, "swarm_beacon", "json");
        w.add_metadata("swarm.recording", {{"run.seed", "7"}});
        for (int i = 0; i < 100; ++i) {
            const std::uint16_t ch = (i % 3 == 0) ? c : a;
            const std::uint64_t t = 1000 + 10 * static_cast<std::uint64_t>(i);
            w.write_message(ch, static_cast<std::uint32_t>(i), t, t - 1,
                            "{\"i\":" + std::to_string(i) + "}");
            sent[ch].push_back(t);
        }
        stats = w.close();
        EXPECT_EQ(w.close().messages, 100u);  // idempotent
    }
    const Bytes b = read_all(path_);
    EXPECT_EQ(stats.bytes, b.size());
    EXPECT_EQ(stats.messages, 100u);
    EXPECT_GT(stats.chunks, 3u);

    // Footer: the last record before the trailing magic (opcode + 8 + 20 bytes of content).
    const std::size_t footer = b.size() - 8 - 29;
    ASSERT_EQ(b[footer], 0x02);
    ASSERT_EQ(le(b, footer + 1, 8), 20u);
    const auto summary_start = le(b, footer + 9, 8);
    const auto summary_offset_start = le(b, footer + 17, 8);
    const auto summary_crc = static_cast<std::uint32_t>(le(b, footer + 25, 4));
    EXPECT_EQ(summary_crc, mcap::crc32(std::span<const std::uint8_t>(b.data() + summary_start,
                                                                     footer + 25 - summary_start)));

    // Data section: Header ... Data End; its CRC covers everything before Data End.
    const auto data = records(b, 8, summary_start);
    ASSERT_EQ(data.back().op, 0x0F);
    EXPECT_EQ(le(b, data.back().content, 4),
              mcap::crc32(std::span<const std::uint8_t>(b.data(), data.back().at)));

    // Every chunk: CRC of its records; every message inside indexed by the message indexes
    // that follow it, with offsets relative to the records.
    std::map<std::uint16_t, std::vector<std::uint64_t>> seen;
    std::map<std::size_t, std::size_t> chunk_at;  // chunk offset -> index in data
    std::uint64_t messages_in_chunks = 0;
    for (std::size_t i = 0; i < data.size(); ++i) {
        const Rec& r = data[i];
        EXPECT_NE(r.op, 0x05) << "a message outside a chunk";
        if (r.op != 0x06) continue;
        chunk_at[r.at] = i;
        std::size_t p = r.content + 24;
        const auto size = le(b, r.content + 16, 8);
        const auto crc = static_cast<std::uint32_t>(le(b, p, 4));
        p += 4;
        EXPECT_EQ(str_at(b, p), "");
        EXPECT_EQ(le(b, p, 8), size);
        p += 8;
        const std::size_t rec0 = p;
        EXPECT_EQ(crc, mcap::crc32(std::span<const std::uint8_t>(b.data() + rec0, size)));
        std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> inside;
        for (const Rec& m : records(b, rec0, rec0 + size)) {
            if (m.op != 0x05) continue;
            const auto ch = static_cast<std::uint16_t>(le(b, m.content, 2));
            inside[ch].emplace_back(le(b, m.content + 6, 8), m.at - rec0);
            seen[ch].push_back(le(b, m.content + 6, 8));
            EXPECT_EQ(le(b, m.content + 14, 8), le(b, m.content + 6, 8) - 1);  // publish time
            ++messages_in_chunks;
        }
        EXPECT_GE(le(b, r.content, 8), 1000u);
        // Message Index records right after the chunk, one per channel present.
        std::size_t j = i + 1;
        std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> indexed;
        while (j < data.size() && data[j].op == 0x07) {
            const Rec& mi = data[j];
            const auto ch = static_cast<std::uint16_t>(le(b, mi.content, 2));
            const auto n = le(b, mi.content + 2, 4) / 16;
            for (std::uint64_t k = 0; k < n; ++k) {
                indexed[ch].emplace_back(le(b, mi.content + 6 + 16 * k, 8),
                                         le(b, mi.content + 14 + 16 * k, 8));
            }
            ++j;
        }
        EXPECT_EQ(indexed, inside);
    }
    EXPECT_EQ(messages_in_chunks, 100u);
    EXPECT_EQ(seen, sent);

    // Summary: grouped by opcode, Summary Offsets naming each group exactly.
    const auto summary = records(b, summary_start, summary_offset_start);
    const auto offsets = records(b, summary_offset_start, footer);
    std::map<std::uint8_t, std::pair<std::size_t, std::size_t>> groups;  // op -> [start, end)
    for (const Rec& r : summary) {
        auto& g = groups[r.op];
        if (g.second == 0) g.first = r.at;
        EXPECT_TRUE(g.second == 0 || g.second == r.at) << "summary not grouped by opcode";
        g.second = r.content + r.len;
    }
    ASSERT_EQ(offsets.size(), groups.size());
    for (const Rec& o : offsets) {
        ASSERT_EQ(o.op, 0x0E);
        const auto op = b[o.content];
        ASSERT_TRUE(groups.count(op)) << int(op);
        EXPECT_EQ(le(b, o.content + 1, 8), groups[op].first);
        EXPECT_EQ(le(b, o.content + 9, 8), groups[op].second - groups[op].first);
    }
    std::size_t chunk_indexes = 0;
    for (const Rec& r : summary) {
        if (r.op == 0x0B) {  // Statistics
            EXPECT_EQ(le(b, r.content, 8), 100u);
            EXPECT_EQ(le(b, r.content + 8, 2), 2u);   // schemas
            EXPECT_EQ(le(b, r.content + 10, 4), 2u);  // channels
            EXPECT_EQ(le(b, r.content + 18, 4), 1u);  // metadata
            EXPECT_EQ(le(b, r.content + 22, 4), stats.chunks);
            EXPECT_EQ(le(b, r.content + 26, 8), 1000u);
            EXPECT_EQ(le(b, r.content + 34, 8), 1990u);
            const auto n = le(b, r.content + 42, 4) / 10;
            std::map<std::uint16_t, std::uint64_t> counts;
            for (std::uint64_t k = 0; k < n; ++k) {
                counts[static_cast<std::uint16_t>(le(b, r.content + 46 + 10 * k, 2))] =
                    le(b, r.content + 48 + 10 * k, 8);
            }
            EXPECT_EQ(counts[0], sent[0].size());
            EXPECT_EQ(counts[1], sent[1].size());
        }
        if (r.op == 0x08) {  // Chunk Index -> a chunk, its length, its message indexes
            ++chunk_indexes;
            const auto off = le(b, r.content + 16, 8);
            ASSERT_TRUE(chunk_at.count(off));
            const Rec& chunk = data[chunk_at[off]];
            EXPECT_EQ(le(b, r.content + 24, 8), 9 + chunk.len);
            EXPECT_EQ(le(b, r.content, 8), le(b, chunk.content, 8));
            const auto n = le(b, r.content + 32, 4) / 10;
            for (std::uint64_t k = 0; k < n; ++k) {
                const auto mi = le(b, r.content + 36 + 10 * k + 2, 8);
                EXPECT_EQ(b.at(mi), 0x07);
                EXPECT_EQ(le(b, mi + 9, 2), le(b, r.content + 36 + 10 * k, 2));
            }
        }
        if (r.op == 0x0D) {  // Metadata Index -> the Metadata record
            const auto off = le(b, r.content, 8);
            EXPECT_EQ(b.at(off), 0x0C);
            EXPECT_EQ(le(b, r.content + 8, 8), 9 + le(b, off + 1, 8));
        }
    }
    EXPECT_EQ(chunk_indexes, stats.chunks);
}

TEST_F(McapWriterTest, UnknownChannelAndSchemaAreErrors) {
    mcap::Writer w(path_);
    EXPECT_THROW(w.add_channel(3, "x", "json"), std::invalid_argument);
    EXPECT_THROW(w.write_message(0, 0, 0, 0, std::string_view("{}")), std::invalid_argument);
}

TEST(McapWriter, UnwritablePathIsAStorageWriteError) {
    EXPECT_THROW(mcap::Writer("/nonexistent-dir/x.mcap"), StorageWriteError);
}

TEST(JsonFields, StateRoundTripsThroughAJsonParserWithItsSchemaFields) {
    swarm::msg::AgentState s;
    s.id = 3;
    s.seq = 18446744073709551615ull;
    s.step = 12;
    s.t = 0.1;
    s.position = {1.0 / 3.0, -2.5e-300, 7.0};
    s.velocity = {NAN, INFINITY, 0.0};
    s.phase = 2;
    std::string out;
    swarm::recorder::detail::json_message(out, s);
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j["id"], 3);
    EXPECT_EQ(j["seq"].get<std::uint64_t>(), s.seq);
    EXPECT_EQ(j["t"].get<double>(), 0.1);
    EXPECT_EQ(j["position"][0].get<double>(), 1.0 / 3.0);  // shortest round-trip form
    EXPECT_EQ(j["position"][1].get<double>(), -2.5e-300);
    EXPECT_TRUE(j["velocity"][0].is_null());
    EXPECT_TRUE(j["velocity"][1].is_null());
    const auto schema =
        nlohmann::json::parse(swarm::recorder::detail::json_schema<swarm::msg::AgentState>());
    EXPECT_EQ(schema["title"], "swarm::State");
    EXPECT_EQ(schema["required"].size(), j.size());
    for (const auto& [k, v] : j.items()) EXPECT_TRUE(schema["properties"].contains(k)) << k;
    EXPECT_EQ(schema["properties"]["position"]["maxItems"], 3);
}

TEST(JsonFields, StringsAreEscaped) {
    std::string out;
    swarm::recorder::detail::json_string(out, "a\"b\\c\n\x01");
    EXPECT_EQ(nlohmann::json::parse(out).get<std::string>(), "a\"b\\c\n\x01");
}

// ---- chunk compression ---------------------------------------------------------------------
#if defined(SWARM_TEST_ZSTD) && defined(SWARM_TEST_LZ4)
}  // namespace
#include <lz4frame.h>
#include <zstd.h>
namespace {

struct ChunkView {
    std::uint64_t uncompressed_size;
    std::uint32_t crc;
    std::string compression;
    Bytes records;
};

// Every Chunk record of the data section, parsed independently of the writer.
std::vector<ChunkView> chunks_of(const Bytes& b) {
    std::vector<ChunkView> out;
    std::size_t at = 8;
    while (at < b.size() - 8) {
        const std::uint8_t op = b[at];
        const std::uint64_t len = le(b, at + 1, 8);
        if (op == 0x0F) break;  // Data End
        if (op == 0x06) {
            std::size_t c = at + 9 + 16;
            ChunkView v;
            v.uncompressed_size = le(b, c, 8);
            v.crc = static_cast<std::uint32_t>(le(b, c + 8, 4));
            c += 12;
            v.compression = str_at(b, c);
            const std::uint64_t n = le(b, c, 8);
            v.records.assign(b.begin() + static_cast<std::ptrdiff_t>(c + 8),
                             b.begin() + static_cast<std::ptrdiff_t>(c + 8 + n));
            EXPECT_EQ(c + 8 + n, at + 9 + len) << "chunk records overrun the chunk";
            out.push_back(std::move(v));
        }
        at += 9 + len;
    }
    return out;
}

Bytes unpack(const ChunkView& v) {
    Bytes out(v.uncompressed_size);
    if (v.compression == "zstd") {
        const std::size_t n =
            ZSTD_decompress(out.data(), out.size(), v.records.data(), v.records.size());
        EXPECT_FALSE(ZSTD_isError(n));
        EXPECT_EQ(n, out.size());
    } else if (v.compression == "lz4") {
        LZ4F_dctx* ctx = nullptr;
        EXPECT_FALSE(LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)));
        std::size_t dst = out.size(), src = v.records.size();
        const std::size_t r =
            LZ4F_decompress(ctx, out.data(), &dst, v.records.data(), &src, nullptr);
        EXPECT_EQ(r, 0u);  // 0: the frame is complete
        EXPECT_EQ(dst, out.size());
        EXPECT_EQ(src, v.records.size());
        LZ4F_freeDecompressionContext(ctx);
    } else {
        out = v.records;
    }
    return out;
}

TEST_F(McapWriterTest, CompressedChunksDecompressToTheUncompressedRecords) {
    auto write = [&](const std::string& compression) {
        mcap::WriterOptions o;
        o.chunk_size = 4096;
        o.compression = compression;
        mcap::Writer w(path_, o);
        const auto s = w.add_schema("swarm::State", "jsonschema", R"({"type":"object"})");
        const auto ch = w.add_channel(s, "swarm_state", "json");
        for (int i = 0; i < 500; ++i) {
            const auto t = 1000 + static_cast<std::uint64_t>(i);
            w.write_message(ch, static_cast<std::uint32_t>(i), t, t,
                            R"({"id":)" + std::to_string(i % 9) + R"(,"position":[1.5,2.5,3.5]})");
        }
        const auto st = w.close();
        return std::make_pair(read_all(path_), st);
    };
    const auto [plain, plain_stats] = write("");
    const auto base = chunks_of(plain);
    ASSERT_GT(base.size(), 3u);
    EXPECT_EQ(plain_stats.chunk_bytes_stored, plain_stats.chunk_bytes_uncompressed);
    for (const std::string c : {"zstd", "lz4"}) {
        ASSERT_TRUE(mcap::compression_available(c));
        const auto [packed, st] = write(c);
        const auto chunks = chunks_of(packed);
        ASSERT_EQ(chunks.size(), base.size()) << c;
        for (std::size_t i = 0; i < chunks.size(); ++i) {
            EXPECT_EQ(chunks[i].compression, c);
            EXPECT_LT(chunks[i].records.size(), base[i].records.size()) << c << " chunk " << i;
            const Bytes raw = unpack(chunks[i]);
            EXPECT_EQ(raw, base[i].records) << c << " chunk " << i;
            EXPECT_EQ(chunks[i].crc, base[i].crc);
            EXPECT_EQ(mcap::crc32(raw), chunks[i].crc);
        }
        EXPECT_EQ(st.chunk_bytes_uncompressed, plain_stats.chunk_bytes_uncompressed);
        EXPECT_LT(st.chunk_bytes_stored * 2, st.chunk_bytes_uncompressed) << c;
        EXPECT_LT(packed.size(), plain.size());
    }
}
#endif

TEST_F(McapWriterTest, UnknownCompressionIsRefused) {
    mcap::WriterOptions o;
    o.compression = "brotli";
    EXPECT_FALSE(mcap::compression_available("brotli"));
    EXPECT_TRUE(mcap::compression_available(""));
    EXPECT_THROW(mcap::Writer(path_, o), std::invalid_argument);
}

}  // namespace
