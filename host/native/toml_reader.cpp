// toml_reader.cpp — checked reading of case-file tables.
#include "toml_reader.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "../core/input_checks.hpp"

namespace scarp::native {

namespace {

const char* type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

// The line of a node in its file; 0 for a node that was not read from a file (a case's overrides, read_case).
int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// "FILE:LINE", or "FILE" for line 0.
std::string at_line(const std::string& file, int line) { return line > 0 ? fmt::format("{}:{}", file, line) : file; }

}  // namespace

std::string KeyIndex::location(const std::string& key) const {
  auto it = line_.find(key);
  return it == line_.end() ? file_ : at_line(file_, it->second);
}

std::string KeyIndex::where(const std::string& key) const { return location(key) + ": '" + key + "'"; }

TableReader::TableReader(const toml::table& table, std::string prefix, KeyIndex& index, int line)
    : table_(&table), prefix_(std::move(prefix)), index_(&index), line_(line) {}

const toml::node* TableReader::lookup(const std::string& key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.push_back(key);
  const toml::node* n = table_->get(key);
  if (n) index_->add(name(key), line_of(*n));
  return n;
}

void TableReader::fail(const std::string& key, const std::string& message) const {
  throw Error(index_->where(name(key)) + " " + message);
}

void TableReader::wrong_type(const std::string& key, const toml::node& node, const char* expected) const {
  fail(key, fmt::format("must be {}, found {}", expected, type_name(node.type())));
}

std::optional<double> TableReader::number(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (auto* i = n->as_integer()) return static_cast<double>(i->get());
  if (auto* f = n->as_floating_point()) {
    if (!std::isfinite(f->get())) fail(key, fmt::format("must be a finite number, found {}", f->get()));
    return f->get();
  }
  wrong_type(key, *n, "a number");
}

std::optional<long> TableReader::integer(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (auto* i = n->as_integer()) return static_cast<long>(i->get());
  wrong_type(key, *n, "an integer");
}

std::optional<std::string> TableReader::text(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (auto* s = n->as_string()) return s->get();
  wrong_type(key, *n, "a string");
}

std::optional<bool> TableReader::flag(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (auto* b = n->as_boolean()) return b->get();
  wrong_type(key, *n, "true or false");
}

std::optional<std::vector<std::string>> TableReader::texts(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  const toml::array* a = n->as_array();
  if (!a) wrong_type(key, *n, "an array of strings");
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    if (!e.as_string()) fail(key, fmt::format("must be an array of strings, found {} in it", type_name(e.type())));
    out.push_back(e.as_string()->get());
  }
  return out;
}

std::optional<toml::date_time> TableReader::date_time(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (auto* d = n->as_date_time()) return d->get();
  if (auto* d = n->as_date()) return toml::date_time{d->get(), toml::time{0, 0, 0, 0}};
  wrong_type(key, *n, "a TOML date-time (e.g. 2011-03-11T05:46:24Z)");
}

std::optional<TableReader> TableReader::table(const std::string& key) {
  const toml::node* n = lookup(key);
  if (!n) return std::nullopt;
  if (auto* t = n->as_table()) return TableReader(*t, name(key), *index_, line_of(*n));
  wrong_type(key, *n, "a table");
}

std::vector<TableReader> TableReader::tables(const std::string& key) {
  const toml::node* n = lookup(key);
  std::vector<TableReader> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) wrong_type(key, *n, fmt::format("an array of tables ([[{}]])", key).c_str());
  int k = 0;
  for (const toml::node& e : *a) {
    ++k;
    const std::string entry = fmt::format("{}[{}]", name(key), k);
    index_->add(entry, line_of(e));
    out.emplace_back(*e.as_table(), entry, *index_, line_of(e));
  }
  return out;
}

double TableReader::required_number(const std::string& key) {
  auto v = number(key);
  if (!v) fail(key, "is missing (a number is required here)");
  return *v;
}

std::string TableReader::required_text(const std::string& key) {
  auto v = text(key);
  if (!v) fail(key, "is missing (a string is required here)");
  return *v;
}

void TableReader::finish() const {
  for (auto&& [k, node] : *table_) {
    const std::string key(k.str());
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string list;
    for (const auto& known : known_) list += (list.empty() ? "" : ", ") + known;
    const std::string where = at_line(index_->file(), line_of(node));
    const std::string table = prefix_.empty() ? "the top level" : "[" + prefix_ + "]";
    throw Error(fmt::format("{}: unknown key '{}' (the keys of {} are: {})", where, name(key), table, list));
  }
}

toml::table parse_toml_file(const std::string& path) {
  if (!input_file_exists(path)) throw Error(path + ": cannot find the case file");
  std::ifstream probe(path);
  if (!probe) throw Error(path + ": cannot read the case file");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}:{}: bad TOML: {}", path, e.source().begin.line, e.source().begin.column,
                            e.description()));
  }
}

}  // namespace scarp::native
