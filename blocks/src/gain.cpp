#include "blocksim/blocks/gain.hpp"

namespace blocksim {

const ParamTable<Gain::Params>& Gain::param_table() {
  static const auto t =
      ParamTable<Params>()
          .matrix("k", &Params::k, "", "gain: a number, or a matrix (array of rows)")
          .integer("width", &Params::width, "", "signal width for a scalar gain", check::width());
  return t;
}

Gain::Gain(const Params& p) : k_(p.k), scalar_(p.k.size() == 1), width_(p.width) {
  declare_no_time_events();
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
  if (scalar_) {
    declare_diagonal(Of::output(0), Wrt::input(0), width_);
  } else {
    for (Eigen::Index i = 0; i < k_.rows(); ++i)
      for (Eigen::Index j = 0; j < k_.cols(); ++j)
        if (k_(i, j) != 0.0)
          declare_partial(Of::output(0, static_cast<int>(i)), Wrt::input(0, static_cast<int>(j)));
  }
  provide_partials();
  declare_linear();
}

void Gain::calc_partials(const Context&, double* values) const {
  if (scalar_) {
    for (int i = 0; i < width_; ++i) values[i] = k_(0, 0);
    return;
  }
  for (Eigen::Index i = 0; i < k_.rows(); ++i)
    for (Eigen::Index j = 0; j < k_.cols(); ++j)
      if (k_(i, j) != 0.0) *values++ = k_(i, j);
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
