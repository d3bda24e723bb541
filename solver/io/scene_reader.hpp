// SPDX-License-Identifier: MIT
// Validating reader over a TOML table: every access states the type and allowed range, every
// error names the key path, the value and the range, and finish() refuses keys nobody read.
#pragma once
#include <limits>
#include <optional>
#include <set>
#include <string_view>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/types.hpp"

namespace bpm {

/// Allowed interval of a number; open ends exclude the bound.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  const char* unit = "";

  static Range positive(const char* unit) { return {0.0, std::numeric_limits<double>::infinity(), true, false, unit}; }
  static Range non_negative(const char* unit) { return {0.0, std::numeric_limits<double>::infinity(), false, false, unit}; }
  static Range closed(double lo, double hi, const char* unit) { return {lo, hi, false, false, unit}; }
  static Range any(const char* unit) { return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), false, false, unit}; }
  bool contains(double v) const;
  std::string describe() const;
  /// "a number " + describe(), or "a finite number [unit]" when unbounded.
  std::string wanted() const;
};

/// The validator's table of keys, as its accessors state them while they read scenes: for each
/// key, its table ("walls[]" for every [[walls]] entry), type, allowed values with their unit, and
/// whether it is required or what it defaults to, under the choice (`type = "disc"`) it was read
/// for. `bpm schema` prints it over a set of scenes; docs/scenes.md holds that print
/// (tests/python/test_docs.py).
class KeySchema {
 public:
  /// A table's choice among named alternatives: a string key with a list of allowed values.
  struct Choice {
    std::string key, value;
  };
  struct Use {
    Choice when;       ///< the table's choice made before the key was read (empty key: none)
    std::string need;  ///< "required", "optional" (read only where given) or the default
  };
  struct Key {
    std::string table, key, type;
    std::vector<std::string> allowed;  ///< as the refusal states it, each context's once
    std::vector<Use> uses;
  };
  /// One accessor call; `fallback` null for a required key, `probed` for one read only where given.
  void note(std::string_view table_path, const std::string& key, const char* type, const std::string& allowed,
            const std::string* fallback, bool probed, const Choice& when);
  /// A choice key of a table and its allowed values.
  void note_choice(std::string_view table_path, const std::string& key, const std::vector<std::string>& values);
  const std::vector<Key>& keys() const { return keys_; }
  /// A Markdown table of every key, a row each, grouped by table in the order first read.
  std::string markdown() const;

 private:
  std::vector<Key> keys_;
  std::vector<std::pair<std::string, std::vector<std::string>>> choices_;  ///< "table.key" -> its values
};

/// The optional accessors take `shown`, the default as docs/scenes.md states it, where the fallback
/// is worked out from other keys ("run.seed") or is a marker for "not given".
class SceneTable {
 public:
  SceneTable(const toml::table* table, std::string path, KeySchema* schema = nullptr)
      : t_(table), path_(std::move(path)), schema_(schema) {}

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;

  double number(const std::string& key, const Range& r);                 // required
  double number(const std::string& key, const Range& r, double fallback, const char* shown = nullptr);  // optional
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi);
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi, std::int64_t fallback, const char* shown = nullptr);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::vector<std::string>& allowed);  // required, one of allowed (empty: any)
  std::string string(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback);
  Vec3 vec3(const std::string& key, const char* unit);
  Vec3 vec3(const std::string& key, const char* unit, const Vec3& fallback, const char* shown = nullptr);
  std::vector<double> numbers(const std::string& key, const Range& r);  // optional list, empty if absent
  std::vector<std::string> strings(const std::string& key);  // optional list, empty if absent
  /// Optional list of distinct entries, each one of `allowed`; `fallback` when absent (`shown` in the docs).
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& allowed,
                                   const std::vector<std::string>& fallback, const std::string& shown);
  std::vector<std::int64_t> integers(const std::string& key, std::int64_t lo, std::int64_t hi);

  /// Sub-table; required or optional (nullopt when absent).
  SceneTable table(const std::string& key);
  std::optional<SceneTable> optional_table(const std::string& key);
  /// Array of tables ([[key]]), empty when absent.
  std::vector<SceneTable> tables(const std::string& key);

  /// Refuses the table unless it holds `key`: "KEY is missing: " + why. (Not a probe: a key read after
  /// it is required.)
  void require(const std::string& key, const std::string& why) const;

  /// Throws if the table holds a key that no accessor asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// Refusal of a value of the wrong type: its text, its type and `want`, what the key takes.
  [[noreturn]] void wrong_type(const std::string& key, const toml::node& n, const std::string& want) const;

 private:
  const toml::node* get(const std::string& key);
  // the accessors' reading and checking, without a note to the schema
  double number_value(const std::string& key, const Range& r);
  std::int64_t integer_value(const std::string& key, std::int64_t lo, std::int64_t hi);
  std::string string_value(const std::string& key, const std::vector<std::string>& allowed);
  std::vector<std::string> strings_value(const std::string& key, const std::string& want);  // empty if absent
  Vec3 vec3_value(const std::string& key, const char* unit);
  SceneTable table_value(const std::string& key);
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  void note(const std::string& key, const char* type, const std::string& allowed, const std::string* fallback) const {
    if (schema_) schema_->note(path_, key, type, allowed, fallback, probed_.count(key) > 0, choice_);
  }
  const toml::table* t_;
  std::string path_;
  std::set<std::string> read_;
  KeySchema* schema_;
  mutable std::set<std::string> probed_;  ///< keys asked for by has(): for the schema
  KeySchema::Choice choice_;              ///< the last string read with a list of allowed values: for the schema
};

/// A non-zero vector at `key` (or `fallback` when absent), normalised.
Vec3 direction(SceneTable& t, const std::string& key, const Vec3& fallback, const char* shown = nullptr);
/// A required non-zero vector at `key`, normalised.
Vec3 direction(SceneTable& t, const std::string& key);
/// A wall, group or receiver name names HDF5 objects of the output (/history/walls/NAME, /groups
/// attributes, /receivers/NAME): one or more letters, digits, _ and -.
void check_name(SceneTable& t, const char* key, const std::string& name);

/// Text of a TOML node for messages, escaped and shortened (core/text.hpp).
std::string node_text(const toml::node& n);
/// "a string", "an integer", "an array of 2", ...: what a node is, for messages.
std::string type_name(const toml::node& n);

}  // namespace bpm
