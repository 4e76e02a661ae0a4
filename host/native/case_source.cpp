// case_source.cpp — the [source] table of a case file: [[source.fault]] tables and a subfaults CSV file with the
// same columns (docs/case-file.md, [source]). A [[source.fault]] table and a CSV row are read by the same function,
// through the accessors of FaultFields.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include <fmt/format.h>

#include "case_file.hpp"
#include "../core/csv.hpp"

namespace scarp::native {

namespace {

// The values of one subfault by key: a TOML table or a CSV row. `fail` throws, naming the table or row and key.
struct FaultFields {
  std::function<std::optional<double>(const std::string&)> number;
  std::function<std::optional<std::string>(const std::string&)> text;
  std::function<void(const std::string& key, const std::string& message)> fail;
  std::string where;  // "case.toml:12: source.fault[1]" or "faults.csv:7"
};

double required(FaultFields& f, const std::string& key) {
  const auto v = f.number(key);
  if (!v) f.fail(key, "is missing");
  return *v;
}

FaultReference reference_of(FaultFields& f) {
  const auto r = f.text("reference");
  if (!r) f.fail("reference", "is missing: give \"centroid\", \"top-center\" or \"bottom-center\"");
  if (*r == "centroid") return FaultReference::centroid;
  if (*r == "top-center") return FaultReference::top_center;
  if (*r == "bottom-center") return FaultReference::bottom_center;
  f.fail("reference", fmt::format("must be \"centroid\", \"top-center\" or \"bottom-center\", found \"{}\"", *r));
  return FaultReference::centroid;
}

Subfault read_subfault(FaultFields& f, bool& in_degrees) {
  Subfault s;
  s.where = f.where;
  s.strike_deg = required(f, "strike_deg");
  s.dip_deg = required(f, "dip_deg");
  s.rake_deg = required(f, "rake_deg");
  s.slip_m = required(f, "slip_m");
  s.length_m = required(f, "length_km") * 1e3;
  s.width_m = required(f, "width_km") * 1e3;
  s.depth_m = required(f, "depth_km") * 1e3;
  s.reference = reference_of(f);
  const auto lon = f.number("longitude_deg"), lat = f.number("latitude_deg");
  const auto x = f.number("x_m"), y = f.number("y_m");
  if ((lon || lat) && (x || y)) f.fail("x_m", "and 'longitude_deg' are both given: give one position");
  in_degrees = lon || lat;
  if (in_degrees) {
    s.x = required(f, "longitude_deg");
    s.y = required(f, "latitude_deg");
  } else {
    if (!x) f.fail("x_m", "is missing: give longitude_deg, latitude_deg (geographic grids) or x_m, y_m (Cartesian)");
    s.x = *x;
    s.y = required(f, "y_m");
  }
  s.rupture_time_s = f.number("rupture_time_s").value_or(0.0);
  s.rise_time_s = f.number("rise_time_s").value_or(0.0);
  const std::string problem = subfault_problem(s);
  if (!problem.empty()) throw CaseError(f.where + ": " + problem);
  return s;
}

const char* const kFaultKeys[] = {"strike_deg",    "dip_deg",      "rake_deg",  "slip_m",       "length_km",
                                  "width_km",      "depth_km",     "reference", "longitude_deg", "latitude_deg",
                                  "x_m",           "y_m",          "rupture_time_s", "rise_time_s"};

// One [[source.fault]] table.
Subfault read_fault_table(TableReader& t, bool& in_degrees) {
  FaultFields f;
  f.where = t.index().location(t.prefix()) + ": " + t.prefix();
  f.number = [&](const std::string& key) { return t.number(key); };
  f.text = [&](const std::string& key) { return t.text(key); };
  f.fail = [&](const std::string& key, const std::string& message) { t.fail(key, message); };
  Subfault s = read_subfault(f, in_degrees);
  t.finish();
  return s;
}

// The rows of a subfaults CSV file: a header of column names (the keys of [[source.fault]]), then one row per
// subfault; blank lines and lines starting with '#' are skipped.
void read_subfaults_csv(const std::string& path, const std::string& key_where, Case& c) {
  std::ifstream in(path);
  if (!in) throw CaseError(fmt::format("{} {}: cannot open the file", key_where, path));
  std::string line;
  std::vector<std::string> header;
  for (int number = 1; std::getline(in, line); ++number) {
    if (csv_line_skipped(line)) continue;
    const std::vector<std::string> cells = split_csv(line);
    const std::string where = fmt::format("{}:{}", path, number);
    if (header.empty()) {
      header = cells;
      for (const auto& name : header)
        if (std::find(std::begin(kFaultKeys), std::end(kFaultKeys), name) == std::end(kFaultKeys))
          throw CaseError(fmt::format("{}: unknown column '{}' (the columns are those of [[source.fault]]: {})", where,
                                      name, fmt::join(kFaultKeys, ", ")));
      continue;
    }
    if (cells.size() != header.size())
      throw CaseError(fmt::format("{}: {} values for {} columns", where, cells.size(), header.size()));
    auto cell = [&](const std::string& key) -> std::optional<std::string> {
      for (size_t k = 0; k < header.size(); ++k)
        if (header[k] == key && !cells[k].empty()) return cells[k];
      return std::nullopt;
    };
    FaultFields f;
    f.where = where;
    f.fail = [&](const std::string& key, const std::string& message) {
      const bool column = std::find(header.begin(), header.end(), key) != header.end();
      throw CaseError(fmt::format("{}: '{}' {}{}", where, key, message, column ? "" : " (no such column)"));
    };
    f.text = cell;
    f.number = [&](const std::string& key) -> std::optional<double> {
      const auto text = cell(key);
      if (!text) return std::nullopt;
      const std::optional<double> v = csv_number(*text);
      if (!v) f.fail(key, fmt::format("= \"{}\" is not a number", *text));
      return v;
    };
    bool in_degrees = false;
    c.faults.push_back(read_subfault(f, in_degrees));
    c.fault_in_degrees.push_back(in_degrees);
  }
  if (header.empty()) throw CaseError(fmt::format("{} {}: the file has no header row", key_where, path));
}

}  // namespace

void read_source(TableReader& top, Case& c) {
  auto source = top.table("source");
  if (!source) return;
  SourceOptions& o = c.source;
  o.poisson_ratio = source->number("poisson_ratio").value_or(o.poisson_ratio);
  if (!(o.poisson_ratio > 0 && o.poisson_ratio < 0.5))
    source->fail("poisson_ratio", fmt::format("must be in (0, 0.5), found {}", o.poisson_ratio));
  o.horizontal_displacement = source->flag("horizontal_displacement").value_or(false);
  o.kajiura_filter = source->flag("kajiura_filter").value_or(false);
  for (TableReader& t : source->tables("fault")) {
    bool in_degrees = false;
    c.faults.push_back(read_fault_table(t, in_degrees));
    c.fault_in_degrees.push_back(in_degrees);
  }
  if (const auto file = source->text("subfaults_file")) {
    c.subfaults_file = resolve(c.dir, *file);
    read_subfaults_csv(c.subfaults_file, c.where(source->name("subfaults_file")), c);
  }
  if (c.faults.empty())
    source->fail("fault", "is missing: give [[source.fault]] tables or a 'subfaults_file' (a [source] needs faults)");
  source->finish();
}

}  // namespace scarp::native
