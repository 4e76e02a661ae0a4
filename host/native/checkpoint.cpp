// checkpoint.cpp — OUTDIR/checkpoint.nc: its layout (docs/reliability.md, "Checkpoints and resume"), its atomic
// write, its checks on resume.
#include "checkpoint.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "../core/input_checks.hpp"
#include "../core/netcdf.hpp"
#include "../core/output_files.hpp"
#include "../core/parallel.hpp"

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

// The attributes of the file, written through this so that a digest of them is kept: in an MPI run every rank
// writes the same metadata (parallel NetCDF-4 needs it), and the digests of the ranks are compared before the file
// is finished. Counters as NC_INT64 (exact: they are below 2^53), times and volumes as NC_DOUBLE (exact).
class Attributes {
 public:
  explicit Attributes(NcFile& f) : f_(f) {}
  NcFile& file() { return f_; }
  void count(int var, const std::string& name, double v) { f_.put_att(var, name, NC_INT64, {v}); note(var, name, v); }
  void real(int var, const std::string& name, double v) { f_.put_att(var, name, NC_DOUBLE, {v}); note(var, name, v); }
  void text(int var, const std::string& name, const std::string& v) { f_.put_att(var, name, v); note(var, name, v); }
  // A data array (written by rank 0 alone) in the digest by its hash.
  void note_values(const std::string& name, const std::vector<double>& v) {
    note(NC_GLOBAL, name, bytes_hash(v.data(), v.size() * sizeof(double)));
  }
  const std::string& digest() const { return digest_; }

 private:
  template <class T>
  void note(int var, const std::string& name, const T& v) { digest_ += fmt::format("{}:{}={};", var, name, v); }
  NcFile& f_;
  std::string digest_;  // "var:name=value;" of every attribute, "{}" of a double being exact
};

// The variables of one grid: a scalar `grid<g>` whose attributes hold its counters, and its arrays.
struct GridVars {
  int meta = -1;
  std::array<int, 7> fields{};
  int input_time = -1;
  std::array<int, 4> input_sides{-1, -1, -1, -1};
};

GridVars define_grid(Attributes& a, size_t index, const GridCheckpoint& g) {
  NcFile& f = a.file();
  const std::string p = prefix(index);
  GridVars v;
  v.meta = f.def_var(p, NC_INT, {});
  a.text(v.meta, "name", g.name);
  a.count(v.meta, "nx", g.nx);
  a.count(v.meta, "ny", g.ny);
  a.text(v.meta, "depth_hash", g.depth_hash);
  const NestTree::GridProgress& q = g.progress;
  a.count(v.meta, "started", q.started);
  a.real(v.meta, "t_start_s", q.t_start);
  a.real(v.meta, "t_s", q.t);
  a.count(v.meta, "steps", static_cast<double>(q.steps));
  a.real(v.meta, "step_seconds", q.step_seconds);
  a.count(v.meta, "input_ended_at", static_cast<double>(q.input_ended_at));
  a.count(v.meta, "feeds", static_cast<double>(q.feeds_arrived.size()));
  for (size_t k = 0; k < q.feeds_arrived.size(); ++k) a.count(v.meta, fmt::format("feed{}_arrived", k), q.feeds_arrived[k]);
  const OutputProgress& o = g.outputs;
  for (size_t k = 0; k < kCadences.size(); ++k)
    a.count(v.meta, std::string("next_") + kCadences[k], static_cast<double>(o.cadence_next[k]));
  a.real(v.meta, "start_s", o.start_s);
  a.real(v.meta, "volume_start", o.volume_start);
  a.count(v.meta, "frames", static_cast<double>(o.frames));
  a.count(v.meta, "gauge_records", static_cast<double>(o.gauge_records));
  a.count(v.meta, "has_input", q.has_input);
  if (q.has_input) {
    const BoundaryInput::Progress& in = q.input;
    a.count(v.meta, "input_records", in.records);
    a.count(v.meta, "input_start_record", in.start_record);
    a.count(v.meta, "input_irec", in.irec);
    a.count(v.meta, "input_active", in.active);
    a.count(v.meta, "input_found_start", in.found_start);
    a.real(v.meta, "input_start_time_s", in.start_time);
    if (!in.time.empty()) {
      v.input_time = f.def_var(p + "_input_time", NC_DOUBLE, {f.def_dim(p + "_input_records", in.time.size())});
      a.note_values(p + "_input_time", in.time);
      for (size_t s = 0; s < kSides.size(); ++s)
        if (!in.vals[s].empty()) {
          v.input_sides[s] = f.def_var(p + "_input_" + kSides[s], NC_DOUBLE,
                                       {f.def_dim(p + "_input_" + kSides[s] + "_values", in.vals[s].size())});
          a.note_values(p + "_input_" + kSides[s], in.vals[s]);
        }
    }
  }
  if (q.started) {
    const int ydim = f.def_dim(p + "_y", static_cast<size_t>(g.ny)), xdim = f.def_dim(p + "_x", static_cast<size_t>(g.nx));
    for (size_t k = 0; k < kFields.size(); ++k) v.fields[k] = f.def_var(p + "_" + kFields[k], NC_DOUBLE, {ydim, xdim});
  }
  return v;
}

// The grid's arrays: each rank (the one process) its owned nodes of the fields as a hyperslab of the whole-grid
// variables; the boundary records (the same on every rank) by rank 0, the others writing none (collective access).
void write_grid(NcFile& f, const GridVars& v, const GridCheckpoint& g) {
  if (g.progress.started) {
    const OutputBlock& b = g.nodes;
    const NodeRect& o = b.owned;
    std::vector<double> owned;
    const auto fields = fields_of(g);
    for (size_t k = 0; k < kFields.size(); ++k) {
      const std::vector<double>& local = *fields[k];
      if (local.size() != b.local.size())
        throw Error(fmt::format("grid '{}': {} has {} values in the checkpoint's state, its block {}", g.name,
                                kFields[k], local.size(), b.local.size()));
      const double* data = local.data();
      if (!b.owned_is_local()) {
        owned.resize(o.size());
        size_t n = 0;
        for (int j = o.j0; j < o.j0 + o.ny; ++j)
          for (int i = o.i0; i < o.i0 + o.nx; ++i) owned[n++] = local[b.at(i, j)];
        data = owned.data();
      }
      f.write_double(v.fields[k], {static_cast<size_t>(o.j0), static_cast<size_t>(o.i0)},
                     {static_cast<size_t>(o.ny), static_cast<size_t>(o.nx)}, data);
    }
  }
  const bool root = ranks::is_root();
  auto put = [&](int var, const std::vector<double>& values) {
    f.write_double(var, {0}, {root ? values.size() : 0}, values.data());
  };
  const BoundaryInput::Progress& in = g.progress.input;
  if (v.input_time >= 0) put(v.input_time, in.time);
  for (size_t s = 0; s < kSides.size(); ++s)
    if (v.input_sides[s] >= 0) put(v.input_sides[s], in.vals[s]);
}

// The values only rank 0 has or that are its clock's (MPI runs): wall times, the log's length, the gauges' records.
void take_root_values(Checkpoint& c) {
  if (ranks::size() == 1) return;
  std::vector<double> v = {c.loop_seconds, c.feed_seconds, static_cast<double>(c.log_bytes)};
  for (const GridCheckpoint& g : c.grids) v.insert(v.end(), {g.progress.step_seconds, static_cast<double>(g.outputs.gauge_records)});
  ranks::broadcast(v);
  c.loop_seconds = v[0];
  c.feed_seconds = v[1];
  c.log_bytes = static_cast<long>(v[2]);
  for (size_t g = 0; g < c.grids.size(); ++g) {
    c.grids[g].progress.step_seconds = v[3 + 2 * g];
    c.grids[g].outputs.gauge_records = static_cast<long>(v[4 + 2 * g]);
  }
}

// Every rank must have written the same metadata (the counters, cursors, feeds and boundary records of every grid
// are computed alike on every rank): a rank that differs is a bug, and no checkpoint is written.
void require_same_on_every_rank(const std::string& digest, const std::string& path) {
  if (ranks::size() == 1) return;
  std::string root = digest;
  ranks::broadcast(root);
  if (ranks::any(root != digest))  // every rank knows it: one message, every rank exits 1
    throw CollectiveError(path + ": the ranks disagree on the run's counters (a bug in scarp): no checkpoint written");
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
  // The rectangle `r` (whole-grid indices) of a (y, x) variable of the grid's shape.
  std::vector<double> rectangle(const std::string& name, int nx, int ny, const NodeRect& r) const {
    const int id = f.find_var(name);
    if (id < 0) throw Error(fmt::format("{}: variable '{}' is missing", f.path(), name));
    const std::vector<int> dims = f.var_dims(id);
    if (dims.size() != 2 || f.dim_len(dims[0]) != static_cast<size_t>(ny) || f.dim_len(dims[1]) != static_cast<size_t>(nx))
      throw Error(fmt::format("{}: variable '{}' is not of {} x {} nodes", f.path(), name, nx, ny));
    return f.read_double(id, {static_cast<size_t>(r.j0), static_cast<size_t>(r.i0)},
                         {static_cast<size_t>(r.ny), static_cast<size_t>(r.nx)});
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
  return g;
}

// Grid g's state and arrival times in the rectangle `local` (this rank's local nodes), from the file.
void read_grid_state(const Reader& r, size_t index, const GridCheckpoint& g, const NodeRect& local, State& state,
                     std::vector<double>& arrival_s) {
  const std::string p = prefix(index);
  std::array<std::vector<double>*, 7> to = {&state.dep, &state.cel, &state.xvel, &state.yvel, &state.hmax,
                                            &state.velmax, &arrival_s};
  for (size_t k = 0; k < kFields.size(); ++k) *to[k] = r.rectangle(p + "_" + kFields[k], g.nx, g.ny, local);
}

// FNV-1a (64 bits) continued over more bytes.
std::uint64_t fnv1a(std::uint64_t h, const unsigned char* p, size_t bytes) {
  for (size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 0x100000001b3ULL;  // FNV prime
  return h;
}
constexpr std::uint64_t kFnvBasis = 0xcbf29ce484222325ULL;

// splitmix64's finalizer: every bit of the result depends on every bit of z.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::string checkpoint_path(const std::string& directory) { return (fs::path(directory) / "checkpoint.nc").string(); }

std::string bytes_hash(const void* data, size_t bytes) {
  return fmt::format("{:016x}", fnv1a(kFnvBasis, static_cast<const unsigned char*>(data), bytes));
}

std::string file_hash(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read the " + what);
  std::uint64_t h = kFnvBasis;
  std::vector<char> piece(1 << 20);
  while (in) {
    in.read(piece.data(), static_cast<std::streamsize>(piece.size()));
    h = fnv1a(h, reinterpret_cast<const unsigned char*>(piece.data()), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw Error(path + ": cannot read the " + what);
  return fmt::format("{:016x}", h);
}

std::string case_file_hash(const std::string& path) { return file_hash(path, "case file"); }

std::uint64_t depth_hash_part(const std::vector<double>& dep, const NodeRect& stored, const NodeRect& part, long nx) {
  std::uint64_t sum = 0;  // modulo 2^64
  for (int j = part.j0; j < part.j0 + part.ny; ++j)
    for (int i = part.i0; i < part.i0 + part.nx; ++i) {
      const double d = dep[static_cast<size_t>(j - stored.j0) * static_cast<size_t>(stored.nx) +
                           static_cast<size_t>(i - stored.i0)];
      std::uint64_t bits = 0;
      std::memcpy(&bits, &d, sizeof bits);
      const auto k = static_cast<std::uint64_t>(static_cast<GlobalIndex>(j) * nx + i);
      sum += mix64(bits ^ mix64(k));
    }
  return sum;
}

std::string depth_hash(Solver& solver) {
  // Each rank hashes its owned nodes of the grid's held depth (its block and halo), and the parts are added.
  const Grid& grid = solver.grid();
  const BlockExchange* b = solver.blocks();
  std::uint64_t sum = depth_hash_part(grid.dep, grid.held(), solver.owned(), grid.nx);
  if (b) {
    std::vector<std::uint64_t> parts;
    b->gather_u64({sum}, parts);
    sum = 0;
    for (const std::uint64_t s : parts) sum += s;
  }
  return fmt::format("{:016x}", sum);
}

void write_checkpoint(const std::string& directory, Checkpoint& c) {
  const std::string path = checkpoint_path(directory), temporary = path + ".tmp";
  take_root_values(c);
  {
    // Created by every rank together in an MPI run (each writes its blocks), as one process's file otherwise.
    NcFile f(temporary, NcFile::Mode::create_netcdf4_parallel);
    Attributes a(f);
    a.text(NC_GLOBAL, "title", "scarp run checkpoint: the whole state of the run (docs/reliability.md)");
    a.count(NC_GLOBAL, "scarp_checkpoint_format", kCheckpointFormat);
    a.text(NC_GLOBAL, "scarp_version", c.scarp_version);
    a.text(NC_GLOBAL, "precision", c.precision);
    a.text(NC_GLOBAL, "case_file", c.case_path);
    a.text(NC_GLOBAL, "case_hash", c.case_hash);
    a.count(NC_GLOBAL, "input_files", static_cast<double>(c.inputs.size()));
    for (size_t k = 0; k < c.inputs.size(); ++k) {
      a.text(NC_GLOBAL, fmt::format("input{}_file", k), c.inputs[k].path);
      a.text(NC_GLOBAL, fmt::format("input{}_hash", k), c.inputs[k].hash);
    }
    a.real(NC_GLOBAL, "loop_seconds", c.loop_seconds);
    a.real(NC_GLOBAL, "feed_seconds", c.feed_seconds);
    a.count(NC_GLOBAL, "log_bytes", static_cast<double>(c.log_bytes));
    a.count(NC_GLOBAL, "grids", static_cast<double>(c.grids.size()));
    std::vector<GridVars> vars;
    for (size_t g = 0; g < c.grids.size(); ++g) vars.push_back(define_grid(a, g, c.grids[g]));
    require_same_on_every_rank(a.digest(), path);
    f.enddef();
    f.set_collective_access();
    for (size_t g = 0; g < c.grids.size(); ++g) write_grid(f, vars[g], c.grids[g]);
    f.close();
  }
  // Rank 0 puts the file in place once every rank closed it (nc_close is collective).
  collective([&] {
    if (!ranks::is_root()) return;
    sync_to_storage(temporary);
    std::error_code ec;
    fs::rename(temporary, path, ec);
    if (ec) throw Error(path + ": cannot rename the new checkpoint into place: " + ec.message());
    sync_directory_to_storage(directory);
  });
}

Checkpoint read_checkpoint(const std::string& directory) {
  const std::string path = checkpoint_path(directory);
  if (!input_file_exists(path))
    throw Error(path + ": no checkpoint to resume from (give [run] checkpoint_every_steps or checkpoint_every_s; a "
                       "run that ended removes its checkpoint)");
  NcFile f(path, NcFile::Mode::read);
  const Reader r{f};
  const long format = r.count(NC_GLOBAL, "scarp_checkpoint_format");
  if (format == 1)
    throw Error(fmt::format("{}: scarp_checkpoint_format is 1, written by an earlier scarp (without the hashes of the "
                            "input files); this scarp reads format {}: run the case again from its start",
                            path, kCheckpointFormat));
  if (format != kCheckpointFormat)
    throw Error(fmt::format("{}: scarp_checkpoint_format is {}, this scarp reads format {}", path, format,
                            kCheckpointFormat));
  Checkpoint c;
  c.path = path;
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
  const long inputs = r.count(NC_GLOBAL, "input_files");
  for (long k = 0; k < inputs; ++k)
    c.inputs.push_back({f.att_text(NC_GLOBAL, fmt::format("input{}_file", k)), f.att_text(NC_GLOBAL, fmt::format("input{}_hash", k))});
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
    Solver& solver = tree.solver(g);
    const Grid& grid = tree.grid(g);
    k.name = tree.name(g);
    k.nx = grid.nx;
    k.ny = grid.ny;
    k.depth_hash = depth_hash(solver);
    k.progress = tree.progress(g);
    if (!tree.started(g)) continue;
    // This rank's local arrays (the whole grid in one process): nothing is gathered.
    k.nodes = OutputBlock::of(solver.blocks(), grid);
    k.state = solver.local_state();
    solver.local_arrival(k.arrival_s);
  }
}

void restore_tree(const Checkpoint& c, NestTree& tree) {
  const std::string& path = c.path;
  if (c.grids.size() != static_cast<size_t>(tree.size()))
    throw Error(fmt::format("{}: the checkpoint has {} grids, the case {}", path, c.grids.size(), tree.size()));
  // The checks first, the same on every rank (the depth hashes are collective), then each rank's reads.
  for (int g = 0; g < tree.size(); ++g) {
    const GridCheckpoint& k = c.grids[static_cast<size_t>(g)];
    const Grid& grid = tree.grid(g);
    if (k.name != tree.name(g) || k.nx != grid.nx || k.ny != grid.ny)
      throw Error(fmt::format("{}: grid {} is '{}' of {} x {} nodes in the checkpoint, '{}' of {} x {} in the case",
                              path, g + 1, k.name, k.nx, k.ny, tree.name(g), grid.nx, grid.ny));
  }
  for (int g = 0; g < tree.size(); ++g)
    if (c.grids[static_cast<size_t>(g)].depth_hash != depth_hash(tree.solver(g)))
      throw Error(fmt::format("{}: grid '{}': its depths differ from the checkpoint's (the grid file or the walls "
                              "changed)",
                              path, tree.name(g)));
  std::optional<NcFile> f;
  for (int g = 0; g < tree.size(); ++g) {
    const GridCheckpoint& k = c.grids[static_cast<size_t>(g)];
    State local;
    std::vector<double> arrival_s;
    if (k.progress.started) {
      if (!f) f.emplace(path, NcFile::Mode::read);
      const BlockExchange* b = tree.solver(g).blocks();
      read_grid_state(Reader{*f}, static_cast<size_t>(g), k, b ? b->local() : NodeRect{0, 0, k.nx, k.ny}, local,
                      arrival_s);
    }
    try {
      tree.restore(g, k.progress, std::move(local), arrival_s);
    } catch (const Error& e) {
      throw Error(path + ": " + e.what());
    }
  }
  tree.restore_feed_seconds(c.feed_seconds);
}

void require_same_inputs(const Checkpoint& c, const std::vector<InputFile>& now) {
  for (const InputFile& file : now) {
    const auto was = std::find_if(c.inputs.begin(), c.inputs.end(), [&](const InputFile& k) { return k.path == file.path; });
    if (was == c.inputs.end())
      throw Error(fmt::format("{}: an input file of the case that {} does not list (it was written for other inputs): "
                              "resume with the inputs it was written with",
                              file.path, c.path));
    if (was->hash != file.hash)
      throw Error(fmt::format("{}: changed since {} was written (its bytes hash to {} now, to {} then): resume with "
                              "the input files unchanged",
                              file.path, c.path, file.hash, was->hash));
  }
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
