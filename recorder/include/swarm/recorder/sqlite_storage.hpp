#pragma once
// SQLite storage backend (Debian's libsqlite3). Schema version 1, documented in
// docs/recording.md:
//
//   PRAGMA application_id = 0x53574D46 ('SWMF'); PRAGMA user_version = 1; journal_mode = WAL;
//   synchronous = NORMAL (a committed transaction survives a crash of the process).
//   metadata(key TEXT PRIMARY KEY, value TEXT)                  run metadata, schema version
//   types(id INTEGER PRIMARY KEY, name TEXT UNIQUE, encoding TEXT)
//   topics(id INTEGER PRIMARY KEY, name TEXT UNIQUE, type_id -> types.id)
//   writers(id INTEGER PRIMARY KEY, guid BLOB(16) UNIQUE)       DataWriter identities
//   messages(id INTEGER PRIMARY KEY, topic_id, writer_id, writer_seq, source_ts, reception_ts,
//            data BLOB)                                         one row per sample, times [ns]
//   INDEX messages_by_reception ON messages(reception_ts)
//
// Writes are batched in transactions: write() appends to an open transaction that is committed
// when the commit interval has elapsed, on flush() and on close().

#include <cstdint>
#include <memory>
#include <string>

#include "swarm/recorder/storage.hpp"

namespace swarm::recorder {

inline constexpr std::int32_t kSqliteApplicationId = 0x53574D46;  // 'SWMF'
inline constexpr int kSqliteSchemaVersion = 1;
inline constexpr std::string_view kRecordingFormatName = "swarmfield-recording";

std::unique_ptr<StorageWriter> open_sqlite_writer(const std::string& path,
                                                  const StorageWriterOptions& options);
/// @param integrity_check run SQLite's quick_check on open (reads the whole file once).
std::unique_ptr<StorageReader> open_sqlite_reader(const std::string& path,
                                                  bool integrity_check = true);

/// True if the file starts with the SQLite header magic.
bool looks_like_sqlite(const std::string& path);

}  // namespace swarm::recorder
