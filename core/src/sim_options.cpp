// The simulation settings' table and everything derived from it: parsing, checking, saving
// (the loader, the saver, describe and the Python module use these, never a list of their own).
#include "blocksim/sim_options.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace blocksim {

const ParamTable<SimOptions>& sim_option_table() {
  using S = SimOptions;
  static const auto t =
      ParamTable<S>()
          .number("t_start", &S::t_start, "s", "start time")
          .number("t_end", &S::t_end, "s", "final time; must be > t_start")
          .choice("solver", &S::method,
                  "bdf: BDF with Newton (stiff); adams: Adams-Moulton (non-stiff)",
                  {{"bdf", Method::Bdf}, {"adams", Method::Adams}})
          .choice("linear_solver", &S::linear_solver,
                  "Newton's linear solver: dense LU; band LU over the Jacobian's band; sparse: "
                  "KLU over the Jacobian's pattern (which the blocks declare); auto: dense below "
                  "16 states, below 64 unless the band needs under a quarter of its storage, or "
                  "above a quarter filled, otherwise band when the band holds at "
                  "most 4 times the pattern's entries, sparse when not",
                  {{"auto", LinearSolver::Auto},
                   {"dense", LinearSolver::Dense},
                   {"band", LinearSolver::Band},
                   {"sparse", LinearSolver::Sparse}})
          .choice("jacobian", &S::jacobian,
                  "Newton's Jacobian: assembled from the blocks' partial derivatives along the "
                  "schedule (difference quotients, a few per Jacobian, for blocks that give "
                  "none); difference_quotient: CVODE's own, one right-hand side per state "
                  "(dense and band only)",
                  {{"assembled", JacobianMethod::Assembled},
                   {"difference_quotient", JacobianMethod::DifferenceQuotient}})
          .choice("algebraic_loops", &S::algebraic_loops,
                  "outputs that feed through to each other in a cycle: error: refused when the "
                  "model is compiled, naming the loop; solve: each loop is torn at a few signals "
                  "and solved at every evaluation by a damped Newton iteration on their values "
                  "(warm-started from the last solution; a loop that does not converge stops "
                  "the run, naming its ports)",
                  {{"error", AlgebraicLoops::Error}, {"solve", AlgebraicLoops::Solve}})
          .number("rtol", &S::rtol, "", "relative tolerance", check::open_interval(0, 1))
          .number("atol", &S::atol, "",
                  "absolute tolerance; 0 is a pure relative tolerance, which CVODE refuses once "
                  "a state is exactly 0",
                  check::nonnegative())
          .number("max_step", &S::max_step, "s",
                  "largest solver step; auto: (t_end - t_start) / 50, as Simulink's; 0: "
                  "unlimited (blocks may still limit it)",
                  check::automatic(check::nonnegative()))
          .number("initial_step", &S::initial_step, "s", "first solver step; 0: chosen by CVODE",
                  check::nonnegative())
          .integer("max_steps", &S::max_steps, "", "internal solver steps in the whole run",
                   check::at_least(1))
          .number("output_step", &S::output_step, "s",
                  "log every output_step from t_start (and at t_end); 0: no grid",
                  check::nonnegative())
          .vector("output_times", &S::output_times, "s",
                  "log at these times (within [t_start, t_end]) instead of a grid")
          .boolean("log_steps", &S::log_steps, "also log at every internal solver step")
          .boolean("log_events", &S::log_events, "also log just before and after every event")
          .strings("log", &S::log,
                   "signals to log: \"block.port\" or \"block\" (all its outputs); empty: all")
          .integer("max_consecutive_events", &S::max_consecutive_events, "",
                   "chattering guard: this many events in a row, each less than min_event_gap "
                   "after the previous, stop the run",
                   check::at_least(1))
          .number("min_event_gap", &S::min_event_gap, "",
                  "events closer than this (relative to max(1, |t|)) count as consecutive for "
                  "the chattering guard",
                  check::nonnegative())
          .integer("zeno_events", &S::zeno_events, "",
                   "Zeno guard (docs/events.md): events of one zero crossing whose gaps shrink "
                   "by a constant ratio accumulate at a finite time; at least this many, with "
                   "gaps shrunk to zeno_shrink of the first, stop the run, naming the block and "
                   "that time; 0: off",
                   check::at_least(0))
          .number("zeno_max_ratio", &S::zeno_max_ratio, "",
                  "Zeno guard: the largest ratio of successive gaps that counts as shrinking "
                  "(periodic events have 1)",
                  check::open_interval(0, 1))
          .number("zeno_shrink", &S::zeno_shrink, "",
                  "Zeno guard: accumulating events stop the run once their gap is this fraction "
                  "of the first gap of the shrinking sequence",
                  check::open_interval(0, 1))
          .integer("max_samples", &S::max_samples, "",
                   "most rows a run logs (memory cap; the output grid is checked before the run)",
                   check::at_least(1))
          .number("timeout", &S::timeout, "s", "wall-clock budget; 0: none", check::nonnegative());
  return t;
}

SimOptions sim_options_from_json(const Json& s, SimOptions o) {
  if (!s.is_object()) throw ParamError("simulation", "settings must be an object");
  try {
    apply_params(sim_option_table().specs(), s, &o);
  } catch (ParamError& e) {
    e.add_context("simulation");  // the loader reports detail() at /simulation/<name> instead
    throw;
  }
  return o;
}

Json sim_options_to_json(const SimOptions& o) { return sim_option_table().changed_to_json(o); }

namespace {

std::string fmt_count(double n) {  // exact below a million, else three digits (1e13 samples)
  return n < 1e6 ? std::to_string(static_cast<long>(n)) : format_number(n, 3);
}

[[noreturn]] void fail(const std::string& name, const std::string& what, const std::string& hint) {
  ParamError e(name, what, hint);
  e.add_context("simulation");
  throw e;
}

}  // namespace

void check_sim_options(const SimOptions& o) {
  try {
    sim_option_table().check(o);
  } catch (ParamError& e) {
    e.add_context("simulation");
    throw;
  }
  if (!(o.t_end > o.t_start))
    fail("t_end",
         "must be > t_start = " + format_number(o.t_start) + ", got " + format_number(o.t_end), "");
  // Below these the solver's own arithmetic fails (its step sizes squared underflow; t_end
  // within rounding of t_start): a located error instead of CVODE's "tstop is behind t".
  const double span = o.t_end - o.t_start,
               scale = std::max(std::fabs(o.t_start), std::fabs(o.t_end));
  if (span < 1e-150 || span < 1e3 * std::numeric_limits<double>::epsilon() * scale)
    fail("t_end",
         "the run [" + format_number(o.t_start) + ", " + format_number(o.t_end) +
             "] is too short for the solver (at least 1e-150 s and 2.2e-13 of |t|)",
         "give a longer interval, or rescale time");
  if (o.zeno_events > 0 && o.zeno_events < 4)
    fail("zeno_events",
         "must be 0 (off) or at least 4 (two ratios of gaps), got " + std::to_string(o.zeno_events),
         "");
  if (o.linear_solver == LinearSolver::Sparse && o.jacobian == JacobianMethod::DifferenceQuotient)
    fail("linear_solver",
         "sparse needs the assembled Jacobian (CVODE's difference quotients fill only dense and "
         "band matrices)",
         "set jacobian to \"assembled\" or linear_solver to \"band\"");
  const double n = output_sample_count(o), cap = static_cast<double>(o.max_samples);
  if (n <= cap) return;
  if (o.output_times.empty())
    fail("output_step",
         format_number(o.output_step) + " over [" + format_number(o.t_start) + ", " +
             format_number(o.t_end) + "] gives " + fmt_count(n) +
             " samples, more than max_samples = " + fmt_count(cap),
         "raise max_samples or output_step");
  fail("output_times", fmt_count(n) + " times, more than max_samples = " + fmt_count(cap),
       "raise max_samples or give fewer times");
}

double max_step_limit(const SimOptions& o) {
  return o.max_step == kAutomatic ? (o.t_end - o.t_start) / 50.0 : o.max_step;
}

double output_sample_count(const SimOptions& o) {
  if (!o.output_times.empty()) return static_cast<double>(o.output_times.size());
  if (!(o.output_step > 0)) return 0.0;
  // The grid of the output logger, counted in double: k = 0..n, plus t_end when it is not on it.
  const double n = std::floor((o.t_end - o.t_start) / o.output_step * (1 + 1e-12));
  if (!(n < 1e15)) return n + 1;  // also inf and NaN
  const double last = o.t_start + n * o.output_step;
  return n + 1 + (o.t_end - last > 1e-9 * o.output_step ? 1 : 0);
}

}  // namespace blocksim
