// Linearisation of a diagram around a point of a run (as Simulink's linearize with analysis
// points):
//     d(dx)/dt = A dx + B du,    dy = C dx + D du
// for deviations from the point. An input is a signal "block.port" used as an analysis point: a
// perturbation is added to the signal, so every block that reads it sees it. An output is a
// signal. A signal listed in `open` is cut for the analysis (a loop opening): its readers see
// the point's value plus what is injected there, and as an output it gives its driver's value,
// so inputs = outputs = open = {"pid.u"} gives the loop transfer -C(s)P(s) of a negative
// feedback loop. Exact for blocks that give partial derivatives (every built-in block),
// difference quotients for the others. Modes (a Saturation's) and discrete states are those of
// the point and are held. A transport delay is refused, or replaced by a Pade approximation of
// order pade_order (its states are named "delay.pade[i]").
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "blocksim/limits.hpp"
#include "blocksim/model.hpp"
#include "blocksim/sim_options.hpp"

namespace blocksim {

struct LinearModel {
  std::vector<std::string> states;   // "block" or "block[i]" (path inside subsystems)
  std::vector<std::string> inputs;   // "block.port" or "block.port[k]" for wide signals
  std::vector<std::string> outputs;  // likewise
  // Row-major: A is n x n, B n x m, C p x n, D p x m.
  std::vector<double> A, B, C, D;
  double t = 0;            // the operating point's time
  std::vector<double> x;   // its states
  std::vector<double> dx;  // dx/dt there (zero at an equilibrium)
  std::vector<double> u;   // the inputs' values there
  std::vector<double> y;   // the outputs' values there (an opened signal: its driver's)
};

struct LinearizeOptions {
  std::vector<std::string> open;  // signals cut for the analysis (loop openings)
  int pade_order = 0;             // transport delays: 0 refuses them, N approximates them
  bool at_start = false;          // at t_start, after the blocks' initialisation (no run)
};

// Linearises where a run of `options` ends (how.at_start: at options.t_start after the start
// instant, without integrating; with options.initial_state that is the snapshot's point).
// Throws DiagramError for unknown signals (with a "did you mean"), for a transport delay without
// pade_order, and what simulate() throws.
LinearModel linearize(const Model& model, const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs, const SimOptions& options,
                      const LinearizeOptions& how = {});

// The Pade approximation of exp(-delay s) of order n as (num, den), descending powers of s.
std::pair<std::vector<double>, std::vector<double>> pade(double delay, int n);

}  // namespace blocksim
