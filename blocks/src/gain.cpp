#include "blocksim/blocks/gain.hpp"

namespace blocksim {

const ParamTable<Gain::Params>& Gain::param_table() {
  static const auto t =
      ParamTable<Params>()
          .matrix("k", &Params::k, "", "gain: a number, or a matrix (array of rows)")
          .integer("width", &Params::width, "", "signal width for a scalar gain",
                   check::at_least(1));
  return t;
}

Gain::Gain(const Params& p) : k_(p.k), scalar_(p.k.size() == 1), width_(p.width) {
  if (k_.size() == 0) throw ParamError("k", "must not be empty");
  if (scalar_) {
    add_input("u", width_);
    add_output("y", width_);
  } else {
    if (width_ != 1 && width_ != k_.cols())
      throw ParamError(
          "width", "must be 1 or cols(k) = " + std::to_string(k_.cols()) + " for a matrix gain");
    add_input("u", static_cast<int>(k_.cols()));
    add_output("y", static_cast<int>(k_.rows()));
  }
}

void Gain::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  if (scalar_) {
    const double k = k_(0, 0);
    for (int i = 0; i < width_; ++i) y[i] = k * u[i];
    return;
  }
  Eigen::Map<Eigen::VectorXd>(y, k_.rows()).noalias() =
      k_ * Eigen::Map<const Eigen::VectorXd>(u, k_.cols());
}

}  // namespace blocksim
