// Helpers of the design tools' tests (tests/design/).
#pragma once

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/registry.hpp"

namespace blocksim::design_test {

inline const std::string kMsd =
    std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/mass_spring_damper_pid.json";

inline double overshoot_of(double zeta) {
  return std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta));
}
inline double peak_time_of(double zeta, double w_n) {
  return M_PI / (w_n * std::sqrt(1 - zeta * zeta));
}

inline std::set<std::string> param_names(const std::string& type) {
  std::set<std::string> out;
  for (const auto& s : default_registry().get(type).params) out.insert(s.name);
  return out;
}

inline std::set<std::string> keys(const Json& j) {
  std::set<std::string> out;
  for (auto it = j.begin(); it != j.end(); ++it) out.insert(it.key());
  return out;
}

// Step (time t_step, initial -> final) -> TransportDelay -> y'' = w_n^2 (u - y) - 2 zeta w_n y';
// without `connect_ref` the delay's input is left for the caller.
inline Diagram delayed_loop(double zeta, double w_n, double delay, double t_step, double initial,
                            double final, bool connect_ref = true) {
  Diagram d;
  d.add("Step", "ref", {{"time", t_step}, {"initial", initial}, {"final", final}});
  d.add("TransportDelay", "delay", {{"delay", delay}, {"initial", initial}});
  d.add("Sum", "err", {{"signs", "+-"}});
  d.add("Gain", "wn2", {{"k", w_n * w_n}});
  d.add("Gain", "damp", {{"k", 2 * zeta * w_n}});
  d.add("Sum", "acc", {{"signs", "+-"}});
  d.add("Integrator", "ydot");
  d.add("Integrator", "y", {{"x0", {initial}}});
  if (connect_ref) d.connect("ref.y", "delay.u");
  d.connect("delay.y", "err.u1");
  d.connect("y.y", "err.u2");
  d.connect("err.y", "wn2.u");
  d.connect("wn2.y", "acc.u1");
  d.connect("ydot.y", "damp.u");
  d.connect("damp.y", "acc.u2");
  d.connect("acc.y", "ydot.u");
  d.connect("ydot.y", "y.u");
  return d;
}

// The sampled 2 % settling time: the last sample outside the band (an independent check).
inline double sampled_settling(const std::vector<double>& t, const std::vector<double>& y,
                               double final, double size, double t_step) {
  double last = t_step;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_step && std::fabs(y[i] - final) > 0.02 * size) last = t[i];
  return last - t_step;
}

}  // namespace blocksim::design_test
