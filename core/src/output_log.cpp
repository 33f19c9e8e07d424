#include "output_log.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_set>

#include "blocksim/errors.hpp"
#include "suggest.hpp"

namespace blocksim::sim {

OutputLog::OutputLog(ModelEval& ev, const SimOptions& opt, Result& result)
    : ev_(ev), opt_(opt), result_(result) {
  if (opt_.log.empty())
    for (const auto& s : ev_.model().signals()) add(s);
  else
    for (const SignalInfo* s : resolve(opt_.log)) add(*s);
  finals_ = resolve(opt_.log_final);
  setup_grid();
  if (!opt_.log.empty()) {  // a selection: accepted points need only its signals' outputs
    std::vector<int> offsets;
    for (const Logged& l : logged_) offsets.push_back(l.offset);
    ev_.select_accepted(offsets);
  }
}

std::vector<const SignalInfo*> OutputLog::resolve(const std::vector<std::string>& names) const {
  const Model& model = ev_.model();
  const auto& sigs = model.signals();
  std::vector<const SignalInfo*> out;
  std::unordered_set<const SignalInfo*> taken;  // a signal, or an alias of one
  auto take = [&](const SignalInfo& s) {
    if (taken.insert(&s).second) out.push_back(&s);
  };
  for (const auto& name : names) {
    if (const SignalInfo* s = model.find_signal(name)) {
      take(*s);
      continue;
    }
    const int b = model.find_block(name);
    if (b >= 0) {
      for (const auto& s : sigs)
        if (s.block == b) take(s);
      continue;
    }
    std::vector<std::string> known;
    for (std::size_t i = 0; i < sigs.size() && i < 5000; ++i) known.push_back(sigs[i].name);
    const std::string shown = name.size() <= 200 ? name : name.substr(0, 197) + "...";
    throw DiagramError("cannot log \"" + shown + "\": no such signal",
                       suggestion_hint(name, known));
  }
  return out;
}

void OutputLog::add(const SignalInfo& s) {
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
    ev_.eval_accepted_outputs();  // what the log reads (with a selection)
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

void OutputLog::record_final(double t) {
  if (finals_.empty()) return;
  ev_.eval_outputs(true);
  result_.final_time = t;
  result_.final_values.clear();
  for (const SignalInfo* s : finals_) {
    const double* v = ev_.signals.data() + s->offset;
    result_.final_values.push_back({s->name, s->width, std::vector<double>(v, v + s->width)});
  }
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
