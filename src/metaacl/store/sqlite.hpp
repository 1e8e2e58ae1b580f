// A thin RAII layer over SQLite: a connection, prepared statements, transactions.
// Every failure throws StoreError with SQLite's message and the statement or file involved.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace metaacl::store {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind_blob(int index, const std::vector<std::uint8_t>& value);
  bool step();  // true while a row is available
  void run();   // step to completion
  void reset();

  // Each throws StoreError naming the column when it holds another type (or NULL).
  std::int64_t column_int(int index) const;
  double column_double(int index) const;
  std::string column_text(int index) const;
  std::vector<std::uint8_t> column_blob(int index) const;
  bool column_is_null(int index) const;

 private:
  void require(int index, bool accepted, const char* expected) const;
  sqlite3* db_;
  sqlite3_stmt* statement_ = nullptr;
  std::string sql_;
};

class Database {
 public:
  enum class Mode { kReadWrite, kReadOnly };
  Database(const std::filesystem::path& path, Mode mode);
  // A writer leaves the database in rollback-journal mode when it closes, so that the .db file
  // alone holds everything: no -wal or -shm is left for a copy, and readers of a finished,
  // possibly read-only folder create none. The next writer switches back to WAL.
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void execute(std::string_view sql);
  Statement prepare(std::string_view sql) { return Statement(db_, sql); }
  const std::filesystem::path& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
  Mode mode_;
};

// Whether `db` is a database left in WAL mode (its writer did not close: a crash) whose
// write-ahead log `db`-wal is not beside it (or is empty): what was committed after the last
// checkpoint is then not readable. False for a missing file or a cleanly closed one.
bool write_ahead_log_missing(const std::filesystem::path& db);

// Commits on commit(), rolls back when destroyed without it.
class Transaction {
 public:
  explicit Transaction(Database& db) : db_(db) { db_.execute("BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) {
      try {
        db_.execute("ROLLBACK");
      } catch (...) {
      }
    }
  }
  void commit() {
    db_.execute("COMMIT");
    done_ = true;
  }

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace metaacl::store
