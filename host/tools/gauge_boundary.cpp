// gauge_boundary.cpp — `scarp boundary-from-gauge` (gauge_boundary.hpp): one side's boundary file from a gauge record.
#include "gauge_boundary.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <fmt/format.h>

#include "../../backends/error.hpp"
#include "../../kernels/portable.h"
#include "../core/csv.hpp"
#include "../core/input_checks.hpp"
#include "../core/netcdf.hpp"

namespace scarp {

namespace {

// CSV: a header row naming the columns time_s, eta_m and (optional) u_m_s, in any order, then one row per record.
std::vector<GaugeSample> read_csv_record(const std::string& path, bool with_u) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the file");
  std::vector<std::string> header;
  int time_col = -1, eta_col = -1, u_col = -1;
  std::vector<GaugeSample> record;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (csv_line_skipped(line)) continue;
    const std::vector<std::string> cells = split_csv(line);
    if (header.empty()) {
      header = cells;
      for (int k = 0; k < static_cast<int>(header.size()); ++k) {
        const std::string& name = header[static_cast<size_t>(k)];
        int* col = name == "time_s" ? &time_col : name == "eta_m" ? &eta_col : name == "u_m_s" ? &u_col : nullptr;
        if (!col)
          throw Error(fmt::format("{}:{}: unknown column '{}' (the columns are time_s, eta_m and u_m_s)", path, number,
                                  name));
        *col = k;
      }
      if (time_col < 0 || eta_col < 0)
        throw Error(fmt::format("{}:{}: the header needs the columns time_s and eta_m", path, number));
      if (with_u && u_col < 0)
        throw Error(fmt::format("{}:{}: --velocity record needs a column u_m_s", path, number));
      continue;
    }
    if (cells.size() != header.size())
      throw Error(fmt::format("{}:{}: {} values for {} columns", path, number, cells.size(), header.size()));
    auto number_at = [&](int col) {
      const std::optional<double> v = csv_number(cells[static_cast<size_t>(col)]);
      if (!v)
        throw Error(fmt::format("{}:{}: '{}' = \"{}\" is not a finite number", path, number,
                                header[static_cast<size_t>(col)], cells[static_cast<size_t>(col)]));
      return *v;
    };
    record.push_back({number_at(time_col), number_at(eta_col), with_u ? number_at(u_col) : 0.0});
  }
  if (header.empty()) throw Error(path + ": the file has no header row");
  return record;
}

// NetCDF: the variable `time` (or standard_name time), the eta variable (named, else `eta`, else the only other
// 1-D variable along time) and with --velocity record the variable `u`.
std::vector<GaugeSample> read_netcdf_record(const std::string& path, const std::string& variable, bool with_u) {
  NcFile f(path, NcFile::Mode::read);
  int t_id = f.find_var("time");
  for (int v = 0; v < f.nvars() && t_id < 0; ++v)
    if (f.att_text(v, "standard_name") == "time") t_id = v;
  if (t_id < 0 || f.var_dims(t_id).size() != 1)
    throw Error(path + ": no 1-D variable 'time' (or with standard_name time): the record times, s");
  const std::vector<int> along = f.var_dims(t_id);
  int eta_id = variable.empty() ? f.find_var("eta") : f.find_var(variable);
  if (!variable.empty() && eta_id < 0) throw Error(path + ": no variable '" + variable + "' (--variable)");
  if (eta_id < 0) {
    for (int v = 0; v < f.nvars(); ++v) {
      if (v == t_id || f.var_dims(v) != along || f.var_name(v) == "u") continue;
      if (eta_id >= 0) throw Error(path + ": several 1-D variables along time: name the elevation with --variable");
      eta_id = v;
    }
  }
  if (eta_id < 0 || f.var_dims(eta_id) != along)
    throw Error(path + ": no elevation variable along '" + f.dim_name(along[0]) + "' (name it with --variable)");
  const int u_id = with_u ? f.find_var("u") : -1;
  if (with_u && (u_id < 0 || f.var_dims(u_id) != along))
    throw Error(path + ": --velocity record needs a variable 'u' along '" + f.dim_name(along[0]) + "'");
  const std::vector<double> t = f.read_double(t_id), eta = f.read_double(eta_id);
  const std::vector<double> u = with_u ? f.read_double(u_id) : std::vector<double>(t.size(), 0.0);
  std::vector<GaugeSample> record;
  for (size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(eta[k]) || !std::isfinite(u[k]))
      throw Error(fmt::format("{}: record {} is not finite (time {}, eta {}, u {})", path, k + 1, t[k], eta[k], u[k]));
    record.push_back({t[k], eta[k], u[k]});
  }
  return record;
}

void check_options(const GaugeBoundaryOptions& o) {
  if (o.side != "west" && o.side != "east" && o.side != "south" && o.side != "north")
    throw Error("boundary-from-gauge: --side must be west, east, south or north, not '" + o.side + "'");
  if (!(o.depth_m > 0) || !std::isfinite(o.depth_m))
    throw Error(fmt::format("boundary-from-gauge: --depth {} must be a still-water depth > 0 m", o.depth_m));
  if (o.points < 1) throw Error(fmt::format("boundary-from-gauge: --points {} must be >= 1", o.points));
  if (o.velocity != "simple-wave" && o.velocity != "record")
    throw Error("boundary-from-gauge: --velocity must be simple-wave or record, not '" + o.velocity + "'");
  if (!input_file_exists(o.record)) throw Error(o.record + ": cannot find the file");
}

// vals(tim, uvq, pnt) and time(tim), dimensions defined in Cliffs' order (pnt, uvq, tim) so that `scarp cliffs`
// reads the file too; CF attributes say what each is.
void write_side_file(const GaugeBoundaryOptions& o, const std::vector<GaugeSample>& record) {
  NcFile f(o.output, NcFile::Mode::create_classic);
  const size_t np = static_cast<size_t>(o.points), nt = record.size();
  const int dp = f.def_dim("pnt", np), dc = f.def_dim("uvq", 3), dt = f.def_dim("tim", 0);
  const int vv = f.def_var("vals", NC_DOUBLE, {dt, dc, dp}), vt = f.def_var("time", NC_DOUBLE, {dt});
  f.put_att(vv, "long_name", "u (east, m s-1), v (north, m s-1) and eta (m) at each node of the " + o.side + " side");
  f.put_att(vt, "standard_name", "time");
  f.put_att(vt, "units", "s");
  f.put_att(NC_GLOBAL, "source", fmt::format("scarp boundary-from-gauge {} --side {} --depth {} --velocity {}",
                                             o.record, o.side, o.depth_m, o.velocity));
  f.enddef();
  // Inwards: +x across the west side, -x across the east side, +y across the south side, -y across the north side.
  const int along = o.side == "west" || o.side == "east" ? 0 : 1;
  const double sign = o.side == "west" || o.side == "south" ? 1.0 : -1.0;
  std::vector<double> vals(3 * np), times;
  for (size_t r = 0; r < nt; ++r) {
    for (size_t p = 0; p < np; ++p) {
      vals[static_cast<size_t>(along) * np + p] = sign * record[r].u_in;
      vals[static_cast<size_t>(1 - along) * np + p] = 0.0;
      vals[2 * np + p] = record[r].eta;
    }
    f.write_double(vv, {r, 0, 0}, {1, 3, np}, vals.data());
    times.push_back(record[r].t);
  }
  f.write_double(vt, {0}, {nt}, times.data());
}

}  // namespace

double simple_wave_velocity(double eta_m, double depth_m) {
  return 2.0 * (std::sqrt(SCARP_G * (depth_m + eta_m)) - std::sqrt(SCARP_G * depth_m));
}

std::vector<GaugeSample> read_gauge_record(const GaugeBoundaryOptions& o) {
  const bool with_u = o.velocity == "record";
  const bool csv = o.record.size() >= 4 && o.record.compare(o.record.size() - 4, 4, ".csv") == 0;
  std::vector<GaugeSample> record =
      csv ? read_csv_record(o.record, with_u) : read_netcdf_record(o.record, o.variable, with_u);
  if (record.size() < 2)
    throw Error(fmt::format("{}: {} records: a boundary input needs 2 or more", o.record, record.size()));
  for (size_t k = 1; k < record.size(); ++k)
    if (!(record[k].t > record[k - 1].t))
      throw Error(fmt::format("{}: time is not increasing at record {} ({} s after {} s)", o.record, k + 1, record[k].t,
                              record[k - 1].t));
  return record;
}

std::vector<GaugeSample> run_boundary_from_gauge(const GaugeBoundaryOptions& o) {
  check_options(o);
  std::vector<GaugeSample> record = read_gauge_record(o);
  for (size_t k = 0; k < record.size(); ++k) {
    if (!(o.depth_m + record[k].eta > 0))
      throw Error(fmt::format("{}: record {} (t = {} s): eta = {} m dries the side (depth {} m)", o.record, k + 1,
                              record[k].t, record[k].eta, o.depth_m));
    if (o.velocity == "simple-wave") record[k].u_in = simple_wave_velocity(record[k].eta, o.depth_m);
  }
  try {
    write_side_file(o, record);
  } catch (...) {
    std::remove(o.output.c_str());
    throw;
  }
  if (!o.quiet)
    fmt::print("boundary-from-gauge: {} records from t = {} to {} s, {} side of {} node{} in {} m of water ({} "
               "velocity) -> {}\n",
               record.size(), record.front().t, record.back().t, o.side, o.points, o.points > 1 ? "s" : "", o.depth_m,
               o.velocity, o.output);
  return record;
}

}  // namespace scarp
