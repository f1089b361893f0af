// SQLite storage: round trip of every field, ordering and filters, metadata, clear errors on bad
// files (missing, empty, foreign, truncated, corrupt, newer schema), and crash safety (SIGKILL).
#include "swarm/recorder/storage.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "swarm/recorder/sqlite_storage.hpp"
#include "test_util.hpp"

namespace swarm::recorder {
namespace {

using test::make_message;
using test::ScratchDir;

std::vector<SerializedMessage> read_all(const StorageReader& r, const MessageFilter& f = {}) {
    std::vector<SerializedMessage> out;
    auto c = r.read(f);
    SerializedMessage m;
    while (c->next(m)) out.push_back(m);
    return out;
}

bool same(const SerializedMessage& a, const SerializedMessage& b) {
    return a.topic == b.topic && a.type == b.type && a.payload == b.payload &&
           a.writer_guid == b.writer_guid && a.writer_seq == b.writer_seq &&
           a.source_timestamp_ns == b.source_timestamp_ns &&
           a.reception_timestamp_ns == b.reception_timestamp_ns;
}

/// Messages on three topics from three writers with shuffled reception times.
std::vector<SerializedMessage> sample_set(std::size_t n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::int64_t> jitter(0, 5'000'000);
    std::vector<SerializedMessage> v;
    const char* topics[] = {"swarm_state", "swarm_command", "swarm_clock"};
    for (std::size_t i = 0; i < n; ++i) {
        const auto w = static_cast<std::uint8_t>(i % 3);
        v.push_back(make_message(
            topics[w], w, i / 3 + 1,
            1'700'000'000'000'000'000 + static_cast<std::int64_t>(i) * 1'000'000 + jitter(rng),
            static_cast<std::size_t>(i % 5) * 40));
    }
    return v;
}

TEST(SqliteStorage, RoundTripKeepsEveryFieldInReceptionOrder) {
    ScratchDir dir("roundtrip");
    const std::string path = dir.file("a.swrec");
    auto msgs = sample_set(600, 1);
    {
        auto w = open_writer(path);
        w->set_metadata("run.seed", "42");
        w->set_metadata("run.scenario", "name: test\nagents: 9\n");
        // Two batches, written out of reception order.
        std::vector<SerializedMessage> shuffled = msgs;
        std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
        w->write(std::span(shuffled).first(250));
        w->flush();
        w->write(std::span(shuffled).subspan(250));
        EXPECT_EQ(w->message_count(), msgs.size());
        w->close();
    }
    auto r = open_reader(path);
    EXPECT_EQ(r->message_count(), msgs.size());
    auto got = read_all(*r);
    ASSERT_EQ(got.size(), msgs.size());
    std::stable_sort(msgs.begin(), msgs.end(), [](const auto& a, const auto& b) {
        return a.reception_timestamp_ns < b.reception_timestamp_ns;
    });
    for (std::size_t i = 1; i < got.size(); ++i) {
        ASSERT_LE(got[i - 1].reception_timestamp_ns, got[i].reception_timestamp_ns);
    }
    // Same multiset: every stored message equals the one written at that reception time.
    for (std::size_t i = 0; i < got.size(); ++i) {
        auto it =
            std::find_if(msgs.begin(), msgs.end(), [&](const auto& m) { return same(m, got[i]); });
        ASSERT_NE(it, msgs.end()) << "message " << i << " was altered";
    }
    const auto md = r->metadata();
    EXPECT_EQ(md.at("run.seed"), "42");
    EXPECT_EQ(md.at("run.scenario"), "name: test\nagents: 9\n");
    EXPECT_EQ(md.at(meta::kSchemaVersion), std::to_string(kSqliteSchemaVersion));
    EXPECT_EQ(md.at(meta::kClosed), "1");
}

TEST(SqliteStorage, TopicsReportTypesCountsTimesAndBytes) {
    ScratchDir dir("topics");
    const std::string path = dir.file("a.swrec");
    const auto msgs = sample_set(300, 2);
    {
        auto w = open_writer(path);
        w->write(msgs);
    }
    auto r = open_reader(path);
    const auto topics = r->topics();
    ASSERT_EQ(topics.size(), 3U);
    for (const auto& t : topics) {
        std::uint64_t count = 0, bytes = 0;
        std::int64_t first = INT64_MAX, last = INT64_MIN;
        for (const auto& m : msgs) {
            if (m.topic != t.name) continue;
            ++count;
            bytes += m.payload.size();
            first = std::min(first, m.reception_timestamp_ns);
            last = std::max(last, m.reception_timestamp_ns);
        }
        EXPECT_EQ(t.type, "swarm::" + t.name);
        EXPECT_EQ(t.encoding, "xcdr1");
        EXPECT_EQ(t.message_count, count) << t.name;
        EXPECT_EQ(t.payload_bytes, bytes) << t.name;
        EXPECT_EQ(t.first_reception_ns, first);
        EXPECT_EQ(t.last_reception_ns, last);
    }
}

TEST(SqliteStorage, FiltersByTopicAndInclusiveTimeRange) {
    ScratchDir dir("filter");
    const std::string path = dir.file("a.swrec");
    const auto msgs = sample_set(900, 3);
    {
        auto w = open_writer(path);
        w->write(msgs);
    }
    auto r = open_reader(path);
    const std::int64_t b = msgs[200].reception_timestamp_ns;
    const std::int64_t e = msgs[500].reception_timestamp_ns;
    MessageFilter f;
    f.topics = {"swarm_state", "swarm_clock", "no_such_topic"};
    f.begin_ns = b;
    f.end_ns = e;
    const auto got = read_all(*r, f);
    const auto expected = std::count_if(msgs.begin(), msgs.end(), [&](const auto& m) {
        return m.topic != "swarm_command" && m.reception_timestamp_ns >= b &&
               m.reception_timestamp_ns <= e;
    });
    EXPECT_EQ(static_cast<long>(got.size()), expected);
    for (const auto& m : got) {
        EXPECT_NE(m.topic, "swarm_command");
        EXPECT_GE(m.reception_timestamp_ns, b);
        EXPECT_LE(m.reception_timestamp_ns, e);
    }
    MessageFilter none;
    none.topics = {"no_such_topic"};
    EXPECT_TRUE(read_all(*r, none).empty());
    MessageFilter headers;
    headers.with_payload = false;
    const auto h = read_all(*r, headers);
    ASSERT_EQ(h.size(), msgs.size());
    for (const auto& m : h) EXPECT_TRUE(m.payload.empty());
}

TEST(SqliteStorage, RejectsSecondTypeOnATopicAndExistingFile) {
    ScratchDir dir("reject");
    const std::string path = dir.file("a.swrec");
    auto w = open_writer(path);
    auto m = make_message("swarm_state", 1, 1, 1000);
    w->write(std::span(&m, 1));
    m.type = "swarm::Other";
    EXPECT_THROW(w->write(std::span(&m, 1)), StorageWriteError);
    EXPECT_THROW(open_writer(path), StorageWriteError);
    StorageWriterOptions o;
    o.overwrite = true;
    w->close();
    auto w2 = open_writer(path, o);
    w2->close();
    EXPECT_EQ(open_reader(path)->message_count(), 0U);
    EXPECT_THROW(open_writer(path, {}, "mcap"), ConfigError);
}

/// Expect a RecordingFormatError naming the file, from opening or reading it fully.
void expect_format_error(const std::string& path, const std::string& reason_part) {
    try {
        auto r = open_reader(path);
        (void)r->topics();
        (void)r->metadata();
        (void)read_all(*r);
        FAIL() << "no error for " << path;
    } catch (const RecordingFormatError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path), std::string::npos) << what;
        EXPECT_NE(what.find(reason_part), std::string::npos) << what;
    }
}

void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

TEST(SqliteStorage, ClearErrorsForMissingEmptyAndForeignFiles) {
    ScratchDir dir("foreign");
    expect_format_error(dir.file("missing.swrec"), "no such file");
    write_bytes(dir.file("empty.swrec"), "");
    expect_format_error(dir.file("empty.swrec"), "empty");
    write_bytes(dir.file("text.swrec"), "time,x,y\n0,1,2\n");
    expect_format_error(dir.file("text.swrec"), "not an SQLite database");
    write_bytes(dir.file("fake.swrec"),
                std::string("SQLite format 3\0", 16) + std::string(200, 'x'));
    expect_format_error(dir.file("fake.swrec"), "recording");

    // A valid SQLite database that is not a swarm recording.
    const std::string other = dir.file("other.db");
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(other.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(
        sqlite3_exec(db, "CREATE TABLE t(x); INSERT INTO t VALUES (1);", nullptr, nullptr, nullptr),
        SQLITE_OK);
    sqlite3_close(db);
    expect_format_error(other, "not a swarm recording");
}

// Probe finding 7: a `swarm record` that failed on a full disk left a 0-byte file, and the retry
// failed with "already exists". A file size limit stands in for the full disk.
TEST(SqliteStorage, AWriterThatCannotCreateItsFileLeavesNothingBehind) {
    ScratchDir dir("full");
    const std::string path = dir.file("a.swrec");
    rlimit old{};
    ::getrlimit(RLIMIT_FSIZE, &old);
    auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit tiny = old;
    tiny.rlim_cur = 1024;  // smaller than the first page of the schema
    ::setrlimit(RLIMIT_FSIZE, &tiny);
    bool threw = false;
    try {
        (void)open_writer(path);
    } catch (const StorageWriteError& e) {
        threw = true;
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, old_handler);
    EXPECT_TRUE(threw);
    for (const char* suffix : {"", "-wal", "-shm"}) {
        EXPECT_FALSE(std::filesystem::exists(path + suffix)) << path << suffix;
    }
    auto w = open_writer(path);  // the retry is not blocked
    w->close();
    EXPECT_EQ(open_reader(path)->message_count(), 0U);
}

// Probe finding 8: the types' `encoding` column was never read; a payload in another encoding
// would be decoded as XCDR1.
TEST(SqliteStorage, AnUnknownPayloadEncodingIsAFormatError) {
    ScratchDir dir("encoding");
    const std::string path = dir.file("a.swrec");
    {
        auto w = open_writer(path);
        auto m = make_message("swarm_state", 1, 1, 1000);
        w->write(std::span(&m, 1));
        w->close();
    }
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "UPDATE types SET encoding = 'json'", nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
    expect_format_error(path, "topic 'swarm_state' has payload encoding 'json', expected 'xcdr1'");
}

// Found by fuzzing: a reception time of -9e18 overflowed `last - first` in `swarm info` (UB).
TEST(SqliteStorage, ANegativeReceptionTimeIsAFormatError) {
    ScratchDir dir("negative");
    const std::string path = dir.file("a.swrec");
    {
        auto w = open_writer(path);
        auto m = make_message("swarm_state", 1, 1, 1'800'000'000'000'000'000);
        w->write(std::span(&m, 1));
        w->close();
    }
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "UPDATE messages SET reception_ts = -8961914259155220504", nullptr,
                           nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
    expect_format_error(path, "negative reception time");
}

TEST(SqliteStorage, ClearErrorForNewerSchemaVersion) {
    ScratchDir dir("version");
    const std::string path = dir.file("a.swrec");
    open_writer(path)->close();
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version = 99", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
    expect_format_error(path, "schema version 99");
}

std::string make_recording(const ScratchDir& dir, const std::string& name, std::size_t n) {
    const std::string path = dir.file(name);
    auto w = open_writer(path);
    w->write(sample_set(n, 4));
    w->close();
    return path;
}

TEST(SqliteStorage, ClearErrorForTruncatedFiles) {
    ScratchDir dir("truncated");
    const std::string path = make_recording(dir, "a.swrec", 3000);
    const auto size = std::filesystem::file_size(path);
    ASSERT_GT(size, 40'000U);
    for (const double keep : {0.9, 0.5, 0.1}) {
        const std::string cut = dir.file("cut" + std::to_string(keep) + ".swrec");
        std::filesystem::copy_file(path, cut);
        std::filesystem::resize_file(cut,
                                     static_cast<std::uintmax_t>(keep * static_cast<double>(size)));
        expect_format_error(cut, "truncated");
    }
    const std::string tiny = dir.file("tiny.swrec");
    std::filesystem::copy_file(path, tiny);
    std::filesystem::resize_file(tiny, 60);
    expect_format_error(tiny, "truncated");
}

TEST(SqliteStorage, ClearErrorForCorruptPages) {
    ScratchDir dir("corrupt");
    const std::string path = make_recording(dir, "a.swrec", 3000);
    const auto size = std::filesystem::file_size(path);
    const std::size_t pages = size / 4096;
    ASSERT_GT(pages, 8U);
    std::mt19937 rng(7);
    // Overwrite whole pages at several places (b-tree interior/leaf pages, indexes).
    for (std::size_t page : {pages / 4, pages / 2, pages - 2, std::size_t{1}}) {
        const std::string bad = dir.file("bad" + std::to_string(page) + ".swrec");
        std::filesystem::copy_file(path, bad);
        std::fstream f(bad, std::ios::binary | std::ios::in | std::ios::out);
        f.seekp(static_cast<std::streamoff>(page * 4096));
        std::string junk(4096, '\0');
        for (auto& c : junk) c = static_cast<char>(rng());
        f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
        f.close();
        expect_format_error(bad, "corrupt");
    }
}

// The storage layer alone: a child writes continuously with a 100 ms commit interval and is
// killed with SIGKILL; the file must open, hold a gap-free prefix of what was written, and lose
// at most the last second before the kill.
TEST(SqliteStorage, SigkillLosesAtMostTheLastSecond) {
    ScratchDir dir("sigkill");
    const std::string path = dir.file("killed.swrec");
    auto realtime = [] {
        return std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::system_clock::now().time_since_epoch())
            .count();
    };
    int ready[2];
    ASSERT_EQ(pipe(ready), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        close(ready[0]);
        StorageWriterOptions o;
        o.commit_interval_ms = 100;
        auto w = open_writer(path, o);
        w->set_metadata("run.seed", "5");
        w->flush();
        const char go = 'g';
        if (write(ready[1], &go, 1) != 1) _exit(3);
        for (std::uint64_t seq = 1;; ++seq) {
            auto m = make_message("swarm_state", 1, seq, realtime(), 140);
            w->write(std::span(&m, 1));
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
    }
    close(ready[1]);
    char go = 0;
    ASSERT_EQ(read(ready[0], &go, 1), 1);
    close(ready[0]);
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    const std::int64_t kill_ns = realtime();
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));

    auto r = open_reader(path);
    EXPECT_EQ(r->metadata().at(meta::kClosed), "0");
    EXPECT_EQ(r->metadata().at("run.seed"), "5");
    const auto got = read_all(*r);
    ASSERT_GT(got.size(), 100U);
    for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i].writer_seq, i + 1) << "stored messages are not a gap-free prefix";
        ASSERT_EQ(got[i].payload, make_message("swarm_state", 1, i + 1, 0, 140).payload);
    }
    EXPECT_GE(got.back().reception_timestamp_ns, kill_ns - 1'000'000'000)
        << "more than the last second was lost";
}

// A restarted recorder (`swarm record --append`): the file of a writer killed with SIGKILL is
// opened again, its topics, types and writers are reused, the new messages follow the old ones.
TEST(SqliteStorage, AppendAfterSigkillKeepsEverythingAndContinues) {
    ScratchDir dir("append");
    const std::string path = dir.file("appended.swrec");
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        StorageWriterOptions o;
        auto w = open_writer(path, o);
        for (std::uint64_t seq = 1; seq <= 50; ++seq) {
            auto m = make_message("swarm_state", 1, seq, 1000 + static_cast<std::int64_t>(seq));
            w->write(std::span(&m, 1));
        }
        w->flush();
        ::kill(::getpid(), SIGKILL);
        _exit(3);
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    {
        StorageWriterOptions o;
        o.append = true;
        auto w = open_writer(path, o);
        for (std::uint64_t seq = 51; seq <= 80; ++seq) {
            auto m = make_message("swarm_state", 1, seq, 1000 + static_cast<std::int64_t>(seq));
            w->write(std::span(&m, 1));
        }
        auto c = make_message("swarm_command", 2, 1, 2000);
        w->write(std::span(&c, 1));
        w->close();
    }
    auto r = open_reader(path);
    EXPECT_EQ(r->metadata().at(meta::kClosed), "1");
    EXPECT_EQ(r->metadata().at(meta::kAppends), "1");
    const auto topics = r->topics();
    ASSERT_EQ(topics.size(), 2U) << "the appended writer registered swarm_state again";
    const auto got = read_all(*r, MessageFilter{{"swarm_state"}, {}, {}, true});
    ASSERT_EQ(got.size(), 80U);
    for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].writer_seq, i + 1);
        EXPECT_EQ(got[i].writer_guid, test::make_guid(1)) << "one writer row, reused";
    }
    // A second restart counts again; append and overwrite exclude each other.
    {
        StorageWriterOptions o;
        o.append = true;
        open_writer(path, o)->close();
    }
    EXPECT_EQ(open_reader(path)->metadata().at(meta::kAppends), "2");
    StorageWriterOptions both;
    both.append = true;
    both.overwrite = true;
    EXPECT_THROW((void)open_writer(path, both), StorageWriteError);
}

TEST(SqliteStorage, AppendRefusesAForeignFileAndCreatesAMissingOne) {
    ScratchDir dir("append_foreign");
    const std::string foreign = dir.file("foreign.db");
    {
        sqlite3* db = nullptr;
        ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
        ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
        sqlite3_close(db);
    }
    StorageWriterOptions o;
    o.append = true;
    try {
        (void)open_writer(foreign, o);
        FAIL() << "appended to a foreign SQLite file";
    } catch (const StorageWriteError& e) {
        EXPECT_NE(std::string(e.what()).find("not a swarm recording"), std::string::npos)
            << e.what();
    }
    const std::string fresh = dir.file("fresh.swrec");
    auto w = open_writer(fresh, o);
    auto m = make_message("swarm_state", 1, 1, 5);
    w->write(std::span(&m, 1));
    w->close();
    EXPECT_EQ(open_reader(fresh)->message_count(), 1U);
}

// The append count is read by its key (meta::kAppends); a value that is not a count is an error
// naming the key and the value, not a silent restart of the count at 1.
TEST(SqliteStorage, AppendRefusesAnAppendCountThatIsNotACount) {
    ScratchDir dir("append_count");
    const std::string path = dir.file("rec.swrec");
    StorageWriterOptions o;
    o.append = true;
    open_writer(path, o)->close();  // created: no count yet
    open_writer(path, o)->close();
    EXPECT_EQ(open_reader(path)->metadata().at(meta::kAppends), "1");
    {
        sqlite3* db = nullptr;
        ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
        const std::string sql =
            std::string("UPDATE metadata SET value = 'x1' WHERE key = '") + meta::kAppends + "'";
        ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
        sqlite3_close(db);
    }
    try {
        (void)open_writer(path, o);
        FAIL() << "appended with a bad append count";
    } catch (const StorageWriteError& e) {
        const std::string want = std::string(meta::kAppends) + " = 'x1' is not a count";
        EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace swarm::recorder
