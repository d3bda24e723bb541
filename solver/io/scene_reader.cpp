// SPDX-License-Identifier: MIT
#include "io/scene_reader.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "core/text.hpp"

namespace bpm {

namespace {
/// "walls[3].slow" -> "walls[].slow": one row for every entry of an array of tables.
std::string table_pattern(std::string_view path) {
  std::string table;
  for (std::size_t i = 0; i < path.size(); ++i) {
    table += path[i];
    if (path[i] == '[')
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
  }
  return table;
}

template <class T, class Eq>
void add_once(std::vector<T>& list, const T& item, Eq eq) {
  if (std::none_of(list.begin(), list.end(), [&](const T& e) { return eq(e, item); })) list.push_back(item);
}
}  // namespace

void KeySchema::note(std::string_view table_path, const std::string& key, const char* type, const std::string& allowed,
                     const std::string* fallback, bool probed, const Choice& when) {
  const std::string table = table_pattern(table_path);
  auto k = std::find_if(keys_.begin(), keys_.end(), [&](const Key& e) { return e.table == table && e.key == key; });
  if (k == keys_.end()) k = keys_.insert(keys_.end(), Key{table, key, type, {}, {}});
  else if (k->type.find(type) == std::string::npos) k->type += std::string(" or ") + type;
  if (!allowed.empty()) add_once(k->allowed, allowed, std::equal_to<>());
  const Choice ctx = when.key == key ? Choice{} : when;
  const Use use{ctx, fallback ? *fallback : probed ? "optional" : "required"};
  add_once(k->uses, use, [](const Use& a, const Use& b) { return a.need == b.need && a.when.key == b.when.key && a.when.value == b.when.value; });
}

void KeySchema::note_choice(std::string_view table_path, const std::string& key, const std::vector<std::string>& values) {
  const std::string name = table_pattern(table_path) + "." + key;
  if (std::none_of(choices_.begin(), choices_.end(), [&](const auto& c) { return c.first == name; })) choices_.emplace_back(name, values);
}

std::string KeySchema::markdown() const {
  auto cell = [](std::string text) {  // a table cell: | escaped
    for (std::size_t i = 0; (i = text.find('|', i)) != std::string::npos; i += 2) text.replace(i, 1, "\\|");
    return text;
  };
  std::vector<std::string> tables;
  for (const Key& k : keys_)
    if (std::find(tables.begin(), tables.end(), k.table) == tables.end()) tables.push_back(k.table);
  std::string out = "| table | key | type | required or default | allowed |\n|---|---|---|---|---|\n";
  for (const std::string& t : tables) {
    bool first = true;
    for (const Key& k : keys_) {
      if (k.table != t) continue;
      // Each distinct need, with the choices it was read under; none named where it was read under no
      // choice, or under every value of its choice.
      std::vector<std::string> needs;
      for (const Use& u : k.uses) add_once(needs, u.need, std::equal_to<>());
      std::string need;
      for (const std::string& n : needs) {
        std::vector<Choice> when;
        bool always = false;
        for (const Use& u : k.uses)
          if (u.need == n) {
            if (u.when.key.empty()) always = true;
            else add_once(when, u.when, [](const Choice& a, const Choice& b) { return a.key == b.key && a.value == b.value; });
          }
        std::string values;
        if (!always && !when.empty()) {
          const auto c = std::find_if(choices_.begin(), choices_.end(), [&](const auto& e) { return e.first == t + "." + when[0].key; });
          const bool every = c != choices_.end() && c->second.size() == when.size();
          if (!every) {
            for (const Choice& w : when) values += (values.empty() ? "" : ", ") + quote(w.value);
            values = " (" + when[0].key + " " + values + ")";
          }
        }
        need += (need.empty() ? "" : "; ") + n + values;
      }
      std::string allowed;
      for (const auto& a : k.allowed) allowed += (allowed.empty() ? "" : "; or ") + a;
      out += "| " + (first ? "`" + (t.empty() ? std::string("(top)") : t) + "`" : std::string()) + " | `" + k.key + "` | " +
             k.type + " | " + cell(need) + " | " + cell(allowed) + " |\n";
      first = false;
    }
  }
  return out;
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  std::string s;
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) s = std::string(lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]");
  else if (has_lo) s = std::string(lo_open ? "> " : ">= ") + number_text(lo);
  else if (has_hi) s = std::string(hi_open ? "< " : "<= ") + number_text(hi);
  else s = "any finite number";
  if (*unit) s += std::string(" [") + unit + "]";
  return s;
}

std::string Range::wanted() const {
  return std::isfinite(lo) || std::isfinite(hi) ? "a number " + describe() : "a finite number" + (*unit ? std::string(" [") + unit + "]" : "");
}

std::string node_text(const toml::node& n) {
  if (n.is_string()) return quote(*n.value<std::string>());
  if (n.is_table()) return "a table";
  std::ostringstream s;
  if (n.is_floating_point()) return number_text(*n.value<double>());
  if (n.is_array()) s << toml::toml_formatter(*n.as_array(), toml::format_flags::none);
  else n.visit([&](auto&& v) { s << v; });
  return printable(s.str());
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array of " + std::to_string(n.as_array()->size());
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

void SceneTable::wrong_type(const std::string& key, const toml::node& n, const std::string& want) const {
  fail(key, "= " + node_text(n) + " has the wrong type: " + type_name(n) + " where " + want + " is expected");
}

void SceneTable::fail(const std::string& key, const std::string& what) const {
  throw InputError("scene error: " + key_path(key) + " " + what);
}

void SceneTable::require(const std::string& key, const std::string& why) const {
  if (!(t_ && t_->contains(key))) fail(key, "is missing: " + why);
}

bool SceneTable::has(const std::string& key) const {
  probed_.insert(key);
  return t_ && t_->contains(key);
}

const toml::node* SceneTable::get(const std::string& key) {
  read_.insert(key);
  return t_ ? t_->get(key) : nullptr;
}

double SceneTable::number(const std::string& key, const Range& r) {
  note(key, "number", r.describe(), nullptr);
  return number_value(key, r);
}

double SceneTable::number_value(const std::string& key, const Range& r) {
  const toml::node* n = get(key);
  if (!n) fail(key, "is missing: " + r.wanted() + " is required");
  std::optional<double> v = n->is_integer() ? std::optional<double>(static_cast<double>(*n->value<std::int64_t>()))
                                            : n->value<double>();
  if (!v || n->is_boolean()) wrong_type(key, *n, r.wanted());
  if (!r.contains(*v)) fail(key, "= " + node_text(*n) + " is out of range: allowed " + r.describe());
  return *v;
}

double SceneTable::number(const std::string& key, const Range& r, double fallback, const char* shown) {
  const std::string text = shown ? shown : number_text(fallback);
  note(key, "number", r.describe(), &text);
  return has(key) ? number_value(key, r) : (read_.insert(key), fallback);
}

namespace {
std::string integer_range(std::int64_t lo, std::int64_t hi) {
  return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}
/// The same for the schema: ">= lo" when only the type bounds it above.
std::string integer_allowed(std::int64_t lo, std::int64_t hi) {
  return hi == INT64_MAX ? ">= " + std::to_string(lo) : integer_range(lo, hi);
}
}  // namespace

std::int64_t SceneTable::integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
  note(key, "integer", integer_allowed(lo, hi), nullptr);
  return integer_value(key, lo, hi);
}

std::int64_t SceneTable::integer_value(const std::string& key, std::int64_t lo, std::int64_t hi) {
  const toml::node* n = get(key);
  const std::string range = integer_range(lo, hi);
  if (!n) fail(key, "is missing: an integer in " + range + " is required");
  if (!n->is_integer()) wrong_type(key, *n, "an integer in " + range);
  const std::int64_t v = *n->value<std::int64_t>();
  if (v < lo || v > hi) fail(key, "= " + node_text(*n) + " is out of range: allowed " + range);
  return v;
}

std::int64_t SceneTable::integer(const std::string& key, std::int64_t lo, std::int64_t hi, std::int64_t fallback,
                                 const char* shown) {
  const std::string text = shown ? shown : std::to_string(fallback);
  note(key, "integer", integer_allowed(lo, hi), &text);
  return has(key) ? integer_value(key, lo, hi) : (read_.insert(key), fallback);
}

bool SceneTable::boolean(const std::string& key, bool fallback) {
  const std::string text = fallback ? "true" : "false";
  note(key, "boolean", "true or false", &text);
  const toml::node* n = get(key);
  if (!n) return fallback;
  if (!n->is_boolean()) wrong_type(key, *n, "true or false");
  return *n->value<bool>();
}

namespace {
std::string one_of(const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + quote(a);
  return allowed.empty() ? "a string" : "one of " + list;
}
}  // namespace

std::string SceneTable::string(const std::string& key, const std::vector<std::string>& allowed) {
  note(key, "string", one_of(allowed), nullptr);
  std::string v = string_value(key, allowed);
  if (!allowed.empty()) {  // the keys read after it belong to this alternative (for the schema)
    choice_ = {key, v};
    if (schema_) schema_->note_choice(path_, key, allowed);
  }
  return v;
}

std::string SceneTable::string_value(const std::string& key, const std::vector<std::string>& allowed) {
  const toml::node* n = get(key);
  const std::string want = one_of(allowed);
  if (!n) fail(key, "is missing: " + want + " is required");
  if (!n->is_string()) wrong_type(key, *n, want);
  const std::string v = *n->value<std::string>();
  if (!allowed.empty()) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == v;
    if (!ok) fail(key, "= " + quote(v) + " is not allowed: expected " + want);
  }
  return v;
}

std::string SceneTable::string(const std::string& key, const std::vector<std::string>& allowed,
                               const std::string& fallback) {
  const std::string text = quote(fallback);
  note(key, "string", one_of(allowed), &text);
  return has(key) ? string_value(key, allowed) : (read_.insert(key), fallback);
}

namespace {
std::string unit_text(const char* unit) { return *unit ? std::string(" [") + unit + "]" : std::string(); }
}  // namespace

Vec3 SceneTable::vec3(const std::string& key, const char* unit) {
  note(key, "vector", "three finite numbers" + unit_text(unit), nullptr);
  return vec3_value(key, unit);
}

Vec3 SceneTable::vec3_value(const std::string& key, const char* unit) {
  const toml::node* n = get(key);
  const std::string want = std::string("an array of three numbers [") + unit + "]";
  if (!n) fail(key, "is missing: " + want + " is required");
  const toml::array* a = n->as_array();
  if (!a) wrong_type(key, *n, want);
  if (a->size() != 3) fail(key, "= " + node_text(*n) + " has length " + std::to_string(a->size()) + ": expected " + want);
  Vec3 v;
  for (int c = 0; c < 3; ++c) {
    const toml::node& e = *a->get(c);
    const std::string at = key + "[" + std::to_string(c) + "]";
    std::optional<double> x = e.is_integer() ? std::optional<double>(static_cast<double>(*e.value<std::int64_t>()))
                                             : e.value<double>();
    if (!x || e.is_boolean()) wrong_type(at, e, std::string("a finite number [") + unit + "]");
    if (!std::isfinite(*x)) fail(at, "= " + node_text(e) + " is not a finite number");
    v[c] = *x;
  }
  return v;
}

Vec3 SceneTable::vec3(const std::string& key, const char* unit, const Vec3& fallback, const char* shown) {
  const std::string text = shown ? shown : "[" + number_text(fallback[0]) + ", " + number_text(fallback[1]) + ", " + number_text(fallback[2]) + "]";
  note(key, "vector", "three finite numbers" + unit_text(unit), &text);
  return has(key) ? vec3_value(key, unit) : (read_.insert(key), fallback);
}

namespace {
const std::string kEmptyList = "[]";
}  // namespace

std::vector<double> SceneTable::numbers(const std::string& key, const Range& r) {
  note(key, "array of numbers", "each " + r.describe(), &kEmptyList);
  const toml::node* n = get(key);
  std::vector<double> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) wrong_type(key, *n, "an array of numbers " + r.describe());
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    std::optional<double> x = e.is_integer() ? std::optional<double>(static_cast<double>(*e.value<std::int64_t>()))
                                             : e.value<double>();
    if (!x || e.is_boolean()) wrong_type(key + "[" + std::to_string(k) + "]", e, r.wanted());
    if (!r.contains(*x)) fail(key + "[" + std::to_string(k) + "]", "= " + node_text(e) + " is out of range: allowed " + r.describe());
    out.push_back(*x);
  }
  return out;
}

std::vector<std::string> SceneTable::strings(const std::string& key) {
  note(key, "array of strings", "", &kEmptyList);
  return strings_value(key, "an array of strings");
}

std::vector<std::string> SceneTable::strings_value(const std::string& key, const std::string& want) {
  const toml::node* n = get(key);
  std::vector<std::string> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) wrong_type(key, *n, want);
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    if (!e.is_string()) wrong_type(key + "[" + std::to_string(k) + "]", e, "a string");
    out.push_back(*e.value<std::string>());
  }
  return out;
}

std::vector<std::string> SceneTable::strings(const std::string& key, const std::vector<std::string>& allowed,
                                             const std::vector<std::string>& fallback, const std::string& shown) {
  const std::string want = "distinct, each " + one_of(allowed);
  note(key, "array of strings", want, &shown);
  if (!has(key)) return read_.insert(key), fallback;
  const std::vector<std::string> out = strings_value(key, "an array of strings, " + want);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::string at = key + "[" + std::to_string(k) + "]";
    if (std::find(allowed.begin(), allowed.end(), out[k]) == allowed.end())
      fail(at, "= " + quote(out[k]) + " is not allowed: expected " + one_of(allowed));
    if (std::find(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k), out[k]) != out.begin() + static_cast<std::ptrdiff_t>(k))
      fail(at, "= " + quote(out[k]) + " is given twice");
  }
  return out;
}

std::vector<std::int64_t> SceneTable::integers(const std::string& key, std::int64_t lo, std::int64_t hi) {
  const std::string range = integer_range(lo, hi);
  note(key, "array of integers", "each " + integer_allowed(lo, hi), &kEmptyList);
  const toml::node* n = get(key);
  std::vector<std::int64_t> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) wrong_type(key, *n, "an array of integers in " + range);
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    if (!e.is_integer()) wrong_type(key + "[" + std::to_string(k) + "]", e, "an integer in " + range);
    const std::int64_t v = *e.value<std::int64_t>();
    if (v < lo || v > hi) fail(key + "[" + std::to_string(k) + "]", "= " + node_text(e) + " is out of range: allowed " + range);
    out.push_back(v);
  }
  return out;
}

namespace {
const std::string kAbsent = "absent";
}  // namespace

SceneTable SceneTable::table(const std::string& key) {
  note(key, "table", "", nullptr);
  return table_value(key);
}

SceneTable SceneTable::table_value(const std::string& key) {
  const toml::node* n = get(key);
  if (!n) fail(key, "is missing: a table is required");
  if (!n->is_table()) wrong_type(key, *n, "a table");
  return SceneTable(n->as_table(), key_path(key), schema_);
}

std::optional<SceneTable> SceneTable::optional_table(const std::string& key) {
  note(key, "table", "", &kAbsent);
  if (!has(key)) {
    read_.insert(key);
    return std::nullopt;
  }
  return table_value(key);
}

std::vector<SceneTable> SceneTable::tables(const std::string& key) {
  note(key, "array of tables", "", &kAbsent);
  const toml::node* n = get(key);
  std::vector<SceneTable> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) wrong_type(key, *n, "an array of tables ([[" + key + "]])");
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::table* t = a->get(k)->as_table();
    if (!t) wrong_type(key + "[" + std::to_string(k) + "]", *a->get(k), "a table");
    out.emplace_back(t, key_path(key) + "[" + std::to_string(k) + "]", schema_);
  }
  return out;
}

void SceneTable::finish() const {
  if (!t_) return;
  for (const auto& [k, v] : *t_) {
    const std::string key(k.str());
    if (read_.count(key)) continue;
    std::string allowed;
    for (const auto& r : read_) allowed += (allowed.empty() ? "" : ", ") + r;
    fail(printable(key), "is not a known key (allowed here: " + (allowed.empty() ? std::string("none") : allowed) + ")");
  }
}

namespace {
/// The direction read at `key`, refused if zero, normalised.
Vec3 unit(SceneTable& t, const std::string& key, const Vec3& v) {
  if (v.norm() == 0.0) t.fail(key, "= [0, 0, 0] is not allowed: a direction must be non-zero");
  return v.normalized();
}
}  // namespace

Vec3 direction(SceneTable& t, const std::string& key, const Vec3& fallback, const char* shown) {
  return unit(t, key, t.vec3(key, "-", fallback, shown));
}

Vec3 direction(SceneTable& t, const std::string& key) { return unit(t, key, t.vec3(key, "-")); }

void check_name(SceneTable& t, const char* key, const std::string& name) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!ok) t.fail(key, "= " + quote(name) + " is not allowed: a name is one or more letters, digits, _ and - (it names HDF5 objects)");
}

}  // namespace bpm
