#include "placement_opt/evaluation_store.h"

#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace placement_opt {

namespace {
// SQLite has no NaN: NULL stands for "not measured" (infinities it keeps).
void bindNumber(sqlite3_stmt* st, int i, double v) {
  if (std::isnan(v)) {
    sqlite3_bind_null(st, i);
  } else {
    sqlite3_bind_double(st, i, v);
  }
}

double columnNumber(sqlite3_stmt* st, int i) {
  return sqlite3_column_type(st, i) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(st, i);
}

std::string columnText(sqlite3_stmt* st, int i) {
  const unsigned char* t = sqlite3_column_text(st, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}

std::string joinNumbers(const std::vector<double>& v) {
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < v.size(); ++i) out << (i ? " " : "") << v[i];
  return out.str();
}

std::vector<double> splitNumbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  double x;
  while (in >> x) out.push_back(x);
  return out;
}

struct Statement {
  sqlite3_stmt* st = nullptr;
  Statement(sqlite3* db, const char* sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) != SQLITE_OK) {
      throw std::runtime_error(path + ": SQLite: " + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(st); }
};
}  // namespace

std::string EvaluationStore::hash(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

EvaluationStore::EvaluationStore(const std::string& path, const std::string& config_json)
    : path_(path), config_hash_(hash(config_json)) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error(path + ": cannot open the evaluation store: " + why);
  }
  sqlite3_busy_timeout(db_, 5000);
  try {
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
    exec("CREATE TABLE IF NOT EXISTS evaluations (key TEXT PRIMARY KEY, state TEXT NOT NULL, value REAL, "
         "ci95 REAL, rpe_trans REAL, rpe_rot_deg REAL, ate_rmse REAL, wall_s REAL, repeats INTEGER, ok INTEGER, "
         "reason TEXT, per_seed TEXT, sequence INTEGER)");
    // A new file gets our version and configuration; an old one must have them.
    std::map<std::string, std::string> meta;
    {
      Statement st(db_, "SELECT key, value FROM meta", path_);
      while (sqlite3_step(st.st) == SQLITE_ROW) meta[columnText(st.st, 0)] = columnText(st.st, 1);
    }
    if (meta.empty()) {
      Statement st(db_, "INSERT INTO meta (key, value) VALUES (?, ?), (?, ?), (?, ?)", path_);
      const std::string version = std::to_string(kSchemaVersion);
      sqlite3_bind_text(st.st, 1, "schema_version", -1, SQLITE_STATIC);
      sqlite3_bind_text(st.st, 2, version.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st.st, 3, "config_hash", -1, SQLITE_STATIC);
      sqlite3_bind_text(st.st, 4, config_hash_.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st.st, 5, "config", -1, SQLITE_STATIC);
      sqlite3_bind_text(st.st, 6, config_json.c_str(), -1, SQLITE_TRANSIENT);
      if (sqlite3_step(st.st) != SQLITE_DONE) throw std::runtime_error(path_ + ": SQLite: " + sqlite3_errmsg(db_));
    } else {
      if (meta["schema_version"] != std::to_string(kSchemaVersion)) {
        throw std::runtime_error(path_ + ": evaluation store of schema version '" + meta["schema_version"] +
                                 "', this program reads version " + std::to_string(kSchemaVersion));
      }
      if (meta["config_hash"] != config_hash_) {
        throw std::runtime_error(path_ + ": this store belongs to another objective configuration (hash " +
                                 meta["config_hash"] + ", now " + config_hash_ + "): use another --out");
      }
    }
    Statement st(db_,
                 "SELECT state, value, ci95, rpe_trans, rpe_rot_deg, ate_rmse, wall_s, repeats, ok, reason, "
                 "per_seed, sequence FROM evaluations",
                 path_);
    while (sqlite3_step(st.st) == SQLITE_ROW) {
      Score s;
      s.value = columnNumber(st.st, 1);
      s.ci95 = columnNumber(st.st, 2);
      s.rpe_trans = columnNumber(st.st, 3);
      s.rpe_rot_deg = columnNumber(st.st, 4);
      s.ate_rmse = columnNumber(st.st, 5);
      s.wall_s = columnNumber(st.st, 6);
      s.repeats = sqlite3_column_int(st.st, 7);
      s.ok = sqlite3_column_int(st.st, 8) != 0;
      s.reason = columnText(st.st, 9);
      s.per_seed = splitNumbers(columnText(st.st, 10));
      cache_[columnText(st.st, 0)] = s;
      sequence_ = std::max<long long>(sequence_, sqlite3_column_int64(st.st, 11));
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

EvaluationStore::~EvaluationStore() { sqlite3_close(db_); }

void EvaluationStore::exec(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string why = error ? error : "unknown error";
    sqlite3_free(error);
    throw std::runtime_error(path_ + ": not a usable evaluation store: " + why);
  }
}

std::string EvaluationStore::keyFor(const std::string& state_key) const { return hash(config_hash_ + "|" + state_key); }

bool EvaluationStore::find(const std::string& state_key, Score& score) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = cache_.find(state_key);
  if (it == cache_.end()) return false;
  score = it->second;
  return true;
}

void EvaluationStore::put(const std::string& state_key, const Score& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  Statement st(db_,
               "INSERT OR REPLACE INTO evaluations (key, state, value, ci95, rpe_trans, rpe_rot_deg, ate_rmse, "
               "wall_s, repeats, ok, reason, per_seed, sequence) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
               path_);
  const std::string key = keyFor(state_key), per_seed = joinNumbers(s.per_seed);
  sqlite3_bind_text(st.st, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.st, 2, state_key.c_str(), -1, SQLITE_TRANSIENT);
  bindNumber(st.st, 3, s.value);
  bindNumber(st.st, 4, s.ci95);
  bindNumber(st.st, 5, s.rpe_trans);
  bindNumber(st.st, 6, s.rpe_rot_deg);
  bindNumber(st.st, 7, s.ate_rmse);
  bindNumber(st.st, 8, s.wall_s);
  sqlite3_bind_int(st.st, 9, s.repeats);
  sqlite3_bind_int(st.st, 10, s.ok ? 1 : 0);
  sqlite3_bind_text(st.st, 11, s.reason.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.st, 12, per_seed.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(st.st, 13, ++sequence_);
  if (sqlite3_step(st.st) != SQLITE_DONE) throw std::runtime_error(path_ + ": SQLite: " + sqlite3_errmsg(db_));
  cache_[state_key] = s;
}

std::vector<EvaluationStore::Row> EvaluationStore::all() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Row> out;
  Statement st(db_, "SELECT key, state, sequence FROM evaluations ORDER BY sequence", path_);
  while (sqlite3_step(st.st) == SQLITE_ROW) {
    Row r;
    r.key = columnText(st.st, 0);
    r.state = columnText(st.st, 1);
    r.sequence = sqlite3_column_int64(st.st, 2);
    r.score = cache_.at(r.state);
    out.push_back(r);
  }
  return out;
}

std::size_t EvaluationStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cache_.size();
}

}  // namespace placement_opt
