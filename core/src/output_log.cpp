#include "output_log.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "blocksim/errors.hpp"
#include "suggest.hpp"

namespace blocksim::sim {

OutputLog::OutputLog(ModelEval& ev, const SimOptions& opt, Result& result)
    : ev_(ev), opt_(opt), result_(result) {
  select();
  setup_grid();
  if (!opt_.log.empty()) {  // a selection: accepted points need only its signals' outputs
    std::vector<int> offsets;
    for (const Logged& l : logged_) offsets.push_back(l.offset);
    ev_.select_accepted(offsets);
  }
}

void OutputLog::select() {
  const Model& model = ev_.model();
  const auto& sigs = model.signals();
  if (opt_.log.empty()) {
    for (const auto& s : sigs) add(s);
    return;
  }
  for (const auto& name : opt_.log) {
    if (const SignalInfo* s = model.find_signal(name)) {
      add(*s);
      continue;
    }
    const int b = model.find_block(name);
    if (b >= 0) {
      for (const auto& s : sigs)
        if (s.block == b) add(s);
      continue;
    }
    std::vector<std::string> names;
    for (std::size_t i = 0; i < sigs.size() && i < 5000; ++i) names.push_back(sigs[i].name);
    const std::string shown = name.size() <= 200 ? name : name.substr(0, 197) + "...";
    throw DiagramError("cannot log \"" + shown + "\": no such signal",
                       suggestion_hint(name, names));
  }
}

void OutputLog::add(const SignalInfo& s) {
  for (const auto& existing : result_.series)
    if (existing.name == s.name) return;
  logged_.push_back({s.offset, s.width});
  result_.series.push_back({s.name, s.width, {}});
}

void OutputLog::setup_grid() {
  if (!opt_.output_times.empty()) {
    for (double t : opt_.output_times)
      if (t >= opt_.t_start && t <= opt_.t_end) grid_.push_back(t);
    std::sort(grid_.begin(), grid_.end());
    grid_.erase(std::unique(grid_.begin(), grid_.end()), grid_.end());
  } else if (opt_.output_step > 0) {
    const double span = opt_.t_end - opt_.t_start;
    const long n = static_cast<long>(std::floor(span / opt_.output_step * (1 + 1e-12)));
    for (long k = 0; k <= n; ++k) grid_.push_back(opt_.t_start + k * opt_.output_step);
    if (opt_.t_end - grid_.back() > 1e-9 * opt_.output_step) grid_.push_back(opt_.t_end);
  }
  every_step_ = grid_.empty() || opt_.log_steps;
  // Capped: a large grid grows by doubling rather than claiming its full size up front.
  const std::size_t rows = std::min<std::size_t>(grid_.size() + (every_step_ ? 1024 : 0), 1 << 20);
  result_.t.reserve(rows);
  for (std::size_t i = 0; i < logged_.size(); ++i)
    result_.series[i].data.reserve(rows * logged_[i].width);
}

void OutputLog::record(double t) {
  if (static_cast<long>(result_.t.size()) >= opt_.max_samples)
    throw SolverError("logged max_samples = " + fmt_count(static_cast<double>(opt_.max_samples)) +
                          " rows at t = " + fmt_time(t) +
                          (every_step_ ? " (every internal step is logged)" : ""),
                      every_step_ ? "raise max_samples, or log on a grid: set output_step "
                                    "(and log_steps false)"
                                  : "raise max_samples, or turn off log_events",
                      t);
  result_.t.push_back(t);
  for (std::size_t i = 0; i < logged_.size(); ++i) {
    const double* v = ev_.signals.data() + logged_[i].offset;
    result_.series[i].data.insert(result_.series[i].data.end(), v, v + logged_[i].width);
  }
}

void OutputLog::log_inside_step(const CvodeIntegrator& integ, double t_new) {
  while (next_ < grid_.size() && grid_[next_] < t_new) {
    const double tq = grid_[next_++];
    integ.interpolate(tq, ev_.tmp.data());
    ev_.set_frame(tq, ev_.tmp.data());
    ev_.eval_outputs(true);
    record(tq);
  }
}

void OutputLog::salvage(const CvodeIntegrator& integ, double t) {
  const double tn = integ.internal_time();
  const NonFinite cause = ev_.nonfinite;
  while (next_ < grid_.size() && grid_[next_] <= tn) {
    const double tq = grid_[next_++];
    if (tq <= t) continue;
    try {
      integ.interpolate(tq, ev_.tmp.data());
      ev_.set_frame(tq, ev_.tmp.data());
      if (!ev_.eval_outputs(false)) break;
      record(tq);
    } catch (const Error&) {
      continue;  // outside the last step's interpolation interval
    } catch (...) {
      break;
    }
  }
  ev_.nonfinite = cause;
}

void OutputLog::log_now(double t) {
  bool on_grid = false;
  // Grid points within rounding of t count as t (0.1 * 3 vs an event at 0.3), so CVODE is never
  // asked for an output time a few ulps ahead.
  const double tol = 1e-12 * std::max(1.0, std::fabs(t));
  while (next_ < grid_.size() && grid_[next_] <= t + tol) {
    on_grid = true;
    ++next_;
  }
  if (on_grid || every_step_) record(t);
}

}  // namespace blocksim::sim
