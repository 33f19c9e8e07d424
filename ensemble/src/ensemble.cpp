#include "blocksim/ensemble/ensemble.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"

namespace blocksim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxResultValues = 2e9;  // 16 GB of doubles

struct Column {
  std::string signal;
  int element;
};

// The columns of signals (one per element: "sig", or "sig[k]" for wider ones).
std::vector<Column> columns_of(const Model& model, const std::vector<std::string>& names,
                               const char* what, std::vector<std::string>& labels) {
  std::vector<Column> out;
  for (const auto& n : names) {
    const SignalInfo* s = model.find_signal(n);
    if (!s)
      throw DiagramError(std::string(what) + " \"" + n + "\": no such signal",
                         "signals are named \"block.port\"");
    for (int k = 0; k < s->width; ++k) {
      out.push_back({n, k});
      labels.push_back(s->width == 1 ? n : n + "[" + std::to_string(k) + "]");
    }
  }
  return out;
}

double metric(const StepMetrics& m, std::size_t k) {
  const double v[] = {m.overshoot,
                      m.peak,
                      m.t_peak,
                      m.rise_time,
                      m.settling_2,
                      m.settling_5,
                      m.undershoot,
                      m.steady_error,
                      m.settled_2 ? 1.0 : 0.0,
                      m.settled_5 ? 1.0 : 0.0};
  return v[k];
}

}  // namespace

const char* to_string(CaseStatus s) {
  switch (s) {
    case CaseStatus::Ok:
      return "ok";
    case CaseStatus::Failed:
      return "failed";
    case CaseStatus::Interrupted:
      return "interrupted";
    case CaseStatus::NotRun:
      break;
  }
  return "not run";
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {
      "overshoot",  "peak",       "t_peak",       "rise_time", "settling_2",
      "settling_5", "undershoot", "steady_error", "settled_2", "settled_5"};
  return names;
}

std::size_t EnsembleResult::count(CaseStatus s) const {
  return static_cast<std::size_t>(std::count(status.begin(), status.end(), s));
}

EnsembleResult run_ensemble(const DiagramFile& base, const CaseTable& cases,
                            const EnsembleSpec& spec) {
  const std::size_t n = cases.size();
  for (std::size_t i = 0; i < n; ++i)
    if (cases.rows[i].size() != cases.names.size())
      throw ParamError("", "case " + std::to_string(i) + " has " +
                               std::to_string(cases.rows[i].size()) + " values for " +
                               std::to_string(cases.names.size()) + " parameters");
  // Measurement probes go into the base diagram (and into any document a case loads again).
  std::shared_ptr<StepProbe> probe;
  std::function<void(Diagram&)> extend;
  if (!spec.metrics.empty()) {
    Diagram check = base.diagram;  // attach once up front: bad signals fail here, not per case
    probe = std::make_shared<StepProbe>(check, spec.metrics, spec.step);
    extend = [&spec](Diagram& d) { StepProbe(d, spec.metrics, spec.step); };
  }
  if (spec.jobs < 0 || spec.jobs > kMaxJobs)
    throw ParamError("jobs", "must be 0 (every core) to " + std::to_string(kMaxJobs) +
                                 " worker threads, got " + std::to_string(spec.jobs));
  const Rebinder binder(base, cases.names, default_registry(), extend);
  const Model& model = *binder.base().model;
  // Several runs writing one file name would replace each other's files (and the outcome would
  // depend on the thread count): each needs its own, numbered by the case.
  if (n > 1)
    for (const auto& fb : model.blocks())
      for (const Block::FileUse& f : fb.block->files())
        if (f.write && f.path.find("{run}") == std::string::npos)
          throw ParamError(f.param,
                           describe_block(fb.path, fb.type) + " writes \"" + excerpt(f.path, 200) +
                               "\" in every one of the " + std::to_string(n) + " cases",
                           "put {run} in the name: each case then writes its own file "
                           "(the case's index)");

  EnsembleResult out;
  out.cases = cases;
  out.status.assign(n, CaseStatus::NotRun);
  out.message.assign(n, "");
  out.t_fail.assign(n, kNaN);
  out.recompiled.assign(n, 0);
  out.steps.assign(n, 0);
  for (const auto& s : spec.metrics)
    for (const auto& m : metric_names()) out.metric_columns.push_back(s + "." + m);
  const auto finals = columns_of(model, spec.finals, "final value of", out.final_columns);
  const auto traces = columns_of(model, spec.traces, "trace of", out.trace_columns);
  out.trace_times = spec.trace_times;
  if (!traces.empty() && spec.trace_times.empty())
    throw ParamError("trace_times", "traces need a time grid", "give the times to trace at");
  const std::size_t nm = out.metric_columns.size(), nf = finals.size(), nt = traces.size();
  const std::size_t ntimes = traces.empty() ? 0 : spec.trace_times.size();
  if (ntimes) {  // a bad grid is one error now, not the same failure in every case
    // Row j of a case's result is trace_times[j]: the engine logs sorted, unique times inside
    // the run, so the grid must be that already.
    const auto& tt = spec.trace_times;
    for (std::size_t j = 0; j < tt.size(); ++j)
      if (!std::isfinite(tt[j]) || (j > 0 && !(tt[j] > tt[j - 1])) ||
          tt[j] < base.options.t_start || tt[j] > base.options.t_end)
        throw ParamError("trace_times",
                         "must increase strictly within [t_start, t_end] = [" +
                             format_number(base.options.t_start) + ", " +
                             format_number(base.options.t_end) + "]; time " + std::to_string(j) +
                             " is " + format_number(tt[j]),
                         "give increasing times inside the run");
    SimOptions grid = base.options;
    grid.output_times = spec.trace_times;
    grid.output_step = 0;
    try {
      check_sim_options(grid);
    } catch (ParamError& e) {
      e.add_context("trace_times");
      throw;
    }
  }
  // The result arrays, checked before they are allocated (overflow-safe: each factor is
  // bounded first).
  const double values = static_cast<double>(n) * static_cast<double>(nm + nf + 4 + ntimes * nt);
  if (values > kMaxResultValues || 8 * values > static_cast<double>(ensemble_memory_budget()))
    throw ParamError("",
                     "the results would hold " + format_number(values) + " values (" +
                         std::to_string(n) + " cases: " + std::to_string(nm) + " metrics, " +
                         std::to_string(nf) + " final values, " + std::to_string(nt) +
                         " traces of " + std::to_string(ntimes) + " times), about " +
                         format_number(8 * values / 1e9, 3) + " GB, more than the budget of " +
                         format_number(static_cast<double>(ensemble_memory_budget()) / 1e9, 3) +
                         " GB",
                     "trace fewer signals or times, run the cases in chunks, or raise the budget "
                     "(sweep --max-memory GB, sweep(max_memory=...))");
  out.metrics.assign(n * nm, kNaN);
  out.finals.assign(n * nf, kNaN);
  out.traces.assign(n * ntimes * nt, kNaN);

  // What every case logs: the traced and final signals (and the measured ones).
  SimOptions logging;
  for (const auto* list : {&spec.traces, &spec.finals, &spec.metrics})
    for (const auto& s : *list)
      if (std::find(logging.log.begin(), logging.log.end(), s) == logging.log.end())
        logging.log.push_back(s);
  if (logging.log.empty() && !model.signals().empty())
    logging.log.push_back(model.signals().front().name);

  std::atomic<bool> stop{false};
  std::atomic<std::size_t> next{0}, done{0}, failed{0};
  std::mutex mutex;
  std::condition_variable wake;

  auto run_case = [&](std::size_t i) {
    Result r;
    try {
      const Rebinder::Case c = binder.bind(cases.rows[i]);
      out.recompiled[i] = c.recompiled ? 1 : 0;
      SimOptions o = c.options;
      o.log = logging.log;
      o.run_index = static_cast<long>(i);
      if (ntimes) {
        o.output_times = spec.trace_times;
        o.output_step = 0;
      }
      o.interrupt = [&stop] { return stop.load(std::memory_order_relaxed); };
      o.progress = nullptr;
      if (probe) {
        const auto ms = probe->measure(*c.model, o, &r);
        for (std::size_t s = 0; s < ms.size(); ++s)
          for (std::size_t k = 0; k < metric_names().size(); ++k)
            out.metrics[i * nm + s * metric_names().size() + k] = metric(ms[s], k);
      } else {
        r = simulate(*c.model, o);
      }
      out.status[i] = CaseStatus::Ok;
    } catch (const Interrupted& e) {
      out.status[i] = CaseStatus::Interrupted;
      out.message[i] = e.what();
      out.t_fail[i] = e.time();
      if (e.partial_result()) r = *e.partial_result();
    } catch (const SolverError& e) {
      out.status[i] = CaseStatus::Failed;
      out.message[i] = e.what();
      out.t_fail[i] = e.time();
      if (e.partial_result()) r = *e.partial_result();
    } catch (const std::exception& e) {
      out.status[i] = CaseStatus::Failed;
      out.message[i] = e.what();
    } catch (...) {
      out.status[i] = CaseStatus::Failed;
      out.message[i] = "unknown exception";
    }
    out.steps[i] = r.stats.steps;
    if (r.t.empty()) return;
    auto value = [&r](const Column& c, std::size_t row) {
      const Series& sr = r.get(c.signal);
      return sr
          .data[row * static_cast<std::size_t>(sr.width) + static_cast<std::size_t>(c.element)];
    };
    if (out.status[i] == CaseStatus::Ok)
      for (std::size_t k = 0; k < nf; ++k)
        out.finals[i * nf + k] = value(finals[k], r.t.size() - 1);
    for (std::size_t k = 0; k < nt; ++k)
      for (std::size_t j = 0; j < ntimes && j < r.t.size(); ++j)
        out.traces[(i * ntimes + j) * nt + k] = value(traces[k], j);
  };

  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs =
      std::min<std::size_t>(n, spec.jobs > 0 ? static_cast<std::size_t>(spec.jobs) : cores);
  std::vector<std::thread> pool;
  auto work = [&] {
    for (std::size_t i; !stop.load() && (i = next.fetch_add(1)) < n;) {
      try {
        run_case(i);
      } catch (...) {  // reading the case's results failed: the row says so
        out.status[i] = CaseStatus::Failed;
        out.message[i] = "the case's results could not be read";
      }
      if (out.status[i] == CaseStatus::Failed) failed.fetch_add(1);
      // Only the last case wakes the watcher early: waking it per case would take a core from
      // the workers hundreds of times a second on short runs.
      if (done.fetch_add(1) + 1 == n) wake.notify_one();
    }
  };
  // A thread the system refuses (memory, a process limit) leaves the cases to those started;
  // with none at all the sweep cannot run.
  std::string refused;
  for (std::size_t w = 0; w < jobs; ++w) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error& e) {
      refused = e.what();
      break;
    }
  }
  if (pool.empty())
    throw Error("cannot start a worker thread: " + refused,
                "lower jobs, or raise the process's limits (threads, memory)");
  std::exception_ptr failure;  // from the callbacks: stop the workers first, then rethrow
  try {
    for (;;) {  // the calling thread watches: interrupt and progress run here
      const std::size_t d = done.load();
      if (spec.progress) spec.progress(d, n, failed.load());
      if (d == n) break;
      std::unique_lock<std::mutex> lock(mutex);
      wake.wait_for(lock, std::chrono::milliseconds(5));
      if (!stop.load() && spec.interrupt && spec.interrupt()) stop = true;
      if (stop.load()) break;
    }
  } catch (...) {
    failure = std::current_exception();
    stop = true;
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  if (spec.progress) spec.progress(done.load(), n, failed.load());
  out.interrupted = stop.load();
  return out;
}

}  // namespace blocksim
