// case_file.cpp — reading and validating a `scarp run` case file (docs/case-file.md).
#include "case_file.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "../core/input_checks.hpp"

namespace scarp::native {

const std::array<const char*, 4> kBoundarySides = {"west", "east", "south", "north"};

namespace fs = std::filesystem;

std::string resolve(const std::string& dir, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || dir.empty()) return path;
  return (fs::path(dir) / path).lexically_normal().string();
}

namespace {
// `n` time steps of `dt` s, for the key `key` = `seconds`: checked (checked_step_count) before it becomes a long.
long steps_of(TableReader& t, const std::string& key, double seconds, double n, double dt) {
  try {
    return checked_step_count(n, fmt::format("= {} s in steps of {} s", seconds, dt));
  } catch (const Error& e) {
    t.fail(key, e.what());
  }
}

// A cadence table's every_steps / every_s, in steps of dt; `fallback` when neither is given.
long read_cadence(TableReader& t, double dt, long fallback) {
  const auto steps = t.integer("every_steps");
  const auto seconds = t.number("every_s");
  if (steps && seconds) t.fail("every_s", "and 'every_steps' are both given: give one of them");
  if (steps) {
    if (*steps < 1) t.fail("every_steps", fmt::format("must be >= 1 (a cadence in time steps), found {}", *steps));
    return *steps;
  }
  if (seconds) {
    const double n = std::round(*seconds / dt);
    if (!(*seconds > 0) || n < 1)
      t.fail("every_s", fmt::format("must be at least one time step ({} s), found {}", dt, *seconds));
    steps_of(t, "every_s", *seconds, n, dt);
    if (std::fabs(n * dt - *seconds) > kRelativeTolerance * *seconds)
      t.fail("every_s", fmt::format("= {} s is not a whole number of time steps of {} s", *seconds, dt));
    return static_cast<long>(n);
  }
  return fallback;
}

// "YYYY-MM-DD hh:mm:ss" in UTC of a TOML date-time (an offset is converted; a local date-time is taken as UTC).
std::string utc_text(TableReader& t, const std::string& key, const toml::date_time& d) {
  std::tm tm{};
  tm.tm_year = d.date.year - 1900;
  tm.tm_mon = d.date.month - 1;
  tm.tm_mday = d.date.day;
  tm.tm_hour = d.time.hour;
  tm.tm_min = d.time.minute;
  tm.tm_sec = d.time.second;
  std::time_t epoch = timegm(&tm);
  if (d.offset) epoch -= static_cast<std::time_t>(d.offset->minutes) * 60;
  std::tm utc{};
  if (!gmtime_r(&epoch, &utc) || utc.tm_year + 1900 < 1 || utc.tm_year + 1900 > 9999)
    t.fail(key, "is not a date-time from year 1 to 9999 in UTC (the time units of the outputs hold four digits)");
  std::string text = fmt::format("{:04d}-{:02d}-{:02d} {:02d}:{:02d}:{:02d}", utc.tm_year + 1900, utc.tm_mon + 1,
                                 utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec);
  if (d.time.nanosecond != 0) text += fmt::format(".{:09d}", d.time.nanosecond);
  return text;
}

double non_negative(TableReader& t, const std::string& key, double fallback) {
  const double v = t.number(key).value_or(fallback);
  if (!(v >= 0)) t.fail(key, fmt::format("must be >= 0, found {}", v));
  return v;
}

long at_least_one(TableReader& t, const std::string& key, long fallback) {
  const long v = t.integer(key).value_or(fallback);
  if (v < 1) t.fail(key, fmt::format("must be >= 1, found {}", v));
  return v;
}

std::string one_of(TableReader& t, const std::string& key, const std::vector<std::string>& choices) {
  const auto v = t.text(key);
  if (!v) return "";
  for (const auto& c : choices)
    if (*v == c) return *v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  t.fail(key, fmt::format("must be one of {}, found \"{}\"", list, *v));
}

GridSpec read_grid(TableReader& t, const std::string& dir) {
  GridSpec g;
  g.key = t.prefix();
  g.file = resolve(dir, t.required_text("file"));
  g.name = t.text("name").value_or(fs::path(g.file).stem().string());
  if (g.name.empty() || g.name.find_first_of("/\\ ") != std::string::npos)
    t.fail("name", fmt::format("= \"{}\" must be a non-empty name without '/' or blanks (it names output files)",
                               g.name));
  g.parent = t.text("parent").value_or("");
  g.time_step_s = t.required_number("time_step_s");
  if (!(g.time_step_s > 0)) t.fail("time_step_s", fmt::format("must be > 0, found {}", g.time_step_s));
  g.coordinates = one_of(t, "coordinates", {"cartesian", "spherical"});
  g.depth_variable = t.text("depth_variable").value_or("");
  g.depth_positive = one_of(t, "depth_positive", {"down", "up"});
  g.x_variable = t.text("x_variable").value_or("");
  g.y_variable = t.text("y_variable").value_or("");
  g.zeta_variable = t.text("zeta_variable").value_or("");
  g.walls_at_depth_m = t.number("walls_at_depth_m");
  // Overrides of [physics] for this grid (checked as [physics] checks them, once that is read).
  g.min_flow_depth_m = t.number("min_flow_depth_m");
  g.manning_n_squared = t.number("manning_n_squared");
  g.still_sea_threshold_m = t.number("still_sea_threshold_m");
  if (g.min_flow_depth_m && !(*g.min_flow_depth_m > 0))
    t.fail("min_flow_depth_m", fmt::format("(h_min) must be > 0, found {}", *g.min_flow_depth_m));
  if (g.manning_n_squared && !(*g.manning_n_squared >= 0))
    t.fail("manning_n_squared", fmt::format("must be >= 0, found {}", *g.manning_n_squared));
  if (g.still_sea_threshold_m && !(*g.still_sea_threshold_m >= 0))
    t.fail("still_sea_threshold_m", fmt::format("must be >= 0, found {}", *g.still_sea_threshold_m));
  t.finish();
  return g;
}

[[noreturn]] void fail_at(const Case& c, const std::string& key, const std::string& message) {
  throw Error(c.where(key) + " " + message);
}

// The names of the grids, for messages: "a", "b", "c".
std::string grid_names(const std::vector<GridSpec>& grids) {
  std::string list;
  for (const auto& g : grids) list += (list.empty() ? "\"" : ", \"") + g.name + "\"";
  return list;
}

// Puts c.grids in tree order (the root first, then every grid after its parent, otherwise in the file's order)
// and resolves parent_index and the step ratios. Errors: no root or two roots, an unknown parent, a cycle.
void resolve_nest_tree(Case& c) {
  std::vector<GridSpec> in = std::move(c.grids), out;
  const GridSpec* root = nullptr;
  for (const auto& g : in) {
    if (!g.parent.empty()) continue;
    if (root)
      fail_at(c, g.key + ".parent",
              fmt::format("is missing, as on {} (\"{}\"): a case has one root grid; name the parent of each nested "
                          "grid",
                          root->key, root->name));
    root = &g;
  }
  for (const auto& g : in) {
    if (g.parent.empty()) continue;
    if (g.parent == g.name) fail_at(c, g.key + ".parent", fmt::format("= \"{}\" is the grid itself", g.parent));
    const bool known = std::any_of(in.begin(), in.end(), [&](const GridSpec& p) { return p.name == g.parent; });
    if (!known)
      fail_at(c, g.key + ".parent", fmt::format("= \"{}\" names no grid (the grids are {})", g.parent, grid_names(in)));
  }
  if (!root) {  // every grid has a known parent: they form cycles
    const GridSpec& g = in.front();
    fail_at(c, g.key + ".parent",
            fmt::format("= \"{}\": the parents form a cycle and no grid is the root (the one without 'parent')",
                        g.parent));
  }
  auto index_of = [&](const std::string& name) {
    for (size_t k = 0; k < out.size(); ++k)
      if (out[k].name == name) return static_cast<int>(k);
    return -1;
  };
  std::vector<bool> placed(in.size(), false);
  for (bool progress = true; progress;) {  // each pass places the grids whose parent is placed
    progress = false;
    for (size_t k = 0; k < in.size(); ++k) {
      if (placed[k]) continue;
      const int parent = in[k].parent.empty() ? -1 : index_of(in[k].parent);
      if (!in[k].parent.empty() && parent < 0) continue;
      out.push_back(in[k]);
      out.back().parent_index = parent;
      placed[k] = progress = true;
    }
  }
  for (size_t k = 0; k < in.size(); ++k)
    if (!placed[k])  // its chain of parents never reaches the root
      fail_at(c, in[k].key + ".parent",
              fmt::format("= \"{}\": the parents form a cycle that does not reach the root grid \"{}\"",
                          in[k].parent, root->name));
  for (auto& g : out) {
    if (g.parent_index < 0) continue;
    const GridSpec& p = out[static_cast<size_t>(g.parent_index)];
    g.steps_per_parent_step = p.time_step_s / g.time_step_s;  // any ratio: as Cliffs, no step need divide
    g.steps_per_root_step = out.front().time_step_s / g.time_step_s;
  }
  c.grids = std::move(out);
}

std::optional<FieldSource> read_field(TableReader& initial, const std::string& key, const std::string& dir) {
  auto t = initial.table(key);
  if (!t) return std::nullopt;
  FieldSource f;
  f.key = t->prefix();
  f.file = resolve(dir, t->required_text("file"));
  f.variable = t->text("variable").value_or("");
  f.x_variable = t->text("x_variable").value_or("");
  f.y_variable = t->text("y_variable").value_or("");
  f.time_variable = t->text("time_variable").value_or("");
  t->finish();
  return f;
}

// [[gauge]] observations: an observed series for the gauge plots (python/scarp/observations.py reads it); checked
// here with the rest of the case, unused by the run.
std::string read_observations(TableReader& gauge, const std::string& dir) {
  auto t = gauge.table("observations");
  if (!t) return "";
  const std::string file = resolve(dir, t->required_text("file"));
  if (!input_file_exists(file)) t->fail("file", fmt::format("= \"{}\": cannot find the file", file));
  at_least_one(*t, "time_column", 1);
  at_least_one(*t, "value_column", 2);
  t->number("time_scale_s");
  t->number("value_scale_m");
  t->finish();
  return file;
}

GaugeSpec read_gauge(TableReader& t, int number, const std::string& dir) {
  GaugeSpec g;
  g.key = t.prefix();
  g.name = t.text("name").value_or(fmt::format("gauge{}", number));
  g.x = t.number("x");
  g.y = t.number("y");
  g.i = t.integer("i");
  g.j = t.integer("j");
  g.grid = t.text("grid").value_or("");
  g.observations = read_observations(t, dir);
  if ((g.x || g.y) && (g.i || g.j))
    t.fail(g.x ? "x" : "y", "and node indices i, j are both given: place a gauge by coordinates or by indices");
  if (!g.x && !g.i) t.fail("x", "is missing: a gauge needs coordinates x (and y) or node indices i (and j)");
  t.finish();
  return g;
}

RunupSpec read_runup(TableReader& t) {
  RunupSpec r;
  r.at_walls = one_of(t, "at", {"walls"}) == "walls";
  r.x_min = t.number("x_min");
  r.x_max = t.number("x_max");
  r.y_min = t.number("y_min");
  r.y_max = t.number("y_max");
  if (r.x_min && r.x_max && !(*r.x_min <= *r.x_max))
    t.fail("x_max", fmt::format("= {} is below 'x_min' = {}", *r.x_max, *r.x_min));
  if (r.y_min && r.y_max && !(*r.y_min <= *r.y_max))
    t.fail("y_max", fmt::format("= {} is below 'y_min' = {}", *r.y_max, *r.y_min));
  t.finish();
  return r;
}

OutputSpec read_output(std::optional<TableReader> t, const std::string& dir, double dt, long steps) {
  OutputSpec o;
  o.frames_every_steps = std::max(1L, steps / 100);  // about 100 frames per run
  o.maxima_every_steps = std::max(1L, steps / 10);   // and 10 rewrites of the maxima
  if (!t) return o;
  o.directory = resolve(dir, t->text("directory").value_or(""));
  o.deflate_level = static_cast<int>(t->integer("deflate_level").value_or(o.deflate_level));
  if (o.deflate_level < 0 || o.deflate_level > 9)
    t->fail("deflate_level", fmt::format("must be 0 (off) .. 9, found {}", o.deflate_level));
  if (auto f = t->table("frames")) {
    o.frames_every_steps = read_cadence(*f, dt, o.frames_every_steps);
    o.frame_variables = f->texts("variables");
    if (o.frame_variables) {
      std::set<std::string> seen;
      for (const auto& v : *o.frame_variables) {
        if (v != "eta" && v != "u" && v != "v")
          f->fail("variables", fmt::format("may hold \"eta\", \"u\" and \"v\", found \"{}\"", v));
        if (!seen.insert(v).second) f->fail("variables", fmt::format("names \"{}\" twice", v));
      }
    }
    o.subsample_x = at_least_one(*f, "subsample_x", 1);
    o.subsample_y = at_least_one(*f, "subsample_y", 1);
    f->finish();
  }
  if (auto m = t->table("maxima")) {
    o.maxima_every_steps = read_cadence(*m, dt, o.maxima_every_steps);
    o.arrival_threshold_m = m->number("arrival_threshold_m").value_or(o.arrival_threshold_m);
    if (!(o.arrival_threshold_m > 0))
      m->fail("arrival_threshold_m", fmt::format("must be > 0, found {}", o.arrival_threshold_m));
    o.arrival_every_steps = at_least_one(*m, "arrival_every_steps", 1);
    m->finish();
  }
  if (auto g = t->table("gauges")) {
    o.gauges_every_steps = read_cadence(*g, dt, 1);
    g->finish();
  }
  if (auto r = t->table("runup")) o.runup = read_runup(*r);
  t->finish();
  return o;
}

// [run]: the number of steps (given, or from duration_s and the root's time step dt) and the event start.
void read_run(TableReader& top, double dt, Case& c) {
  auto run = top.table("run");
  if (!run) throw Error(c.path + ": no [run] table: give [run] steps or duration_s");
  const auto steps = run->integer("steps");
  const auto duration = run->number("duration_s");
  if (steps && duration) run->fail("duration_s", "and 'steps' are both given: give one of them");
  if (!steps && !duration) run->fail("steps", "is missing: give 'steps' or 'duration_s'");
  if (steps) {
    if (*steps < 0) run->fail("steps", fmt::format("must be >= 0, found {}", *steps));
    if (static_cast<double>(*steps) > kMaxSteps)
      run->fail("steps", fmt::format("must be at most 2^53 = {:.0f}, found {}", kMaxSteps, *steps));
    c.steps = *steps;
  } else {
    if (!(*duration >= 0)) run->fail("duration_s", fmt::format("must be >= 0, found {}", *duration));
    // whole steps, rounded up
    c.steps = steps_of(*run, "duration_s", *duration, std::ceil(*duration / dt - kRelativeTolerance), dt);
  }
  c.check_every_steps = at_least_one(*run, "check_every_steps", c.check_every_steps);
  if (const auto n = run->integer("checkpoint_every_steps")) {
    if (*n < 1) run->fail("checkpoint_every_steps", fmt::format("must be >= 1, found {}", *n));
    c.checkpoint_every_steps = *n;
  }
  if (const auto s = run->number("checkpoint_every_s")) {
    if (!(*s > 0)) run->fail("checkpoint_every_s", fmt::format("must be > 0 (seconds of wall time), found {}", *s));
    c.checkpoint_every_s = *s;
  }
  c.event_start = "1970-01-01 00:00:00";
  if (auto d = run->date_time("event_start")) c.event_start = utc_text(*run, "event_start", *d);
  run->finish();
}

// [physics], and every grid's physics: its own keys, else the root's.
void read_physics(TableReader& top, Case& c) {
  auto physics = top.table("physics");
  if (!physics) throw Error(c.path + ": no [physics] table: give [physics] min_flow_depth_m (h_min)");
  c.min_flow_depth_m = physics->required_number("min_flow_depth_m");
  if (!(c.min_flow_depth_m > 0))
    physics->fail("min_flow_depth_m", fmt::format("(h_min) must be > 0, found {}", c.min_flow_depth_m));
  c.manning_n_squared = non_negative(*physics, "manning_n_squared", 0.0);
  c.still_sea_threshold_m = non_negative(*physics, "still_sea_threshold_m", 0.0);
  physics->finish();
  for (auto& g : c.grids)
    g.physics = {g.min_flow_depth_m.value_or(c.min_flow_depth_m), g.manning_n_squared.value_or(c.manning_n_squared),
                 g.still_sea_threshold_m.value_or(c.still_sea_threshold_m)};
}

// [initial] and [boundary]; a case needs one of them.
void read_inputs(TableReader& top, Case& c) {
  if (auto initial = top.table("initial")) {
    c.surface_deformation = read_field(*initial, "surface_deformation", c.dir);
    c.bottom_deformation = read_field(*initial, "bottom_deformation", c.dir);
    c.u_velocity = read_field(*initial, "u_velocity", c.dir);
    c.v_velocity = read_field(*initial, "v_velocity", c.dir);
    if (c.surface_deformation && c.bottom_deformation)
      initial->fail("bottom_deformation", "and 'initial.surface_deformation' are both given: give one of them");
    initial->finish();
  }
  if (auto b = top.table("boundary")) {
    c.has_boundary = true;
    for (size_t s = 0; s < kBoundarySides.size(); ++s) {
      const std::string value = b->text(kBoundarySides[s]).value_or("open");  // a side not named is open
      if (value.empty())
        b->fail(kBoundarySides[s], "is empty: give \"open\", \"wall\" or a boundary file");
      c.boundary_kinds[s] = value == "open" ? SideKind::open : value == "wall" ? SideKind::wall : SideKind::forced;
      if (c.boundary_kinds[s] == SideKind::forced) c.boundary_files[s] = resolve(c.dir, value);
    }
    c.stop_when_input_ends = b->flag("stop_when_input_ends").value_or(false);
    b->finish();
  }
  read_source(top, c);
  if (!c.faults.empty() && (c.surface_deformation || c.bottom_deformation))
    throw Error(c.where(c.surface_deformation ? "initial.surface_deformation" : "initial.bottom_deformation") +
                " and [source] faults are both given: the faults make the deformation; give one of them");
  if (!c.has_boundary_file() && !c.surface_deformation && !c.bottom_deformation && !c.u_velocity && !c.v_velocity &&
      c.faults.empty())
    throw Error(c.path + ": the case has no input: give [initial] fields, [source] faults or [boundary] files "
                         "(docs/case-file.md)");
}

// [[gauge]], each placed on its grid (the root's unless it names one).
void read_gauges(TableReader& top, Case& c) {
  std::vector<TableReader> gauge_tables = top.tables("gauge");
  std::set<std::string> names;
  for (size_t k = 0; k < gauge_tables.size(); ++k) {
    c.gauges.push_back(read_gauge(gauge_tables[k], static_cast<int>(k + 1), c.dir));
    if (!names.insert(c.gauges.back().name).second)
      gauge_tables[k].fail("name", fmt::format("= \"{}\" is the name of an earlier gauge too", c.gauges.back().name));
    GaugeSpec& g = c.gauges.back();
    g.grid_index = -1;
    for (size_t n = 0; n < c.grids.size(); ++n)
      if (g.grid.empty() ? c.grids[n].parent_index < 0 : c.grids[n].name == g.grid) g.grid_index = static_cast<int>(n);
    if (g.grid_index < 0)
      gauge_tables[k].fail("grid", fmt::format("= \"{}\" names no grid (the grids are {})", g.grid, grid_names(c.grids)));
  }
}

}  // namespace

namespace {

// Two keys that give the same quantity: an override of one takes the other out of the case.
const std::array<std::pair<const char*, const char*>, 2> kAlternativeKeys = {
    {{"steps", "duration_s"}, {"every_steps", "every_s"}}};
// The keys of [run], which an override may give at the top level.
const std::array<const char*, 3> kRunKeys = {"steps", "duration_s", "event_start"};

void merge_table(toml::table& into, const toml::table& from) {
  for (auto&& [k, node] : from) {
    const std::string key(k.str());
    for (const auto& [a, b] : kAlternativeKeys) {
      if (key == a) into.erase(b);
      if (key == b) into.erase(a);
    }
    toml::table* sub = into.get_as<toml::table>(key);
    if (sub && node.is_table())
      merge_table(*sub, *node.as_table());
    else
      node.visit([&](const auto& value) { into.insert_or_assign(key, value); });  // a copy
  }
}

}  // namespace

void merge_overrides(toml::table& doc, const toml::table& overrides) {
  toml::table top, run;
  for (auto&& entry : overrides) {  // not a structured binding: C++17 lambdas cannot capture one (clang)
    const toml::key& k = entry.first;
    const bool run_key = std::find(kRunKeys.begin(), kRunKeys.end(), k.str()) != kRunKeys.end();
    entry.second.visit([&](const auto& value) { (run_key ? run : top).insert_or_assign(k, value); });
  }
  if (!run.empty()) {
    toml::table* existing = top.get_as<toml::table>("run");
    if (existing) merge_table(*existing, run);
    else top.insert_or_assign("run", std::move(run));
  }
  merge_table(doc, top);
}

Case read_case(const std::string& path, const toml::table* given, const toml::table* overrides) {
  Case c;
  c.path = path;
  c.dir = fs::path(path).parent_path().string();
  c.keys = KeyIndex(path);
  toml::table doc = given ? *given : parse_toml_file(path);
  if (overrides) merge_overrides(doc, *overrides);
  TableReader top(doc, "", c.keys, 1);
  c.title = top.text("title").value_or("");

  // Grids first: the root grid's time step turns durations and cadences into steps.
  std::vector<TableReader> grid_tables = top.tables("grid");
  if (grid_tables.empty()) throw Error(path + ": no [[grid]] table: a case needs a grid (docs/case-file.md)");
  std::set<std::string> names;
  for (auto& g : grid_tables) {
    c.grids.push_back(read_grid(g, c.dir));
    if (!names.insert(c.grids.back().name).second)
      g.fail("name", fmt::format("= \"{}\" is the name of an earlier grid too", c.grids.back().name));
  }
  resolve_nest_tree(c);
  const double dt = c.grids.front().time_step_s;  // the root's

  read_run(top, dt, c);
  for (const GridSpec& g : c.grids)  // a nested grid's own steps must be countable too
    if (!(static_cast<double>(c.steps) * g.steps_per_root_step <= kMaxSteps))
      fail_at(c, g.key + ".time_step_s",
              fmt::format("= {} s makes {:g} steps per root step: {} root steps would be more than 2^53 steps of "
                          "this grid",
                          g.time_step_s, g.steps_per_root_step, c.steps));
  read_physics(top, c);
  read_inputs(top, c);
  c.output = read_output(top.table("output"), c.dir, dt, c.steps);
  read_gauges(top, c);

  if (auto r = top.table("reference")) {
    c.reference_max_runup_m = r->number("max_runup_m");
    c.reference_description = r->text("description").value_or("");
    r->finish();
  }
  top.finish();
  return c;
}

}  // namespace scarp::native
