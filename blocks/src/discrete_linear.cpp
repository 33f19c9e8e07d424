#include "blocksim/blocks/discrete_linear.hpp"

#include <algorithm>
#include <string>

#include "blocksim/errors.hpp"

namespace blocksim {

DiscreteLinear::DiscreteLinear(LinearSystem sys, std::vector<double> x0, double sample_time,
                               double offset)
    : sys_(std::move(sys)) {
  declare_no_time_events();
  sys_.check_shapes();
  sys_.finish();
  n_ = sys_.states();
  m_ = sys_.inputs();
  if (x0.empty()) x0.assign(n_, 0.0);
  if (static_cast<int>(x0.size()) != n_)
    throw ParamError("x0", "must have " + std::to_string(n_) + " elements (the states), got " +
                               std::to_string(x0.size()));
  add_input("u", m_);
  add_output("y", sys_.outputs(),
             sys_.has_feedthrough() ? Feedthrough::all() : Feedthrough::none());
  std::vector<double> xd(x0);  // x[k], x[k+1], u[k]
  xd.insert(xd.end(), x0.begin(), x0.end());
  xd.resize(2 * n_ + m_, 0.0);
  add_discrete_states(xd);
  add_sample_time(sample_time, offset);  // checks sample_time > 0 and offset >= 0
  provide_partials();                    // the output is discrete states: no continuous dependence
}

void DiscreteLinear::calc_output(const Context& ctx, int, double* y) const {
  const double* xd = ctx.xd();
  sys_.output(xd, xd + 2 * n_, y);
}

void DiscreteLinear::on_sample_hit(int, EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* xd = ctx.xd_mut();
  std::copy(xd + n_, xd + 2 * n_, xd);         // x[k] = the x[k+1] computed at the last hit
  std::copy(u, u + m_, xd + 2 * n_);           // u[k]
  sys_.derivatives(xd, xd + 2 * n_, xd + n_);  // x[k+1] = A x[k] + B u[k]
}

}  // namespace blocksim
