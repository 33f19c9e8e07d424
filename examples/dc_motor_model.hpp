// The paper's DC-motor position loop (Section 3, Table I) built from core blocks only:
//   plant  X/V = K / (s [(J s + b)(L s + R) + K^2]),  PI controller V = Kp e + Ki int(e),
//   e = r - x, unit step reference at t = 0.
// States: theta' = w, J w' = K i - b w, L i' = V - R i - K w. The electrical pole near
// -1.45e6 rad/s makes the problem stiff.
#pragma once

#include "blocksim/diagram.hpp"

namespace dc_motor {

struct Params {
  double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274;
  double kp = 17.0, ki = 200.0;
};

inline blocksim::Diagram pi_loop(const Params& p = {}) {
  using blocksim::Json;
  blocksim::Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("Sum", "err", {{"signs", "+-"}});
  d.add("Integrator", "e_int");
  d.add("Gain", "kp", {{"k", p.kp}});
  d.add("Gain", "ki", {{"k", p.ki}});
  d.add("Sum", "volt", {{"signs", "++"}});
  d.add("Sum", "v_net", {{"signs", "+--"}});  // V - R i - K w
  d.add("Gain", "inv_L", {{"k", 1.0 / p.L}});
  d.add("Integrator", "current");
  d.add("Gain", "R", {{"k", p.R}});
  d.add("Gain", "back_emf", {{"k", p.K}});
  d.add("Gain", "torque_const", {{"k", p.K}});
  d.add("Sum", "torque", {{"signs", "+-"}});  // K i - b w
  d.add("Gain", "friction", {{"k", p.b}});
  d.add("Gain", "inv_J", {{"k", 1.0 / p.J}});
  d.add("Integrator", "speed");
  d.add("Integrator", "angle");

  d.connect("ref.y", "err.u1");
  d.connect("angle.y", "err.u2");
  d.connect("err.y", "e_int.u");
  d.connect("err.y", "kp.u");
  d.connect("e_int.y", "ki.u");
  d.connect("kp.y", "volt.u1");
  d.connect("ki.y", "volt.u2");
  d.connect("volt.y", "v_net.u1");
  d.connect("R.y", "v_net.u2");
  d.connect("back_emf.y", "v_net.u3");
  d.connect("v_net.y", "inv_L.u");
  d.connect("inv_L.y", "current.u");
  d.connect("current.y", "R.u");
  d.connect("speed.y", "back_emf.u");
  d.connect("current.y", "torque_const.u");
  d.connect("torque_const.y", "torque.u1");
  d.connect("friction.y", "torque.u2");
  d.connect("speed.y", "friction.u");
  d.connect("torque.y", "inv_J.u");
  d.connect("inv_J.y", "speed.u");
  d.connect("speed.y", "angle.u");
  return d;
}

}  // namespace dc_motor
