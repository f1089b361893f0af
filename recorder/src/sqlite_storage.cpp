#include "swarm/recorder/sqlite_storage.hpp"

#include <sqlite3.h>

#include <array>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <unordered_map>
#include <utility>

#include "swarm/common/clock.hpp"

namespace swarm::recorder {
namespace {

namespace fs = std::filesystem;

/// Owns the connection; shared by a reader and its cursors so a cursor never dangles.
struct Db {
    sqlite3* handle = nullptr;
    std::string path;
    ~Db() {
        if (handle) sqlite3_close_v2(handle);
    }
};

std::string describe(sqlite3* db, int rc) {
    std::string s = sqlite3_errstr(rc);
    if (db) {
        const char* m = sqlite3_errmsg(db);
        if (m && s != m) s += std::string(" (") + m + ")";
    }
    return s;
}

[[noreturn]] void throw_read_error(const Db& db, int rc, const std::string& what) {
    const int primary = rc & 0xff;
    std::string reason;
    if (primary == SQLITE_NOTADB) {
        reason = "not an SQLite database (not a swarm recording)";
    } else if (primary == SQLITE_CORRUPT) {
        reason = "the file is corrupt or truncated: " + describe(db.handle, rc);
    } else {
        reason = describe(db.handle, rc);
    }
    throw RecordingFormatError("recording '" + db.path + "': " + what + ": " + reason);
}

/// RAII prepared statement.
class Stmt {
  public:
    Stmt() = default;
    Stmt(sqlite3* db, const char* sql) {
        const int rc = sqlite3_prepare_v3(db, sql, -1, SQLITE_PREPARE_PERSISTENT, &s_, nullptr);
        rc_ = rc;
        if (rc != SQLITE_OK) s_ = nullptr;
    }
    Stmt(const Stmt&) = delete;
    Stmt& operator=(const Stmt&) = delete;
    Stmt(Stmt&& o) noexcept : s_(std::exchange(o.s_, nullptr)), rc_(o.rc_) {}
    Stmt& operator=(Stmt&& o) noexcept {
        if (this != &o) {
            if (s_) sqlite3_finalize(s_);
            s_ = std::exchange(o.s_, nullptr);
            rc_ = o.rc_;
        }
        return *this;
    }
    ~Stmt() {
        if (s_) sqlite3_finalize(s_);
    }
    [[nodiscard]] sqlite3_stmt* get() const noexcept { return s_; }
    [[nodiscard]] int prepare_rc() const noexcept { return rc_; }
    explicit operator bool() const noexcept { return s_ != nullptr; }

  private:
    sqlite3_stmt* s_ = nullptr;
    int rc_ = SQLITE_OK;
};

std::string column_text(sqlite3_stmt* s, int col) {
    const auto* p = sqlite3_column_text(s, col);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(s, col)))
             : std::string();
}

constexpr const char* kSchemaSql = R"sql(
CREATE TABLE metadata (
    key   TEXT PRIMARY KEY NOT NULL,
    value TEXT NOT NULL
) WITHOUT ROWID;
CREATE TABLE types (
    id       INTEGER PRIMARY KEY,
    name     TEXT NOT NULL UNIQUE,
    encoding TEXT NOT NULL
);
CREATE TABLE topics (
    id      INTEGER PRIMARY KEY,
    name    TEXT NOT NULL UNIQUE,
    type_id INTEGER NOT NULL REFERENCES types(id)
);
CREATE TABLE writers (
    id   INTEGER PRIMARY KEY,
    guid BLOB NOT NULL UNIQUE
);
CREATE TABLE messages (
    id           INTEGER PRIMARY KEY,
    topic_id     INTEGER NOT NULL REFERENCES topics(id),
    writer_id    INTEGER NOT NULL REFERENCES writers(id),
    writer_seq   INTEGER NOT NULL,
    source_ts    INTEGER NOT NULL,
    reception_ts INTEGER NOT NULL,
    data         BLOB NOT NULL
);
CREATE INDEX messages_by_reception ON messages(reception_ts);
)sql";

namespace {
bool looks_like_mcap(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    char magic[8] = {};
    f.read(magic, sizeof magic);
    return f.gcount() == 8 && std::memcmp(magic, "\x89MCAP0\r\n", 8) == 0;
}
}  // namespace

// ------------------------------------------------------------------------------------------
class SqliteWriter final : public StorageWriter {
  public:
    SqliteWriter(const std::string& path, const StorageWriterOptions& options) : options_(options) {
        db_.path = path;
        std::error_code ec;
        if (options.append && options.overwrite) {
            throw StorageWriteError("recording '" + path +
                                    "': append and overwrite exclude each other");
        }
        if (options.append && fs::exists(path, ec)) {
            try {
                reopen();
            } catch (...) {
                release();  // the file is not ours to remove: it keeps what it held
                throw;
            }
            return;
        }
        if (fs::exists(path, ec)) {
            if (!options.overwrite) {
                throw StorageWriteError("recording '" + path +
                                        "' already exists (choose another --out or remove it)");
            }
            for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
                fs::remove(path + suffix, ec);
            }
        }
        try {
            create();
        } catch (...) {
            // A file we created but could not initialise (disk full, read-only directory)
            // would block the retry ("already exists"): remove it, it holds nothing.
            release();
            for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
                fs::remove(path + suffix, ec);
            }
            throw;
        }
    }

    /// Drops the statements and the connection without writing anything.
    void release() noexcept {
        ins_msg_ = {};
        ins_topic_ = {};
        ins_type_ = {};
        ins_writer_ = {};
        ins_meta_ = {};
        if (db_.handle) sqlite3_close_v2(db_.handle);
        db_.handle = nullptr;
    }

    void create() {
        const std::string& path = db_.path;
        const int rc = sqlite3_open_v2(
            path.c_str(), &db_.handle,
            SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
        if (rc != SQLITE_OK) fail("cannot create the file", rc);
        exec("PRAGMA page_size = 4096");
        exec_expect("PRAGMA journal_mode = WAL", "wal");
        exec("PRAGMA synchronous = NORMAL");
        exec("PRAGMA application_id = " + std::to_string(kSqliteApplicationId));
        exec("PRAGMA user_version = " + std::to_string(kSqliteSchemaVersion));
        begin_if_needed();
        exec(kSchemaSql);
        prepare();
        set_metadata(meta::kFormat, std::string(kRecordingFormatName));
        set_metadata(meta::kSchemaVersion, std::to_string(kSqliteSchemaVersion));
        set_metadata(meta::kCreatedNs, std::to_string(realtime_ns()));
        set_metadata(meta::kClosed, "0");
        commit();
    }

    /// Opens an existing recording for appending (SQLite replays the WAL of a process that was
    /// killed). The file's application id and schema version must be ours.
    void reopen() {
        const std::string& path = db_.path;
        const int rc = sqlite3_open_v2(path.c_str(), &db_.handle,
                                       SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr);
        if (rc != SQLITE_OK) fail("cannot open it to append", rc);
        const auto pragma = [this](const char* sql) {
            Stmt st(db_.handle, sql);
            if (!st) fail(sql, st.prepare_rc());
            if (sqlite3_step(st.get()) != SQLITE_ROW) fail(sql, sqlite3_errcode(db_.handle));
            return sqlite3_column_int64(st.get(), 0);
        };
        if (pragma("PRAGMA application_id") != kSqliteApplicationId) {
            throw StorageWriteError("recording '" + path +
                                    "': not a swarm recording, cannot append to it");
        }
        if (const auto v = pragma("PRAGMA user_version"); v != kSqliteSchemaVersion) {
            throw StorageWriteError("recording '" + path + "': schema version " +
                                    std::to_string(v) + ", this build appends to version " +
                                    std::to_string(kSqliteSchemaVersion) + " only");
        }
        exec_expect("PRAGMA journal_mode = WAL", "wal");
        exec("PRAGMA synchronous = NORMAL");
        prepare();
        // What the earlier writer registered: new messages reuse its topic, type and writer ids.
        {
            Stmt st(db_.handle, "SELECT id, name FROM types");
            while (st && sqlite3_step(st.get()) == SQLITE_ROW) {
                type_ids_.emplace(column_text(st.get(), 1), sqlite3_column_int64(st.get(), 0));
            }
        }
        {
            Stmt st(db_.handle,
                    "SELECT topics.id, topics.name, types.name FROM topics JOIN types ON "
                    "topics.type_id = types.id");
            while (st && sqlite3_step(st.get()) == SQLITE_ROW) {
                topics_.emplace(
                    column_text(st.get(), 1),
                    std::make_pair(sqlite3_column_int64(st.get(), 0), column_text(st.get(), 2)));
            }
        }
        {
            Stmt st(db_.handle, "SELECT id, guid FROM writers");
            while (st && sqlite3_step(st.get()) == SQLITE_ROW) {
                WriterGuid g{};
                if (sqlite3_column_bytes(st.get(), 1) != static_cast<int>(g.size())) continue;
                std::memcpy(g.data(), sqlite3_column_blob(st.get(), 1), g.size());
                writer_ids_.emplace(g, sqlite3_column_int64(st.get(), 0));
            }
        }
        begin_if_needed();
        const auto appends = [this] {
            Stmt st(db_.handle, "SELECT value FROM metadata WHERE key = ?1");
            if (!st) fail("cannot read the metadata", st.prepare_rc());
            sqlite3_bind_text(st.get(), 1, meta::kAppends, -1, SQLITE_STATIC);
            if (sqlite3_step(st.get()) != SQLITE_ROW) return 0LL;
            const std::string v = column_text(st.get(), 0);
            long long n = 0;
            const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
            if (ec != std::errc{} || end != v.data() + v.size() || n < 0) {
                throw StorageWriteError("recording '" + db_.path + "': metadata " + meta::kAppends +
                                        " = '" + v + "' is not a count, cannot append to it");
            }
            return n;
        }();
        set_metadata(meta::kAppends, std::to_string(appends + 1));
        set_metadata(meta::kAppendedNs, std::to_string(realtime_ns()));
        set_metadata(meta::kClosed, "0");
        commit();
    }

    ~SqliteWriter() override {
        try {
            close();
        } catch (...) {  // NOLINT(bugprone-empty-catch): destructor must not throw
        }
    }

    void set_metadata(const std::string& key, const std::string& value) override {
        check_open();
        begin_if_needed();
        sqlite3_stmt* s = ins_meta_.get();
        sqlite3_bind_text(s, 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
        sqlite3_bind_text(s, 2, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
        step_done(s, "writing metadata");
    }

    void write(std::span<const SerializedMessage> batch) override {
        check_open();
        if (batch.empty()) {
            maybe_commit();
            return;
        }
        begin_if_needed();
        sqlite3_stmt* s = ins_msg_.get();
        for (const auto& m : batch) {
            const std::int64_t topic_id = topic_id_for(m);
            const std::int64_t writer_id = writer_id_for(m.writer_guid);
            sqlite3_bind_int64(s, 1, topic_id);
            sqlite3_bind_int64(s, 2, writer_id);
            sqlite3_bind_int64(s, 3, static_cast<sqlite3_int64>(m.writer_seq));
            sqlite3_bind_int64(s, 4, m.source_timestamp_ns);
            sqlite3_bind_int64(s, 5, m.reception_timestamp_ns);
            // An empty payload binds a zero-length blob (a null pointer would bind NULL).
            static const std::uint8_t kEmpty = 0;
            sqlite3_bind_blob(s, 6, m.payload.empty() ? &kEmpty : m.payload.data(),
                              static_cast<int>(m.payload.size()), SQLITE_STATIC);
            step_done(s, "writing a message");
            ++count_;
        }
        maybe_commit();
    }

    void flush() override {
        check_open();
        commit();
    }

    void close() override {
        if (!db_.handle) return;
        set_metadata(meta::kClosedNs, std::to_string(realtime_ns()));
        set_metadata(meta::kClosed, "1");
        commit();
        ins_msg_ = {};
        ins_topic_ = {};
        ins_type_ = {};
        ins_writer_ = {};
        ins_meta_ = {};
        const int rc = sqlite3_close_v2(db_.handle);
        db_.handle = nullptr;
        if (rc != SQLITE_OK) {
            throw StorageWriteError("recording '" + db_.path + "': closing: " + sqlite3_errstr(rc));
        }
    }

    [[nodiscard]] std::uint64_t message_count() const noexcept override { return count_; }

  private:
    [[noreturn]] void fail(const std::string& what, int rc) const {
        throw StorageWriteError("recording '" + db_.path + "': " + what + ": " +
                                describe(db_.handle, rc));
    }

    void check_open() const {
        if (!db_.handle) throw StorageWriteError("recording '" + db_.path + "' is closed");
    }

    void exec(const std::string& sql) {
        char* err = nullptr;
        const int rc = sqlite3_exec(db_.handle, sql.c_str(), nullptr, nullptr, &err);
        if (rc != SQLITE_OK) {
            std::string msg = err ? err : sqlite3_errstr(rc);
            sqlite3_free(err);
            throw StorageWriteError("recording '" + db_.path + "': " + sql.substr(0, 40) + ": " +
                                    msg);
        }
    }

    void exec_expect(const char* sql, const char* expected) {
        Stmt st(db_.handle, sql);
        if (!st) fail(sql, st.prepare_rc());
        const int rc = sqlite3_step(st.get());
        if (rc != SQLITE_ROW || column_text(st.get(), 0) != expected) {
            fail(std::string(sql) + " did not give '" + expected + "'", rc);
        }
    }

    void prepare() {
        auto make = [this](const char* sql) {
            Stmt st(db_.handle, sql);
            if (!st) fail(std::string("preparing ") + sql, st.prepare_rc());
            return st;
        };
        ins_msg_ = make(
            "INSERT INTO messages (topic_id, writer_id, writer_seq, source_ts, reception_ts, data) "
            "VALUES (?, ?, ?, ?, ?, ?)");
        ins_topic_ = make("INSERT INTO topics (name, type_id) VALUES (?, ?)");
        ins_type_ = make("INSERT INTO types (name, encoding) VALUES (?, ?)");
        ins_writer_ = make("INSERT INTO writers (guid) VALUES (?)");
        ins_meta_ = make("INSERT OR REPLACE INTO metadata (key, value) VALUES (?, ?)");
    }

    void step_done(sqlite3_stmt* s, const char* what) {
        const int rc = sqlite3_step(s);
        sqlite3_reset(s);
        sqlite3_clear_bindings(s);
        if (rc != SQLITE_DONE) fail(what, rc);
    }

    void begin_if_needed() {
        if (in_txn_) return;
        exec("BEGIN");
        in_txn_ = true;
    }

    void commit() {
        if (in_txn_) {
            exec("COMMIT");
            in_txn_ = false;
        }
        last_commit_ = std::chrono::steady_clock::now();
    }

    void maybe_commit() {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_commit_ >= std::chrono::milliseconds(options_.commit_interval_ms)) {
            commit();
        }
    }

    std::int64_t type_id_for(const std::string& type) {
        if (auto it = type_ids_.find(type); it != type_ids_.end()) return it->second;
        sqlite3_stmt* s = ins_type_.get();
        sqlite3_bind_text(s, 1, type.data(), static_cast<int>(type.size()), SQLITE_STATIC);
        sqlite3_bind_text(s, 2, options_.payload_encoding.data(),
                          static_cast<int>(options_.payload_encoding.size()), SQLITE_STATIC);
        step_done(s, "registering a type");
        const std::int64_t id = sqlite3_last_insert_rowid(db_.handle);
        type_ids_.emplace(type, id);
        return id;
    }

    std::int64_t topic_id_for(const SerializedMessage& m) {
        if (auto it = topics_.find(m.topic); it != topics_.end()) {
            if (it->second.second != m.type) {
                throw StorageWriteError("recording '" + db_.path + "': topic '" + m.topic +
                                        "' has type '" + it->second.second +
                                        "', a message of type '" + m.type + "' cannot be stored");
            }
            return it->second.first;
        }
        const std::int64_t type_id = type_id_for(m.type);
        sqlite3_stmt* s = ins_topic_.get();
        sqlite3_bind_text(s, 1, m.topic.data(), static_cast<int>(m.topic.size()), SQLITE_STATIC);
        sqlite3_bind_int64(s, 2, type_id);
        step_done(s, "registering a topic");
        const std::int64_t id = sqlite3_last_insert_rowid(db_.handle);
        topics_.emplace(m.topic, std::make_pair(id, m.type));
        return id;
    }

    std::int64_t writer_id_for(const WriterGuid& guid) {
        if (auto it = writer_ids_.find(guid); it != writer_ids_.end()) return it->second;
        sqlite3_stmt* s = ins_writer_.get();
        sqlite3_bind_blob(s, 1, guid.data(), static_cast<int>(guid.size()), SQLITE_STATIC);
        step_done(s, "registering a writer");
        const std::int64_t id = sqlite3_last_insert_rowid(db_.handle);
        writer_ids_.emplace(guid, id);
        return id;
    }

    StorageWriterOptions options_;
    Db db_;
    Stmt ins_msg_, ins_topic_, ins_type_, ins_writer_, ins_meta_;
    bool in_txn_ = false;
    std::chrono::steady_clock::time_point last_commit_;
    std::uint64_t count_ = 0;
    std::unordered_map<std::string, std::int64_t> type_ids_;
    std::unordered_map<std::string, std::pair<std::int64_t, std::string>> topics_;
    std::map<WriterGuid, std::int64_t> writer_ids_;
};

// ------------------------------------------------------------------------------------------
struct TopicRow {
    std::string name;
    std::string type;
};

struct Catalog {
    std::map<std::int64_t, TopicRow> topics;
    std::map<std::int64_t, WriterGuid> writers;
};

class SqliteCursor final : public MessageCursor {
  public:
    SqliteCursor(std::shared_ptr<Db> db, std::shared_ptr<const Catalog> catalog, Stmt stmt,
                 bool with_payload)
        : db_(std::move(db)),
          catalog_(std::move(catalog)),
          stmt_(std::move(stmt)),
          with_payload_(with_payload) {}

    bool next(SerializedMessage& out) override {
        if (done_) return false;
        sqlite3_stmt* s = stmt_.get();
        const int rc = sqlite3_step(s);
        if (rc == SQLITE_DONE) {
            done_ = true;
            return false;
        }
        if (rc != SQLITE_ROW) {
            done_ = true;
            throw_read_error(*db_, rc, "reading messages");
        }
        const auto topic = catalog_->topics.find(sqlite3_column_int64(s, 0));
        const auto writer = catalog_->writers.find(sqlite3_column_int64(s, 1));
        if (topic == catalog_->topics.end() || writer == catalog_->writers.end()) {
            done_ = true;
            throw RecordingFormatError("recording '" + db_->path +
                                       "': a message refers to an unknown topic or writer "
                                       "(the file is corrupt)");
        }
        out.topic = topic->second.name;
        out.type = topic->second.type;
        out.writer_guid = writer->second;
        out.writer_seq = static_cast<std::uint64_t>(sqlite3_column_int64(s, 2));
        out.source_timestamp_ns = sqlite3_column_int64(s, 3);
        out.reception_timestamp_ns = sqlite3_column_int64(s, 4);
        if (out.reception_timestamp_ns < 0) {
            done_ = true;
            throw RecordingFormatError("recording '" + db_->path + "': message " +
                                       std::to_string(out.writer_seq) + " on '" + out.topic +
                                       "' has a negative reception time (corrupt)");
        }
        if (with_payload_) {
            const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(s, 5));
            const auto n = static_cast<std::size_t>(sqlite3_column_bytes(s, 5));
            out.payload.assign(p, p + n);
        } else {
            out.payload.clear();
        }
        return true;
    }

  private:
    std::shared_ptr<Db> db_;
    std::shared_ptr<const Catalog> catalog_;
    Stmt stmt_;
    bool with_payload_;
    bool done_ = false;
};

class SqliteReader final : public StorageReader {
  public:
    SqliteReader(const std::string& path, bool integrity_check) : db_(std::make_shared<Db>()) {
        db_->path = path;
        std::error_code ec;
        if (!fs::exists(path, ec)) {
            throw RecordingFormatError("recording '" + path + "': no such file");
        }
        if (!fs::is_regular_file(path, ec)) {
            throw RecordingFormatError("recording '" + path + "': not a regular file");
        }
        const auto size = fs::file_size(path, ec);
        if (ec || size == 0) {
            throw RecordingFormatError("recording '" + path +
                                       "': empty file (not a swarm recording)");
        }
        if (!looks_like_sqlite(path)) {
            if (looks_like_mcap(path)) {
                throw RecordingFormatError(
                    "recording '" + path +
                    "': an MCAP file (swarm record --format mcap); swarm info, replay, analyze, "
                    "export and view read SQLite recordings (.swrec) only: open it in Foxglove or "
                    "with the MCAP tools, or record with --format sqlite");
            }
            throw RecordingFormatError("recording '" + path +
                                       "': not an SQLite database (not a swarm recording)");
        }
        check_header(path, size);
        // Read-write (without create) lets SQLite recover the WAL of a crashed recorder;
        // fall back to read-only for files we may not write.
        int rc = sqlite3_open_v2(path.c_str(), &db_->handle, SQLITE_OPEN_READWRITE, nullptr);
        if (rc != SQLITE_OK) {
            sqlite3_close_v2(db_->handle);
            db_->handle = nullptr;
            rc = sqlite3_open_v2(path.c_str(), &db_->handle, SQLITE_OPEN_READONLY, nullptr);
        }
        if (rc != SQLITE_OK) throw_read_error(*db_, rc, "opening");
        sqlite3_busy_timeout(db_->handle, 2000);

        const std::int64_t app_id = pragma_int("PRAGMA application_id");
        if (app_id != kSqliteApplicationId) {
            throw RecordingFormatError("recording '" + path +
                                       "': an SQLite database but not a swarm recording "
                                       "(application_id " +
                                       std::to_string(app_id) + ")");
        }
        const std::int64_t version = pragma_int("PRAGMA user_version");
        if (version < 1 || version > kSqliteSchemaVersion) {
            throw RecordingFormatError("recording '" + path + "': schema version " +
                                       std::to_string(version) + " is not supported (this " +
                                       "build reads versions 1.." +
                                       std::to_string(kSqliteSchemaVersion) + ")");
        }
        if (integrity_check) quick_check();
        load_catalog();
    }

    [[nodiscard]] std::vector<TopicInfo> topics() const override {
        Stmt st = prepare(
            "SELECT t.name, ty.name, ty.encoding, COUNT(m.id), MIN(m.reception_ts), "
            "MAX(m.reception_ts), TOTAL(length(m.data)) "
            "FROM topics t JOIN types ty ON ty.id = t.type_id "
            "LEFT JOIN messages m ON m.topic_id = t.id GROUP BY t.id ORDER BY t.name");
        std::vector<TopicInfo> out;
        int rc;
        while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
            TopicInfo info;
            info.name = column_text(st.get(), 0);
            info.type = column_text(st.get(), 1);
            info.encoding = column_text(st.get(), 2);
            info.message_count = static_cast<std::uint64_t>(sqlite3_column_int64(st.get(), 3));
            info.first_reception_ns = sqlite3_column_int64(st.get(), 4);
            info.last_reception_ns = sqlite3_column_int64(st.get(), 5);
            // Reception times are ns since the Unix epoch: never negative, so differences of
            // two never overflow (a corrupt -9e18 did in `swarm info`, found by fuzzing).
            if (info.message_count > 0 && info.first_reception_ns < 0) {
                throw RecordingFormatError("recording '" + db_->path + "': topic '" + info.name +
                                           "' has a negative reception time (corrupt)");
            }
            info.payload_bytes = static_cast<std::uint64_t>(sqlite3_column_double(st.get(), 6));
            out.push_back(std::move(info));
        }
        if (rc != SQLITE_DONE) throw_read_error(*db_, rc, "reading topics");
        return out;
    }

    [[nodiscard]] std::map<std::string, std::string> metadata() const override {
        Stmt st = prepare("SELECT key, value FROM metadata");
        std::map<std::string, std::string> out;
        int rc;
        while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
            out[column_text(st.get(), 0)] = column_text(st.get(), 1);
        }
        if (rc != SQLITE_DONE) throw_read_error(*db_, rc, "reading metadata");
        return out;
    }

    [[nodiscard]] std::unique_ptr<MessageCursor> read(const MessageFilter& filter) const override {
        std::string sql = "SELECT topic_id, writer_id, writer_seq, source_ts, reception_ts, ";
        sql += filter.with_payload ? "data" : "NULL";
        sql += " FROM messages";
        std::vector<std::string> where;
        if (!filter.topics.empty()) {
            std::string in;
            for (const auto& [id, row] : catalog_->topics) {
                for (const auto& want : filter.topics) {
                    if (row.name == want) {
                        if (!in.empty()) in += ',';
                        in += std::to_string(id);
                    }
                }
            }
            where.push_back(in.empty() ? std::string("0") : "topic_id IN (" + in + ")");
        }
        if (filter.begin_ns) where.push_back("reception_ts >= ?1");
        if (filter.end_ns) where.push_back("reception_ts <= ?2");
        for (std::size_t i = 0; i < where.size(); ++i) {
            sql += (i == 0 ? " WHERE " : " AND ") + where[i];
        }
        sql += " ORDER BY reception_ts, id";
        Stmt st = prepare(sql.c_str());
        if (filter.begin_ns) sqlite3_bind_int64(st.get(), 1, *filter.begin_ns);
        if (filter.end_ns) sqlite3_bind_int64(st.get(), 2, *filter.end_ns);
        return std::make_unique<SqliteCursor>(db_, catalog_, std::move(st), filter.with_payload);
    }

    [[nodiscard]] std::uint64_t message_count() const override {
        Stmt st = prepare("SELECT COUNT(*) FROM messages");
        const int rc = sqlite3_step(st.get());
        if (rc != SQLITE_ROW) throw_read_error(*db_, rc, "counting messages");
        return static_cast<std::uint64_t>(sqlite3_column_int64(st.get(), 0));
    }

  private:
    // The SQLite header (first 100 bytes) stores the page size and, when valid, the page count:
    // a file shorter than that was truncated. Only checked without a WAL file, whose frames may
    // legitimately hold pages beyond the end of the main file.
    void check_header(const std::string& path, std::uintmax_t size) const {
        std::error_code ec;
        if (fs::exists(path + "-wal", ec)) return;
        std::array<unsigned char, 100> h{};
        std::ifstream in(path, std::ios::binary);
        in.read(reinterpret_cast<char*>(h.data()), h.size());
        if (in.gcount() < static_cast<std::streamsize>(h.size())) {
            throw RecordingFormatError("recording '" + path +
                                       "': truncated (shorter than the SQLite header)");
        }
        auto be32 = [&h](std::size_t o) {
            return (std::uint32_t{h[o]} << 24) | (std::uint32_t{h[o + 1]} << 16) |
                   (std::uint32_t{h[o + 2]} << 8) | std::uint32_t{h[o + 3]};
        };
        std::uint64_t page_size = (std::uint32_t{h[16]} << 8) | h[17];
        if (page_size == 1) page_size = 65536;
        const std::uint32_t pages = be32(28);
        const bool count_valid = be32(24) == be32(92) && pages > 0;
        if (count_valid && size < page_size * pages) {
            throw RecordingFormatError("recording '" + path + "': truncated (the file has " +
                                       std::to_string(size) + " bytes, its header describes " +
                                       std::to_string(page_size * pages) + ")");
        }
    }

    Stmt prepare(const char* sql) const {
        Stmt st(db_->handle, sql);
        if (!st) throw_read_error(*db_, st.prepare_rc(), "preparing a query");
        return st;
    }

    std::int64_t pragma_int(const char* sql) const {
        Stmt st = prepare(sql);
        const int rc = sqlite3_step(st.get());
        if (rc != SQLITE_ROW) throw_read_error(*db_, rc, sql);
        return sqlite3_column_int64(st.get(), 0);
    }

    void quick_check() const {
        Stmt st = prepare("PRAGMA quick_check(3)");
        std::string problems;
        int rc;
        while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
            const std::string line = column_text(st.get(), 0);
            if (line == "ok") continue;
            if (!problems.empty()) problems += "; ";
            problems += line;
        }
        if (rc != SQLITE_DONE) throw_read_error(*db_, rc, "checking integrity");
        if (!problems.empty()) {
            throw RecordingFormatError("recording '" + db_->path +
                                       "': the file is corrupt or truncated: " + problems);
        }
    }

    void load_catalog() {
        auto catalog = std::make_shared<Catalog>();
        {
            Stmt st = prepare(
                "SELECT t.id, t.name, ty.name, ty.encoding FROM topics t JOIN types ty ON ty.id "
                "= t.type_id");
            int rc;
            const std::string expected = StorageWriterOptions{}.payload_encoding;
            while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
                // Every payload decoder here reads XCDR1; another encoding would decode as
                // garbage (or not at all), so it is a format error naming the topic.
                const std::string encoding = column_text(st.get(), 3);
                if (encoding != expected) {
                    throw RecordingFormatError(
                        "recording '" + db_->path + "': topic '" + column_text(st.get(), 1) +
                        "' has payload encoding '" + encoding + "', expected '" + expected + "'");
                }
                catalog->topics[sqlite3_column_int64(st.get(), 0)] =
                    TopicRow{column_text(st.get(), 1), column_text(st.get(), 2)};
            }
            if (rc != SQLITE_DONE) throw_read_error(*db_, rc, "reading topics");
        }
        {
            Stmt st = prepare("SELECT id, guid FROM writers");
            int rc;
            while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
                WriterGuid g{};
                const auto n = static_cast<std::size_t>(sqlite3_column_bytes(st.get(), 1));
                const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(st.get(), 1));
                if (n != g.size() || p == nullptr) {
                    throw RecordingFormatError("recording '" + db_->path +
                                               "': a writer GUID is not 16 bytes (corrupt)");
                }
                std::memcpy(g.data(), p, g.size());
                catalog->writers[sqlite3_column_int64(st.get(), 0)] = g;
            }
            if (rc != SQLITE_DONE) throw_read_error(*db_, rc, "reading writers");
        }
        catalog_ = std::move(catalog);
    }

    std::shared_ptr<Db> db_;
    std::shared_ptr<const Catalog> catalog_;
};

}  // namespace

bool looks_like_sqlite(const std::string& path) {
    static constexpr char kMagic[] = "SQLite format 3";  // 15 characters + NUL = 16 bytes
    std::array<char, 16> head{};
    std::ifstream in(path, std::ios::binary);
    in.read(head.data(), head.size());
    return in.gcount() == static_cast<std::streamsize>(head.size()) &&
           std::memcmp(head.data(), kMagic, sizeof(kMagic)) == 0;
}

std::unique_ptr<StorageWriter> open_sqlite_writer(const std::string& path,
                                                  const StorageWriterOptions& options) {
    return std::make_unique<SqliteWriter>(path, options);
}

std::unique_ptr<StorageReader> open_sqlite_reader(const std::string& path, bool integrity_check) {
    return std::make_unique<SqliteReader>(path, integrity_check);
}

std::unique_ptr<StorageWriter> open_writer(const std::string& path,
                                           const StorageWriterOptions& options,
                                           std::string_view format) {
    if (format == "sqlite") return open_sqlite_writer(path, options);
    throw ConfigError("unknown storage format '" + std::string(format) + "' (allowed: sqlite)");
}

std::unique_ptr<StorageReader> open_reader(const std::string& path) {
    return open_sqlite_reader(path, true);
}

}  // namespace swarm::recorder
