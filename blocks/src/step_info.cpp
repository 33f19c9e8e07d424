#include "blocksim/blocks/step_info.hpp"

#include <cmath>
#include <optional>

#include "blocksim/blocks/switching.hpp"

namespace blocksim {

namespace {

// Discrete states after the kModes modes.
enum State {
  kLowDone = 5,  // t_low decided (the first change of the low mode at or after t_step)
  kTLow,
  kHighDone,
  kTHigh,
  kHasCross2,  // a crossing of the 2 % band's edge at or after t_step
  kTCross2,
  kHasCross5,
  kTCross5,
  kHasHi,  // a located extreme (a zero of u_dot) in the step's direction
  kHiU,
  kHiT,
  kHasLo,  // ... and in the opposite direction
  kLoU,
  kLoT,
  kArmed,  // t_step reached (its time event ran)
  kNumStates
};
enum Mode { kModeLow = 0, kModeHigh, kModeBand2, kModeBand5, kModeSlope };

struct Sampled {
  bool any = false;
  double hi_u = 0, hi_t = 0, lo_u = 0, lo_t = 0;
};

// Values of u at accepted steps and events at or after t_step.
struct StepInfoWork : Work {
  bool has_first = false;
  double first_u = 0, first_t = 0;  // the first accepted point (its post-event value)
  double t_last = -kInfinity;       // time of the latest sample
  Sampled cur;                      // extremes over the samples at times <= t_last
  Sampled prev;                     // ... at times < t_last (for output times inside a step)

  static constexpr std::size_t kSaved = 14;
  bool save(std::vector<double>& out) const override {
    out.insert(out.end(), {double(has_first), first_u, first_t, t_last});
    for (const Sampled* s : {&cur, &prev})
      out.insert(out.end(), {double(s->any), s->hi_u, s->hi_t, s->lo_u, s->lo_t});
    return true;
  }
  bool restore(const double* d, std::size_t n) override {
    if (n != kSaved || std::isnan(d[3]) || d[3] == kInfinity) return false;
    for (std::size_t i = 0; i < n; ++i)
      if (i != 3 && !std::isfinite(d[i])) return false;
    has_first = d[0] != 0.0;
    first_u = d[1];
    first_t = d[2];
    t_last = d[3];
    for (Sampled* s : {&cur, &prev}) {
      const double* p = d + (s == &cur ? 4 : 9);
      *s = {p[0] != 0.0, p[1], p[2], p[3], p[4]};
    }
    return true;
  }
};

ParamCheck open_unit() {
  ParamCheck c = check::range(0.0, 1.0);
  c.lo_open = c.hi_open = true;
  return c;
}

void check_fraction(const char* name, double v) {
  if (!(v > 0.0 && v < 1.0))
    throw ParamError(name, "must be in (0, 1), got " + format_number(v),
                     "a fraction of the step size final - initial");
}

}  // namespace

const ParamTable<StepInfo::Params>& StepInfo::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("final", &Params::final, "",
                  "final value the response should reach (y_final); required")
          .required()
          .number("initial", &Params::initial, "", "value before the step")
          .number("t_step", &Params::t_step, "s", "time of the step; metrics are measured from it")
          .number("band_2", &Params::band_2, "",
                  "half-width of the settling_2 band, a fraction of the step", open_unit())
          .number("band_5", &Params::band_5, "",
                  "half-width of the settling_5 band, a fraction of the step", open_unit())
          .number("rise_low", &Params::rise_low, "",
                  "lower level of the rise time, a fraction of the step", open_unit())
          .number("rise_high", &Params::rise_high, "",
                  "upper level of the rise time, a fraction of the step", open_unit());
  return t;
}

StepInfo::StepInfo(const Params& p) : p_(p) {
  for (const auto& [name, v] : {std::pair<const char*, double>{"final", p.final},
                                {"initial", p.initial},
                                {"t_step", p.t_step}})
    if (!std::isfinite(v)) throw ParamError(name, "must be finite, got " + format_number(v));
  delta_ = p.final - p.initial;
  if (delta_ == 0.0)
    throw ParamError("final", "must differ from initial = " + format_number(p.initial),
                     "the step size final - initial is what the metrics are relative to");
  check_fraction("band_2", p.band_2);
  check_fraction("band_5", p.band_5);
  check_fraction("rise_low", p.rise_low);
  check_fraction("rise_high", p.rise_high);
  if (!(p.rise_high > p.rise_low))
    throw ParamError("rise_high", "must be greater than rise_low = " + format_number(p.rise_low) +
                                      ", got " + format_number(p.rise_high));
  s_ = delta_ > 0 ? 1.0 : -1.0;
  abs_delta_ = std::fabs(delta_);
  level_[0] = p.initial + p.rise_low * delta_;
  level_[1] = p.initial + p.rise_high * delta_;
  half_width_[0] = p.band_2 * abs_delta_;
  half_width_[1] = p.band_5 * abs_delta_;

  add_input("u");
  add_input("u_dot", 1, true);
  const auto u_only = Feedthrough::inputs({kU});
  add_output("overshoot", 1, u_only);
  add_output("peak", 1, u_only);
  add_output("t_peak", 1, u_only);
  add_output("rise_time", 1, Feedthrough::none());
  add_output("settling_2", 1, Feedthrough::none());
  add_output("settling_5", 1, Feedthrough::none());
  add_output("undershoot", 1, u_only);
  add_output("steady_error", 1, u_only);
  add_discrete_states(std::vector<double>(kNumStates, 0.0));
  add_zero_crossing("rise_low");
  add_zero_crossing("rise_high");
  add_zero_crossing("band_2");
  add_zero_crossing("band_5");
  add_zero_crossing("extremum");
  request_step_hook(/*reads_outputs=*/false);
  declare_observer();  // its events record what it saw; the solver goes on after them
}

std::unique_ptr<Work> StepInfo::make_work() const { return std::make_unique<StepInfoWork>(); }

bool StepInfo::measuring(double t) const {
  return t >= p_.t_step - 1e-12 * std::max(1.0, std::fabs(p_.t_step));
}

void StepInfo::distances(const Context& ctx, double* d) const {
  const double u = ctx.in(kU);
  d[kModeLow] = s_ * (u - level_[0]);
  d[kModeHigh] = s_ * (u - level_[1]);
  const double e = std::fabs(u - p_.final);
  d[kModeBand2] = e - half_width_[0];  // > 0: outside the band
  d[kModeBand5] = e - half_width_[1];
  d[kModeSlope] = ctx.connected(kUDot) ? s_ * ctx.in(kUDot) : 1.0;  // > 0: moving toward final
}

void StepInfo::calc_zero_crossings(const Context& ctx, double* g) const {
  double d[kModes];
  distances(ctx, d);
  const double* xd = ctx.xd();
  for (int i = 0; i < kModes; ++i) g[i] = switching::tie(d[i], xd[i]);
}

void StepInfo::initialize(EventContext& ctx) const {
  double d[kModes];
  distances(ctx, d);
  double* xd = ctx.xd_mut();
  // On an exact tie: below the levels, inside the bands, moving toward the final value.
  const double tie_mode[kModes] = {-1, -1, -1, -1, 1};
  for (int i = 0; i < kModes; ++i) xd[i] = d[i] > 0 ? 1.0 : (d[i] < 0 ? -1.0 : tie_mode[i]);
  xd[kArmed] = measuring(ctx.time()) ? 1.0 : 0.0;
}

void StepInfo::update(EventContext& ctx) const {
  double d[kModes];
  distances(ctx, d);
  const double t = ctx.time(), u = ctx.in(kU);
  const bool on = measuring(t);
  double* xd = nullptr;
  for (int i = 0; i < kModes; ++i) {
    const double old = ctx.xd()[i];
    const double now = d[i] > 0 ? 1.0 : (d[i] < 0 ? -1.0 : old);
    if (now == old) continue;
    if (!xd) xd = ctx.xd_mut();
    xd[i] = now;
    if (!on) continue;
    switch (i) {
      case kModeLow:
      case kModeHigh: {
        const int done = i == kModeLow ? kLowDone : kHighDone;
        if (xd[done] != 0.0) break;
        // The first change since t_step: the old mode is the side at t_step.
        xd[done] = 1.0;
        xd[done + 1] = old > 0 ? p_.t_step : t;
        break;
      }
      case kModeBand2:
        xd[kHasCross2] = 1.0;
        xd[kTCross2] = t;
        break;
      case kModeBand5:
        xd[kHasCross5] = 1.0;
        xd[kTCross5] = t;
        break;
      case kModeSlope: {
        const bool peak = old > 0;  // stopped moving toward the final value: a peak
        const int has = peak ? kHasHi : kHasLo;
        const bool better = peak ? s_ * u > s_ * xd[has + 1] : s_ * u < s_ * xd[has + 1];
        if (xd[has] == 0.0 || better) {
          xd[has] = 1.0;
          xd[has + 1] = u;
          xd[has + 2] = t;
        }
        break;
      }
      default:
        break;
    }
  }
}

void StepInfo::on_zero_crossing(int, bool, EventContext& ctx) const { update(ctx); }

double StepInfo::next_time_event(const Context& ctx) const {
  const double* xd = ctx.xd();
  if (xd[kArmed] == 0.0) return p_.t_step;  // stop there, so that t_step is a sample
  double d[kModes];
  distances(ctx, d);
  for (int i = 0; i < kModes; ++i)
    if ((d[i] > 0 && xd[i] < 0) || (d[i] < 0 && xd[i] > 0))
      return switching::refresh_time(ctx.time());  // a jump carried u past a level
  return kInfinity;
}

void StepInfo::on_time_event(EventContext& ctx) const {
  if (ctx.xd()[kArmed] == 0.0 && measuring(ctx.time())) ctx.xd_mut()[kArmed] = 1.0;
  update(ctx);
}

void StepInfo::on_step_accepted(const Context& ctx, Work& work) const {
  auto& w = static_cast<StepInfoWork&>(work);
  const double t = ctx.time(), u = ctx.in(kU);
  if (!measuring(t)) return;
  if (!w.has_first || t == w.first_t) {
    w.has_first = true;
    w.first_u = u;
    w.first_t = t;
  }
  if (t > w.t_last) {
    w.prev = w.cur;
    w.t_last = t;
  }
  Sampled& c = w.cur;
  if (!c.any) {
    c = {true, u, t, u, t};
    return;
  }
  if (s_ * u > s_ * c.hi_u) c.hi_u = u, c.hi_t = t;
  if (s_ * u < s_ * c.lo_u) c.lo_u = u, c.lo_t = t;
}

StepInfo::Extremes StepInfo::extremes(const Context& ctx) const {
  const double t = ctx.time();
  Extremes e{0, 0, 0, 0};
  bool has_hi = false, has_lo = false;
  // Candidates in time order, so that ties keep the earliest.
  auto add_hi = [&](double u, double tu) {
    if (has_hi && !(s_ * u > s_ * e.hi_u)) return;
    e.hi_u = u;
    e.hi_t = tu;
    has_hi = true;
  };
  auto add_lo = [&](double u, double tu) {
    if (has_lo && !(s_ * u < s_ * e.lo_u)) return;
    e.lo_u = u;
    e.lo_t = tu;
    has_lo = true;
  };
  const auto& w = ctx.work<StepInfoWork>();
  if (ctx.connected(kUDot)) {
    // The interval's start, the located extremes (zeros of u_dot), then u now.
    if (w.has_first && t >= w.first_t) {
      add_hi(w.first_u, w.first_t);
      add_lo(w.first_u, w.first_t);
    }
    const double* xd = ctx.xd();
    if (xd[kHasHi] != 0.0) add_hi(xd[kHiU], xd[kHiT]);
    if (xd[kHasLo] != 0.0) add_lo(xd[kLoU], xd[kLoT]);
  } else {
    const Sampled& sm = t >= w.t_last ? w.cur : w.prev;
    if (sm.any) {
      add_hi(sm.hi_u, sm.hi_t);
      add_lo(sm.lo_u, sm.lo_t);
    }
  }
  const double u = ctx.in(kU);
  add_hi(u, t);
  add_lo(u, t);
  return e;
}

double StepInfo::level_time(const Context& ctx, int level) const {
  const double* xd = ctx.xd();
  const int done = level == 0 ? kLowDone : kHighDone;
  if (xd[done] != 0.0) return xd[done + 1];
  return xd[level == 0 ? kModeLow : kModeHigh] > 0 ? p_.t_step : kInfinity;
}

void StepInfo::calc_output(const Context& ctx, int port, double* y) const {
  const double t = ctx.time();
  if (port == kSteadyError) {
    y[0] = p_.final - ctx.in(kU);
    return;
  }
  if (!measuring(t)) {
    y[0] = port == kPeak ? p_.initial : 0.0;
    return;
  }
  switch (port) {
    case kOvershoot:
    case kPeak:
    case kTPeak:
    case kUndershoot: {
      const Extremes e = extremes(ctx);
      if (port == kOvershoot)
        y[0] = std::max(0.0, s_ * (e.hi_u - p_.final)) / abs_delta_;
      else if (port == kPeak)
        y[0] = e.hi_u;
      else if (port == kTPeak)
        y[0] = e.hi_t - p_.t_step;
      else
        y[0] = std::max(0.0, s_ * (p_.initial - e.lo_u)) / abs_delta_;
      return;
    }
    case kRiseTime: {
      const double lo = level_time(ctx, 0), hi = level_time(ctx, 1);
      y[0] = std::isfinite(lo) && std::isfinite(hi) ? hi - lo : -1.0;
      return;
    }
    case kSettling2:
    case kSettling5: {
      const bool two = port == kSettling2;
      const double* xd = ctx.xd();
      if (xd[two ? kModeBand2 : kModeBand5] > 0)
        y[0] = t - p_.t_step;  // outside the band now
      else if (xd[two ? kHasCross2 : kHasCross5] != 0.0)
        y[0] = xd[two ? kTCross2 : kTCross5] - p_.t_step;
      else
        y[0] = 0.0;
      return;
    }
    default:
      y[0] = 0.0;
  }
}

}  // namespace blocksim
