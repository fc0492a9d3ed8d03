#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "placement_opt/score.h"

struct sqlite3;

namespace placement_opt {

// Every evaluation of an optimisation, in SQLite (WAL journal, schema version
// in the `meta` table, one row per evaluation keyed by a hash of the
// objective's configuration and the state). Each result is committed as soon
// as it arrives, so a run killed at any moment (kill -9) loses nothing that
// finished, and a run started again on the same file finds it.
class EvaluationStore {
 public:
  static constexpr int kSchemaVersion = 1;

  struct Row {
    std::string key;    // hash of configuration and state
    std::string state;  // PlacementState::key()
    Score score;
    long long sequence = 0;  // order of arrival
  };

  // Opens or creates the file. `config_json` describes the objective; a file
  // made for another configuration is refused (std::runtime_error naming it),
  // as is a file of another schema version or one that is not a store.
  EvaluationStore(const std::string& path, const std::string& config_json);
  ~EvaluationStore();
  EvaluationStore(const EvaluationStore&) = delete;
  EvaluationStore& operator=(const EvaluationStore&) = delete;

  // The key of a state under this store's configuration.
  std::string keyFor(const std::string& state_key) const;
  bool find(const std::string& state_key, Score& score) const;
  // Thread-safe; commits before returning.
  void put(const std::string& state_key, const Score& score);
  std::vector<Row> all() const;
  std::size_t size() const;
  const std::string& configHash() const { return config_hash_; }

  // 64-bit FNV-1a of text, as 16 hex digits.
  static std::string hash(const std::string& text);

 private:
  void exec(const std::string& sql) const;
  std::string path_;
  std::string config_hash_;
  sqlite3* db_ = nullptr;
  mutable std::mutex mutex_;
  std::map<std::string, Score> cache_;  // state key -> score
  long long sequence_ = 0;
};

}  // namespace placement_opt
