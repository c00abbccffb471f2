#pragma once
// `play`: re-publishes the CDR bytes of an MCAP recording on their DDS topics.
#include <CLI/CLI.hpp>

namespace pf::bag {

// Registers `play FILE [--rate X] [--topics REGEX] [--start-offset S] [--loop] [--domain N]
// [--vehicle ID] [--lockstep-controller --commands-out FILE]` on `app`. The subcommand runs from
// its CLI11 callback; a failure prints one line "pf-bag play: error: ..." and is raised as
// CLI::RuntimeError(exit code), which app.exit() turns into the process exit code.
void add_play_command(CLI::App& app);

}  // namespace pf::bag
