// StickSlipMass: a mass on a surface with static and kinetic (Coulomb) friction, pushed by a
// force F; its output is the velocity v. An event-driven block: a mode says whether it slides
// (and which way) or sticks, and only events change it.
//
//   sliding, mode s = +1 or -1 (the direction of v):   mass v' = F - kinetic s
//   stuck,   mode 0:                                    v = 0, v' = 0    while |F| <= breakaway
//
//   "stop"        g = v, watched while sliding: v reached 0. It sticks if |F| <= breakaway (v
//                 is set to exactly 0), otherwise it slides on in the direction of F.
//   "break_fwd"   g = F - breakaway, watched while stuck: F overcame static friction, it
//   "break_back"  g = F + breakaway                     slides in the direction of F.
//
// The tie rule and the mode refresh after a jump of F at another block's event are the built-in
// switching blocks' (blocksim/blocks/switching.hpp); breakaway >= kinetic, so that a mass that
// breaks away accelerates away from rest instead of sticking again at once.
//
// Partials (by the mode): d(v')/dF = 1/mass while sliding, 0 while stuck; dy/dv = 1.
//
// | ports   | inputs: F; outputs: v (no feedthrough)                                   |
// | params  | mass > 0 [kg] = 1, kinetic >= 0 [N] = 1, breakaway >= kinetic [N] = 1.5, v0 = 0 |
// | states  | continuous: v; discrete: mode (-1 sliding backwards, 0 stuck, +1 forwards) |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/blocks/switching.hpp"
#include "blocksim/params.hpp"

// [event-block]
class StickSlipMass : public blocksim::Block {
 public:
  static constexpr const char* kType = "StickSlipMass";
  static constexpr const char* kDoc =
      "Mass with static and kinetic friction: slides (mass v' = F - kinetic sign(v)) or sticks.";
  struct Params {
    double mass = 1.0;
    double kinetic = 1.0;
    double breakaway = 1.5;
    double v0 = 0.0;
  };
  static const blocksim::ParamTable<Params>& param_table();
  explicit StickSlipMass(const Params& p);

  void calc_output(const blocksim::Context& ctx, int port, double* y) const override;
  void calc_derivatives(const blocksim::Context& ctx, double* dx) const override;
  void calc_zero_crossings(const blocksim::Context& ctx, double* g) const override;
  void calc_partials(const blocksim::Context& ctx, double* values) const override;
  void initialize(blocksim::EventContext& ctx) const override;
  void on_zero_crossing(int index, bool rising, blocksim::EventContext& ctx) const override;
  double next_time_event(const blocksim::Context& ctx) const override;
  void on_time_event(blocksim::EventContext& ctx) const override;

 private:
  int mode_for(double v, double force, int mode) const;
  void update_mode(blocksim::EventContext& ctx) const;

  Params p_;
  blocksim::switching::Points static_band_;  // F against [-breakaway, breakaway]
};
// [event-block]
