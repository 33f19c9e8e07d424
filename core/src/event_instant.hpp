// The procedure at an event instant (internal to the simulator): the zero crossings CVODE found,
// the time events and sample hits due, and the crossings their jumps cause, in the order that
// core/include/blocksim/simulator.hpp documents. Also the start instant (initialisation and the
// hits due at t_start) and the time of the next time event, CVODE's next stop time.
//
// Sample hits at one instant are ordered by the engine, not by the blocks: every hit reads its
// inputs as they are after all hits of the instant (Simulink's order: the outputs of the
// instant, then the updates that read them). Hits run block by block in evaluation order,
// outputs re-evaluated after each; a block already hit at this instant whose inputs have changed
// since (a block sampled later feeds it, or its own new output comes back through a loop) is
// hit again from its states as they were before the instant, until the inputs settle.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "blocksim/result.hpp"
#include "blocksim/sim_options.hpp"
#include "blocksim/snapshot.hpp"
#include "cvode_integrator.hpp"
#include "model_eval.hpp"

namespace blocksim::sim {

class EventInstant {
 public:
  EventInstant(ModelEval& ev, const SimOptions& opt, Result& result);

  // The instant t0: initialises every block (in evaluation order, with its inputs available),
  // finds each sample clock's first hit at or after t0 and runs the events due at t0.
  void start(double t0);

  // The instant t0 of a run continued from a snapshot: the sample clocks where it left them
  // (blocks, states and works are restored by the caller; nothing is initialised again), then
  // the events due at t0, if any are.
  void resume(double t0, const Snapshot& snap);
  // The next hit of each sample clock into blocks[b].clocks (sized by the caller).
  void save_clocks(std::vector<BlockSnapshot>& blocks) const;

  // Everything that happens at instant t (state in the frame, outputs evaluated). `roots`: the
  // integrator that stopped at a root, or nullptr. Returns true when anything ran.
  bool handle(double t, const CvodeIntegrator* roots);

  // The earliest pending time event or sample hit (<= now: due now), or kInfinity.
  double next_event_time() const;
  bool due(double t_event, double t) const {
    return t_event <= t + 1e-13 * std::max(1.0, std::fabs(t));
  }
  bool due_now(double t) const { return due(next_event_time(), t); }
  // The zero crossings that fired at the last handle(), as 2 * crossing + (1 if rising): the
  // crossing's index in the model's order (FlatBlock::zc_offset + its own index).
  const std::vector<int>& crossings_fired() const { return fired_; }

 private:
  struct SampleClock {
    int block;
    int sample;
    long k;        // index of the next hit
    double hit_t;  // the instant of its last hit
  };
  // A block with sample times, with what the engine needs to hit it again at one instant.
  struct SampledBlock {
    int block;
    int first_clock, num_clocks;  // its clocks in samples_ (contiguous)
    int nxd, nx;                  // its discrete and continuous states
    int saved;                    // offset in saved_: discrete, then continuous states
    int seen;                     // offset in seen_: its inputs, port after port
    int num_inputs;               // total input width
    double hit_t;                 // the instant of its last hit
    int repeats;                  // hits again at that instant
  };

  void init_block(int b, std::vector<char>& done);
  bool handle_time_events(double t);
  bool time_event_pass(double t);
  bool sample_pass(double t);
  void hit(const SampledBlock& s, const SampleClock& c);  // one on_sample_hit, then outputs
  void save_states(const SampledBlock& s);
  void restore_states(const SampledBlock& s);
  void note_inputs(const SampledBlock& s);
  bool inputs_changed(const SampledBlock& s) const;
  double sample_time(const SampleClock& c) const;

  bool handle_zero_crossings(double t, const CvodeIntegrator& integ);
  void propagate_jumps(double t);
  void fire_crossing(double t, std::size_t i, bool rising, std::vector<char>& marks, bool by_jump);
  void mark_handled(int b, std::vector<char>& marks) const;
  void add_event(double t, int b, std::string what);

  ModelEval& ev_;
  const SimOptions& opt_;
  Result& result_;
  std::vector<SampleClock> samples_;   // grouped by block, blocks in evaluation order
  std::vector<SampledBlock> sampled_;  // in evaluation order
  std::vector<double> saved_, seen_;
  std::vector<int> event_blocks_;
  std::vector<std::pair<int, int>> zc_owner_;  // (block, its crossing) of each crossing
  std::vector<int> root_flags_;
  std::vector<double> zc_before_, zc_after_;  // zero-crossing functions around an event
  std::vector<char> handled_, next_handled_;  // crossings already handled at this instant
  int last_timed_ = 0;                        // the block of the last time event or sample hit
  std::vector<int> fired_;                    // crossings_fired()
};

}  // namespace blocksim::sim
