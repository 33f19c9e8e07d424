// The DC-motor PI loop written directly against CVODE: the baseline the engine is measured by.
#pragma once

#include <vector>

namespace handwritten {

struct Output {
  std::vector<double> t, angle;
  long steps = 0, rhs_evals = 0;
};

// Same problem and settings as the engine benchmark: BDF, Newton, dense LU with CVODE's
// difference-quotient Jacobian, rtol 1e-6, atol 1e-9, t in [0, t_end], output every dt.
Output run_dc_motor(double t_end, double dt);

}  // namespace handwritten
