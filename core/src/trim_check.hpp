// What trim (trim.cpp) says about its point beyond the residuals (internal): why a free signal's
// driver does not compute the held value there, and how a run from the point starts.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "blocksim/model.hpp"
#include "blocksim/sim_options.hpp"
#include "blocksim/snapshot.hpp"
#include "run.hpp"

namespace blocksim::sim {

// "pi.u: held at 733, but block "pi" (PID) computes 0 there; ..." with the reason: its output
// depends on no continuous state (dg_dx = d(driver output)/dx all zero), or the states it
// depends on cannot make it so together with the other equations (a singular point).
std::string describe_inconsistent(const Model& m, int offset, const std::string& name, double held,
                                  double computed, const std::vector<double>& dg_dx,
                                  const std::vector<std::string>& state_names);

struct StartCheck {
  std::vector<double> dx;  // dx/dt as the run starts
  std::string problem;     // "" when the run starts at rest (at the requested derivatives)
};

// A run from `point` at its start instant, the free signals computed by their drivers: dx/dt
// there against the requested derivatives d, |dx_i - d_i| <= tolerance * scale_i for every
// state, else `problem` names the largest offence (scaled) and the free signal that jumps most
// from its held value u.
StartCheck check_start(const Model& m, const SimOptions& options,
                       const std::shared_ptr<const Snapshot>& point,
                       const std::vector<AnalysisPoint>& free, const std::vector<double>& u,
                       const Eigen::VectorXd& d, const Eigen::VectorXd& scale,
                       const std::vector<std::string>& state_names, double tolerance);

}  // namespace blocksim::sim
