// BallScrewActuator: the brake actuator of the paper's Section 4 (eq. 23, Table II), a DC servo
// motor driven through a voltage-to-current amplifier and a ball screw:
//
//   T_m = K_a K_i sat(V),   sat(V) = min(max(V, -v_max), v_max)
//   J_m w' = T_m - T_load - B_m w           (torque balance at the motor shaft)
//   x'     = K_m w                          (K_m: gear ratio of the ball screw)
//
// so that X/T_m = K_m / (s (J_m s + B_m)) as in eq. (23), and with T_load = 0 and no saturation
// X/V = K_m K_a K_i / (s (J_m s + B_m)). The load (disturbance) torque is subtracted at the
// torque summing point; unconnected, it is 0. Units are those of Table II (K_i in N/A, K_m a
// dimensionless ratio); the block only assumes they are consistent.
//
// With a finite v_max, zero crossings at V = v_max and V = -v_max locate the corners of the
// saturation to solver tolerance (the solver is restarted there). The saturation itself is
// evaluated from the present V, not from a mode, so that a voltage that jumps past the limit at
// an event (a PID's proportional kick at a reference step) is saturated at once.
//
// Partials: dT_m/dV = K_a K_i inside [-v_max, v_max], 0 outside; dx'/dw = K_m;
// dw'/dw = -B_m / J_m, dw'/dV = (dT_m/dV) / J_m, dw'/dload = -1 / J_m; position: d/dx = 1,
// velocity: d/dw = K_m.
//
// | ports   | inputs: V, load (optional); outputs: position x, velocity x', torque T_m (from V) |
// | params  | k_a = 2 A/V, k_i = 440, k_m = 0.1815, b_m = 33, j_m = 0.3228 (Table II);          |
// |         | x0 = 0, w0 = 0; v_max = inf (V)                                                   |
// | states  | continuous: x (position), w (motor speed)                                         |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class BallScrewActuator : public Block {
 public:
  static constexpr const char* kType = "BallScrewActuator";
  static constexpr const char* kDoc =
      "DC motor + ball screw: T = Ka Ki sat(V), Jm w' = T - T_load - Bm w, x' = Km w (eq. 23).";
  struct Params {
    double k_a = 2.0;
    double k_i = 440.0;
    double k_m = 0.1815;
    double b_m = 33.0;
    double j_m = 0.3228;
    double x0 = 0.0;
    double w0 = 0.0;
    double v_max = kInfinity;
  };
  enum Input { kVoltage = 0, kLoad = 1 };
  enum Output { kPosition = 0, kVelocity = 1, kTorque = 2 };

  static const ParamTable<Params>& param_table();
  explicit BallScrewActuator(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_derivatives(const Context& ctx, double* dx) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;

 private:
  double torque(const Context& ctx) const;
  Params p_;
  double k_torque_;               // K_a K_i
  std::vector<Partial> pattern_;  // the declared entries, for support::scatter
};

}  // namespace blocksim
