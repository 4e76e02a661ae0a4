// MPI: the block writers (each rank writes its own block, docs/mpi.md "Output files") write the same files as the
// one-process writers. Run under mpiexec -n N (ctest label `mpi`, N = 1..4). No solver: on grids of 37 x 23
// (spherical and Cartesian) and 41 x 1, a synthetic state whose values differ at every node (dry nodes, nodes never
// wet, nodes not reached) is written by rank 0 alone with the serial writers, then by all ranks with the block
// writers (each rank given only its local rectangle of the state) for every PX x PY layout of N blocks: frames
// (2 records, subsampling 1, 3 and 13: the last leaves some blocks without a kept node; and a resumed run's copy of
// them, copy_records), maxima (written twice),
// the Cliffs screenshots (2 records, subsampling 1 and 3) and max wave (written twice). Rank 0 reads both files back
// and compares the format, dimensions, every variable's type, shape, storage (chunking, compression, fill) and values,
// and every attribute, byte for byte. A planted bug (the local arrays read as if they had no halo) must be seen.
#include <netcdf.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "../../host/cliffs/cliffs_outputs.hpp"
#include "../../host/core/block_output.hpp"
#include "../../host/core/decomposition.hpp"
#include "../../host/core/parallel.hpp"
#include "../../host/core/solver.hpp"
#include "../../host/native/cf_outputs.hpp"

using namespace scarp;
using native::CfContext;

namespace {

constexpr double kHmin = 0.01;  // m
const double kCelmin = std::sqrt(SCARP_G * kHmin);

// A grid of nx x ny nodes with land in the north-east corner (the east end of a line).
Grid make_grid(int nx, int ny, bool spherical) {
  Grid g;
  g.nx = nx;
  g.ny = ny;
  g.spherical = spherical;
  const double d = spherical ? 0.02 : 250.0;
  for (int i = 0; i < nx; ++i) g.x.push_back((spherical ? 141.0 : 1000.0) + d * i);
  for (int j = 0; j < ny; ++j) g.y.push_back((spherical ? 37.5 : -500.0) + d * j);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double fx = i / (nx - 1.0), fy = ny > 1 ? j / (ny - 1.0) : 0.0;
      g.dep.push_back(10.0 + 2.0 * std::sin(0.7 * i + 0.3 * j) - 40.0 * std::max(0.0, 0.8 * fx + 0.6 * fy - 0.55));
    }
  return g;
}

// A whole-grid state of record `record`: every value differs from node to node and record to record; dry nodes
// (cel <= celmin) and nodes never wet (hmax <= celmin) where the ground is high.
State make_state(const Grid& g, int record) {
  State s;
  s.resize(g.size());
  const double r = record;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const size_t k = g.at(i, j);
      const double eta = 0.4 * std::sin(0.31 * i + 0.17 * j + r) + 1e-4 * static_cast<double>(k);
      const double h = std::max(0.0, eta + g.dep[k]);
      s.dep[k] = g.dep[k];
      s.cel[k] = std::sqrt(SCARP_G * h);
      s.xvel[k] = 0.2 * std::cos(0.23 * i - 0.41 * j) + 1e-5 * static_cast<double>(k) + 0.1 * r;
      s.yvel[k] = -0.3 * std::sin(0.19 * i * j + r) - 2e-5 * static_cast<double>(k);
      s.hmax[k] = g.dep[k] < -6.0 ? 0.0 : s.cel[k] + 0.5 + 0.01 * std::sin(1.0 * k) + r;
      s.velmax[k] = s.xvel[k] * s.xvel[k] + s.yvel[k] * s.yvel[k] + 0.01 * r;
    }
  return s;
}

// First-arrival times: NaN where not reached.
std::vector<double> make_arrival(const Grid& g, int record) {
  std::vector<double> a(g.size());
  for (size_t k = 0; k < g.size(); ++k) a[k] = (k % 7 == 3) ? NAN : 10.0 * static_cast<double>(k) + 0.25 + record;
  return a;
}

// The local rectangle of a whole-grid array: what a rank holds.
std::vector<double> local_part(const std::vector<double>& whole, const Grid& g, const NodeRect& r) {
  std::vector<double> v;
  for (int j = r.j0; j < r.j0 + r.ny; ++j)
    for (int i = r.i0; i < r.i0 + r.nx; ++i) v.push_back(whole[g.at(i, j)]);
  return v;
}
State local_part(const State& s, const Grid& g, const NodeRect& r) {
  State l;
  l.dep = local_part(s.dep, g, r);
  l.cel = local_part(s.cel, g, r);
  l.xvel = local_part(s.xvel, g, r);
  l.yvel = local_part(s.yvel, g, r);
  l.hmax = local_part(s.hmax, g, r);
  l.velmax = local_part(s.velmax, g, r);
  return l;
}

const long kSubsamples[][2] = {{1, 1}, {3, 3}, {13, 13}};
const long kCliffsSubsamples[][2] = {{1, 1}, {3, 3}};

CfContext context(const std::string& history) {
  CfContext cf;
  cf.event_start = "2011-03-11 05:46:18";
  cf.title = "parallel output test";
  cf.history = history;
  cf.case_file = "none.toml";
  cf.deflate_level = 4;
  return cf;
}

// Every file of one grid, written by the serial writers (block null, whole state) or the block writers (local
// states, on every rank). Returns the file paths, in a fixed order.
std::vector<std::string> write_all(const std::string& prefix, const Grid& g, const BlockExchange* block) {
  std::vector<std::string> files;
  // Block mode: each rank's clock-dependent history differs; rank 0's must be written.
  const CfContext cf = context(block ? fmt::format("history of rank {}", block->rank()) : "history of rank 0");
  const NodeRect whole{0, 0, g.nx, g.ny};
  const NodeRect local = block ? block->local() : whole;
  State states[2];
  std::vector<double> arrivals[2];
  for (int r = 0; r < 2; ++r) {
    states[r] = local_part(make_state(g, r), g, local);
    arrivals[r] = local_part(make_arrival(g, r), g, local);
  }
  for (const auto& sub : kSubsamples) {
    files.push_back(fmt::format("{}_frames_{}x{}.nc", prefix, sub[0], sub[1]));
    native::CfFramesWriter w(files.back(), g, {"eta", "u", "v"}, sub[0], sub[1], cf, block);
    for (int r = 0; r < 2; ++r) w.write(100.0 * r + 0.5, states[r], kCelmin, 1e9 + 12345.678 * r);
    w.close();
    // A resumed run's frames file: its records copied from the one just written.
    const std::string earlier = files.back();
    files.push_back(fmt::format("{}_frames_{}x{}_resumed.nc", prefix, sub[0], sub[1]));
    native::CfFramesWriter resumed(files.back(), g, {"eta", "u", "v"}, sub[0], sub[1], cf, block);
    resumed.copy_records(earlier, 2);
    resumed.close();
  }
  files.push_back(prefix + "_maxima.nc");
  {
    native::CfMaximaWriter w(files.back(), g, 0.05, cf, block);
    for (int r = 0; r < 2; ++r) w.write(states[r], kCelmin, arrivals[r]);
    w.close();
  }
  for (const auto& sub : kCliffsSubsamples) {
    const std::string out = fmt::format("{}_cliffs_{}x{}", prefix, sub[0], sub[1]);
    CliffsScreenshotWriter w(out, g, sub[0], sub[1], block);
    for (int r = 0; r < 2; ++r) w.write(60.0 * r, states[r], kCelmin);
    for (const auto& f : w.files()) files.push_back(f);
  }
  {
    CliffsMaxwaveWriter w(prefix + "_cliffs", g, block);
    for (int r = 0; r < 2; ++r) w.write(states[r], states[r].dep, kCelmin);
    files.push_back(w.file());
  }
  return files;
}

// ---- Reading back -----------------------------------------------------------------------------------------

struct Reader {
  int id = -1;
  std::string path;
  explicit Reader(const std::string& p) : path(p) {
    if (nc_open(p.c_str(), NC_NOWRITE, &id) != NC_NOERR) throw Error(p + ": cannot open");
  }
  ~Reader() { nc_close(id); }
  void check(int status, const std::string& what) const {
    if (status != NC_NOERR) throw Error(path + ": " + what + ": " + nc_strerror(status));
  }
  size_t type_size(nc_type t) const {
    size_t n = 0;
    check(nc_inq_type(id, t, nullptr, &n), "type size");
    return n;
  }
};

// The bytes of attribute number a of variable v (NC_GLOBAL for the file's), with its name and type first.
std::string attribute_bytes(const Reader& f, int v, int a) {
  char name[NC_MAX_NAME + 1] = {0};
  f.check(nc_inq_attname(f.id, v, a, name), "attribute name");
  nc_type t = NC_NAT;
  size_t len = 0;
  f.check(nc_inq_att(f.id, v, name, &t, &len), "attribute");
  std::string bytes(len * f.type_size(t), '\0');
  if (len > 0) f.check(nc_get_att(f.id, v, name, bytes.data()), std::string("attribute ") + name);
  return fmt::format("{} type {} len {}: ", name, t, len) + bytes;
}

// What a variable is, apart from its values: name, type, dimensions, storage and attributes, as text.
std::string variable_description(const Reader& f, int v) {
  char name[NC_MAX_NAME + 1] = {0};
  nc_type t = NC_NAT;
  int nd = 0, na = 0, dims[NC_MAX_VAR_DIMS] = {0};
  f.check(nc_inq_var(f.id, v, name, &t, &nd, dims, &na), "variable");
  std::string d = fmt::format("variable '{}' type {} dims", name, t);
  for (int k = 0; k < nd; ++k) d += fmt::format(" {}", dims[k]);
  int format = 0;
  f.check(nc_inq_format(f.id, &format), "format");
  if (format == NC_FORMAT_NETCDF4) {
    int storage = 0, shuffle = 0, deflate = 0, level = 0, no_fill = 0;
    size_t chunks[NC_MAX_VAR_DIMS] = {0};
    f.check(nc_inq_var_chunking(f.id, v, &storage, chunks), "chunking");
    f.check(nc_inq_var_deflate(f.id, v, &shuffle, &deflate, &level), "deflate");
    std::string fill(f.type_size(t), '\0');
    f.check(nc_inq_var_fill(f.id, v, &no_fill, fill.data()), "fill");
    d += fmt::format(" storage {} chunks", storage);
    for (int k = 0; storage == NC_CHUNKED && k < nd; ++k) d += fmt::format(" {}", chunks[k]);
    d += fmt::format(" shuffle {} deflate {} level {} no_fill {} fill ", shuffle, deflate, level, no_fill) + fill;
  }
  for (int a = 0; a < na; ++a) d += "\n  " + attribute_bytes(f, v, a);
  return d;
}

// Variable v's values, as bytes.
std::string variable_bytes(const Reader& f, int v) {
  nc_type t = NC_NAT;
  int nd = 0, dims[NC_MAX_VAR_DIMS] = {0};
  f.check(nc_inq_var(f.id, v, nullptr, &t, &nd, dims, nullptr), "variable");
  size_t n = 1;
  for (int k = 0; k < nd; ++k) {
    size_t len = 0;
    f.check(nc_inq_dimlen(f.id, dims[k], &len), "dimension length");
    n *= len;
  }
  std::string bytes(n * f.type_size(t), '\0');
  if (n > 0) f.check(nc_get_var(f.id, v, bytes.data()), "values");
  return bytes;
}

// The file's format, dimensions, global attributes and variables (descriptions), as text.
std::string file_description(const Reader& f) {
  int format = 0, nd = 0, nv = 0, na = 0, unlimited = -1;
  f.check(nc_inq_format(f.id, &format), "format");
  f.check(nc_inq(f.id, &nd, &nv, &na, &unlimited), "inquiry");
  std::string d = fmt::format("format {} unlimited {}\n", format, unlimited);
  for (int k = 0; k < nd; ++k) {
    char name[NC_MAX_NAME + 1] = {0};
    size_t len = 0;
    f.check(nc_inq_dim(f.id, k, name, &len), "dimension");
    d += fmt::format("dimension '{}' {}\n", name, len);
  }
  for (int a = 0; a < na; ++a) d += attribute_bytes(f, NC_GLOBAL, a) + "\n";
  for (int v = 0; v < nv; ++v) d += variable_description(f, v) + "\n";
  return d;
}

// "" if the two files hold the same, else what differs first.
std::string difference(const std::string& a, const std::string& b) {
  const Reader fa(a), fb(b);
  if (file_description(fa) != file_description(fb))
    return "the metadata differ:\n" + file_description(fa) + "---\n" + file_description(fb);
  int nv = 0;
  fa.check(nc_inq_nvars(fa.id, &nv), "variables");
  for (int v = 0; v < nv; ++v) {
    const std::string va = variable_bytes(fa, v), vb = variable_bytes(fb, v);
    if (va.size() != vb.size() || std::memcmp(va.data(), vb.data(), va.size()) != 0) {
      char name[NC_MAX_NAME + 1] = {0};
      fa.check(nc_inq_varname(fa.id, v, name), "variable name");
      return fmt::format("the values of '{}' differ", name);
    }
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  ranks::init(&argc, &argv);
  const int n = ranks::size();
  int failures = 0;
  auto report = [&](bool ok, const std::string& what) {
    if (!ok) ++failures;
    if (ranks::is_root()) std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  };
  std::string dir;
  try {
    if (ranks::is_root()) {
      std::string t = (std::filesystem::temp_directory_path() / "scarp_parallel_output_XXXXXX").string();
      if (!mkdtemp(t.data())) throw Error("cannot create a temporary directory");
      dir = t;
    }
    ranks::broadcast(dir);
    struct Named {
      std::string name;
      Grid grid;
    };
    const Named grids[] = {{"spherical_37x23", make_grid(37, 23, true)},
                           {"cartesian_37x23", make_grid(37, 23, false)},
                           {"line_41x1", make_grid(41, 1, false)}};
    for (const auto& [name, g] : grids) {
      std::vector<std::string> ref;
      if (ranks::is_root()) ref = write_all(dir + "/serial_" + name, g, nullptr);
      // Every layout of n blocks, then (n > 1) the planted bug on the first layout that has a halo.
      std::vector<BlockLayout> layouts;
      for (int px = 1; px <= n; ++px)
        if (n % px == 0 && layout_problem(BlockLayout{g.nx, g.ny, px, n / px}, n, name).empty())
          layouts.push_back(BlockLayout{g.nx, g.ny, px, n / px});
      const size_t checks = layouts.size() + (n > 1 ? 1 : 0);
      for (size_t c = 0; c < checks; ++c) {
        const bool planted = c == layouts.size();
        const BlockLayout& l = layouts[planted ? 0 : c];
        const BlockExchange block(l, ranks::rank());
        OutputBlock::planted_halo_offset_ignored = planted;
        const std::string prefix = dir + fmt::format("/blocks_{}_{}{}", name, l.text(), planted ? "_planted" : "");
        const std::vector<std::string> got = write_all(prefix, g, &block);
        OutputBlock::planted_halo_offset_ignored = false;
        ranks::barrier();  // every block written and closed
        if (!ranks::is_root()) continue;
        for (size_t k = 0; k < ref.size(); ++k) {
          const std::string file = std::filesystem::path(ref[k]).filename().string().substr(7);  // past "serial_"
          const std::string diff = difference(ref[k], got[k]);
          if (planted)
            report(diff.rfind("the values", 0) == 0,
                   fmt::format("{} on {} blocks with the halo offset ignored: {}", file, l.text(),
                               diff.empty() ? "NOT SEEN" : diff + " (as they must)"));
          else
            report(diff.empty(), fmt::format("{} on {} blocks: {}", file, l.text(),
                                             diff.empty() ? "the same as one process" : diff));
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: %s\n", ranks::rank(), e.what());
    ranks::abort(1);
  }
  const bool failed = ranks::any(failures > 0);
  if (ranks::is_root() && !failed) std::filesystem::remove_all(dir);  // kept for a look when something failed
  ranks::finalize();
  return failed ? 1 : 0;
}
