// The ensemble's command of the blocksim CLI: sweep (parameter grids, Monte Carlo, case tables).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace blocksim {

// Adds the command to `app`. After app.parse(), the returned function runs it when it was chosen
// and returns its exit code (0 every case ok, 1 some failed, 130 interrupted), or -1 when it was
// not chosen; blocksim::Error (bad input) propagates.
std::function<int()> add_sweep_command(CLI::App& app);

}  // namespace blocksim
