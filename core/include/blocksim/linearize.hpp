// Linearisation of a diagram around a point of a run (as Simulink's linearize with analysis
// points):
//     d(dx)/dt = A dx + B du,    dy = C dx + D du          (sample_time = 0: continuous)
//     dx[k+1] = A dx[k] + B du[k],  dy[k] = C dx[k] + D du[k]   (sample_time = Ts > 0)
// for deviations from the point. An input is a signal "block.port" used as an analysis point: a
// perturbation is added to the signal, so every block that reads it sees it. An output is a
// signal. A signal listed in `open` is cut for the analysis (a loop opening): its readers see
// the point's value plus what is injected there, and as an output it gives its driver's value,
// so inputs = outputs = open = {"pid.u"} gives the loop transfer -C(s)P(s) of a negative
// feedback loop. Exact for blocks that give partial derivatives (every built-in block),
// difference quotients for the others. Modes (a Saturation's) are those of the point and are
// held. A transport delay is refused, or replaced by a Pade approximation of order pade_order
// (its states are named "delay.pade[i]").
//
// Blocks with sample times (ZeroOrderHold, UnitDelay, DiscreteTransferFunction, a discrete Pid,
// ...) are linearised through their updates (linearize_sampled.cpp): each one's update
// z[k+1] = F(z[k], u[k]) and output y = G(z) give, about the point, the local model
//     z[k+1] = Fz z[k] + Fu u[k],   y[k] = Gz Fz z[k] + Gz Fu u[k]   (y just after hit k)
// at its period T (states that nothing reads, such as a hold's copy of its input, are dropped).
// With sample_time = Ts the continuous part (its inputs held between samples) is discretised by
// `method` (zoh: exact, [Ad Bd; 0 I] = expm([A B; 0 0] Ts)), blocks at another period are
// converted to Ts (zoh with Ts/T an integer N: [Fz Fu; 0 I]^N; otherwise d2c at T, then c2d at
// Ts), and everything is connected at the sampling instants. With sample_time = 0 every
// discrete block is converted to continuous time by `method` (zoh: [Ac Bc; 0 0] =
// logm([Fz Fu; 0 I]) / T; tustin: the inverse of the bilinear transform). The states of a
// discrete block are named "block.xd[i]" (its discrete state i). A block whose behaviour has no
// linearisation (a Memory, a Quantizer, a pole the method cannot convert) is refused, naming it.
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
  // The model's time base: 0 for a continuous model, else the period Ts of a discrete one. For
  // the states of discrete blocks dx holds z[k+1] - z[k] by their update at the point.
  double sample_time = 0;
  // How parts of another time base were converted: "zoh" or "tustin"; empty when nothing was
  // (a continuous model of a diagram without discrete blocks).
  std::string method;
};

struct LinearizeOptions {
  std::vector<std::string> open;  // signals cut for the analysis (loop openings)
  int pade_order = 0;             // transport delays: 0 refuses them, N approximates them
  bool at_start = false;          // at t_start, after the blocks' initialisation (no run)
  double sample_time = 0;         // 0: a continuous model; Ts > 0: a discrete one at period Ts
  std::string method = "zoh";     // conversions between time bases: "zoh" or "tustin"
};

// Linearises where a run of `options` ends (how.at_start: at options.t_start after the start
// instant, without integrating; with options.initial_state that is the snapshot's point).
// Throws DiagramError for unknown signals (with a "did you mean"), for a transport delay without
// pade_order, for a block that cannot be linearised (named, with a hint), ParamError for a bad
// sample_time or method, and what simulate() throws.
LinearModel linearize(const Model& model, const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs, const SimOptions& options,
                      const LinearizeOptions& how = {});

// The Pade approximation of exp(-delay s) of order n as (num, den), descending powers of s.
std::pair<std::vector<double>, std::vector<double>> pade(double delay, int n);

}  // namespace blocksim
