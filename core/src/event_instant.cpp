#include "event_instant.hpp"

#include <algorithm>
#include <cmath>

#include "blocksim/errors.hpp"

namespace blocksim::sim {
namespace {

// Hits of one block again at one instant before its inputs count as never settling: the block,
// or one feeding it, passes its input through at a hit inside a loop without delay.
constexpr int kMaxRepeats = 100;

}  // namespace

EventInstant::EventInstant(ModelEval& ev, const SimOptions& opt, Result& result)
    : ev_(ev), opt_(opt), result_(result) {
  const Model& m = ev.model();
  const int nzc = m.num_zero_crossings();
  zc_before_.assign(nzc, 0.0);
  zc_after_.assign(nzc, 0.0);
  handled_.assign(nzc, 0);
  next_handled_.assign(nzc, 0);
  root_flags_.assign(nzc, 0);
  fired_.reserve(2 * static_cast<std::size_t>(nzc) + 16);  // no allocation at events
  const int nb = static_cast<int>(m.blocks().size());
  for (int b = 0; b < nb; ++b) {
    if (m.blocks()[b].block->has_time_events()) event_blocks_.push_back(b);
    for (std::size_t z = 0; z < m.blocks()[b].block->zero_crossings().size(); ++z)
      zc_owner_.push_back({b, static_cast<int>(z)});
  }
  // Sampled blocks in evaluation order (blocks without outputs last, in model order).
  std::vector<int> rank(nb, nb);
  const std::vector<int> order = ev.evaluation_order();
  for (std::size_t i = order.size(); i-- > 0;) rank[order[i]] = static_cast<int>(i);
  std::vector<int> blocks;
  for (int b = 0; b < nb; ++b)
    if (!m.blocks()[b].block->sample_times().empty()) blocks.push_back(b);
  std::stable_sort(blocks.begin(), blocks.end(), [&](int a, int b) { return rank[a] < rank[b]; });
  int saved = 0, seen = 0;
  for (int b : blocks) {
    const FlatBlock& fb = m.blocks()[b];
    SampledBlock s{};
    s.block = b;
    s.first_clock = static_cast<int>(samples_.size());
    s.num_clocks = static_cast<int>(fb.block->sample_times().size());
    for (int c = 0; c < s.num_clocks; ++c) samples_.push_back({b, c, 0, -kInfinity});
    s.nxd = fb.block->num_discrete_states();
    s.nx = fb.block->num_states();
    s.saved = saved;
    saved += s.nxd + s.nx;
    s.seen = seen;
    for (int w : fb.slots.input_widths) s.num_inputs += w;
    seen += s.num_inputs;
    s.hit_t = -kInfinity;
    sampled_.push_back(s);
  }
  saved_.assign(saved, 0.0);
  seen_.assign(seen, 0.0);
}

// --- The start instant ---

void EventInstant::init_block(int b, std::vector<char>& done) {
  if (done[b]) return;
  done[b] = 1;
  const FlatBlock& fb = ev_.block(b);
  EventContext ec = ev_.event_context(b);
  ev_.changed = false;
  ev_.guarded(b, [&] { fb.block->initialize(ec); });
  ev_.changed = false;
}

void EventInstant::start(double t0) {
  ev_.set_frame(t0, ev_.x.data());
  // Initialise in evaluation order with the inputs available, so that e.g. a Saturation starts
  // in the mode its input implies: each block just before its first output is evaluated, so it
  // sees its drivers as they are after their own initialisation. One pass: linear in the size
  // (re-evaluating everything after each block that set a mode made the start quadratic).
  ev_.eval_outputs(false);  // from the initial states, for inputs read without feedthrough
  std::vector<char> done(ev_.model().blocks().size(), 0);
  const std::vector<int> order = ev_.evaluation_order();
  for (std::size_t k = 0; k < order.size(); ++k) {
    init_block(order[k], done);
    ev_.eval_output_step(k);
  }
  ev_.nonfinite.clear();
  for (std::size_t b = 0; b < ev_.model().blocks().size(); ++b)  // blocks without outputs
    init_block(static_cast<int>(b), done);
  for (auto& c : samples_) {  // first hit at or after t0
    const SampleTime& s = ev_.block(c.block).block->sample_times()[c.sample];
    c.k = std::max(0L, static_cast<long>(std::ceil((t0 - s.offset) / s.period - 1e-9)));
  }
  ev_.eval_outputs(true);
  handle_time_events(t0);
}

void EventInstant::resume(double t0, const Snapshot& snap) {
  ev_.set_frame(t0, ev_.x.data());
  for (auto& c : samples_) c.k = snap.blocks[c.block].clocks[c.sample];
  ev_.eval_outputs(true);
  handle_time_events(t0);
}

void EventInstant::save_clocks(std::vector<BlockSnapshot>& blocks) const {
  for (const auto& c : samples_) blocks[c.block].clocks[c.sample] = c.k;
}

// --- Time events and sample hits ---

double EventInstant::sample_time(const SampleClock& c) const {
  const SampleTime& s = ev_.block(c.block).block->sample_times()[c.sample];
  return s.offset + static_cast<double>(c.k) * s.period;
}

double EventInstant::next_event_time() const {
  double t = kInfinity;
  for (int b : event_blocks_) t = std::min(t, ev_.block(b).block->next_time_event(ev_.context(b)));
  for (const auto& c : samples_) t = std::min(t, sample_time(c));
  for (const auto& s : sampled_)  // hit at this instant, but its inputs moved on: hit again now
    if (s.hit_t == ev_.frame.t && inputs_changed(s)) t = std::min(t, ev_.frame.t);
  return t;
}

// Runs every time event and sample hit due at time t (state in the frame), in rounds until none
// is due. Returns true if any ran.
bool EventInstant::handle_time_events(double t) {
  bool any = false;
  for (int round = 0;; ++round) {
    if (round > opt_.max_consecutive_events) {
      const FlatBlock& fb = ev_.block(last_timed_);
      throw SolverError("more than " + std::to_string(opt_.max_consecutive_events) +
                            " rounds of time events at t = " + fmt_time(t) + ", the last by " +
                            describe_block(fb.path, fb.type),
                        "that block keeps scheduling events at the current time (a period "
                        "too small to advance t?)",
                        t);
    }
    const bool ran = time_event_pass(t);
    const bool sampled = sample_pass(t);
    if (!ran && !sampled) return any;
    any = true;
  }
}

// The time events due, in model order, then the outputs.
bool EventInstant::time_event_pass(double t) {
  bool ran = false;
  for (int b : event_blocks_) {
    const Block& blk = *ev_.block(b).block;
    if (!due(blk.next_time_event(ev_.context(b)), t)) continue;
    EventContext ec = ev_.event_context(b);
    ev_.note_handler(b);
    ev_.guarded(b, [&] { blk.on_time_event(ec); });
    mark_handled(b, handled_);
    ++result_.stats.time_events;
    add_event(t, b, "time event");
    last_timed_ = b;
    ran = true;
  }
  if (ran) ev_.eval_outputs(true);
  return ran;
}

// The sample hits due, block by block in evaluation order (so a hold fed by a hold sees its new
// value), and the hits again of blocks whose inputs changed after their hit at this instant.
bool EventInstant::sample_pass(double t) {
  bool sampled = false;
  for (SampledBlock& s : sampled_) {
    bool hit_now = false;
    for (int i = 0; i < s.num_clocks; ++i) {
      SampleClock& c = samples_[s.first_clock + i];
      if (!due(sample_time(c), t)) continue;
      if (s.hit_t != t) {  // its first hit at this instant: keep the states it starts from
        save_states(s);
        s.hit_t = t;
        s.repeats = 0;
      }
      c.hit_t = t;
      hit(s, c);
      ++c.k;
      ++result_.stats.sample_hits;
      hit_now = true;
    }
    if (hit_now || s.hit_t != t || !inputs_changed(s)) {
      sampled = sampled || hit_now;
      continue;
    }
    if (s.repeats >= kMaxRepeats) {
      const FlatBlock& fb = ev_.block(s.block);
      ev_.guarded(s.block, [&] {
        throw SolverError(fb.type + ": the input still changes after " +
                              format_number(kMaxRepeats) +
                              " re-samplings at the hit at t = " + format_number(t),
                          "a sampled block that passes its input through at a hit (a hold) "
                          "sits in a loop without delay, here or upstream: use a UnitDelay in "
                          "the loop",
                          t);
      });
    }
    ++s.repeats;
    restore_states(s);  // as if this were its first hit at this instant, with the new inputs
    for (int i = 0; i < s.num_clocks; ++i) {
      SampleClock& c = samples_[s.first_clock + i];
      if (c.hit_t == t) hit(s, c);
    }
    sampled = true;
  }
  return sampled;
}

void EventInstant::hit(const SampledBlock& s, const SampleClock& c) {
  note_inputs(s);
  EventContext ec = ev_.event_context(s.block);
  const Block& blk = *ev_.block(s.block).block;
  ev_.note_handler(s.block);
  ev_.guarded(s.block, [&] { blk.on_sample_hit(c.sample, ec); });
  mark_handled(s.block, handled_);
  last_timed_ = s.block;
  ev_.changed = true;
  ev_.eval_outputs(true);
}

void EventInstant::save_states(const SampledBlock& s) {
  const BlockSlots& slots = ev_.block(s.block).slots;
  std::copy_n(ev_.xd.data() + slots.xd_offset, s.nxd, saved_.data() + s.saved);
  std::copy_n(ev_.x.data() + slots.x_offset, s.nx, saved_.data() + s.saved + s.nxd);
}

void EventInstant::restore_states(const SampledBlock& s) {
  const BlockSlots& slots = ev_.block(s.block).slots;
  std::copy_n(saved_.data() + s.saved, s.nxd, ev_.xd.data() + slots.xd_offset);
  std::copy_n(saved_.data() + s.saved + s.nxd, s.nx, ev_.x.data() + slots.x_offset);
}

void EventInstant::note_inputs(const SampledBlock& s) {
  const BlockSlots& slots = ev_.block(s.block).slots;
  double* out = seen_.data() + s.seen;
  for (std::size_t p = 0; p < slots.input_offsets.size(); ++p) {
    out = std::copy_n(ev_.signals.data() + slots.input_offsets[p], slots.input_widths[p], out);
  }
}

bool EventInstant::inputs_changed(const SampledBlock& s) const {
  const BlockSlots& slots = ev_.block(s.block).slots;
  const double* seen = seen_.data() + s.seen;
  for (std::size_t p = 0; p < slots.input_offsets.size(); ++p) {
    const double* u = ev_.signals.data() + slots.input_offsets[p];
    for (int k = 0; k < slots.input_widths[p]; ++k)
      if (*seen++ != u[k]) return true;
  }
  return false;
}

// --- Zero crossings ---

// Crossing i fires: its block's handler, the record and the count. The caller re-evaluates the
// outputs.
void EventInstant::fire_crossing(double t, std::size_t i, bool rising, std::vector<char>& marks,
                                 bool by_jump) {
  const int b = zc_owner_[i].first, z = zc_owner_[i].second;  // (lambdas cannot capture
  const FlatBlock& fb = ev_.block(b);                         // structured bindings)
  EventContext ec = ev_.event_context(b);
  ev_.note_handler(b);
  ev_.guarded(b, [&] { fb.block->on_zero_crossing(z, rising, ec); });
  mark_handled(b, marks);
  ++result_.stats.zero_crossings;
  if (fired_.size() < fired_.capacity()) fired_.push_back(2 * static_cast<int>(i) + rising);
  add_event(t, b,
            "zero crossing \"" + fb.block->zero_crossings()[z].name + "\" (" +
                (rising ? "rising" : "falling") + (by_jump ? ", by a jump)" : ")"));
}

bool EventInstant::handle_zero_crossings(double t, const CvodeIntegrator& integ) {
  std::fill(root_flags_.begin(), root_flags_.end(), 0);
  integ.root_info(root_flags_);
  bool any = false;
  for (std::size_t i = 0; i < root_flags_.size(); ++i) {
    if (root_flags_[i] == 0) continue;
    fire_crossing(t, i, root_flags_[i] > 0, handled_, false);
    any = true;
  }
  if (any) ev_.eval_outputs(true);
  return any;
}

// A block whose handler ran changes its own zero-crossing functions (modes): those changes are
// not crossings.
void EventInstant::mark_handled(int b, std::vector<char>& marks) const {
  const FlatBlock& fb = ev_.block(b);
  const auto n = static_cast<int>(fb.block->zero_crossings().size());
  std::fill(marks.begin() + fb.zc_offset, marks.begin() + fb.zc_offset + n, 1);
}

// Events make inputs jump; a zero-crossing function that jumped across zero with them was not
// seen by CVODE's root finder. Fire those crossings too (respecting their directions), until
// nothing changes, as Simulink's mode update after a major step does.
void EventInstant::propagate_jumps(double t) {
  for (int round = 0; round <= opt_.max_consecutive_events; ++round) {
    ev_.eval_zero_crossings(zc_after_.data());
    std::fill(next_handled_.begin(), next_handled_.end(), 0);
    bool fired = false;
    for (std::size_t i = 0; i < zc_owner_.size(); ++i) {
      if (handled_[i]) continue;
      const double g0 = zc_before_[i], g1 = zc_after_[i];
      const bool rising = g0 < 0 && g1 >= 0, falling = g0 > 0 && g1 <= 0;
      if (!rising && !falling) continue;
      const Crossing dir =
          ev_.block(zc_owner_[i].first).block->zero_crossings()[zc_owner_[i].second].direction;
      if ((dir == Crossing::Rising && !rising) || (dir == Crossing::Falling && !falling)) continue;
      fire_crossing(t, i, rising, next_handled_, true);
      ev_.eval_outputs(true);
      fired = true;
    }
    if (!fired) return;
    handled_.swap(next_handled_);
    zc_before_.swap(zc_after_);
  }
  throw SolverError("zero crossings keep firing at t = " + fmt_time(t),
                    "event handlers switch each other endlessly; add hysteresis", t);
}

bool EventInstant::handle(double t, const CvodeIntegrator* roots) {
  fired_.clear();
  ev_.eval_zero_crossings(zc_before_.data());
  std::fill(handled_.begin(), handled_.end(), 0);
  bool any = false;
  if (roots) any = handle_zero_crossings(t, *roots);
  if (any || due_now(t)) any = handle_time_events(t) || any;
  if (any && ev_.model().num_zero_crossings() > 0) propagate_jumps(t);
  return any;
}

void EventInstant::add_event(double t, int b, std::string what) {
  if (result_.events.size() < 100000)
    result_.events.push_back({t, ev_.block(b).path, std::move(what)});
}

}  // namespace blocksim::sim
