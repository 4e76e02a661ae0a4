// checkpoint.cpp — OUTDIR/checkpoint.nc: its layout (docs/reliability.md, "Checkpoints and resume"), its atomic
// write, its checks on resume.
#include "checkpoint.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "../core/input_checks.hpp"
#include "../core/netcdf.hpp"
#include "../core/output_files.hpp"

namespace scarp::native {

namespace fs = std::filesystem;

namespace {

// The state arrays of a grid, as variables grid<g>_<name> (y, x).
constexpr std::array<const char*, 7> kFields = {"dep", "cel", "xvel", "yvel", "hmax", "velmax", "arrival_time"};
template <class G>  // GridCheckpoint or const GridCheckpoint
auto fields_of(G& g) {
  auto& s = g.state;
  return std::array{&s.dep, &s.cel, &s.xvel, &s.yvel, &s.hmax, &s.velmax, &g.arrival_s};
}
constexpr std::array<const char*, 4> kSides = {"west", "east", "south", "north"};
constexpr std::array<const char*, 4> kCadences = {"frames", "maxima", "gauges", "arrival"};

std::string prefix(size_t g) { return fmt::format("grid{}", g); }

// Counters as NC_INT64 (exact: they are below 2^53), times and volumes as NC_DOUBLE (exact).
void put_count(NcFile& f, int var, const std::string& name, double v) { f.put_att(var, name, NC_INT64, {v}); }
void put_real(NcFile& f, int var, const std::string& name, double v) { f.put_att(var, name, NC_DOUBLE, {v}); }

// The variables of one grid: a scalar `grid<g>` whose attributes hold its counters, and its arrays.
struct GridVars {
  int meta = -1;
  std::array<int, 7> fields{};
  int input_time = -1;
  std::array<int, 4> input_sides{-1, -1, -1, -1};
};

GridVars define_grid(NcFile& f, size_t index, const GridCheckpoint& g) {
  const std::string p = prefix(index);
  GridVars v;
  v.meta = f.def_var(p, NC_INT, {});
  f.put_att(v.meta, "name", g.name);
  put_count(f, v.meta, "nx", g.nx);
  put_count(f, v.meta, "ny", g.ny);
  f.put_att(v.meta, "depth_hash", g.depth_hash);
  const NestTree::GridProgress& q = g.progress;
  put_count(f, v.meta, "started", q.started);
  put_real(f, v.meta, "t_start_s", q.t_start);
  put_real(f, v.meta, "t_s", q.t);
  put_count(f, v.meta, "steps", static_cast<double>(q.steps));
  put_real(f, v.meta, "step_seconds", q.step_seconds);
  put_count(f, v.meta, "input_ended_at", static_cast<double>(q.input_ended_at));
  put_count(f, v.meta, "feeds", static_cast<double>(q.feeds_arrived.size()));
  for (size_t k = 0; k < q.feeds_arrived.size(); ++k) put_count(f, v.meta, fmt::format("feed{}_arrived", k), q.feeds_arrived[k]);
  const OutputProgress& o = g.outputs;
  for (size_t k = 0; k < kCadences.size(); ++k)
    put_count(f, v.meta, std::string("next_") + kCadences[k], static_cast<double>(o.cadence_next[k]));
  put_real(f, v.meta, "start_s", o.start_s);
  put_real(f, v.meta, "volume_start", o.volume_start);
  put_count(f, v.meta, "frames", static_cast<double>(o.frames));
  put_count(f, v.meta, "gauge_records", static_cast<double>(o.gauge_records));
  put_count(f, v.meta, "has_input", q.has_input);
  if (q.has_input) {
    const BoundaryInput::Progress& in = q.input;
    put_count(f, v.meta, "input_records", in.records);
    put_count(f, v.meta, "input_start_record", in.start_record);
    put_count(f, v.meta, "input_irec", in.irec);
    put_count(f, v.meta, "input_active", in.active);
    put_count(f, v.meta, "input_found_start", in.found_start);
    put_real(f, v.meta, "input_start_time_s", in.start_time);
    if (!in.time.empty()) {
      v.input_time = f.def_var(p + "_input_time", NC_DOUBLE, {f.def_dim(p + "_input_records", in.time.size())});
      for (size_t s = 0; s < kSides.size(); ++s)
        if (!in.vals[s].empty())
          v.input_sides[s] = f.def_var(p + "_input_" + kSides[s], NC_DOUBLE,
                                       {f.def_dim(p + "_input_" + kSides[s] + "_values", in.vals[s].size())});
    }
  }
  if (q.started) {
    const int ydim = f.def_dim(p + "_y", static_cast<size_t>(g.ny)), xdim = f.def_dim(p + "_x", static_cast<size_t>(g.nx));
    for (size_t k = 0; k < kFields.size(); ++k) v.fields[k] = f.def_var(p + "_" + kFields[k], NC_DOUBLE, {ydim, xdim});
  }
  return v;
}

void write_grid(NcFile& f, const GridVars& v, const GridCheckpoint& g) {
  const size_t nx = static_cast<size_t>(g.nx), ny = static_cast<size_t>(g.ny);
  if (g.progress.started) {
    const auto fields = fields_of(g);
    for (size_t k = 0; k < kFields.size(); ++k) f.write_double(v.fields[k], {0, 0}, {ny, nx}, fields[k]->data());
  }
  const BoundaryInput::Progress& in = g.progress.input;
  if (v.input_time >= 0) f.write_double(v.input_time, {0}, {in.time.size()}, in.time.data());
  for (size_t s = 0; s < kSides.size(); ++s)
    if (v.input_sides[s] >= 0) f.write_double(v.input_sides[s], {0}, {in.vals[s].size()}, in.vals[s].data());
}

// Reading: every attribute must be there, as one number.
struct Reader {
  const NcFile& f;
  double number(int var, const std::string& name) const {
    const std::vector<double> v = f.att_numbers(var, name);
    if (v.size() != 1)
      throw Error(fmt::format("{}: attribute '{}' of '{}' is missing: not a checkpoint of this scarp", f.path(), name,
                              var == NC_GLOBAL ? "the file" : f.var_name(var)));
    return v[0];
  }
  long count(int var, const std::string& name) const { return static_cast<long>(number(var, name)); }
  std::vector<double> array(const std::string& name, size_t expected) const {
    const int id = f.find_var(name);
    if (id < 0) throw Error(fmt::format("{}: variable '{}' is missing", f.path(), name));
    std::vector<double> v = f.read_double(id);
    if (v.size() != expected)
      throw Error(fmt::format("{}: variable '{}' has {} values, expected {}", f.path(), name, v.size(), expected));
    return v;
  }
};

GridCheckpoint read_grid(const Reader& r, size_t index) {
  const std::string p = prefix(index);
  const int meta = r.f.find_var(p);
  if (meta < 0) throw Error(fmt::format("{}: variable '{}' is missing", r.f.path(), p));
  GridCheckpoint g;
  g.name = r.f.att_text(meta, "name");
  g.nx = static_cast<int>(r.count(meta, "nx"));
  g.ny = static_cast<int>(r.count(meta, "ny"));
  g.depth_hash = r.f.att_text(meta, "depth_hash");
  NestTree::GridProgress& q = g.progress;
  q.started = r.count(meta, "started") != 0;
  q.t_start = r.number(meta, "t_start_s");
  q.t = r.number(meta, "t_s");
  q.steps = r.count(meta, "steps");
  q.step_seconds = r.number(meta, "step_seconds");
  q.input_ended_at = r.count(meta, "input_ended_at");
  const long feeds = r.count(meta, "feeds");
  for (long k = 0; k < feeds; ++k)
    q.feeds_arrived.push_back(static_cast<unsigned char>(r.count(meta, fmt::format("feed{}_arrived", k)) != 0));
  OutputProgress& o = g.outputs;
  for (size_t k = 0; k < kCadences.size(); ++k) o.cadence_next[k] = r.count(meta, std::string("next_") + kCadences[k]);
  o.start_s = r.number(meta, "start_s");
  o.volume_start = r.number(meta, "volume_start");
  o.frames = r.count(meta, "frames");
  o.gauge_records = r.count(meta, "gauge_records");
  q.has_input = r.count(meta, "has_input") != 0;
  if (q.has_input) {
    BoundaryInput::Progress& in = q.input;
    in.records = static_cast<int>(r.count(meta, "input_records"));
    in.start_record = static_cast<int>(r.count(meta, "input_start_record"));
    in.irec = static_cast<int>(r.count(meta, "input_irec"));
    in.active = r.count(meta, "input_active") != 0;
    in.found_start = r.count(meta, "input_found_start") != 0;
    in.start_time = r.number(meta, "input_start_time_s");
    if (const int t = r.f.find_var(p + "_input_time"); t >= 0) {
      in.time = r.f.read_double(t);
      for (size_t s = 0; s < kSides.size(); ++s)
        if (const int v = r.f.find_var(p + "_input_" + kSides[s]); v >= 0) in.vals[s] = r.f.read_double(v);
    }
  }
  if (q.started) {
    const size_t n = static_cast<size_t>(g.nx) * static_cast<size_t>(g.ny);
    const auto fields = fields_of(g);
    for (size_t k = 0; k < kFields.size(); ++k) *fields[k] = r.array(p + "_" + kFields[k], n);
  }
  return g;
}

}  // namespace

std::string checkpoint_path(const std::string& directory) { return (fs::path(directory) / "checkpoint.nc").string(); }

std::string bytes_hash(const void* data, size_t bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a offset basis
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 0x100000001b3ULL;  // FNV prime
  return fmt::format("{:016x}", h);
}

std::string values_hash(const std::vector<double>& values) {
  return bytes_hash(values.data(), values.size() * sizeof(double));
}

std::string case_file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  if (!in && !in.eof()) throw Error(path + ": cannot read the case file");
  return bytes_hash(text.data(), text.size());
}

void write_checkpoint(const std::string& directory, const Checkpoint& c) {
  const std::string path = checkpoint_path(directory), temporary = path + ".tmp";
  {
    NcFile f(temporary, NcFile::Mode::create_netcdf4);
    f.put_att(NC_GLOBAL, "title", "scarp run checkpoint: the whole state of the run (docs/reliability.md)");
    put_count(f, NC_GLOBAL, "scarp_checkpoint_format", kCheckpointFormat);
    f.put_att(NC_GLOBAL, "scarp_version", c.scarp_version);
    f.put_att(NC_GLOBAL, "precision", c.precision);
    f.put_att(NC_GLOBAL, "case_file", c.case_path);
    f.put_att(NC_GLOBAL, "case_hash", c.case_hash);
    put_real(f, NC_GLOBAL, "loop_seconds", c.loop_seconds);
    put_real(f, NC_GLOBAL, "feed_seconds", c.feed_seconds);
    put_count(f, NC_GLOBAL, "log_bytes", static_cast<double>(c.log_bytes));
    put_count(f, NC_GLOBAL, "grids", static_cast<double>(c.grids.size()));
    std::vector<GridVars> vars;
    for (size_t g = 0; g < c.grids.size(); ++g) vars.push_back(define_grid(f, g, c.grids[g]));
    f.enddef();
    for (size_t g = 0; g < c.grids.size(); ++g) write_grid(f, vars[g], c.grids[g]);
    f.close();
  }
  sync_to_storage(temporary);
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) throw Error(path + ": cannot rename the new checkpoint into place: " + ec.message());
  sync_directory_to_storage(directory);
}

Checkpoint read_checkpoint(const std::string& directory) {
  const std::string path = checkpoint_path(directory);
  if (!input_file_exists(path))
    throw Error(path + ": no checkpoint to resume from (give [run] checkpoint_every_steps or checkpoint_every_s; a "
                       "run that ended removes its checkpoint)");
  NcFile f(path, NcFile::Mode::read);
  const Reader r{f};
  const long format = r.count(NC_GLOBAL, "scarp_checkpoint_format");
  if (format != kCheckpointFormat)
    throw Error(fmt::format("{}: scarp_checkpoint_format is {}, this scarp reads format {}", path, format,
                            kCheckpointFormat));
  Checkpoint c;
  c.scarp_version = f.att_text(NC_GLOBAL, "scarp_version");
  if (c.scarp_version != SCARP_VERSION)
    throw Error(fmt::format("{}: scarp_version is \"{}\": written by another scarp than this one ({}), whose numbers "
                            "may differ",
                            path, c.scarp_version, SCARP_VERSION));
  c.precision = f.att_text(NC_GLOBAL, "precision");
  if (c.precision != precision_name())
    throw Error(fmt::format("{}: precision is {}, this scarp computes in {}", path, c.precision, precision_name()));
  c.case_path = f.att_text(NC_GLOBAL, "case_file");
  c.case_hash = f.att_text(NC_GLOBAL, "case_hash");
  c.loop_seconds = r.number(NC_GLOBAL, "loop_seconds");
  c.feed_seconds = r.number(NC_GLOBAL, "feed_seconds");
  c.log_bytes = r.count(NC_GLOBAL, "log_bytes");
  const long grids = r.count(NC_GLOBAL, "grids");
  if (grids < 1 || grids > f.nvars())
    throw Error(fmt::format("{}: grids is {}: not a checkpoint of this scarp", path, grids));
  for (long g = 0; g < grids; ++g) c.grids.push_back(read_grid(r, static_cast<size_t>(g)));
  return c;
}

void capture_tree(NestTree& tree, Checkpoint& c) {
  c.feed_seconds = tree.feed_seconds();
  c.grids.resize(static_cast<size_t>(tree.size()));
  for (int g = 0; g < tree.size(); ++g) {
    GridCheckpoint& k = c.grids[static_cast<size_t>(g)];
    const Grid& grid = tree.grid(g);
    k.name = tree.name(g);
    k.nx = grid.nx;
    k.ny = grid.ny;
    k.depth_hash = values_hash(grid.dep);
    k.progress = tree.progress(g);
    if (!tree.started(g)) continue;
    k.state = tree.solver(g).state();
    tree.solver(g).download_arrival(k.arrival_s);
  }
}

void restore_tree(Checkpoint& c, const std::string& path, NestTree& tree) {
  if (c.grids.size() != static_cast<size_t>(tree.size()))
    throw Error(fmt::format("{}: the checkpoint has {} grids, the case {}", path, c.grids.size(), tree.size()));
  for (int g = 0; g < tree.size(); ++g) {
    GridCheckpoint& k = c.grids[static_cast<size_t>(g)];
    const Grid& grid = tree.grid(g);
    if (k.name != tree.name(g) || k.nx != grid.nx || k.ny != grid.ny)
      throw Error(fmt::format("{}: grid {} is '{}' of {} x {} nodes in the checkpoint, '{}' of {} x {} in the case",
                              path, g + 1, k.name, k.nx, k.ny, tree.name(g), grid.nx, grid.ny));
    if (k.depth_hash != values_hash(grid.dep))
      throw Error(fmt::format("{}: grid '{}': its depths differ from the checkpoint's (the grid file or the walls "
                              "changed)",
                              path, k.name));
    try {
      tree.restore(g, k.progress, std::move(k.state), k.arrival_s);
    } catch (const Error& e) {
      throw Error(path + ": " + e.what());
    }
  }
  tree.restore_feed_seconds(c.feed_seconds);
}

std::string earlier_output(const std::string& directory, const std::string& name) {
  const fs::path base = fs::path(directory) / name;
  for (const std::string& candidate :
       {snapshot_path(directory, name), base.string() + ".resume", base.string() + ".part", base.string()})
    if (input_file_exists(candidate)) return candidate;
  throw Error(fmt::format("{}: missing (also as .part): a run is resumed with the outputs it wrote before its "
                          "checkpoint",
                          base.string()));
}

std::string snapshot_path(const std::string& directory, const std::string& name) {
  return (fs::path(directory) / name).string() + ".checkpoint";
}

bool is_snapshot(const std::string& path) {
  const std::string suffix = ".checkpoint";
  return path.size() > suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void take_snapshot(const std::string& from, const std::string& directory, const std::string& name) {
  const std::string to = snapshot_path(directory, name), temporary = to + ".tmp";
  std::error_code ec;
  fs::copy_file(from, temporary, fs::copy_options::overwrite_existing, ec);
  if (ec) throw Error(from + ": cannot copy it to " + temporary + " for the checkpoint: " + ec.message());
  sync_to_storage(temporary);
  fs::rename(temporary, to, ec);
  if (ec) throw Error(temporary + ": cannot rename it to " + to + ": " + ec.message());
}

std::string set_aside(const std::string& earlier_path, const std::string& directory, const std::string& name) {
  const std::string aside = (fs::path(directory) / name).string() + ".resume";
  if (earlier_path == aside || earlier_path == snapshot_path(directory, name)) return earlier_path;
  std::error_code ec;
  fs::rename(earlier_path, aside, ec);
  if (ec) throw Error(earlier_path + ": cannot rename it to " + aside + ": " + ec.message());
  return aside;
}

}  // namespace scarp::native
