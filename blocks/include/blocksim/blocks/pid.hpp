// PID controller, parallel form with setpoint weights, derivative filter, output limits and
// anti-windup; continuous (sample_time = 0) or discrete (forward Euler, sample_time > 0).
//
// Errors: e = r - y,  e_p = b r - y,  e_d = c r - y   (input "error": r = e, y = 0, b = c = 1)
// Continuous:
//   D = kd N (e_d - x_f),      x_f' = N (e_d - x_f)          [D(s) = kd N s / (s + N) E_d(s)]
//   v = kp e_p + x_i + D,      u = sat(v) = min(max(v, u_min), u_max)
//   x_i' = ki e                                       anti_windup = "none"
//        = 0 while v is saturated and ki e pushes v further out  ("clamping"; realised as
//          min(ki e, max(0, kt (u_max - v))) for ki e > 0, mirrored below, so that x_i can
//          slide along a limit without events)
//        = ki e + kb (u - v)                          ("back_calculation")
// Discrete, at t_k = k T (Simulink's forward-Euler discrete PID), u held between hits:
//   u_k = sat(v_k),  v_k = kp e_p,k + I_k + kd N (e_d,k - F_k)
//   I_{k+1} = I_k + T ki e_k  (+ T kb (u_k - v_k), or 0 when clamped),
//   F_{k+1} = F_k + T N (e_d,k - F_k)
// N = 1 / tf when the filter time constant tf > 0 is given. Zero crossings at v = u_min, u_max
// (none with clamping, whose integrator may slide along a limit).
//
// Partials (continuous form): with de/dr, de_p/dr, de_d/dr = 1, b, c and -1 for y (1 each for
// input e), dv = kp de_p + dx_i + kd N (de_d - dx_f); du = dv inside [u_min, u_max], 0 outside;
// dx_f' = N (de_d - dx_f); dx_i' = ki de (none), ki de + kb (du - dv) (back_calculation),
// clamping: the branch min/max takes (ki de, -kt dv or 0). Discrete form: none (u is held).
//
// | ports   | inputs: r, y (or e when input = "error"); outputs: u                        |
// | params  | kp = 1, ki = 0, kd = 0, n = 100, tf = 0, b = 1, c = 1, u_min/u_max = -+inf,  |
// |         | anti_windup = none/clamping/back_calculation, kb = 1, kt = 1e4, i0 = 0,    |
// |         | input = reference_measurement/error, sample_time = 0                        |
// | states  | continuous: x_i, x_f (when kd != 0); discrete form: I, F, u                  |
#pragma once

#include <string>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Pid : public Block {
 public:
  static constexpr const char* kType = "PID";
  static constexpr const char* kDoc =
      "PID controller (parallel form) with derivative filter, limits and anti-windup.";
  struct Params {
    double kp = 1.0, ki = 0.0, kd = 0.0;
    double n = 100.0;
    double tf = 0.0;
    double b = 1.0, c = 1.0;
    double u_min = -kInfinity, u_max = kInfinity;
    std::string anti_windup = "none";
    double kb = 1.0;
    double kt = 1e4;
    double i0 = 0.0;
    std::string input = "reference_measurement";
    double sample_time = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Pid(const Params& p);

  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_derivatives(const Context& ctx, double* dx) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_sample_hit(int sample, EventContext& ctx) const override;

 private:
  enum class Windup { None, Clamping, BackCalculation };
  struct Errors {
    double e, ep, ed;
  };
  Errors errors(const Context& ctx) const;
  double saturate(double v) const;
  // Integrator input given the unsaturated output v: continuous and discrete forms.
  double integrator_rate(double e, double v) const;
  double discrete_rate(double e, double v) const;

  Params p_;
  double n_;
  Windup windup_;
  bool error_input_, discrete_, has_d_, limited_;
  std::vector<Partial> pattern_;  // the declared entries, for support::scatter
};

}  // namespace blocksim
