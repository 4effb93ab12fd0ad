// ROS 2 bag reader, SQLite 3 storage (rosbag2_storage_default_plugins): the `topics` table (id,
// name, type, serialization_format) and the `messages` table (topic_id, timestamp, data as CDR).
// A bag folder's files are read one after the other, in metadata.yaml's order.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <sqlite3.h>

#include <map>

#include "log_reader.hpp"

namespace allanite::detail {
namespace {

struct Db {
  sqlite3* db = nullptr;
  ~Db() {
    if (db) sqlite3_close(db);
  }
};

struct Stmt {
  sqlite3_stmt* s = nullptr;
  ~Stmt() {
    if (s) sqlite3_finalize(s);
  }
};

class Ros2SqliteReader final : public LogReader {
 public:
  Ros2SqliteReader(std::vector<std::string> files, std::string path) : files_(std::move(files)), path_(std::move(path)) {}

  Result<LogContents> list() override {
    if (listed_) return contents_;
    TopicTable table;
    for (const auto& f : files_) {
      Db db;
      if (auto st = open(f, db); !st) return st.error();
      Stmt q;
      const char* sql =
          "SELECT t.name, t.type, t.serialization_format, COUNT(m.id), MIN(m.timestamp), MAX(m.timestamp) "
          "FROM topics t LEFT JOIN messages m ON m.topic_id = t.id GROUP BY t.id ORDER BY t.name";
      if (sqlite3_prepare_v2(db.db, sql, -1, &q.s, nullptr) != SQLITE_OK)
        return Error::format(std::string("not a ROS 2 bag (") + sqlite3_errmsg(db.db) + ")", f);
      int rc;
      while ((rc = sqlite3_step(q.s)) == SQLITE_ROW) {
        auto text = [&](int i) {
          const unsigned char* t = sqlite3_column_text(q.s, i);
          return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
        };
        const std::string name = text(0);
        serialization_[name] = text(2);
        table.add(name, text(1), sqlite3_column_int64(q.s, 3), sqlite3_column_int64(q.s, 4),
                  sqlite3_column_int64(q.s, 5));
      }
      if (rc != SQLITE_DONE)
        return Error::format(std::string("cannot read the topics (") + sqlite3_errmsg(db.db) + ")", f);
    }
    contents_.candidates = table.candidates();
    listed_ = true;
    return contents_;
  }

  Status select(const ImportOptions& options, SampleSpec& spec) override {
    auto pick = chooseTopic(list(), options, path_, spec);
    if (!pick) return pick.error();
    const LogCandidate& c = *pick;
    topic_ = c.name;
    kind_ = msgKindOf(c.type);
    total_ = c.count;
    source_ = spec.source;
    if (serialization_[topic_] != "cdr")
      return Error::format("topic " + topic_ + " is serialized as '" + serialization_[topic_] +
                               "', not cdr", path_);
    return Ok{};
  }

  Status read(const SampleFn& fn, const ProgressFn& progress) override {
    std::int64_t index = 0;
    std::vector<double> v(static_cast<std::size_t>(msgValueCount(kind_)));
    for (const auto& f : files_) {
      Db db;
      if (auto st = open(f, db); !st) return st.error();
      Stmt q;
      const char* sql =
          "SELECT m.data FROM messages m JOIN topics t ON m.topic_id = t.id WHERE t.name = ?1 ORDER BY m.id";
      if (sqlite3_prepare_v2(db.db, sql, -1, &q.s, nullptr) != SQLITE_OK)
        return Error::format(std::string("cannot read the messages (") + sqlite3_errmsg(db.db) + ")", f);
      sqlite3_bind_text(q.s, 1, topic_.c_str(), -1, SQLITE_STATIC);
      int rc;
      while ((rc = sqlite3_step(q.s)) == SQLITE_ROW) {
        ++index;
        const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(q.s, 0));
        const auto size = static_cast<std::size_t>(sqlite3_column_bytes(q.s, 0));
        std::int64_t t = 0;
        std::string why;
        if (!decodeMessage(kind_, MsgEncoding::Cdr, data, size, &t, v.data(), &why))
          return Error::format(source_ + ", message " + std::to_string(index) + ": " + why, f);
        if (!fn(t, v.data())) return Error::cancelled(path_);
        if ((index & 4095) == 0 && progress && total_ > 0 &&
            !progress(static_cast<double>(index) / static_cast<double>(total_)))
          return Error::cancelled(path_);
      }
      if (rc != SQLITE_DONE)
        return Error::format(source_ + ", after message " + std::to_string(index) +
                                 ": the database is corrupt (" + sqlite3_errmsg(db.db) + ")", f);
    }
    return Ok{};
  }

 private:
  static Status open(const std::string& f, Db& db) {
    if (sqlite3_open_v2(f.c_str(), &db.db, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK)
      return Error::io(std::string("cannot open the database: ") + (db.db ? sqlite3_errmsg(db.db) : "?"), f);
    return Ok{};
  }

  std::vector<std::string> files_;
  std::string path_;
  bool listed_ = false;
  LogContents contents_;
  std::map<std::string, std::string> serialization_;
  std::string topic_, source_;
  MsgKind kind_ = MsgKind::None;
  std::int64_t total_ = 0;
};

}  // namespace

std::unique_ptr<LogReader> ros2SqliteReader(const std::vector<std::string>& files, const std::string& path) {
  return std::make_unique<Ros2SqliteReader>(files, path);
}

}  // namespace allanite::detail
