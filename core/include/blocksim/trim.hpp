// Trim: an operating point of a diagram, where every derivative takes its requested value (0
// unless options.derivatives says otherwise), chosen outputs hit targets and every free signal
// is what its driver computes (as Simulink's trim / findop):
//     find x (every continuous state) and u (the free signals) such that
//         dx/dt = f(t0, x, u) = d          (d_i = 0, or the requested derivative of state i)
//         y_i(t0, x, u)       = target_i
//         g_j(t0, x, u)       = u_j        (g_j: what the driver of free signal j computes)
// at t0 = options.t_start after the start instant (modes set from the trial states). A free
// signal "block.port" is held at a trial value u_j while trimming (its loop is open there); the
// last equations close it again: the driver's states are solved so that it computes u_j (a PI's
// integrator such that its output is the trimmed value), so a run from the point starts there.
// In two phases: first f = d and the targets (the free signals' drivers ignored), then all
// equations from that point; when the second phase cannot meet them (a driver whose output
// depends on no state, a singular point), the first phase's point is kept and `inconsistent`
// names the free signals whose drivers compute something else there.
// Each phase: a damped Gauss-Newton iteration with a backtracking line search on the residual,
// each equation scaled by the size of its terms, from the initial states (or options.x0, or
// options.initial_state) and the free signals' values there; the step is the minimum-norm
// least-squares one, so unknowns that no equation determines keep their starting values and
// redundant equations are fine. The Jacobian is the linearisation's [A B; C D], exact for
// blocks with partials. Finally every result is checked as a run from operating_point starts
// (the free signals computed by their drivers, not held): dx/dt there (start_dx) must be d to
// the tolerance, or ok is false and the message names the largest offending derivative and the
// free signal that jumps most. Dense, O(n^3) per iteration: (equations x unknowns) up to
// kMaxTrimEntries (about 2000 states, a few seconds per iteration); larger models are refused
// before any work. Ctrl-C (SimOptions::interrupt) and SimOptions::timeout are polled at every
// trial point.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blocksim/model.hpp"
#include "blocksim/sim_options.hpp"
#include "blocksim/snapshot.hpp"

namespace blocksim {

inline constexpr std::size_t kMaxTrimEntries = 4'000'000;

struct TrimOptions {
  std::vector<std::pair<std::string, double>> targets;  // signal "block.port" -> value
  std::vector<std::string> free;                        // signals whose values are unknowns
  // State "block" (one state) or "block[i]" (as TrimResult::states) -> dx/dt; others: 0.
  std::vector<std::pair<std::string, double>> derivatives;
  double tolerance = 1e-10;  // on every equation, relative to the size of its terms
  int max_iterations = 100;
};

struct TrimResult {
  bool ok = false;
  std::string message;  // what happened: converged, or why not
  int iterations = 0;
  std::vector<std::string> states;  // "block" or "block[i]"
  std::vector<double> x;
  std::vector<std::string> free;  // the free signals' elements
  std::vector<double> u;
  // One per equation: "d(block[i])/dt = 0" (or the requested value), then "block.port = value"
  // per target element, then "block.port = its driver's output" per free element.
  std::vector<std::string> equations;
  std::vector<double> residuals;   // unscaled
  std::vector<std::string> unmet;  // the equations beyond the tolerance (when !ok)
  double residual = 0.0;           // the largest scaled residual
  // The free signals whose drivers could not be made to compute the held value, each with why:
  // "pi.u: held at 733 but block "pi" (PID) computes 0 there; ...".
  std::vector<std::string> inconsistent;
  // dx/dt as a run from operating_point starts (the free signals computed by their drivers).
  std::vector<double> start_dx;
  // The state at the point (the start instant at x): simulate from it with
  // SimOptions::initial_state (the free signals are then computed by their drivers again).
  std::shared_ptr<const Snapshot> operating_point;
};

// Throws DiagramError for unknown signals or states and transport delays (an equilibrium passes a
// delay's input through: trim a variant without it); ParamError for bad options. A target that
// cannot be reached is no exception: ok is false and `unmet` names the equations.
TrimResult trim(const Model& model, const TrimOptions& trim, const SimOptions& options);

}  // namespace blocksim
