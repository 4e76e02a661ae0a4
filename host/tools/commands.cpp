// commands.cpp — the companion tools' subcommands (smooth-depth, boundary-from-sea).
#include "../cli.hpp"

namespace scarp {

void register_tool_commands(CLI::App& /*app*/, CommandRegistry& /*reg*/, CommonOptions& /*common*/) {}

}  // namespace scarp
