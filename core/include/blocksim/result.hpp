// Result of a run: the time vector, the logged signals by "block.port" name, events, statistics.
// Each signal is one contiguous row-major array (times x width), so Python views it without copy.
#pragma once

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace blocksim {

struct Snapshot;

struct SolverStats {
  long steps = 0;
  long rhs_evals = 0;  // including those of the finite-difference Jacobian
  long jac_evals = 0;
  long root_evals = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_failures = 0;
  long zero_crossings = 0;
  long time_events = 0;
  long sample_hits = 0;
  long reinits = 0;

  // Adds every counter (e.g. the solver's counters to the engine's event counters).
  SolverStats& operator+=(const SolverStats& o) {
    steps += o.steps;
    rhs_evals += o.rhs_evals;
    jac_evals += o.jac_evals;
    root_evals += o.root_evals;
    error_test_failures += o.error_test_failures;
    nonlinear_iterations += o.nonlinear_iterations;
    nonlinear_failures += o.nonlinear_failures;
    zero_crossings += o.zero_crossings;
    time_events += o.time_events;
    sample_hits += o.sample_hits;
    reinits += o.reinits;
    return *this;
  }
};

struct EventRecord {
  double t;
  std::string block;
  std::string what;  // "zero crossing \"upper\" (rising)", "time event", "sample hit 0"
};

struct Series {
  std::string name;  // "block.port"
  int width = 1;
  std::vector<double> data;  // row-major: data[i * width + k] is element k at time t[i]
};

class Result {
 public:
  std::vector<double> t;
  std::vector<Series> series;
  std::vector<EventRecord> events;
  // SimOptions::log_final's signals where the run ended (one row each, at final_time); empty
  // for a failed run.
  std::vector<Series> final_values;
  double final_time = 0;
  SolverStats stats;
  bool ok = true;
  std::string error;  // the message when !ok; the data is what was logged before the failure
  std::string linear_solver;  // Newton's: "dense", "band (upper U, lower L)", "sparse (KLU, ...)"
  std::string jacobian;       // how its Jacobian was formed: "assembled (...)" or CVODE's
  // The run's complete state where it ended (also when interrupted: at the last accepted point),
  // to continue from (SimOptions::initial_state) or save; null when the run failed.
  std::shared_ptr<const Snapshot> final_state;

  bool has(const std::string& name) const;
  const Series& get(const std::string& name) const;  // throws DiagramError with a hint
  // Element k of a signal over time.
  std::vector<double> column(const std::string& name, int k = 0) const;
  // Element k of a signal of final_values; throws DiagramError when it is not there.
  double final_value(const std::string& name, int k = 0) const;
  // Linear interpolation of element k at time tq (clamped to the logged range).
  double at(const std::string& name, double tq, int k = 0) const;

  // CSV: header "t,block.port[,block.port[1],...]", one row per time, full precision.
  void write_csv(std::ostream& os) const;
  void write_csv(const std::string& path) const;  // throws Error when the file can't be written
  // JSON: {"t": [...], "signals": {"name": [...] (width 1) or [[...], ...]}, "events": [...],
  // "stats": {...}, "ok": bool, "error": "..."}.
  void write_json(std::ostream& os) const;
  // NumPy's .npz: arrays "t" and one per signal (times, or times x width), float64.
  void write_npz(const std::string& path) const;
  // Parquet: columns "t", then each signal element ("name" or "name[k]").
  void write_parquet(const std::string& path) const;
  // HDF5: the .npz's arrays as float64 datasets "t" and one per signal (times, or times x
  // width), chunked, shuffled and gzip-compressed at gzip_level (0: not compressed, 1 to 9);
  // root attributes created_by, ok and (for a failed run) error. hdf5_writer.cpp; an Error in
  // a build without HDF5 (has_hdf5()).
  void write_hdf5(const std::string& path, int gzip_level = 0) const;
  // By extension: .csv, .json, .parquet, .npz or .h5/.hdf5 (check_result_path); throws Error
  // when the file cannot be written.
  void write(const std::string& path) const;
};

// Whether this build writes HDF5 files (-DBLOCKSIM_WITH_HDF5; wheels go without).
bool has_hdf5();

// True for a path ending in .h5 or .hdf5 (any case): the HDF5 result format.
bool is_hdf5_path(const std::string& path);

// Throws unless `path` can name a results file: ParamError for an extension other than .csv,
// .json, .parquet, .npz, .h5 and .hdf5, Error for a folder. Front ends call it before a run.
void check_result_path(const std::string& path);

}  // namespace blocksim
