// engine.cpp — the module scarp._engine: `scarp run` in-process for the Python package (python/scarp, docs/python.md).
// It only converts: a Python dict into the TOML table the case-file reader takes, the run's summary into a dict,
// and scarp's errors into scarp.Error. The run itself is native::run_case, the same code as the command line's.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "backends/error.hpp"
#include "backends/runtime.hpp"
#include "host/core/input_checks.hpp"
#include "host/native/native_run.hpp"

namespace py = pybind11;

namespace {

toml::table to_table(const py::dict& d, const std::string& where);

// Appends one Python value to `a` as a TOML node of the same kind (a bool before an int: bool is an int in
// Python). `where`: the dotted key, for the message of a value TOML cannot hold.
void append(toml::array& a, const py::handle& v, const std::string& where) {
  if (py::isinstance<py::bool_>(v)) return void(a.push_back(v.cast<bool>()));
  if (py::isinstance<py::int_>(v)) return void(a.push_back(v.cast<int64_t>()));
  if (py::isinstance<py::float_>(v)) return void(a.push_back(v.cast<double>()));
  if (py::isinstance<py::str>(v)) return void(a.push_back(v.cast<std::string>()));
  if (py::isinstance<py::dict>(v)) return void(a.push_back(to_table(v.cast<py::dict>(), where)));
  const py::module_ datetime = py::module_::import("datetime");
  if (py::isinstance(v, datetime.attr("datetime"))) {  // a TOML offset date-time (UTC if naive)
    const py::object utc = v.attr("tzinfo").is_none() ? py::reinterpret_borrow<py::object>(v)
                                                      : v.attr("astimezone")(datetime.attr("timezone").attr("utc"));
    const toml::date date(utc.attr("year").cast<int>(), utc.attr("month").cast<int>(), utc.attr("day").cast<int>());
    const toml::time time(utc.attr("hour").cast<int>(), utc.attr("minute").cast<int>(), utc.attr("second").cast<int>());
    return void(a.push_back(toml::date_time(date, time, toml::time_offset{})));
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array items;
    for (const py::handle& e : v) append(items, e, where);
    return void(a.push_back(std::move(items)));
  }
  throw py::type_error(fmt::format("case key '{}': a value of type {} cannot be given in a case (a number, string, "
                                   "bool, datetime, list or dict can)",
                                   where, std::string(py::str(v.get_type().attr("__name__")))));
}

// A dict with the case file's structure as a TOML table.
toml::table to_table(const py::dict& d, const std::string& where) {
  toml::table t;
  for (const auto& [k, v] : d) {
    if (!py::isinstance<py::str>(k)) throw py::type_error(fmt::format("case key '{}': keys must be strings", where));
    const std::string key = k.cast<std::string>();
    toml::array one;
    append(one, v, where.empty() ? key : where + "." + key);
    one[0].visit([&](auto& node) { t.insert_or_assign(key, std::move(node)); });
  }
  return t;
}

py::dict grid_dict(const scarp::native::GridSummary& g) {
  py::dict d;
  d["name"] = g.name;
  d["parent"] = g.parent;
  d["nx"] = g.nx;
  d["ny"] = g.ny;
  d["spherical"] = g.spherical;
  d["dt_s"] = g.dt;
  d["started"] = g.started;
  d["steps"] = g.steps;
  d["t_start_s"] = g.t_start;
  d["t_end_s"] = g.t_end;
  d["step_seconds"] = g.step_seconds;
  d["node_steps_per_second"] = g.node_steps_per_second;
  d["volume_start"] = g.volume_start;
  d["volume_end"] = g.volume_end;
  d["land_flooded"] = g.land_flooded;
  d["max_runup_m"] = g.max_runup_m;
  d["runup_x"] = g.runup_x;
  d["runup_y"] = g.runup_y;
  d["frames"] = g.frames;
  return d;
}

py::dict summary_dict(const scarp::native::RunSummary& s) {
  py::dict d;
  d["case"] = s.case_path;
  d["title"] = s.title;
  py::list grids;
  for (const auto& g : s.grids) grids.append(grid_dict(g));
  d["grids"] = grids;
  d["steps"] = s.steps;
  d["t_end_s"] = s.t_end;
  d["interrupted"] = s.interrupted;
  d["interrupt_signal"] = s.interrupt_signal;
  d["wall_seconds"] = s.wall_seconds;
  d["node_steps_per_second"] = s.node_steps_per_second;
  d["land_flooded"] = s.land_flooded;
  d["max_runup_m"] = s.max_runup_m;
  d["reference_runup_m"] = s.reference_runup_m;
  d["reference_description"] = s.reference_description;
  d["directory"] = s.directory;
  d["outputs"] = s.outputs;
  return d;
}

// The process-wide start-up of the backends (Kokkos), made at the first run and kept to the end of the process.
void start_backends() {
  static int argc = 1;
  static char name[] = "scarp";
  static char* argv[] = {name, nullptr};
  static scarp::BackendRuntime runtime(argc, argv);
}

// Runs a case: `case_path` (a file, or the name of `case_table` in messages), the overrides, the output
// directory, the backend; `progress(step, steps, t)` is called at most every 0.1 s and after the last step.
py::dict run(const std::string& case_path, std::optional<py::dict> case_table, py::dict overrides,
             const std::string& out_dir, const std::string& backend, const std::string& device, bool quiet,
             py::object progress) {
  scarp::native::RunOptions o;
  o.case_path = case_path;
  o.out_dir = out_dir;
  o.backend = backend;
  o.backend_options.device = device;
  o.quiet = quiet;
  const toml::table overrides_table = to_table(overrides, "");
  o.overrides = &overrides_table;
  std::optional<toml::table> table;
  if (case_table) {
    table = to_table(*case_table, "");
    o.case_table = &*table;
  }
  std::optional<py::error_already_set> progress_error;  // raised after the run (the run goes on without it)
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  if (!progress.is_none())
    o.on_root_step = [&](long step, long steps, double t) {
      const auto now = std::chrono::steady_clock::now();
      if (progress_error || (step < steps && now - last < std::chrono::milliseconds(100))) return;
      last = now;
      py::gil_scoped_acquire gil;
      try {
        progress(step, steps, t);
      } catch (py::error_already_set& e) {
        progress_error = std::move(e);
      }
    };
  start_backends();
  scarp::native::RunSummary s;
  {
    py::gil_scoped_release release;  // Ctrl-C reaches the run's own guard (interrupt.hpp) while it runs
    s = scarp::native::run_case(o);
  }
  if (progress_error) throw *progress_error;
  return summary_dict(s);
}

}  // namespace

PYBIND11_MODULE(_engine, m) {
  m.doc() = "scarp's engine, in-process: use scarp.run (python/scarp/runner.py)";
  static py::exception<scarp::Error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::bad_alloc&) {
      throw;  // MemoryError
    } catch (const py::builtin_exception&) {
      throw;  // TypeError and the like, as pybind11 makes them
    } catch (const std::exception& e) {  // as the command line: its error line, less "scarp: error: "
      error(scarp::printable(e.what()).c_str());
    }
  });
  m.def("run", &run, py::arg("case_path"), py::arg("case_table"), py::arg("overrides"), py::arg("out_dir"),
        py::arg("backend"), py::arg("device"), py::arg("quiet"), py::arg("progress"));
  m.attr("version") = SCARP_VERSION;
}
