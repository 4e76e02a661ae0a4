// pass_dump.cpp — writing and comparing per-pass dumps.
#include "pass_dump.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "../../backends/error.hpp"

namespace fs = std::filesystem;

namespace scarp {

PassDumper::PassDumper(const std::string& dir, int nx, int ny, long first_step, long last_step)
    : dir_(dir), nx_(nx), ny_(ny), first_step_(first_step), last_step_(last_step) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the dump directory: " + ec.message());
}

std::unique_ptr<PassDumper> attach_pass_dumper(Backend& backend, const std::string& dir, const std::string& steps,
                                               int nx, int ny) {
  if (dir.empty()) return nullptr;
  const auto [first, last] = steps.empty() ? std::pair<long, long>{1, -1} : parse_dump_steps(steps);
  auto dumper = std::make_unique<PassDumper>(dir, nx, ny, first, last);
  backend.set_pass_observer(dumper.get());
  return dumper;
}

void PassDumper::pass(Direction dir, const char* pass, const PassFields& f) {
  const long seq = seq_++, step = step_;
  if (std::strcmp(pass, "max") == 0) ++step_;  // the last pass of a time step
  if (step < first_step_ || (last_step_ >= 0 && step > last_step_)) return;
  const std::string path = fmt::format("{}/{:06d}_{}_{}.bin", dir_, seq, dir == Direction::x ? "x" : "y", pass);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path + ": cannot write the pass dump");
  const int64_t head[3] = {nx_, ny_, static_cast<int64_t>(f.line_wet.size())};
  out.write(reinterpret_cast<const char*>(head), sizeof head);
  for (const auto* a : {&f.cel, &f.xvel, &f.yvel, &f.hmax, &f.velmax, &f.front_c, &f.front_u, &f.front_v})
    out.write(reinterpret_cast<const char*>(a->data()), static_cast<std::streamsize>(a->size() * sizeof(double)));
  out.write(reinterpret_cast<const char*>(f.front_flags.data()), static_cast<std::streamsize>(f.front_flags.size()));
  out.write(reinterpret_cast<const char*>(f.line_wet.data()), static_cast<std::streamsize>(f.line_wet.size()));
  if (!out) throw Error(path + ": write failed");
}

namespace {

struct Dump {
  int64_t nx = 0, ny = 0, nlines = 0;
  std::vector<std::vector<double>> fields;  // 8 double fields
  std::vector<unsigned char> flags, line_wet;
};

Dump read_dump(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  Dump d;
  int64_t head[3];
  if (!in.read(reinterpret_cast<char*>(head), sizeof head)) throw Error(p.string() + ": not a pass dump");
  d.nx = head[0];
  d.ny = head[1];
  d.nlines = head[2];
  const size_t n = static_cast<size_t>(d.nx * d.ny);
  d.fields.assign(8, std::vector<double>(n));
  for (auto& f : d.fields) in.read(reinterpret_cast<char*>(f.data()), static_cast<std::streamsize>(n * sizeof(double)));
  d.flags.resize(n);
  d.line_wet.resize(static_cast<size_t>(d.nlines));
  in.read(reinterpret_cast<char*>(d.flags.data()), static_cast<std::streamsize>(n));
  in.read(reinterpret_cast<char*>(d.line_wet.data()), static_cast<std::streamsize>(d.nlines));
  if (!in) throw Error(p.string() + ": truncated pass dump");
  return d;
}

std::vector<std::string> dump_files(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".bin") names.push_back(e.path().filename().string());
  if (ec) throw Error(dir + ": cannot list the dump directory: " + ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

std::pair<long, long> parse_dump_steps(const std::string& text) {
  long a = 0, b = 0;
  char extra = 0;
  const int n = std::sscanf(text.c_str(), "%ld:%ld%c", &a, &b, &extra);
  if (n == 1 && text.find(':') == std::string::npos) b = a;
  else if (n != 2) a = 0;
  if (a < 1 || b < a) throw Error("--dump-steps '" + text + "': expected FIRST:LAST, time steps 1 <= FIRST <= LAST");
  return {a, b};
}

std::string first_dump_difference(const std::string& dir_a, const std::string& dir_b) {
  const auto a = dump_files(dir_a), b = dump_files(dir_b);
  const char* names[8] = {"cel", "xvel", "yvel", "hmax", "velmax", "front_c", "front_u", "front_v"};
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    if (a[k] != b[k]) return fmt::format("pass {}: the dumps list different passes ({} vs {})", k, a[k], b[k]);
    Dump da = read_dump(fs::path(dir_a) / a[k]), db = read_dump(fs::path(dir_b) / b[k]);
    if (da.nx != db.nx || da.ny != db.ny) return a[k] + ": different grid sizes";
    const bool xsweep = a[k].find("_x_") != std::string::npos;
    const bool max_pass = a[k].find("_max") != std::string::npos;  // after both sweeps: no scratch to compare
    if (!max_pass && da.line_wet != db.line_wet) return a[k] + ": different sets of wet lines";
    for (int64_t j = 0; j < da.ny; ++j)
      for (int64_t i = 0; i < da.nx; ++i) {
        const size_t n = static_cast<size_t>(j * da.nx + i);
        const bool swept = !max_pass && da.line_wet[static_cast<size_t>(xsweep ? j : i)] != 0;
        for (int f = 0; f < 8; ++f) {
          if (f >= 5 && !swept) continue;
          if (std::memcmp(&da.fields[f][n], &db.fields[f][n], sizeof(double)) != 0)
            return fmt::format("{}: first difference in {} at node (i, j) = ({}, {}) [1-based]: {:.17g} vs {:.17g}", a[k],
                               names[f], i + 1, j + 1, da.fields[f][n], db.fields[f][n]);
        }
        if (swept && da.flags[n] != db.flags[n])
          return fmt::format("{}: first difference in front flags at node ({}, {}): {} vs {}", a[k], i + 1, j + 1,
                             da.flags[n], db.flags[n]);
      }
  }
  if (a.size() != b.size()) return fmt::format("the dumps have {} and {} passes", a.size(), b.size());
  return "";
}

}  // namespace scarp
