#include "metaacl/store/sqlite.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <fstream>

#include "metaacl/store/file_read.hpp"

namespace metaacl::store {

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db), sql_(sql) {
  if (sqlite3_prepare_v2(db_, sql_.c_str(), static_cast<int>(sql_.size()), &statement_, nullptr) !=
      SQLITE_OK) {
    throw StoreError(fmt::format("SQL error in '{}': {}", sql_, sqlite3_errmsg(db_)));
  }
}

Statement::~Statement() { sqlite3_finalize(statement_); }

Statement& Statement::bind(int index, std::int64_t value) {
  sqlite3_bind_int64(statement_, index, value);
  return *this;
}
Statement& Statement::bind(int index, double value) {
  sqlite3_bind_double(statement_, index, value);
  return *this;
}
Statement& Statement::bind(int index, std::string_view value) {
  sqlite3_bind_text(statement_, index, value.data(), static_cast<int>(value.size()),
                    SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::bind_blob(int index, const std::vector<std::uint8_t>& value) {
  sqlite3_bind_blob(statement_, index, value.data(), static_cast<int>(value.size()),
                    SQLITE_TRANSIENT);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw StoreError(fmt::format("SQL error in '{}': {}", sql_, sqlite3_errmsg(db_)));
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

namespace {

const char* storage_name(int type) {
  switch (type) {
    case SQLITE_INTEGER:
      return "an integer";
    case SQLITE_FLOAT:
      return "a real number";
    case SQLITE_TEXT:
      return "text";
    case SQLITE_BLOB:
      return "a blob";
    default:
      return "NULL";
  }
}

}  // namespace

void Statement::require(int index, bool accepted, const char* expected) const {
  if (accepted) return;
  const int type = sqlite3_column_type(statement_, index);
  std::string shown;
  if (type == SQLITE_TEXT || type == SQLITE_INTEGER || type == SQLITE_FLOAT) {
    shown = reinterpret_cast<const char*>(sqlite3_column_text(statement_, index));
    if (shown.size() > 40) shown = shown.substr(0, 40) + "...";
    shown = fmt::format(" '{}'", shown);
  }
  throw StoreError(fmt::format("column {} holds {}{}, not {}",
                               sqlite3_column_name(statement_, index), storage_name(type), shown,
                               expected));
}

// SQLite converts between types silently ('abc' reads as 0): each getter takes only the storage
// classes that mean the value asked for, and names the column otherwise.
std::int64_t Statement::column_int(int index) const {
  require(index, sqlite3_column_type(statement_, index) == SQLITE_INTEGER, "an integer");
  return sqlite3_column_int64(statement_, index);
}
double Statement::column_double(int index) const {
  const int type = sqlite3_column_type(statement_, index);
  require(index, type == SQLITE_FLOAT || type == SQLITE_INTEGER, "a number");
  return sqlite3_column_double(statement_, index);
}
std::string Statement::column_text(int index) const {
  require(index, sqlite3_column_type(statement_, index) == SQLITE_TEXT, "text");
  const auto* text = sqlite3_column_text(statement_, index);
  const int size = sqlite3_column_bytes(statement_, index);
  return std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(size));
}
std::vector<std::uint8_t> Statement::column_blob(int index) const {
  const int type = sqlite3_column_type(statement_, index);
  require(index, type == SQLITE_BLOB, "a blob");
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(statement_, index));
  const int size = sqlite3_column_bytes(statement_, index);
  return data ? std::vector<std::uint8_t>(data, data + size) : std::vector<std::uint8_t>();
}
bool Statement::column_is_null(int index) const {
  return sqlite3_column_type(statement_, index) == SQLITE_NULL;
}

Database::Database(const std::filesystem::path& path, Mode mode) : path_(path), mode_(mode) {
  // SQLite would block on a FIFO and read a device; a folder gives "unable to open".
  if (const std::string is = not_a_regular_file(path); !is.empty() && is != "missing")
    throw StoreError(fmt::format("{} is {}, not a database file", path.string(), is));
  const int flags =
      mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(fmt::format("cannot open database {}: {}", path.string(), message));
  }
  sqlite3_busy_timeout(db_, 10000);
  if (mode == Mode::kReadWrite) {
    execute("PRAGMA journal_mode=WAL");
    execute("PRAGMA synchronous=NORMAL");
  }
  // A corrupted or foreign file fails here with a clear message rather than later.
  try {
    execute("SELECT count(*) FROM sqlite_master");
  } catch (const StoreError& error) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(
        fmt::format("{} is not a readable metaacl database: {}", path.string(), error.what()));
  }
}

Database::~Database() {
  if (db_ != nullptr && mode_ == Mode::kReadWrite) {
    // Fails harmlessly (SQLITE_BUSY) while another connection has the database open; the WAL is
    // then checkpointed by the last one to close.
    sqlite3_busy_timeout(db_, 0);
    sqlite3_exec(db_, "PRAGMA journal_mode=DELETE", nullptr, nullptr, nullptr);
  }
  sqlite3_close(db_);
}

bool write_ahead_log_missing(const std::filesystem::path& db) {
  // The file format's bytes 18 and 19 (write and read versions) are 2 in WAL mode.
  if (!not_a_regular_file(db).empty()) return false;  // opening it says what it is
  std::ifstream file(db, std::ios::binary);
  char header[20] = {};
  if (!file.read(header, sizeof(header))) return false;
  const bool wal_mode = header[18] == 2 && header[19] == 2;
  // A reader of such a file creates an empty log, which holds nothing either.
  const std::filesystem::path log = db.string() + "-wal";
  std::error_code error;
  return wal_mode && (!std::filesystem::exists(log) || std::filesystem::file_size(log, error) == 0);
}

void Database::execute(std::string_view sql) {
  char* error = nullptr;
  const std::string statement(sql);
  if (sqlite3_exec(db_, statement.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw StoreError(
        fmt::format("SQL error in '{}' on {}: {}", statement, path_.string(), message));
  }
}

}  // namespace metaacl::store
