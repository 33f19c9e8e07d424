// The guards of a run (internal to the simulator): they stop a run that would otherwise hang or
// go on with garbage, with a message that names the cause.
//
//   NonFinite     a NaN or infinite output or derivative: the first one is kept as the cause
//   StopPoll      the wall-clock budget (SimOptions::timeout) and the interrupt callback
//   EventGuards   the chattering guard (too many events too close together) and the stall
//                 guard (steps that no longer advance time)
//   check_step_budget, check_max_steps, explain_zero_atol: limits CVODE cannot meet
#pragma once

#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include "blocksim/model.hpp"
#include "blocksim/result.hpp"
#include "blocksim/sim_options.hpp"

namespace blocksim::sim {

// Numbers in messages.
std::string fmt_time(double t);  // never "nan": "an undefined time"
std::string fmt_num(double x, int precision = 6);
std::string fmt_count(double n);  // exact below a million, else three digits (1e13 samples)

// True when no value is NaN or infinite (x * 0 is NaN exactly for those, and a NaN survives
// any sum). Four independent sums: one would be a chain of dependent additions, which the
// compiler may not reorder, at one element per add latency.
inline bool all_finite(const double* v, int n) {
  double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    a0 += v[i] * 0.0;
    a1 += v[i + 1] * 0.0;
    a2 += v[i + 2] * 0.0;
    a3 += v[i + 3] * 0.0;
  }
  for (; i < n; ++i) a0 += v[i] * 0.0;
  return (a0 + a1) + (a2 + a3) == 0.0;
}

// The first non-finite value since the last accepted step: the root cause, not the states
// CVODE's retries may have spoiled after it.
class NonFinite {
 public:
  bool empty() const { return message_.empty(); }
  void clear() { message_.clear(); }
  // Keeps the first: "<block>: <what> is NaN or infinite at t = <t>".
  void note(const FlatBlock& fb, const std::string& what, double t);
  // After an accepted step: remembered for the stall guard's message, then forgotten.
  void accept() {
    if (!message_.empty()) last_ = message_;
    message_.clear();
  }
  const std::string& last() const { return last_; }
  [[noreturn]] void raise() const;

 private:
  std::string message_;
  double time_ = 0;
  std::string last_;
};

// Interruption and the wall-clock budget. One CVODE call may take thousands of steps, so the
// right-hand side polls too, every `stride` evaluations, with the stride adapted so that the clock
// is read about every 0.25-1 ms whatever one evaluation costs.
class StopPoll {
  using Clock = std::chrono::steady_clock;

 public:
  explicit StopPoll(const SimOptions& o);
  // From the right-hand side: true when the run must stop (the caller returns -1 to CVODE).
  bool in_rhs(double t) {
    return watch_ && (stop_ != Stop::None || (++polls_ >= stride_ && poll_in_rhs(t)));
  }
  // Once per solver call: throws when the run must stop (the clock is read for a timeout only).
  void check(double t) {
    if (watch_ && check_stop(t, timed_ ? Clock::now() : Clock::time_point{})) raise();
  }
  // After a solver call that failed: throws if the right-hand side had tripped, stopping where
  // the solution is (t_reached).
  void raise_if_tripped(double t_reached) {
    if (stop_ == Stop::None) return;
    stop_time_ = t_reached;
    raise();
  }
  bool tripped() const { return stop_ != Stop::None; }

 private:
  enum class Stop { None, Interrupt, Timeout };
  bool poll_in_rhs(double t);
  bool check_stop(double t, Clock::time_point now);
  [[noreturn]] void raise() const;

  const SimOptions& opt_;
  bool watch_ = false;  // an interrupt callback or a timeout is set
  bool timed_ = false;  // a timeout is set
  Stop stop_ = Stop::None;
  double stop_time_ = 0;
  Clock::time_point deadline_ = Clock::time_point::max();
  Clock::time_point last_poll_;
  unsigned polls_ = 0, stride_ = 1;
};

// Runs that make no progress.
class EventGuards {
 public:
  explicit EventGuards(const SimOptions& o) : opt_(o) {}
  // After an event instant t: N consecutive instants within min_event_gap (relative) of each
  // other are chattering. `events`: the run's records, the last names the suspect.
  void chattering(double t, const std::vector<EventRecord>& events);
  // After a step without events: 500 steps in a row smaller than 1e-12 s (relative) are a stall.
  void stall(double t_new, double last_step, long new_steps, const std::vector<EventRecord>& events,
             const std::string& last_nonfinite);
  void reset_stall() { stalled_ = 0; }

 private:
  const SimOptions& opt_;
  int consecutive_ = 0;
  int stalled_ = 0;
  double last_event_time_ = -std::numeric_limits<double>::infinity();
};

// A step limit that cannot cover [t_start, t_end] within max_steps fails now, not after
// max_steps steps (a vanishing delay would otherwise spin for minutes). `limiter`: the block
// that limits the step most, or -1 (the max_step setting).
void check_step_budget(const Model& model, const SimOptions& opt, double hmax, int limiter);
void check_max_steps(const SimOptions& opt, long steps, double t);

// Inside a catch block: CVODE rejects error weights 1 / (rtol |x| + atol) that are infinite,
// which atol = 0 gives as soon as a state is exactly 0. Say so; otherwise return.
void explain_zero_atol();

}  // namespace blocksim::sim
