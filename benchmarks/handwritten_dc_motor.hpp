// The DC-motor PI loop written directly against CVODE: the baseline the engine is measured by.
#pragma once

#include <vector>

namespace handwritten {

struct Output {
  std::vector<double> t, angle;
  long steps = 0, rhs_evals = 0, jac_evals = 0;
  double peak = 0;  // the largest angle (with find_peak: located as a zero of the speed)
};

// Same problem and settings as the engine benchmark: BDF, Newton, dense LU with CVODE's
// difference-quotient Jacobian, rtol 1e-6, atol 1e-9, t in [0, t_end], output every dt.
Output run_dc_motor(double t_end, double dt);
// The same with gain kp and, with find_peak, CVODE's root finder on the speed (falling zeros
// are the maxima of the angle), as the ensemble benchmark (B3) measures the overshoot. With
// engine_kernels, CVODE's vector and dense-matrix kernels are the engine's (SUNDIALS as
// installed here is built without optimisation; see core/src/sundials_kernels.hpp): the same
// arithmetic, so the same results, and the comparison of the engine's own overhead alone.
Output run_dc_motor(double t_end, double dt, double kp, bool find_peak,
                    bool engine_kernels = false);

}  // namespace handwritten
