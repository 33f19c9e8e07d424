#include "run_guards.hpp"

#include <algorithm>
#include <cmath>

#include "blocksim/errors.hpp"

namespace blocksim::sim {

std::string fmt_time(double t) {
  if (std::isnan(t)) return "an undefined time";  // never print "t = nan" to a user
  return format_number(t, 10);
}

std::string fmt_num(double x, int precision) { return format_number(x, precision); }

std::string fmt_count(double n) {
  return n < 1e6 ? std::to_string(static_cast<long>(n)) : fmt_num(n, 3);
}

// --- NonFinite ---

void NonFinite::note(const FlatBlock& fb, const std::string& what, double t) {
  if (!message_.empty()) return;
  message_ =
      describe_block(fb.path, fb.type) + ": " + what + " is NaN or infinite at t = " + fmt_time(t);
  time_ = t;
}

void NonFinite::raise() const {
  throw SolverError(message_,
                    "check the block's parameters and inputs (division by zero, log or sqrt "
                    "of a negative value, an unstable loop)",
                    time_);
}

// --- StopPoll ---

StopPoll::StopPoll(const SimOptions& o) : opt_(o) {
  timed_ = opt_.timeout > 0;
  watch_ = timed_ || static_cast<bool>(opt_.interrupt);
  last_poll_ = Clock::now();
  if (opt_.timeout > 0)  // beyond ~3 years: no deadline (and no overflow of the clock's type)
    deadline_ = opt_.timeout < 1e8 ? last_poll_ + std::chrono::duration_cast<Clock::duration>(
                                                      std::chrono::duration<double>(opt_.timeout))
                                   : Clock::time_point::max();
}

bool StopPoll::poll_in_rhs(double t) {
  polls_ = 0;
  const auto now = Clock::now();
  const auto since = now - last_poll_;
  last_poll_ = now;
  if (since < std::chrono::microseconds(250)) {
    if (stride_ < 4096) stride_ *= 2;
  } else if (since > std::chrono::milliseconds(1) && stride_ > 1) {
    stride_ /= 2;
  }
  return check_stop(t, now);
}

// True when the run must stop: the wall-clock budget is spent or the interrupt callback says so.
// Remembers why (stop_) for raise().
bool StopPoll::check_stop(double t, Clock::time_point now) {
  if (stop_ != Stop::None) return true;
  if (now >= deadline_)
    stop_ = Stop::Timeout;
  else if (opt_.interrupt && opt_.interrupt())
    stop_ = Stop::Interrupt;
  else
    return false;
  stop_time_ = t;
  return true;
}

void StopPoll::raise() const {
  if (stop_ == Stop::Timeout)
    throw SolverError("wall-clock timeout of " + fmt_num(opt_.timeout) +
                          " s reached at t = " + fmt_time(stop_time_),
                      "raise \"timeout\" (seconds; 0: none), or look for what makes the run "
                      "slow (a stiff model with solver \"adams\", tight rtol, tiny max_step)",
                      stop_time_);
  throw Interrupted("interrupted at t = " + fmt_time(stop_time_), stop_time_);
}

// --- EventGuards ---

void EventGuards::chattering(double t, const std::vector<EventRecord>& events) {
  const double gap = opt_.min_event_gap * std::max(1.0, std::fabs(t));
  consecutive_ = (t - last_event_time_ <= gap) ? consecutive_ + 1 : 0;
  last_event_time_ = t;
  if (consecutive_ >= opt_.max_consecutive_events) {
    std::string who =
        events.empty() ? std::string("?") : events.back().block + ": " + events.back().what;
    throw SolverError("chattering: " + std::to_string(consecutive_) +
                          " consecutive events within " + fmt_time(gap) +
                          " s of each other near t = " + fmt_time(t) + " (last: " + who + ")",
                      "the model switches endlessly (e.g. an ideal sign or relay in a sliding "
                      "mode); add a boundary layer or hysteresis",
                      t);
  }
}

void EventGuards::stall(double t_new, double last_step, long new_steps,
                        const std::vector<EventRecord>& events, const std::string& last_nonfinite) {
  const bool tiny = std::fabs(last_step) <= 1e-12 * std::max(1.0, std::fabs(t_new));
  stalled_ = tiny ? stalled_ + static_cast<int>(new_steps) : 0;
  if (stalled_ < 500) return;
  const std::string cause = last_nonfinite.empty() ? "" : last_nonfinite + "; ";
  std::string last;  // the latest event nearby is the usual suspect (a switching block)
  if (!events.empty() &&
      std::fabs(events.back().t - t_new) <= 1e-6 * std::max(1.0, std::fabs(t_new)))
    last = " (last event: " + events.back().block + ": " + events.back().what +
           " at t = " + fmt_time(events.back().t) + ")";
  throw SolverError(
      cause + "the solver is stuck at t = " + fmt_time(t_new) + ": " + std::to_string(stalled_) +
          " steps in a row advanced less than 1e-12 s" + last,
      last_nonfinite.empty() ? "look for a singularity or a discontinuity without a zero crossing"
                             : "the model cannot be evaluated past this time; check that block",
      t_new);
}

// --- Limits ---

void check_step_budget(const Model& model, const SimOptions& opt, double hmax, int limiter) {
  if (!(hmax > 0) || !std::isfinite(hmax)) return;
  const double needed = (opt.t_end - opt.t_start) / hmax;
  if (needed <= static_cast<double>(opt.max_steps)) return;
  const std::string who =
      limiter < 0 ? std::string(opt.max_step == kAutomatic
                                    ? "the max_step setting (auto: (t_end - t_start) / 50)"
                                    : "the max_step setting")
                  : describe_block(model.blocks()[limiter].path, model.blocks()[limiter].type);
  throw SolverError(who + " limits the step to " + fmt_num(hmax) + " s: [" + fmt_num(opt.t_start) +
                        ", " + fmt_num(opt.t_end) + "] needs at least " + fmt_num(needed) +
                        " steps, more than max_steps = " + fmt_num(opt.max_steps),
                    limiter < 0 ? "raise max_step or max_steps"
                                : "a delay this short is nearly no delay: remove or lengthen "
                                  "it, or raise max_steps",
                    opt.t_start);
}

void check_max_steps(const SimOptions& opt, long steps, double t) {
  if (steps >= opt.max_steps)
    throw SolverError(
        "reached max_steps = " + std::to_string(opt.max_steps) + " at t = " + fmt_time(t),
        "raise max_steps, or look for fast dynamics or chattering", t);
}

void explain_zero_atol() {
  try {
    throw;
  } catch (const SolverError& e) {
    if (std::string(e.what()).find("CV_ILL_INPUT") == std::string::npos) return;
    throw SolverError(e.detail(),
                      "atol = 0 needs every state to stay nonzero (CVODE's error weights are "
                      "1 / (rtol |x| + atol)); set atol > 0",
                      e.time());
  } catch (...) {
  }
}

}  // namespace blocksim::sim
