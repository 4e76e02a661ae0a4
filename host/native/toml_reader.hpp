// toml_reader.hpp — reading a case file one table at a time. Every key is checked off as it is read, so that
// what is left over is an unknown key; every error names the file, the line and the dotted key, e.g.
//   cases/bp01.toml:14: 'grid[1].time_step_s' must be a number, found a string
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace scarp::native {

// Where the keys of one case file are, so that checks made after reading (a Courant number, a missing NetCDF
// variable) can still name the file, the line and the key.
class KeyIndex {
 public:
  explicit KeyIndex(std::string file = "") : file_(std::move(file)) {}
  const std::string& file() const { return file_; }
  void add(const std::string& key, int line) { line_[key] = line; }
  // "FILE:LINE: 'KEY'" (or "FILE: 'KEY'" for a key the file leaves at its default).
  std::string where(const std::string& key) const;
  // "FILE:LINE" of the key, or "FILE".
  std::string location(const std::string& key) const;

 private:
  std::string file_;
  std::map<std::string, int> line_;
};

// One table of the case file (a [table], an inline { } table or one [[array]] entry).
class TableReader {
 public:
  // prefix: the table's dotted name ("" for the top level, "output.frames", "grid[1]"); line: where it starts.
  TableReader(const toml::table& table, std::string prefix, KeyIndex& index, int line);

  // Each returns nothing when the key is absent and throws Error when it has the wrong type.
  std::optional<double> number(const std::string& key);  // a TOML integer or float
  std::optional<long> integer(const std::string& key);
  std::optional<std::string> text(const std::string& key);
  std::optional<bool> flag(const std::string& key);
  std::optional<std::vector<std::string>> texts(const std::string& key);  // an array of strings
  std::optional<toml::date_time> date_time(const std::string& key);      // a TOML date-time, or a date (00:00)
  std::optional<TableReader> table(const std::string& key);              // a [table] or an inline table
  std::vector<TableReader> tables(const std::string& key);               // an array of tables ([[key]])
  bool has(const std::string& key) const { return table_->contains(key); }

  // The same, throwing "missing key" when absent.
  double required_number(const std::string& key);
  std::string required_text(const std::string& key);

  // Throws on the first key of this table that no call above asked for, naming the keys it knows.
  void finish() const;
  // Throws Error("FILE:LINE: 'PREFIX.KEY' MESSAGE").
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  // The dotted name of a key of this table.
  std::string name(const std::string& key) const {
    return key.empty() ? prefix_ : prefix_.empty() ? key : prefix_ + "." + key;
  }
  const std::string& prefix() const { return prefix_; }
  int line() const { return line_; }
  const KeyIndex& index() const { return *index_; }

 private:
  const toml::node* lookup(const std::string& key);  // records the key as known (and its line when present)
  [[noreturn]] void wrong_type(const std::string& key, const toml::node& node, const char* expected) const;

  const toml::table* table_;
  std::string prefix_;
  KeyIndex* index_;
  int line_;
  std::vector<std::string> known_;  // keys asked for, in order
};

// Parses the file; a syntax error throws Error("FILE:LINE:COLUMN: bad TOML: ...").
toml::table parse_toml_file(const std::string& path);

}  // namespace scarp::native
