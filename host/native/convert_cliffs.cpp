// convert_cliffs.cpp — a Cliffs run (its arguments and parameter file) written as a `scarp run` case.
#include "convert_cliffs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>
#include <functional>

#include <fmt/format.h>

#include "../core/input_checks.hpp"
#include "../core/start_up.hpp"
#include "../cliffs/cliffs_params.hpp"
#include "../../backends/error.hpp"
#include "../core/netcdf.hpp"
#include "case_file.hpp"

namespace scarp::native {

namespace {

namespace fs = std::filesystem;

// A TOML basic string.
std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') q += '\\';
    q += ch;
  }
  return q + "\"";
}

// The first variable whose name starts with one of `prefixes` (Cliffs' rule for IC coordinates, §4.1), or "".
std::string variable_by_prefix(const NcFile& f, std::initializer_list<const char*> prefixes) {
  for (int v = 0; v < f.nvars(); ++v) {
    const std::string name = f.var_name(v);
    for (const char* p : prefixes)
      if (name.compare(0, 3, p) == 0) return name;
  }
  return "";
}

// The inline table of one Cliffs IC file: its data variable is the last one (§4.1); the coordinates are named
// where Cliffs' choice differs from the variables named like the data variable's dimensions.
std::string initial_field(const std::string& path, const std::string& relative_path) {
  NcFile f(path, NcFile::Mode::read);
  const int data = f.nvars() - 1;
  if (data < 0) throw Error(path + ": no variables");
  std::string t = "{ file = " + quoted(relative_path) + ", variable = " + quoted(f.var_name(data));
  const std::vector<int> dims = f.var_dims(data);
  if (dims.size() == 3) {
    const struct {
      const char* key;
      int dim;
      std::initializer_list<const char*> prefixes;
    } coords[] = {{"x_variable", dims[2], {"xxx", "lon"}}, {"y_variable", dims[1], {"yyy", "lat"}},
                  {"time_variable", dims[0], {"tim"}}};
    for (const auto& c : coords) {
      const std::string cliffs_choice = variable_by_prefix(f, c.prefixes);
      if (!cliffs_choice.empty() && cliffs_choice != f.dim_name(c.dim))
        t += std::string(", ") + c.key + " = " + quoted(cliffs_choice);
    }
  }
  return t + " }";
}

// One grid of the converted case: its parameter file (with Cliffs' time step, which the case keeps), its name
// and its parent (-1: the root).
struct ConvertedGrid {
  CliffsParams params;
  std::string name;
  int parent = -1;
  std::string notes;   // comment lines for the grid's table (what differs from the Cliffs run)
};

fs::path same_file_key(const std::string& path) { return fs::weakly_canonical(fs::absolute(path)); }

// The --child parameter files as grids without a parent yet; a file given twice, or the root's, is an error.
std::vector<ConvertedGrid> read_children(const CliffsParams& root, const std::vector<std::string>& child_files) {
  std::vector<ConvertedGrid> pending;
  for (const auto& f : child_files) {
    CliffsParams c = read_cliffs_params(f);
    for (const auto& other : pending)
      if (same_file_key(other.params.file) == same_file_key(f))
        throw Error(f + ": given twice with --child");
    if (same_file_key(f) == same_file_key(root.file))
      throw Error(f + ": given with --child, but it is the root's parameter file (the last argument)");
    pending.push_back({c, c.master_stem(), -1, ""});
  }
  return pending;
}

// The grid files a parameter file lists as its nested grids.
std::vector<fs::path> listed_by(const CliffsParams& p) {
  std::vector<fs::path> files;
  for (const auto& line : p.children) files.push_back(same_file_key(p.indir + line));
  return files;
}

// Sets pending[k].parent to the index in `all` (0 = the root, k + 1 = pending[k]) of the one parameter file that
// lists pending[k]'s grid; checks that every listed grid has its parameter file.
void link_parents(const std::vector<CliffsParams>& all, std::vector<ConvertedGrid>& pending) {
  const CliffsParams& root = all[0];
  for (size_t k = 0; k < pending.size(); ++k) {
    const CliffsParams& c = pending[k].params;
    const fs::path mine = same_file_key(c.indir + c.master_grid);
    int parent = -1;
    for (size_t q = 0; q < all.size(); ++q) {
      if (q == k + 1) continue;
      for (const auto& f : listed_by(all[q]))
        if (f == mine) {
          if (parent >= 0)
            throw Error(c.file + ": its grid " + c.master_grid + " is listed as a nested grid by both " +
                        all[static_cast<size_t>(parent)].file + " and " + all[q].file);
          parent = static_cast<int>(q);
        }
    }
    if (parent < 0)
      throw Error(c.file + ": its grid " + c.master_grid + " is not among the nested grids of " + root.file +
                  " or of the other --child parameter files (their lists of enclosed grids)");
    if (c.quake != root.quake)
      throw Error(c.file + ": deformation flag " + std::to_string(c.quake) + " differs from the root's (" +
                  std::to_string(root.quake) + " in " + root.file +
                  "): the case applies one [initial] deformation to every grid");
    pending[k].parent = parent;
  }
  for (size_t q = 0; q < all.size(); ++q)
    for (size_t l = 0; l < all[q].children.size(); ++l) {
      const fs::path f = listed_by(all[q])[l];
      const bool given = std::any_of(pending.begin(), pending.end(), [&](const ConvertedGrid& g) {
        return same_file_key(g.params.indir + g.params.master_grid) == f;
      });
      if (!given)
        throw Error(all[q].file + ": nested grid " + all[q].children[l] +
                    " has no parameter file: give it with --child PARAMFILE (a case computes every grid it lists)");
    }
}

// Tree order: the root, then every grid after its parent (parents as indices into the result); grid names unique.
std::vector<ConvertedGrid> tree_order(const CliffsParams& root, const std::vector<ConvertedGrid>& pending) {
  std::vector<ConvertedGrid> grids{{root, root.master_stem(), -1, ""}};
  std::vector<int> position(pending.size() + 1, -1);  // index in `grids` of all[q] (0 = root, k + 1 = pending[k])
  position[0] = 0;
  for (bool progress = true; progress;) {
    progress = false;
    for (size_t k = 0; k < pending.size(); ++k) {
      if (position[k + 1] >= 0 || position[static_cast<size_t>(pending[k].parent)] < 0) continue;
      ConvertedGrid g = pending[k];
      g.parent = position[static_cast<size_t>(pending[k].parent)];
      position[k + 1] = static_cast<int>(grids.size());
      grids.push_back(g);
      progress = true;
    }
  }
  for (size_t k = 0; k < pending.size(); ++k)
    if (position[k + 1] < 0)
      throw Error(pending[k].params.file + ": its chain of enclosing grids does not reach the root " + root.file);
  for (size_t a = 0; a < grids.size(); ++a)
    for (size_t b = a + 1; b < grids.size(); ++b)
      if (grids[a].name == grids[b].name)
        throw Error(grids[b].params.file + ": grid name \"" + grids[b].name + "\" (its file's stem) is also the name of " +
                    grids[a].params.file + "'s grid");
  return grids;
}

// The nest of a Cliffs run: the root's parameter file and those of its nested grids (any order, any depth), each
// nested grid attached to the parameter file whose list of enclosed grids names its grid file. Errors: a nested
// grid's file that no parameter file lists, or that two list; a listed grid without a parameter file; two grids
// of one name; a nested grid whose deformation flag differs from the root's (a case has one [initial]).
std::vector<ConvertedGrid> read_nest(const CliffsParams& root, const std::vector<std::string>& child_files) {
  std::vector<ConvertedGrid> pending = read_children(root, child_files);
  std::vector<CliffsParams> all{root};
  for (const auto& g : pending) all.push_back(g.params);
  link_parents(all, pending);
  std::vector<ConvertedGrid> grids = tree_order(root, pending);
  // What a nested grid's table says differs from Cliffs' run. Its time step is Cliffs' own: as in Cliffs, it need
  // not divide its parent's (docs/scheme.md §15).
  for (size_t k = 1; k < grids.size(); ++k) {
    ConvertedGrid& g = grids[k];
    if (g.params.freeze_flag == 0)
      g.notes += "# (Cliffs' freeze flag 0, stop when the feed ends: a nested grid runs to the end of the run)\n";
    const long feed_every = grids[static_cast<size_t>(g.parent)].params.bndout;
    if (feed_every != 1)  // the case feeds after every parent step; Cliffs interpolates between sparser records
      g.notes += fmt::format("# feed: Cliffs' parent writes it every {} of its steps; here it comes after every "
                             "parent step (the numbers differ from Cliffs')\n",
                             feed_every);
  }
  return grids;
}

// The [[grid]] table of one grid; physics keys where they differ from the root's [physics].
std::string grid_table(const ConvertedGrid& g, const std::vector<ConvertedGrid>& grids,
                       const std::function<std::string(const std::string&)>& relative) {
  const CliffsParams& P = g.params;
  const CliffsParams& root = grids.front().params;
  const std::string grid_path = P.indir + P.master_grid;
  // The grid, by ID as Cliffs reads it (§2.3): dims 1, 2 = x, y; variables 1, 2, 3 = x, y, depth; a 4th = zeta.
  NcFile f(grid_path, NcFile::Mode::read);
  if (f.ndims() < 2 || f.nvars() < 3)
    throw Error(grid_path + ": a Cliffs grid needs 2 dimensions and 3 variables (x, y, depth)");
  std::string t = "[[grid]]\n" + g.notes + "name = " + quoted(g.name) + "\n";
  if (g.parent >= 0) t += "parent = " + quoted(grids[static_cast<size_t>(g.parent)].name) + "\n";
  t += "file = " + quoted(relative(grid_path)) + "\n";
  t += fmt::format("time_step_s = {}\ncoordinates = {}\n", P.dt, quoted(P.spherical() ? "spherical" : "cartesian"));
  t += "x_variable = " + quoted(f.var_name(0)) + "\ny_variable = " + quoted(f.var_name(1)) + "\n";
  t += "depth_variable = " + quoted(f.var_name(2)) + "\ndepth_positive = \"down\"\n";
  if (f.nvars() > 3) t += "zeta_variable = " + quoted(f.var_name(f.nvars() - 1)) + "\n";
  if (P.itopo == 0) t += fmt::format("walls_at_depth_m = {}\n", P.dwall);
  if (g.parent >= 0) {
    if (P.min_flow_depth_m != root.min_flow_depth_m) t += fmt::format("min_flow_depth_m = {}\n", P.min_flow_depth_m);
    if (P.manning_n_squared != root.manning_n_squared) t += fmt::format("manning_n_squared = {}\n", P.manning_n_squared);
    if (P.still_sea_threshold_m != root.still_sea_threshold_m) t += fmt::format("still_sea_threshold_m = {}\n", P.still_sea_threshold_m);
  }
  return t + "\n";
}

// The arguments of the Cliffs run, as `scarp cliffs` takes them.
struct ConvertArgs {
  std::string outdir, casetitle, srcdir, bprefix, aprefix, notes;
};

ConvertArgs parse_args(const std::vector<std::string>& a) {
  if (a.size() < 5)
    throw Error("usage: scarp convert-cliffs [-o CASE.toml] [--child PARAMS]... OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 "
                "PARAMDIR/PARAMFILE [notes...]");
  ConvertArgs r;
  std::tie(r.outdir, r.casetitle) = split_at_last_slash(a[0]);
  if (r.casetitle.empty()) throw Error("argument 1 '" + a[0] + "': the case title after the last '/' is empty");
  r.srcdir = a[1];
  r.bprefix = a[2];
  r.aprefix = a[3];
  for (const auto& arg : a)
    if (arg == "--child" || arg == "-o" || arg == "--output" || arg.rfind("--child=", 0) == 0)
      throw Error("'" + arg + "' among the arguments of the Cliffs run: the options (-o, --child) go before "
                  "OUTDIR/CASETITLE");
  for (size_t k = 5; k < a.size(); ++k) r.notes += (k > 5 ? " " : "") + a[k];
  if (r.bprefix == "0" && r.aprefix == "0") throw Error("no input of any kind (BPREFIX and APREFIX are both 0)");
  return r;
}

using RelativePath = std::function<std::string(const std::string&)>;

// The comment at the top of the case, the title, [run] and [physics].
std::string head_text(const std::vector<std::string>& a, const ConvertArgs& r, const CliffsParams& P,
                      const std::vector<ConvertedGrid>& grids) {
  std::string t;
  t += "# Converted by `scarp convert-cliffs` from the Cliffs run\n";
  t += "#   scarp cliffs";
  for (const auto& arg : a) t += " " + arg;
  t += "\n";
  if (grids.size() > 1) {
    t += "# and its nested grids' runs (one case: the parents feed their children in memory, docs/case-file.md,\n"
         "# Nested grids), with the parameter files\n";
    for (size_t k = 1; k < grids.size(); ++k) t += "#   " + grids[k].params.file + "\n";
    t += "# Every grid keeps Cliffs' time step; the cadences are the root's (in its steps), the same interval of\n"
         "# simulated time on every grid.\n";
  }
  t += "# Every key is described in docs/case-file.md; paths are relative to this file.\n";
  t += "title = " + quoted(r.notes.empty() ? r.casetitle : r.casetitle + ": " + r.notes) + "\n\n";
  t += fmt::format("[run]\nsteps = {}\n\n", P.steps_total);
  t += fmt::format("[physics]\nmin_flow_depth_m = {}\nmanning_n_squared = {}\nstill_sea_threshold_m = {}\n\n", P.min_flow_depth_m,
                   P.manning_n_squared, P.still_sea_threshold_m);
  return t;
}

// [initial] from the IC files that exist, and [boundary] for the sides the master grid sweeps.
std::string inputs_text(const ConvertArgs& r, const CliffsParams& P, const RelativePath& relative) {
  std::string t;
  if (r.aprefix != "0") {
    bool any_ic = false;
    std::string section = "[initial]\n";
    const struct {
      const char* suffix;
      std::string key;
    } files[] = {{"_h.nc", P.quake == 1 ? "bottom_deformation" : "surface_deformation"},
                 {"_u.nc", "u_velocity"},
                 {"_v.nc", "v_velocity"}};
    for (const auto& f : files) {
      const std::string path = r.srcdir + r.aprefix + f.suffix;
      if (!input_file_exists(path)) {
        section += "# " + f.key + ": " + path + " not found\n";
        continue;
      }
      section += f.key + " = " + initial_field(path, relative(path)) + "\n";
      any_ic = true;
    }
    t += section + "\n";
    if (!any_ic && r.bprefix == "0")
      throw Error(r.srcdir + r.aprefix + "_{h,u,v}.nc: no initial-condition file found and no boundary input");
  }
  if (r.bprefix != "0") {
    size_t nx = 0, ny = 0;
    {
      NcFile g(P.indir + P.master_grid, NcFile::Mode::read);
      if (g.ndims() >= 2) nx = g.dim_len(0), ny = g.dim_len(1);
    }
    t += "[boundary]\n";
    for (size_t s = 0; s < kBoundarySides.size(); ++s) {
      const bool swept = s < 2 ? nx > 2 : ny > 2;
      if (swept)
        t += std::string(kBoundarySides[s]) + " = " +
             quoted(relative(r.srcdir + r.bprefix + "_" + P.master_stem() + "_" + kBoundarySides[s] + ".nc")) + "\n";
    }
    t += fmt::format("stop_when_input_ends = {}\n\n", P.freeze_flag == 0 ? "true" : "false");
  }
  return t;
}

// [output], its cadences and the gauges of every grid.
std::string outputs_text(const ConvertArgs& r, const CliffsParams& P, const std::vector<ConvertedGrid>& grids,
                         const RelativePath& relative) {
  std::string t = "[output]\ndirectory = " + quoted(relative(r.outdir + r.casetitle)) + "\n\n";
  t += fmt::format("[output.frames]\nevery_steps = {}\nsubsample_x = {}\nsubsample_y = {}\n\n", P.seaout, P.lonsub,
                   P.latsub);
  t += fmt::format("[output.maxima]\nevery_steps = {}\n", P.maxout);
  // Gauges: one cadence for every grid, in root steps; the root's, else that of the first grid with gauges,
  // as the nearest whole number of root steps to its interval.
  const ConvertedGrid* first = nullptr;
  for (const auto& g : grids)
    if (!first && !g.params.gauges.empty()) first = &g;
  if (first) {
    const long every =
        first == &grids.front()
            ? P.gout
            : std::max(1L, std::lround(static_cast<double>(first->params.gout) * first->params.dt /
                                       P.dt));  // Cliffs' interval gout x dt, in root steps
    t += fmt::format("\n[output.gauges]\nevery_steps = {}\n", every);
  }
  for (const auto& g : grids)
    for (auto [I, J] : g.params.gauges) {
      if (&g == &grids.front())
        t += fmt::format("\n[[gauge]]\nname = \"node_{}_{}\"\ni = {}\nj = {}\n", I, J, I, J);
      else
        t += fmt::format("\n[[gauge]]\nname = \"{}_node_{}_{}\"\ngrid = {}\ni = {}\nj = {}\n", g.name, I, J,
                         quoted(g.name), I, J);
    }
  return t;
}

}  // namespace

std::string convert_cliffs(const ConvertOptions& opt) {
  const ConvertArgs r = parse_args(opt.cliffs_args);
  const CliffsParams P = read_cliffs_params(opt.cliffs_args[4]);
  if (!P.children.empty() && opt.child_params.empty())
    throw Error(P.file + ": " + std::to_string(P.children.size()) +
                " nested grid(s): give the parameter file of each nested grid (at any depth) with --child "
                "PARAMFILE, and the nest becomes one case (docs/case-file.md, Nested grids)");
  const std::vector<ConvertedGrid> grids = read_nest(P, opt.child_params);
  const std::string case_path = opt.case_path.empty() ? r.casetitle + ".toml" : opt.case_path;
  const fs::path case_dir = fs::absolute(case_path).parent_path();
  // Paths relative to the case file, unless the two have nothing but the root in common.
  const RelativePath relative = [&](const std::string& p) {
    const fs::path target = fs::absolute(p).lexically_normal();
    const auto first = [](const fs::path& q) { return std::next(q.begin()) == q.end() ? fs::path() : *std::next(q.begin()); };
    if (first(target) != first(case_dir.lexically_normal())) return target.generic_string();
    return target.lexically_relative(case_dir.lexically_normal()).generic_string();
  };

  std::string t = head_text(opt.cliffs_args, r, P, grids);
  for (const auto& g : grids) t += grid_table(g, grids, relative);
  t += inputs_text(r, P, relative);
  t += outputs_text(r, P, grids, relative);

  std::ofstream out(case_path);
  if (!out) throw Error(case_path + ": cannot create the case file");
  out << t;
  out.close();
  if (!out) throw Error(case_path + ": cannot write the case file");
  return case_path;
}

}  // namespace scarp::native
