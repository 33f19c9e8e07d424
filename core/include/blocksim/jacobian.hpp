// The Jacobian df/dx of a model's continuous dynamics at a point of a run: the one the solver
// assembles for Newton's matrix (from the blocks' partial derivatives and, for blocks that give
// none, coloured difference quotients), next to central differences of the whole right-hand
// side, for checks and analysis.
#pragma once

#include <vector>

#include "blocksim/model.hpp"
#include "blocksim/sim_options.hpp"

namespace blocksim {

struct JacobianAt {
  double t = 0;
  std::vector<double> x;  // the states there
  int n = 0;
  // n x n, row-major: d(dx_i/dt)/dx_j as the solver assembles it (0 outside the pattern).
  std::vector<double> assembled;
  // n x n, row-major: central differences of the right-hand side, one state at a time.
  std::vector<double> central;
  // n x n, row-major: 1 where the composed pattern has an entry.
  std::vector<char> structural;
  int colours = 0;         // directional derivatives per assembled Jacobian
  int numeric_blocks = 0;  // blocks differentiated by difference quotients
};

// Runs the model from options.t_start to options.t_end and evaluates both there, with the
// modes and discrete states the run left. Throws what simulate() throws.
JacobianAt jacobian_at(const Model& model, const SimOptions& options);

}  // namespace blocksim
