// commands.cpp — native-mode subcommands (run, convert-cliffs).
#include "../cli.hpp"

namespace scarp {

void register_native_commands(CLI::App& /*app*/, CommandRegistry& /*reg*/, CommonOptions& /*common*/) {}

}  // namespace scarp
