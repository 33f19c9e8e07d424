#include "trim_check.hpp"

#include <cmath>

#include "blocksim/errors.hpp"

namespace blocksim::sim {

std::string describe_inconsistent(const Model& m, int offset, const std::string& name, double held,
                                  double computed, const std::vector<double>& dg_dx,
                                  const std::vector<std::string>& state_names) {
  std::string driver = "its driver";
  for (const SignalInfo& s : m.signals())
    if (offset >= s.offset && offset < s.offset + s.width) {
      const FlatBlock& fb = m.blocks()[s.block];
      driver = describe_block(fb.path, fb.type);
    }
  std::string states;
  int count = 0;
  for (std::size_t k = 0; k < dg_dx.size(); ++k) {
    if (dg_dx[k] == 0.0) continue;
    if (++count <= 4) states += (states.empty() ? "" : ", ") + state_names[k];
  }
  if (count > 4) states += " and " + std::to_string(count - 4) + " more";
  const std::string head = name + ": held at " + format_number(held) + ", but " + driver +
                           " computes " + format_number(computed) + " there";
  if (count == 0)
    return head +
           "; no continuous state moves its output toward it (none drives it, or it "
           "saturates): give the signal a driver with a state (an integrator), or set the "
           "driver's parameters so that it computes the held value";
  return head + "; the states it depends on (" + states +
         ") cannot make it so together with the other equations";
}

StartCheck check_start(const Model& m, const SimOptions& options,
                       const std::shared_ptr<const Snapshot>& point,
                       const std::vector<AnalysisPoint>& free, const std::vector<double>& u,
                       const Eigen::VectorXd& d, const Eigen::VectorXd& scale,
                       const std::vector<std::string>& state_names, double tolerance) {
  SimOptions o = options;
  o.initial_state = point;
  o.x0.clear();  // already in the point
  o.t_start = point->t;
  Run run(m, o);
  run.start_only();
  StartCheck out;
  out.dx = run.derivatives_here();
  Eigen::Index worst = -1;
  double worst_scaled = tolerance;
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    const double scaled = std::fabs(out.dx[static_cast<std::size_t>(i)] - d[i]) / scale[i];
    if (!(scaled <= worst_scaled)) {  // also NaN
      worst = i;
      worst_scaled = scaled;
    }
  }
  if (worst < 0) return out;
  const bool at_rest = d.cwiseAbs().maxCoeff() == 0.0;
  out.problem = std::string("a run from the operating point would not start ") +
                (at_rest ? "at rest" : "at the requested derivatives") + ": d(" +
                state_names[static_cast<std::size_t>(worst)] +
                ")/dt = " + format_number(out.dx[static_cast<std::size_t>(worst)]) +
                " there, not " + format_number(d[worst]) + " (scaled " +
                format_number(worst_scaled, 3) + ")";
  std::size_t jumper = free.size();
  double largest = tolerance;
  for (std::size_t j = 0; j < free.size(); ++j) {
    const double jump = std::fabs(run.signal_here(free[j].offset) - u[j]) / (1 + std::fabs(u[j]));
    if (!(jump <= largest)) {
      jumper = j;
      largest = jump;
    }
  }
  if (jumper < free.size())
    out.problem += ", as " + free[jumper].name + " starts at " +
                   format_number(run.signal_here(free[jumper].offset)) + ", not at the held " +
                   format_number(u[jumper]);
  return out;
}

}  // namespace blocksim::sim
