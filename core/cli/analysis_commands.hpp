// The analysis commands of the blocksim CLI: linearize and trim (blocksim/linearize.hpp,
// blocksim/trim.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace blocksim::cli {

// Adds the commands to `app`. After app.parse(), the returned function runs the one chosen and
// returns its exit code (0 ok, 1 a trim that did not converge), or -1 when none was chosen;
// blocksim::Error (bad input) propagates.
std::function<int()> add_analysis_commands(CLI::App& app);

}  // namespace blocksim::cli
