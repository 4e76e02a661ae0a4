// cli.hpp — how a subcommand joins the `scarp` command line: a module adds its CLI11 subcommand and the
// action to run when it was chosen. Actions return the exit status and throw scarp::Error on bad input.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "../backends/backend.hpp"

namespace scarp {

struct CommandRegistry {
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  void add(CLI::App* sub, std::function<int()> action) { actions.emplace_back(sub, std::move(action)); }
};

// Options every run-like command shares.
struct CommonOptions {
  std::string backend = "openmp";  // --backend, or the SCARP_BACKEND environment variable
  BackendOptions backend_options;  // --device (OpenCL), or SCARP_OPENCL_DEVICE
  std::string dump_dir;            // --dump-dir: every field after every pass, for tracing divergences
  std::string dump_steps;          // --dump-steps FIRST:LAST: only these time steps are dumped
  bool quiet = false;              // --quiet: no progress line
  bool profile = false;            // --profile: per-phase timer table at the end
};

// Adds --backend, --device, --quiet and --profile to a subcommand.
void add_common_options(CLI::App* sub, CommonOptions& common);
// Adds --dump-dir and --dump-steps (host/pass_dump.hpp) to a subcommand that runs a case.
void add_dump_options(CLI::App* sub, CommonOptions& common);

// Module registrations, called once by main (host/native/commands.cpp, host/tools/commands.cpp).
void register_native_commands(CLI::App& app, CommandRegistry& reg, CommonOptions& common);
void register_tool_commands(CLI::App& app, CommandRegistry& reg, CommonOptions& common);

}  // namespace scarp
