// Ensembles: one diagram run for many cases (parameter sweeps, Monte Carlo), on a thread pool.
//
// The diagram is loaded, evaluated and compiled once; each case re-creates only the blocks its
// values change (Rebinder), runs with its own state, and returns compact results: a status, the
// step metrics of chosen signals, final values, and traces on a requested time grid. A failing
// case is reported and never stops the others. Every case's results land in its own row,
// whatever thread ran it and in whatever order: the results are identical for any number of
// threads (and for any split of the cases into chunks, which is how Dask distributes them).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "blocksim/design/step_metrics.hpp"
#include "blocksim/ensemble/cases.hpp"
#include "blocksim/rebind.hpp"

namespace blocksim {

// Most worker threads an ensemble starts: beyond the cores they only cost memory (a stack each).
inline constexpr int kMaxJobs = 1024;

struct EnsembleSpec {
  std::vector<std::string> metrics;  // signals whose step metrics each case measures
  StepSpec step;                     // how (final value, bands, derivative...)
  std::vector<std::string> finals;   // signals whose values at the end each case returns
  std::vector<std::string> traces;   // signals each case returns at trace_times
  std::vector<double> trace_times;   // the traces' grid (the runs log on it)
  int jobs = 0;                      // worker threads; 0: every core; at most kMaxJobs
  // Polled on the calling thread about every 5 ms: true stops the ensemble (running cases stop
  // where they are and are reported as interrupted, the others as not run).
  std::function<bool()> interrupt;
  // Called on the calling thread as cases complete (done, total, failed so far).
  std::function<void(std::size_t, std::size_t, std::size_t)> progress;
};

enum class CaseStatus { Ok, Failed, Interrupted, NotRun };
const char* to_string(CaseStatus s);

// The metrics a case reports per signal, in this order (columns "signal.name").
const std::vector<std::string>& metric_names();

struct EnsembleResult {
  CaseTable cases;
  std::vector<CaseStatus> status;
  std::vector<std::string> message;  // why a case failed ("" otherwise)
  std::vector<double> t_fail;        // where it failed (NaN when it did not)
  std::vector<char> recompiled;      // the case changed the structure
  std::vector<long> steps;           // solver steps of the case's (first) run
  // Case-major tables (NaN where a case has no value): value (i, k) at [i * columns + k].
  std::vector<std::string> metric_columns, final_columns, trace_columns;
  std::vector<double> metrics, finals;
  std::vector<double> trace_times;
  std::vector<double> traces;  // (case, time, column) at [(i * times + j) * columns + k]
  bool interrupted = false;
  std::size_t count(CaseStatus s) const;
};

// Runs every case of `cases` (columns: binder.targets(), in any order) on `base` with
// binder-bound parameters. Throws ParamError/DiagramError up front for a spec that cannot work
// (unknown signals, columns that are not targets); everything that goes wrong in a case is
// reported in its row.
EnsembleResult run_ensemble(const DiagramFile& base, const CaseTable& cases,
                            const EnsembleSpec& spec);

}  // namespace blocksim
