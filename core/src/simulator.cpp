#include "blocksim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "cvode_integrator.hpp"
#include "suggest.hpp"

namespace blocksim {
namespace {

std::string fmt_time(double t) {
  if (std::isnan(t)) return "an undefined time";  // never print "t = nan" to a user
  return format_number(t, 10);
}

std::string fmt_num(double x, int precision = 6) { return format_number(x, precision); }

// A count in a message: exact below a million, else three digits (1e13 samples).
std::string fmt_count(double n) {
  return n < 1e6 ? std::to_string(static_cast<long>(n)) : fmt_num(n, 3);
}

// True when no value is NaN or infinite (x * 0 is NaN exactly for those; the loop vectorises).
bool all_finite(const double* v, int n) {
  double acc = 0.0;
  for (int i = 0; i < n; ++i) acc += v[i] * 0.0;
  return acc == 0.0;
}

// CVODE's counters plus the engine's event counters.
SolverStats merge_stats(const SolverStats& events, const SolverStats& solver) {
  SolverStats s = solver;
  s.zero_crossings = events.zero_crossings;
  s.time_events = events.time_events;
  s.sample_hits = events.sample_hits;
  return s;
}

// One run of a model: owns every mutable buffer, implements the ODE for CVODE, drives events.
class Run final : public OdeSystem {
  using Clock = std::chrono::steady_clock;

 public:
  Run(const Model& m, const SimOptions& o) : model_(m), opt_(o) {
    const int nx = std::max(1, m.num_states());  // CVODE needs N >= 1: a dummy state, dx = 0
    x_.assign(nx, 0.0);
    const auto x0 = m.initial_states();
    std::copy(x0.begin(), x0.end(), x_.begin());
    tmp_.assign(nx, 0.0);
    xd_ = m.initial_discrete_states();
    if (xd_.empty()) xd_.push_back(0.0);
    signals_.assign(std::max(1, m.signal_size()), 0.0);
    zc_.assign(std::max(1, m.num_zero_crossings()), 0.0);
    zc_before_.assign(m.num_zero_crossings(), 0.0);
    zc_after_.assign(m.num_zero_crossings(), 0.0);
    handled_.assign(m.num_zero_crossings(), 0);
    for (const auto& fb : m.blocks()) {
      owned_work_.push_back(fb.block->make_work());
      work_.push_back(owned_work_.back().get());
    }
    frame_.xd = xd_.data();
    frame_.signals = signals_.data();
    frame_.work = work_.data();
    for (const auto& fb : m.blocks()) contexts_.emplace_back(&frame_, &fb.slots);
    for (const OutputEval& e : m.schedule()) {
      const FlatBlock& fb = m.blocks()[e.block];
      eval_.push_back({fb.block.get(), &contexts_[e.block], e.port,
                       signals_.data() + fb.slots.output_offsets[e.port],
                       fb.block->outputs()[e.port].width, e.block});
    }
    for (int b : m.state_blocks())
      derivs_.push_back(
          {m.blocks()[b].block.get(), &contexts_[b], m.blocks()[b].slots.x_offset, b});
    for (std::size_t b = 0; b < m.blocks().size(); ++b) {
      const Block& blk = *m.blocks()[b].block;
      for (std::size_t s = 0; s < blk.sample_times().size(); ++s)
        samples_.push_back({static_cast<int>(b), static_cast<int>(s), 0});
      event_blocks_.push_back(static_cast<int>(b));  // any block may have time events
      for (std::size_t z = 0; z < blk.zero_crossings().size(); ++z)
        zc_owner_.push_back({static_cast<int>(b), static_cast<int>(z)});
    }
    std::vector<int> rank(m.blocks().size(), static_cast<int>(m.blocks().size()));
    for (std::size_t i = m.schedule().size(); i-- > 0;)
      rank[m.schedule()[i].block] = static_cast<int>(i);
    std::stable_sort(
        samples_.begin(), samples_.end(),
        [&](const SampleClock& a, const SampleClock& b) { return rank[a.block] < rank[b.block]; });
    select_log();
    setup_output_grid();
    watch_ = opt_.timeout > 0 || static_cast<bool>(opt_.interrupt);
    last_poll_ = Clock::now();
    if (opt_.timeout > 0)  // beyond ~3 years: no deadline (and no overflow of the clock's type)
      deadline_ = opt_.timeout < 1e8 ? last_poll_ + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(opt_.timeout))
                                     : Clock::time_point::max();
  }

  Result run();

  // --- OdeSystem ---
  int rhs(double t, const double* x, double* dx) override {
    // One CVODE call may take thousands of steps: look at the clock from here too, every
    // poll_stride_ evaluations. A negative return makes CVODE give up at once; loop() throws.
    if (watch_ && (stop_ != Stop::None || (++polls_ >= poll_stride_ && poll_in_rhs(t)))) return -1;
    set_frame(t, x);
    if (!eval_outputs(false)) return 1;
    if (model_.num_states() == 0) {
      dx[0] = 0.0;
      return 0;
    }
    const DerivStep* current = nullptr;
    try {
      for (const DerivStep& d : derivs_) {
        current = &d;
        d.block->calc_derivatives(*d.ctx, dx + d.offset);
      }
    } catch (...) {
      rethrow_naming(current->flat);
    }
    if (all_finite(dx, model_.num_states())) return 0;
    for (const DerivStep& d : derivs_)
      for (int i = 0, n = d.block->num_states(); i < n; ++i)
        if (!std::isfinite(dx[d.offset + i])) {
          note_nonfinite(d.flat, "derivative of state " + std::to_string(i), t);
          return 1;
        }
    return 1;
  }

  int roots(double t, const double* x, double* g) override {
    set_frame(t, x);
    if (!eval_outputs(false)) return 1;
    eval_zero_crossings(g);
    return 0;
  }

 private:
  struct SampleClock {
    int block;
    int sample;
    long k;  // index of the next hit
  };
  // The schedule with every pointer resolved, so the RHS does no look-ups.
  struct EvalStep {
    const Block* block;
    const Context* ctx;
    int port;
    double* y;
    int width;
    int flat;  // index in the model, for messages
  };
  struct DerivStep {
    const Block* block;
    const Context* ctx;
    int offset;
    int flat;
  };
  struct Logged {
    int offset;
    int width;
  };

  void set_frame(double t, const double* x) {
    frame_.t = t;
    frame_.x = const_cast<double*>(x);  // Context exposes it read-only
  }

  // Evaluates every output in schedule order. `strict`: a non-finite value is an error now;
  // otherwise it is noted and reported as recoverable (CVODE retries with a smaller step).
  bool eval_outputs(bool strict) {
    const EvalStep* current = nullptr;
    try {  // free unless something throws: no work per block beyond remembering which one
      for (const EvalStep& e : eval_) {
        current = &e;
        e.block->calc_output(*e.ctx, e.port, e.y);
      }
    } catch (...) {
      rethrow_naming(current->flat);
    }
    if (all_finite(signals_.data(), model_.signal_size())) return true;
    for (const EvalStep& e : eval_)  // the first in evaluation order is the origin
      if (!all_finite(e.y, e.width)) {
        if (strict) nonfinite_.clear();
        note_nonfinite(e.flat, "output \"" + e.block->outputs()[e.port].name + "\"", frame_.t);
        break;
      }
    if (strict) throw_nonfinite();
    return false;
  }

  // Keeps the first non-finite value since the last accepted step: the root cause, not the
  // states CVODE's retries may have spoiled after it.
  void note_nonfinite(int b, const std::string& what, double t) {
    if (!nonfinite_.empty()) return;
    const FlatBlock& fb = model_.blocks()[b];
    nonfinite_ = describe_block(fb.path, fb.type) + ": " + what +
                 " is NaN or infinite at t = " + fmt_time(t);
    nonfinite_time_ = t;
  }

  // Inside a catch block: rethrows the exception a method of block b threw, naming the block.
  // Exceptions that are not blocksim errors (std::runtime_error, std::bad_alloc, a Python
  // error already converted by the binding) become SolverErrors.
  [[noreturn]] void rethrow_naming(int b) {
    const std::string who = describe_block(model_.blocks()[b].path, model_.blocks()[b].type);
    try {
      throw;
    } catch (Error& e) {
      e.add_context(who);
      throw;
    } catch (const std::bad_alloc&) {
      throw SolverError(who + ": out of memory at t = " + fmt_time(frame_.t), "", frame_.t);
    } catch (const std::exception& e) {
      throw SolverError(who + ": " + e.what() + " (at t = " + fmt_time(frame_.t) + ")", "",
                        frame_.t);
    } catch (...) {
      throw SolverError(who + ": unknown exception at t = " + fmt_time(frame_.t), "", frame_.t);
    }
  }

  // Polls the deadline and the interrupt callback from the right-hand side. The stride adapts
  // so that the clock is read about every 0.25-1 ms whatever one evaluation costs.
  bool poll_in_rhs(double t) {
    polls_ = 0;
    const auto now = Clock::now();
    const auto since = now - last_poll_;
    last_poll_ = now;
    if (since < std::chrono::microseconds(250)) {
      if (poll_stride_ < 4096) poll_stride_ *= 2;
    } else if (since > std::chrono::milliseconds(1) && poll_stride_ > 1) {
      poll_stride_ /= 2;
    }
    return check_stop(t, now);
  }

  // True when the run must stop: the wall-clock budget is spent or the interrupt callback says
  // so. Remembers why (stop_) for loop(), which throws.
  bool check_stop(double t, Clock::time_point now) {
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

  [[noreturn]] void throw_stop() {
    if (stop_ == Stop::Timeout)
      throw SolverError("wall-clock timeout of " + fmt_num(opt_.timeout) +
                            " s reached at t = " + fmt_time(stop_time_),
                        "raise \"timeout\" (seconds; 0: none), or look for what makes the run "
                        "slow (a stiff model with solver \"adams\", tight rtol, tiny max_step)",
                        stop_time_);
    throw Interrupted("interrupted at t = " + fmt_time(stop_time_), stop_time_);
  }

  // Inside a catch block: CVODE rejects error weights 1 / (rtol |x| + atol) that are infinite,
  // which atol = 0 gives as soon as a state is exactly 0. Say so; otherwise return.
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

  [[noreturn]] void throw_nonfinite() {
    throw SolverError(nonfinite_,
                      "check the block's parameters and inputs (division by zero, log or sqrt "
                      "of a negative value, an unstable loop)",
                      nonfinite_time_);
  }

  void select_log() {
    const auto& sigs = model_.signals();
    if (opt_.log.empty()) {
      for (const auto& s : sigs) add_logged(s);
      return;
    }
    for (const auto& name : opt_.log) {
      if (const SignalInfo* s = model_.find_signal(name)) {
        add_logged(*s);
        continue;
      }
      const int b = model_.find_block(name);
      if (b >= 0) {
        for (const auto& s : sigs)
          if (s.block == b) add_logged(s);
        continue;
      }
      std::vector<std::string> names;
      for (std::size_t i = 0; i < sigs.size() && i < 5000; ++i) names.push_back(sigs[i].name);
      const std::string shown = name.size() <= 200 ? name : name.substr(0, 197) + "...";
      throw DiagramError("cannot log \"" + shown + "\": no such signal",
                         suggestion_hint(name, names));
    }
  }

  void add_logged(const SignalInfo& s) {
    for (const auto& existing : result_.series)
      if (existing.name == s.name) return;
    logged_.push_back({s.offset, s.width});
    result_.series.push_back({s.name, s.width, {}});
  }

  void setup_output_grid() {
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
    const std::size_t rows =
        std::min<std::size_t>(grid_.size() + (every_step_ ? 1024 : 0), 1 << 20);
    result_.t.reserve(rows);
    for (std::size_t i = 0; i < logged_.size(); ++i)
      result_.series[i].data.reserve(rows * logged_[i].width);
  }

  void record(double t) {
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
      const double* v = signals_.data() + logged_[i].offset;
      result_.series[i].data.insert(result_.series[i].data.end(), v, v + logged_[i].width);
    }
  }

  // Log grid points in (t_prev, t_new) from the dense output of the step just taken.
  void log_inside_step(double t_new) {
    while (next_grid_ < grid_.size() && grid_[next_grid_] < t_new) {
      const double tq = grid_[next_grid_++];
      integ_->interpolate(tq, tmp_.data());
      set_frame(tq, tmp_.data());
      eval_outputs(true);
      record(tq);
    }
  }

  // After a failed call: log what the dense output of the last good internal step still holds.
  void salvage_outputs(double t) {
    const double tn = integ_->internal_time();
    const std::string cause = nonfinite_;
    while (next_grid_ < grid_.size() && grid_[next_grid_] <= tn) {
      const double tq = grid_[next_grid_++];
      if (tq <= t) continue;
      try {
        integ_->interpolate(tq, tmp_.data());
        set_frame(tq, tmp_.data());
        if (!eval_outputs(false)) break;
        record(tq);
      } catch (const Error&) {
        continue;  // outside the last step's interpolation interval
      } catch (...) {
        break;
      }
    }
    nonfinite_ = cause;
  }

  // Log at the current instant (state x_) if it is a grid point, or for every-step logging.
  void log_now(double t) {
    bool on_grid = false;
    // Grid points within rounding of t count as t (0.1 * 3 vs an event at 0.3), so CVODE is
    // never asked for an output time a few ulps ahead.
    const double tol = 1e-12 * std::max(1.0, std::fabs(t));
    while (next_grid_ < grid_.size() && grid_[next_grid_] <= t + tol) {
      on_grid = true;
      ++next_grid_;
    }
    if (on_grid || every_step_) record(t);
  }

  double sample_time(const SampleClock& c) const {
    const SampleTime& s = model_.blocks()[c.block].block->sample_times()[c.sample];
    return s.offset + static_cast<double>(c.k) * s.period;
  }

  double next_event_time() {
    double t = kInfinity;
    for (int b : event_blocks_)
      t = std::min(t, model_.blocks()[b].block->next_time_event(contexts_[b]));
    for (const auto& c : samples_) t = std::min(t, sample_time(c));
    return t;
  }

  bool due(double t_event, double t) const {
    return t_event <= t + 1e-13 * std::max(1.0, std::fabs(t));
  }

  // Runs every time event and sample hit due at time t (state x_). Returns true if any ran.
  bool handle_time_events(double t) {
    bool any = false;
    for (int round = 0;; ++round) {
      if (round > opt_.max_consecutive_events) {
        const FlatBlock& fb = model_.blocks()[last_timed_];
        throw SolverError("more than " + std::to_string(opt_.max_consecutive_events) +
                              " rounds of time events at t = " + fmt_time(t) + ", the last by " +
                              describe_block(fb.path, fb.type),
                          "that block keeps scheduling events at the current time (a period "
                          "too small to advance t?)",
                          t);
      }
      bool ran = false;
      for (int b : event_blocks_) {
        const Block& blk = *model_.blocks()[b].block;
        if (!due(blk.next_time_event(contexts_[b]), t)) continue;
        EventContext ec(&frame_, &model_.blocks()[b].slots, &changed_);
        guarded(b, [&] { blk.on_time_event(ec); });
        mark_handled(b, handled_);
        ++result_.stats.time_events;
        add_event(t, b, "time event");
        last_timed_ = b;
        ran = true;
      }
      if (ran) eval_outputs(true);
      bool sampled = false;
      for (auto& c : samples_) {  // in evaluation order, so a hold fed by a hold sees its new value
        if (!due(sample_time(c), t)) continue;
        EventContext ec(&frame_, &model_.blocks()[c.block].slots, &changed_);
        guarded(c.block, [&] { model_.blocks()[c.block].block->on_sample_hit(c.sample, ec); });
        mark_handled(c.block, handled_);
        ++c.k;
        last_timed_ = c.block;
        ++result_.stats.sample_hits;
        sampled = true;
        changed_ = true;
        eval_outputs(true);
      }
      if (!ran && !sampled) return any;
      any = true;
    }
  }

  bool handle_zero_crossings(double t) {
    root_flags_.assign(model_.num_zero_crossings(), 0);
    integ_->root_info(root_flags_);
    bool any = false;
    for (std::size_t i = 0; i < root_flags_.size(); ++i) {
      if (root_flags_[i] == 0) continue;
      const int b = zc_owner_[i].first, z = zc_owner_[i].second;  // (lambdas cannot capture
      const FlatBlock& fb = model_.blocks()[b];                   // structured bindings)
      EventContext ec(&frame_, &fb.slots, &changed_);
      const bool rising = root_flags_[i] > 0;
      guarded(b, [&] { fb.block->on_zero_crossing(z, rising, ec); });
      mark_handled(b, handled_);
      ++result_.stats.zero_crossings;
      add_event(t, b,
                "zero crossing \"" + fb.block->zero_crossings()[z].name + "\" (" +
                    (rising ? "rising" : "falling") + ")");
      any = true;
    }
    if (any) eval_outputs(true);
    return any;
  }

  // Runs f (an event handler of block b), naming the block in any error it throws.
  template <class F>
  void guarded(int b, F&& f) {
    try {
      f();
    } catch (...) {
      rethrow_naming(b);
    }
  }

  void eval_zero_crossings(double* g) {
    int current = -1;
    try {
      for (int b : model_.zc_blocks()) {
        current = b;
        const FlatBlock& fb = model_.blocks()[b];
        fb.block->calc_zero_crossings(contexts_[b], g + fb.zc_offset);
      }
    } catch (...) {
      rethrow_naming(current);
    }
  }
  void eval_zero_crossings(std::vector<double>& g) { eval_zero_crossings(g.data()); }

  // A block whose handler ran changes its own zero-crossing functions (modes): those changes
  // are not crossings.
  void mark_handled(int b, std::vector<char>& marks) const {
    const FlatBlock& fb = model_.blocks()[b];
    const auto n = static_cast<int>(fb.block->zero_crossings().size());
    std::fill(marks.begin() + fb.zc_offset, marks.begin() + fb.zc_offset + n, 1);
  }

  // Events make inputs jump; a zero-crossing function that jumped across zero with them was not
  // seen by CVODE's root finder. Fire those crossings too (respecting their directions), until
  // nothing changes, as Simulink's mode update after a major step does.
  void propagate_jumps(double t) {
    std::vector<char> next(handled_.size());
    for (int round = 0; round <= opt_.max_consecutive_events; ++round) {
      eval_zero_crossings(zc_after_);
      std::fill(next.begin(), next.end(), 0);
      bool fired = false;
      for (std::size_t i = 0; i < zc_owner_.size(); ++i) {
        if (handled_[i]) continue;
        const double g0 = zc_before_[i], g1 = zc_after_[i];
        const bool rising = g0 < 0 && g1 >= 0, falling = g0 > 0 && g1 <= 0;
        if (!rising && !falling) continue;
        const int b = zc_owner_[i].first, z = zc_owner_[i].second;
        const FlatBlock& fb = model_.blocks()[b];
        const Crossing dir = fb.block->zero_crossings()[z].direction;
        if ((dir == Crossing::Rising && !rising) || (dir == Crossing::Falling && !falling))
          continue;
        EventContext ec(&frame_, &fb.slots, &changed_);
        guarded(b, [&] { fb.block->on_zero_crossing(z, rising, ec); });
        mark_handled(b, next);
        ++result_.stats.zero_crossings;
        add_event(t, b,
                  "zero crossing \"" + fb.block->zero_crossings()[z].name + "\" (" +
                      (rising ? "rising" : "falling") + ", by a jump)");
        eval_outputs(true);
        fired = true;
      }
      if (!fired) return;
      handled_.swap(next);
      zc_before_.swap(zc_after_);
    }
    throw SolverError("zero crossings keep firing at t = " + fmt_time(t),
                      "event handlers switch each other endlessly; add hysteresis", t);
  }

  // Everything that happens at one instant: roots found by CVODE, time events and sample hits
  // due now, and the crossings they cause. Returns true when anything ran.
  bool handle_events_at(double t, bool root) {
    eval_zero_crossings(zc_before_);
    std::fill(handled_.begin(), handled_.end(), 0);
    bool any = false;
    if (root) any = handle_zero_crossings(t);
    if (any || due(next_event_time(), t)) any = handle_time_events(t) || any;
    if (any && model_.num_zero_crossings() > 0) propagate_jumps(t);
    return any;
  }

  void add_event(double t, int b, std::string what) {
    if (result_.events.size() < 100000)
      result_.events.push_back({t, model_.blocks()[b].path, std::move(what)});
  }

  void guard_chattering(double t) {
    const double gap = opt_.min_event_gap * std::max(1.0, std::fabs(t));
    consecutive_ = (t - last_event_time_ <= gap) ? consecutive_ + 1 : 0;
    last_event_time_ = t;
    if (consecutive_ >= opt_.max_consecutive_events) {
      std::string who = result_.events.empty()
                            ? std::string("?")
                            : result_.events.back().block + ": " + result_.events.back().what;
      throw SolverError("chattering: " + std::to_string(consecutive_) +
                            " consecutive events within " + fmt_time(gap) +
                            " s of each other near t = " + fmt_time(t) + " (last: " + who + ")",
                        "the model switches endlessly (e.g. an ideal sign or relay in a sliding "
                        "mode); add a boundary layer or hysteresis",
                        t);
    }
  }

  // Steps that no longer advance time (e.g. every trial past some t fails): stop with the cause.
  void guard_stall(double t_new, long new_steps) {
    const bool tiny = std::fabs(integ_->last_step()) <= 1e-12 * std::max(1.0, std::fabs(t_new));
    stalled_ = tiny ? stalled_ + static_cast<int>(new_steps) : 0;
    if (stalled_ < 500) return;
    const std::string cause = last_nonfinite_.empty() ? "" : last_nonfinite_ + "; ";
    std::string last;  // the latest event nearby is the usual suspect (a switching block)
    if (!result_.events.empty() &&
        std::fabs(result_.events.back().t - t_new) <= 1e-6 * std::max(1.0, std::fabs(t_new)))
      last = " (last event: " + result_.events.back().block + ": " + result_.events.back().what +
             " at t = " + fmt_time(result_.events.back().t) + ")";
    throw SolverError(cause + "the solver is stuck at t = " + fmt_time(t_new) + ": " +
                          std::to_string(stalled_) + " steps in a row advanced less than 1e-12 s" +
                          last,
                      last_nonfinite_.empty()
                          ? "look for a singularity or a discontinuity without a zero crossing"
                          : "the model cannot be evaluated past this time; check that block",
                      t_new);
  }

  void init_block(int b, std::vector<char>& done) {
    if (done[b]) return;
    done[b] = 1;
    const FlatBlock& fb = model_.blocks()[b];
    EventContext ec(&frame_, &fb.slots, &changed_);
    guarded(b, [&] { fb.block->initialize(ec); });
    if (fb.block->num_discrete_states() > 0 || fb.block->num_states() > 0) eval_outputs(false);
    nonfinite_.clear();
  }

  // A step limit that cannot cover [t_start, t_end] within max_steps fails now, not after
  // max_steps steps (a vanishing delay would otherwise spin for minutes).
  void check_step_budget(double hmax, int limiter) const {
    if (!(hmax > 0) || !std::isfinite(hmax)) return;
    const double needed = (opt_.t_end - opt_.t_start) / hmax;
    if (needed <= static_cast<double>(opt_.max_steps)) return;
    const std::string who =
        limiter < 0 ? std::string("the max_step setting")
                    : describe_block(model_.blocks()[limiter].path, model_.blocks()[limiter].type);
    throw SolverError(who + " limits the step to " + fmt_num(hmax) + " s: [" +
                          fmt_num(opt_.t_start) + ", " + fmt_num(opt_.t_end) + "] needs at least " +
                          fmt_num(needed) +
                          " steps, more than max_steps = " + fmt_num(opt_.max_steps),
                      limiter < 0 ? "raise max_step or max_steps"
                                  : "a delay this short is nearly no delay: remove or lengthen "
                                    "it, or raise max_steps",
                      opt_.t_start);
  }

  void run_step_hooks() {
    for (int b : model_.hook_blocks())
      guarded(b, [&] { model_.blocks()[b].block->on_step_accepted(contexts_[b], *work_[b]); });
  }

  void loop();

  const Model& model_;
  SimOptions opt_;
  Frame frame_;
  std::vector<double> x_, tmp_, xd_, signals_, zc_;
  std::vector<std::unique_ptr<Work>> owned_work_;
  std::vector<Work*> work_;
  std::vector<Context> contexts_;
  std::vector<EvalStep> eval_;
  std::vector<DerivStep> derivs_;
  std::vector<SampleClock> samples_;
  std::vector<int> event_blocks_;
  std::vector<std::pair<int, int>> zc_owner_;
  std::vector<int> root_flags_;
  std::vector<double> zc_before_, zc_after_;  // zero-crossing functions around an event
  std::vector<char> handled_;                 // crossings already handled at this instant
  std::vector<Logged> logged_;
  std::vector<double> grid_;
  std::size_t next_grid_ = 0;
  bool every_step_ = false;
  bool changed_ = false;
  std::unique_ptr<CvodeIntegrator> integ_;
  Result result_;
  std::string nonfinite_;
  double nonfinite_time_ = 0;
  std::string last_nonfinite_;
  int consecutive_ = 0;
  int stalled_ = 0;
  long steps_ = 0;  // internal steps at the previous return
  double last_event_time_ = -kInfinity;
  int last_timed_ = 0;  // the block of the last time event or sample hit
  // Interruption and the wall-clock budget.
  enum class Stop { None, Interrupt, Timeout };
  bool watch_ = false;  // an interrupt callback or a timeout is set
  Stop stop_ = Stop::None;
  double stop_time_ = 0;
  Clock::time_point deadline_ = Clock::time_point::max();
  Clock::time_point last_poll_;
  unsigned polls_ = 0, poll_stride_ = 1;
};

void Run::loop() {
  const double t0 = opt_.t_start;
  set_frame(t0, x_.data());
  // Initialise in evaluation order with the inputs available, re-evaluating after blocks with
  // discrete states (modes), so that e.g. a Saturation starts in the mode its input implies.
  eval_outputs(false);
  nonfinite_.clear();
  std::vector<char> done(model_.blocks().size(), 0);
  for (const EvalStep& e : eval_) init_block(e.flat, done);
  for (std::size_t b = 0; b < model_.blocks().size(); ++b) init_block(static_cast<int>(b), done);
  for (auto& c : samples_) {  // first hit at or after t0
    const SampleTime& s = model_.blocks()[c.block].block->sample_times()[c.sample];
    c.k = std::max(0L, static_cast<long>(std::ceil((t0 - s.offset) / s.period - 1e-9)));
  }
  eval_outputs(true);
  handle_time_events(t0);
  run_step_hooks();
  log_now(t0);

  IntegratorSettings is;
  is.bdf = opt_.method == Method::Bdf;
  is.rtol = opt_.rtol;
  // atol = 0 is a pure relative tolerance; the dummy state of a model without states is 0.
  is.atol = model_.num_states() == 0 && opt_.atol == 0 ? 1.0 : opt_.atol;
  double hmax = opt_.max_step > 0 ? opt_.max_step : kInfinity;
  int limiter = -1;  // the block that limits the step most, or -1 (the max_step setting)
  for (std::size_t b = 0; b < model_.blocks().size(); ++b) {
    const double h = model_.blocks()[b].block->max_step();
    if (h < hmax) {
      hmax = h;
      limiter = static_cast<int>(b);
    }
  }
  check_step_budget(hmax, limiter);
  is.max_step = std::isfinite(hmax) ? hmax : 0.0;
  is.initial_step = opt_.initial_step;
  for (const auto& fb : model_.blocks())
    for (const auto& z : fb.block->zero_crossings())
      is.root_directions.push_back(static_cast<int>(z.direction));
  integ_ = std::make_unique<CvodeIntegrator>(*this, static_cast<int>(x_.size()), t0, x_.data(), is);

  double t = t0;
  const double t_end = opt_.t_end;
  // One internal step per call when blocks need every accepted step (or the user logs them);
  // otherwise CVODE's normal mode, which interpolates to each output time itself.
  const bool one_step = every_step_ || !model_.hook_blocks().empty();
  while (t < t_end) {
    if (watch_ && check_stop(t, Clock::now())) throw_stop();
    if (due(next_event_time(), t)) {  // scheduled "now" by a handler of another event
      changed_ = false;
      handle_events_at(t, false);
      guard_chattering(t);
      run_step_hooks();
      integ_->reinit(t, x_.data());
    }
    const double t_stop = std::min(t_end, next_event_time());
    if (!(t_stop > t))
      throw SolverError("internal: an event at t = " + fmt_time(t_stop) + " was not handled", "",
                        t);
    double tout = t_stop;
    if (!one_step && next_grid_ < grid_.size()) tout = std::min(t_stop, grid_[next_grid_]);
    CvodeIntegrator::Outcome outcome;
    try {
      outcome = integ_->advance(tout, t_stop, one_step);
    } catch (...) {
      salvage_outputs(t);
      if (stop_ != Stop::None) {  // tripped in the right-hand side: stop where the solution is
        stop_time_ = std::max(t, integ_->internal_time());
        throw_stop();
      }
      if (!nonfinite_.empty()) throw_nonfinite();  // the root cause CVODE could not step past
      if (opt_.atol == 0) explain_zero_atol();
      throw;
    }
    if (!nonfinite_.empty()) last_nonfinite_ = nonfinite_;
    nonfinite_.clear();
    const long steps = integ_->steps();
    if (steps >= opt_.max_steps)
      throw SolverError("reached max_steps = " + std::to_string(opt_.max_steps) +
                            " at t = " + fmt_time(integ_->time()),
                        "raise max_steps, or look for fast dynamics or chattering", integ_->time());
    const double t_new = integ_->time();
    if (one_step) log_inside_step(t_new);
    std::copy(integ_->state(), integ_->state() + x_.size(), x_.begin());
    set_frame(t_new, x_.data());
    eval_outputs(true);
    run_step_hooks();

    changed_ = false;
    const bool root = outcome == CvodeIntegrator::Outcome::Root;
    const bool stop = outcome == CvodeIntegrator::Outcome::StopTime;  // also at t_end
    bool event = false;
    if (root || stop || due(next_event_time(), t_new)) {
      if (opt_.log_events) record(t_new);
      event = handle_events_at(t_new, root);
    }
    if (event) {
      stalled_ = 0;
      guard_chattering(t_new);
      if (opt_.log_events) record(t_new);
      run_step_hooks();  // hooks see the post-event values too: a jump is two points at t_new
      if (t_new < t_end) integ_->reinit(t_new, x_.data());
    } else {
      guard_stall(t_new, steps - steps_);
    }
    steps_ = steps;
    log_now(t_new);
    t = t_new;
    if (opt_.progress) opt_.progress(t);
  }
}

Result Run::run() {
  auto fail = [this](SolverError& e) {
    result_.ok = false;
    result_.error = e.what();
    if (integ_) result_.stats = merge_stats(result_.stats, integ_->stats());
    e.set_partial_result(std::make_shared<Result>(std::move(result_)));
  };
  try {
    loop();
  } catch (SolverError& e) {  // Interrupted too: rethrown as itself
    fail(e);
    throw;
  } catch (Error& e) {
    SolverError wrapped(e.what(), "", frame_.t);
    fail(wrapped);
    throw wrapped;
  } catch (const std::bad_alloc&) {
    SolverError wrapped("out of memory at t = " + fmt_time(frame_.t) + " after logging " +
                            std::to_string(result_.t.size()) + " rows of " +
                            std::to_string(result_.series.size()) + " signals",
                        "log fewer signals (\"log\") or fewer rows (output_step, max_samples)",
                        frame_.t);
    fail(wrapped);
    throw wrapped;
  } catch (const std::exception& e) {
    SolverError wrapped(
        std::string("unexpected error at t = ") + fmt_time(frame_.t) + ": " + e.what(), "",
        frame_.t);
    fail(wrapped);
    throw wrapped;
  }
  result_.stats = merge_stats(result_.stats, integ_->stats());
  return std::move(result_);
}

}  // namespace

Result simulate(const Model& model, const SimOptions& options) {
  check_sim_options(options);
  std::unique_ptr<Run> run;
  try {
    run = std::make_unique<Run>(model, options);
  } catch (const Error&) {
    throw;                             // e.g. a signal to log that does not exist
  } catch (const std::exception& e) {  // std::bad_alloc, std::length_error: buffers too large
    const bool memory =
        dynamic_cast<const std::bad_alloc*>(&e) || dynamic_cast<const std::length_error*>(&e);
    SolverError wrapped(
        std::string(memory ? "out of memory" : "unexpected error") +
            " while preparing the run's buffers (" + std::to_string(model.num_states()) +
            " states, " + std::to_string(model.signals().size()) + " signals): " + e.what(),
        memory ? "log fewer signals (\"log\"), or lower max_samples or the output grid's size" : "",
        options.t_start);
    auto partial = std::make_shared<Result>();
    partial->ok = false;
    partial->error = wrapped.what();
    wrapped.set_partial_result(std::move(partial));
    throw wrapped;
  }
  return run->run();
}

Result simulate(const Diagram& diagram, const SimOptions& options) {
  const Model model(diagram);
  return simulate(model, options);
}

}  // namespace blocksim
