// convert_cliffs.cpp — a Cliffs run (its arguments and parameter file) written as a `scarp run` case.
#include "convert_cliffs.hpp"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "../case_setup.hpp"
#include "../cliffs_params.hpp"
#include "../error.hpp"
#include "../netcdf.hpp"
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

}  // namespace

std::string convert_cliffs(const ConvertOptions& opt) {
  const auto& a = opt.cliffs_args;
  if (a.size() < 5)
    throw Error("usage: scarp convert-cliffs [-o CASE.toml] OUTDIR/CASETITLE SRCDIR/ BPREFIX|0 APREFIX|0 "
                "PARAMDIR/PARAMFILE [notes...]");
  const auto [outdir, casetitle] = split_at_last_slash(a[0]);
  if (casetitle.empty()) throw Error("argument 1 '" + a[0] + "': the case title after the last '/' is empty");
  const std::string srcdir = a[1], bprefix = a[2], aprefix = a[3];
  std::string notes;
  for (size_t k = 5; k < a.size(); ++k) notes += (k > 5 ? " " : "") + a[k];
  if (bprefix == "0" && aprefix == "0") throw Error("no input of any kind (BPREFIX and APREFIX are both 0)");

  const CliffsParams P = read_cliffs_params(a[4]);
  if (!P.children.empty())
    throw Error(P.file + ": " + std::to_string(P.children.size()) +
                " nested grid(s): convert-cliffs converts one grid; convert each grid's parameter file on its own "
                "and join them as [[grid]] tables naming their 'parent' (docs/case-file.md, Nested grids; "
                "cases/bp09.toml is an example)");
  const std::string case_path = opt.case_path.empty() ? casetitle + ".toml" : opt.case_path;
  const fs::path case_dir = fs::absolute(case_path).parent_path();
  // Paths relative to the case file, unless the two have nothing but the root in common.
  auto relative = [&](const std::string& p) {
    const fs::path target = fs::absolute(p).lexically_normal();
    const auto first = [](const fs::path& q) { return std::next(q.begin()) == q.end() ? fs::path() : *std::next(q.begin()); };
    if (first(target) != first(case_dir.lexically_normal())) return target.generic_string();
    return target.lexically_relative(case_dir.lexically_normal()).generic_string();
  };

  // The grid, by ID as Cliffs reads it (§2.3): dims 1, 2 = x, y; variables 1, 2, 3 = x, y, depth; a 4th = zeta.
  const std::string grid_path = P.indir + P.master_grid;
  NcFile g(grid_path, NcFile::Mode::read);
  if (g.ndims() < 2 || g.nvars() < 3)
    throw Error(grid_path + ": a Cliffs grid needs 2 dimensions and 3 variables (x, y, depth)");
  const size_t nx = g.dim_len(0), ny = g.dim_len(1);

  std::string t;
  t += "# Converted by `scarp convert-cliffs` from the Cliffs run\n";
  t += "#   scarp cliffs";
  for (const auto& arg : a) t += " " + arg;
  t += "\n# Every key is described in docs/case-file.md; paths are relative to this file.\n";
  t += "title = " + quoted(notes.empty() ? casetitle : casetitle + ": " + notes) + "\n\n";
  t += fmt::format("[run]\nsteps = {}\n\n", P.steps_total);
  t += fmt::format("[physics]\nmin_flow_depth_m = {}\nmanning_n_squared = {}\nstill_sea_threshold_m = {}\n\n", P.ground,
                   P.crough, P.cuke);
  t += "[[grid]]\nname = " + quoted(P.master_stem()) + "\nfile = " + quoted(relative(grid_path)) + "\n";
  t += fmt::format("time_step_s = {}\ncoordinates = {}\n", P.dt, quoted(P.spherical() ? "spherical" : "cartesian"));
  t += "x_variable = " + quoted(g.var_name(0)) + "\ny_variable = " + quoted(g.var_name(1)) + "\n";
  t += "depth_variable = " + quoted(g.var_name(2)) + "\ndepth_positive = \"down\"\n";
  if (g.nvars() > 3) t += "zeta_variable = " + quoted(g.var_name(g.nvars() - 1)) + "\n";
  if (P.itopo == 0) t += fmt::format("walls_at_depth_m = {}\n", P.dwall);
  t += "\n";

  bool any_ic = false;
  if (aprefix != "0") {
    std::string section = "[initial]\n";
    const struct {
      const char* suffix;
      std::string key;
    } files[] = {{"_h.nc", P.quake == 1 ? "bottom_deformation" : "surface_deformation"},
                 {"_u.nc", "u_velocity"},
                 {"_v.nc", "v_velocity"}};
    for (const auto& f : files) {
      const std::string path = srcdir + aprefix + f.suffix;
      if (!fs::is_regular_file(path)) {
        section += "# " + f.key + ": " + path + " not found\n";
        continue;
      }
      section += f.key + " = " + initial_field(path, relative(path)) + "\n";
      any_ic = true;
    }
    t += section + "\n";
    if (!any_ic && bprefix == "0")
      throw Error(srcdir + aprefix + "_{h,u,v}.nc: no initial-condition file found and no boundary input");
  }
  if (bprefix != "0") {
    t += "[boundary]\n";
    for (size_t s = 0; s < kBoundarySides.size(); ++s) {
      const bool swept = s < 2 ? nx > 2 : ny > 2;
      if (swept)
        t += std::string(kBoundarySides[s]) + " = " +
             quoted(relative(srcdir + bprefix + "_" + P.master_stem() + "_" + kBoundarySides[s] + ".nc")) + "\n";
    }
    t += fmt::format("stop_when_input_ends = {}\n\n", P.freeze_flag == 0 ? "true" : "false");
  }
  t += "[output]\ndirectory = " + quoted(relative(outdir + casetitle)) + "\n\n";
  t += fmt::format("[output.frames]\nevery_steps = {}\nsubsample_x = {}\nsubsample_y = {}\n\n", P.seaout, P.lonsub,
                   P.latsub);
  t += fmt::format("[output.maxima]\nevery_steps = {}\n", P.maxout);
  if (!P.gauges.empty()) {
    t += fmt::format("\n[output.gauges]\nevery_steps = {}\n", P.gout);
    for (auto [I, J] : P.gauges) t += fmt::format("\n[[gauge]]\nname = \"node_{}_{}\"\ni = {}\nj = {}\n", I, J, I, J);
  }

  std::ofstream out(case_path);
  if (!out) throw Error(case_path + ": cannot create the case file");
  out << t;
  out.close();
  if (!out) throw Error(case_path + ": cannot write the case file");
  return case_path;
}

}  // namespace scarp::native
