#include "blocksim/blocks/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace blocksim {

LinearSystem realize_transfer_function(std::vector<double> num, const std::vector<double>& den,
                                       bool discrete) {
  const std::string var = discrete ? "z" : "s";
  if (den.empty()) throw ParamError("den", "must have at least one coefficient");
  if (den[0] == 0.0)
    throw ParamError("den", "leading coefficient is zero",
                     "write den in descending powers of " + var + " without leading zeros");
  while (num.size() > 1 && num[0] == 0.0) num.erase(num.begin());
  if (num.empty()) throw ParamError("num", "must have at least one coefficient");
  // The realisation is a dense n x n matrix: checked before it is made.
  if (den.size() > kMaxTransferFunctionOrder + 1)
    throw ParamError("den",
                     "order " + std::to_string(den.size() - 1) + " is beyond the limit of " +
                         std::to_string(kMaxTransferFunctionOrder),
                     "a model this large belongs in a StateSpace block, or in several smaller "
                     "transfer functions in series");
  const int n = static_cast<int>(den.size()) - 1;
  const int m = static_cast<int>(num.size()) - 1;
  if (m > n)
    throw ParamError("num",
                     "improper transfer function: degree of num (" + std::to_string(m) +
                         ") exceeds degree of den (" + std::to_string(n) + ")",
                     discrete ? "a causal system needs deg num <= deg den: multiply den by a "
                                "power of z (a delay)"
                              : "add poles, e.g. a fast filter 1/(tau s + 1)");
  // Normalise: a_i = den_i / den_0, b padded to n + 1 coefficients.
  std::vector<double> a(n + 1), b(n + 1, 0.0);
  for (int i = 0; i <= n; ++i) a[i] = den[i] / den[0];
  for (int i = 0; i <= m; ++i) b[n - m + i] = num[i] / den[0];
  LinearSystem s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.C = Eigen::MatrixXd::Zero(1, n);
  s.D = Eigen::MatrixXd::Constant(1, 1, b[0]);
  // x_i ~ s^i X(s):  x_i' = x_{i+1},  x_{n-1}' = u - sum_k a_{n-k} x_k
  for (int i = 0; i + 1 < n; ++i) s.A(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) {
    s.A(n - 1, k) = -a[n - k];
    s.C(0, k) = b[n - k] - a[n - k] * b[0];
  }
  if (n > 0) s.B(n - 1, 0) = 1.0;
  return s;
}

const ParamTable<TransferFunction::Params>& TransferFunction::param_table() {
  static const auto t =
      ParamTable<Params>()
          .vector("num", &Params::num, "", "numerator coefficients, descending powers of s")
          .vector("den", &Params::den, "", "denominator coefficients, descending powers of s")
          .boolean("output_derivative", &Params::output_derivative,
                   "add output dy = dy/dt (needs deg num < deg den)");
  return t;
}

TransferFunction::TransferFunction(const Params& p)
    : sys_(realize_transfer_function(p.num, p.den)) {
  declare_no_time_events();
  sys_.balance();
  sys_.finish();
  add_input("u");
  add_output("y", 1, sys_.has_feedthrough() ? Feedthrough::all() : Feedthrough::none());
  if (p.output_derivative) {
    if (sys_.has_feedthrough() || sys_.states() == 0)
      throw ParamError("output_derivative",
                       "needs a strictly proper transfer function (deg num < deg den)",
                       "dy/dt of a biproper transfer function would need du/dt");
    ca_ = sys_.C * sys_.A;
    cb_ = (sys_.C * sys_.B)(0, 0);
    add_output("dy", 1, cb_ != 0.0 ? Feedthrough::all() : Feedthrough::none());
  }
  add_states(std::vector<double>(sys_.states(), 0.0));
  auto declare = [&](Of of, Wrt wrt, double v) {
    declare_partial(of, wrt);
    partials_.push_back(v);
  };
  sys_.for_each_nonzero(0, declare);
  if (p.output_derivative) {  // dy = C A x + C B u
    for (int j = 0; j < sys_.states(); ++j)
      if (ca_(j) != 0.0) declare(Of::output(1), Wrt::state(j), ca_(j));
    if (cb_ != 0.0) declare(Of::output(1), Wrt::input(0), cb_);
  }
  provide_partials();
  declare_linear();
}

void TransferFunction::calc_partials(const Context&, double* values) const {
  std::copy(partials_.begin(), partials_.end(), values);
}

void TransferFunction::calc_output(const Context& ctx, int port, double* y) const {
  if (port == 0) {
    sys_.output(ctx.x(), ctx.input(0), y);
    return;
  }
  y[0] = ca_.dot(Eigen::Map<const Eigen::VectorXd>(ctx.x(), sys_.states())) + cb_ * ctx.in(0);
}

void TransferFunction::calc_derivatives(const Context& ctx, double* dx) const {
  sys_.derivatives(ctx.x(), ctx.input(0), dx);
}

}  // namespace blocksim
