// The design tools' commands of the blocksim CLI: stepinfo, identify, deovershoot.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace blocksim {

// Adds the commands to `app`. After app.parse(), the returned function runs the one chosen and
// returns its exit code (0 ok, 1 a failed simulation), or -1 when none of them was chosen;
// blocksim::Error (bad input) propagates.
std::function<int()> add_design_commands(CLI::App& app);

}  // namespace blocksim
