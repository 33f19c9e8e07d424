// Linearisation of a diagram around a point of a run (as Simulink's linearize with analysis
// points):
//     d(dx)/dt = A dx + B du,    dy = C dx + D du
// for deviations from the point. An input is a signal "block.port" opened as an analysis point:
// a perturbation is added to the signal, so every block that reads it sees it. An output is a
// signal. Exact for blocks that give partial derivatives (every built-in block), difference
// quotients for the others. Modes (a Saturation's) and discrete states are those of the point
// and are held; a transport delay has no finite-dimensional linearisation and is refused.
#pragma once

#include <string>
#include <vector>

#include "blocksim/model.hpp"
#include "blocksim/sim_options.hpp"

namespace blocksim {

struct LinearModel {
  std::vector<std::string> states;   // "block" or "block[i]" (path inside subsystems)
  std::vector<std::string> inputs;   // "block.port" or "block.port[k]" for wide signals
  std::vector<std::string> outputs;  // likewise
  // Row-major: A is n x n, B n x m, C p x n, D p x m.
  std::vector<double> A, B, C, D;
  double t = 0;           // the operating point's time
  std::vector<double> x;  // and states
};

// Linearises where a run of `options` ends (at_start: at options.t_start after the blocks'
// initialisation, without integrating). Throws DiagramError for unknown signals (with a "did you
// mean"), for a transport delay, and what simulate() throws.
LinearModel linearize(const Model& model, const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs, const SimOptions& options,
                      bool at_start = false);

}  // namespace blocksim
