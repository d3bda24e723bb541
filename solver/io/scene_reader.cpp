// SPDX-License-Identifier: MIT
#include "io/scene_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/text.hpp"

namespace bpm {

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

bool SceneTable::has(const std::string& key) const { return t_ && t_->contains(key); }

const toml::node* SceneTable::get(const std::string& key) {
  read_.insert(key);
  return t_ ? t_->get(key) : nullptr;
}

double SceneTable::number(const std::string& key, const Range& r) {
  const toml::node* n = get(key);
  if (!n) fail(key, "is missing: " + r.wanted() + " is required");
  std::optional<double> v = n->is_integer() ? std::optional<double>(static_cast<double>(*n->value<std::int64_t>()))
                                            : n->value<double>();
  if (!v || n->is_boolean()) wrong_type(key, *n, r.wanted());
  if (!r.contains(*v)) fail(key, "= " + node_text(*n) + " is out of range: allowed " + r.describe());
  return *v;
}

double SceneTable::number(const std::string& key, const Range& r, double fallback) {
  return has(key) ? number(key, r) : (read_.insert(key), fallback);
}

std::int64_t SceneTable::integer(const std::string& key, std::int64_t lo, std::int64_t hi) {
  const toml::node* n = get(key);
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!n) fail(key, "is missing: an integer in " + range + " is required");
  if (!n->is_integer()) wrong_type(key, *n, "an integer in " + range);
  const std::int64_t v = *n->value<std::int64_t>();
  if (v < lo || v > hi) fail(key, "= " + node_text(*n) + " is out of range: allowed " + range);
  return v;
}

std::int64_t SceneTable::integer(const std::string& key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) {
  return has(key) ? integer(key, lo, hi) : (read_.insert(key), fallback);
}

bool SceneTable::boolean(const std::string& key, bool fallback) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  if (!n->is_boolean()) wrong_type(key, *n, "true or false");
  return *n->value<bool>();
}

std::string SceneTable::string(const std::string& key, const std::vector<std::string>& allowed) {
  const toml::node* n = get(key);
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + quote(a);
  const std::string want = allowed.empty() ? "a string" : "one of " + list;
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
  return has(key) ? string(key, allowed) : (read_.insert(key), fallback);
}

Vec3 SceneTable::vec3(const std::string& key, const char* unit) {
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

Vec3 SceneTable::vec3(const std::string& key, const char* unit, const Vec3& fallback) {
  return has(key) ? vec3(key, unit) : (read_.insert(key), fallback);
}

std::vector<double> SceneTable::numbers(const std::string& key, const Range& r) {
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
  const toml::node* n = get(key);
  std::vector<std::string> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) wrong_type(key, *n, "an array of strings");
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::node& e = *a->get(k);
    if (!e.is_string()) wrong_type(key + "[" + std::to_string(k) + "]", e, "a string");
    out.push_back(*e.value<std::string>());
  }
  return out;
}

std::vector<std::int64_t> SceneTable::integers(const std::string& key, std::int64_t lo, std::int64_t hi) {
  const toml::node* n = get(key);
  std::vector<std::int64_t> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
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

SceneTable SceneTable::table(const std::string& key) {
  const toml::node* n = get(key);
  if (!n) fail(key, "is missing: a table is required");
  if (!n->is_table()) wrong_type(key, *n, "a table");
  return SceneTable(n->as_table(), key_path(key));
}

std::optional<SceneTable> SceneTable::optional_table(const std::string& key) {
  if (!has(key)) {
    read_.insert(key);
    return std::nullopt;
  }
  return table(key);
}

std::vector<SceneTable> SceneTable::tables(const std::string& key) {
  const toml::node* n = get(key);
  std::vector<SceneTable> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) wrong_type(key, *n, "an array of tables ([[" + key + "]])");
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::table* t = a->get(k)->as_table();
    if (!t) wrong_type(key + "[" + std::to_string(k) + "]", *a->get(k), "a table");
    out.emplace_back(t, key_path(key) + "[" + std::to_string(k) + "]");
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

Vec3 direction(SceneTable& t, const std::string& key, const Vec3& fallback) {
  const Vec3 v = t.vec3(key, "-", fallback);
  if (v.norm() == 0.0) t.fail(key, "= [0, 0, 0] is not allowed: a direction must be non-zero");
  return v.normalized();
}

void check_name(SceneTable& t, const char* key, const std::string& name) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!ok) t.fail(key, "= " + quote(name) + " is not allowed: a name is one or more letters, digits, _ and - (it names HDF5 objects)");
}

}  // namespace bpm
