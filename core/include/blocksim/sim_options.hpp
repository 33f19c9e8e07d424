// Simulation settings: the "simulation" object of a diagram file, Python's simulate(**settings),
// the CLI's --sim NAME=VALUE and C++'s SimOptions are all read, checked, saved and documented
// through one table, sim_option_table(). Adding a setting is one field here plus one row there.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blocksim/params.hpp"

namespace blocksim {

struct Snapshot;

enum class Method { Bdf, Adams };
// The linear solver of the Newton iteration. Auto chooses by size and fill (the rule is in the
// settings table and docs/design.md); the run's statistics name the choice.
enum class LinearSolver { Auto, Dense, Band, Sparse };
// The Newton matrix's Jacobian: assembled from the blocks' partial derivatives along the
// schedule (difference quotients per colour for blocks that give none), or CVODE's own
// difference quotients over every column (dense and band only).
enum class JacobianMethod { Assembled, DifferenceQuotient };
// Direct-feedthrough outputs that form a cycle: refused when the model is compiled, or solved at
// every evaluation by a Newton iteration on a few torn signals (docs/design.md).
enum class AlgebraicLoops { Error, Solve };

struct SimOptions {
  double t_start = 0.0;
  double t_end = 10.0;
  Method method = Method::Bdf;  // BDF + Newton + dense LU (stiff), or Adams-Moulton
  LinearSolver linear_solver = LinearSolver::Auto;
  JacobianMethod jacobian = JacobianMethod::Assembled;
  AlgebraicLoops algebraic_loops = AlgebraicLoops::Error;
  double rtol = 1e-6;
  double atol = 1e-8;
  // Largest solver step: kAutomatic ("auto", the default) is (t_end - t_start) / 50, as in
  // Simulink, so that no switch without a zero crossing can hide inside one step; 0: unlimited
  // (blocks may still limit it).
  double max_step = kAutomatic;
  double initial_step = 0.0;  // 0: chosen by CVODE
  long max_steps = 5000000;   // internal steps in the whole run
  // Logging: output_times if given, else every output_step, else at every internal step.
  double output_step = 0.0;
  std::vector<double> output_times;
  bool log_steps = false;        // also log at every internal step
  bool log_events = false;       // also log just before and after every event
  std::vector<std::string> log;  // "block.port" or "block" (all its outputs); empty: everything
  // Chattering guard: this many events in a row, each less than min_event_gap (relative to
  // max(1,|t|)) after the previous, stop the run.
  int max_consecutive_events = 1000;
  double min_event_gap = 1e-10;
  // Zeno guard (accumulating events, run_guards.hpp): the last zeno_events events of one zero
  // crossing (in one direction) whose gaps shrink by a constant ratio of at most
  // zeno_max_ratio, once the gaps have shrunk to zeno_shrink of the first gap of the sequence,
  // stop the run, naming the block and the predicted accumulation time (0 events: off).
  int zeno_events = 6;
  double zeno_max_ratio = 0.99;
  double zeno_shrink = 1e-3;
  // Most rows a run logs: the output grid is checked against it before the run, every-step and
  // event logging stop the run (SolverError, partial result kept) when they reach it.
  long max_samples = 10000000;
  // Wall-clock budget in seconds (0: none). When spent, the run stops with a SolverError.
  double timeout = 0.0;

  // Not settings (no table rows): what only the user decides, and hooks for front ends.
  // Where files a diagram writes (ToFile) go: names relative to this folder ("": the current
  // one), never outside it; an existing file there is replaced only with `overwrite` (CLI
  // --out-dir/--overwrite, Python out_dir=/overwrite=). A diagram file cannot set them.
  std::string out_dir;
  bool overwrite = false;
  // The run's number, "{run}" in the names of files it writes: the case's index in an
  // ensemble, 0 for a single run.
  long run_index = 0;
  // Signals ("block.port", or "block" for all its outputs) recorded once, where the run ends
  // (t_end, or the last accepted point of an interrupted run), into Result::final_values: for
  // measurements whose last value is all that counts (StepInfo's metrics), without evaluating
  // and logging them at every output time.
  std::vector<std::string> log_final;
  // Polled on the thread that runs simulate() about every millisecond of wall time, also from
  // inside long solver calls (from the right-hand side); returning true stops the run, which
  // then throws Interrupted with the partial result. Keep it cheap (e.g. read an atomic flag).
  std::function<bool()> interrupt;
  // Called after every solver return with the current time (e.g. for a progress bar).
  std::function<void(double)> progress;
  // The run continues from this snapshot (blocksim/snapshot.hpp; Result::final_state), at its
  // time: t_start must equal it (front ends set it). It must fit the model (same structure).
  std::shared_ptr<const Snapshot> initial_state;
  // Initial continuous states by block path ("motor", "loop/pid"), over the blocks' own (or
  // the snapshot's): each block's full state vector.
  std::vector<std::pair<std::string, std::vector<double>>> x0;
};

// The settings' table: name, kind, unit, meaning and accepted range of each.
const ParamTable<SimOptions>& sim_option_table();

// Applies settings {"t_end": 1, "solver": "bdf", "output_step": 0.01, "log": [...], ...} to
// `base`; throws ParamError naming the setting (unknown ones with a "did you mean").
SimOptions sim_options_from_json(const Json& settings, SimOptions base = {});
// The settings that differ from the defaults (what a saved diagram file needs).
Json sim_options_to_json(const SimOptions& options);

// Checks every setting (each against its table row, then t_end > t_start and the number of
// output samples against max_samples). Throws ParamError whose param() is the setting's name.
// simulate() calls it; so may front ends, earlier.
void check_sim_options(const SimOptions& options);

// Rows the output grid will have (output_times in [t_start, t_end], or every output_step), as a
// double so that absurd settings do not overflow; 0 when neither is given (every-step logging).
double output_sample_count(const SimOptions& options);
// The step limit max_step sets (0: none): its value, or (t_end - t_start) / 50 for "auto".
double max_step_limit(const SimOptions& options);

}  // namespace blocksim
