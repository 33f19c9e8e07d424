// Helpers of the design tools' tests (tests/design/).
#pragma once

#include <cmath>
#include <initializer_list>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/registry.hpp"
#include "blocksim/simulator.hpp"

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

// Connects each (output, input) pair.
inline void connect_all(Diagram& d,
                        std::initializer_list<std::pair<const char*, const char*>> pairs) {
  for (const auto& [from, to] : pairs) d.connect(from, to);
}

// Settings of a run: t_end, output every dt, tolerances rtol and atol.
inline SimOptions run_options(double t_end, double dt, double rtol, double atol) {
  SimOptions o;
  o.t_end = t_end;
  o.output_step = dt;
  o.rtol = rtol;
  o.atol = atol;
  return o;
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
  connect_all(d, {{"delay.y", "err.u1"},
                  {"y.y", "err.u2"},
                  {"err.y", "wn2.u"},
                  {"wn2.y", "acc.u1"},
                  {"ydot.y", "damp.u"},
                  {"damp.y", "acc.u2"},
                  {"acc.y", "ydot.u"},
                  {"ydot.y", "y.u"}});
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
