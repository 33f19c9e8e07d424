#include "blocksim/blocks/lookup_1d.hpp"

#include "lookup_axis.hpp"

namespace blocksim {
namespace {

using support::LookupAxis;

// Natural cubic spline through (x[i], v[i]): per segment i the coefficients of
// v[i] + b d + c d^2 + e d^3 (d = u - x[i]), from the second derivatives M (M[0] = M[n-1] = 0)
// of the tridiagonal system h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (slope[i] -
// slope[i-1]), solved by the Thomas algorithm (diagonally dominant: no pivoting needed).
std::vector<std::array<double, 4>> natural_spline(const std::vector<double>& x,
                                                  const std::vector<double>& v) {
  const std::size_t n = x.size();
  std::vector<double> h(n - 1), slope(n - 1), M(n, 0.0), diag(n, 1.0), rhs(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[i + 1] - x[i];
    slope[i] = (v[i + 1] - v[i]) / h[i];
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {  // forward elimination
    diag[i] = 2.0 * (h[i - 1] + h[i]);
    rhs[i] = 6.0 * (slope[i] - slope[i - 1]);
    if (i > 1) {
      const double f = h[i - 1] / diag[i - 1];
      diag[i] -= f * h[i - 1];
      rhs[i] -= f * rhs[i - 1];
    }
  }
  for (std::size_t i = n - 2; i >= 1; --i) M[i] = (rhs[i] - h[i] * M[i + 1]) / diag[i];
  std::vector<std::array<double, 4>> out(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i)
    out[i] = {v[i], slope[i] - h[i] * (2.0 * M[i] + M[i + 1]) / 6.0, 0.5 * M[i],
              (M[i + 1] - M[i]) / (6.0 * h[i])};
  return out;
}

}  // namespace

const ParamTable<Lookup1D::Params>& Lookup1D::param_table() {
  static const auto t =
      ParamTable<Params>()
          .vector("breakpoints", &Params::breakpoints, "", "input values, strictly increasing")
          .required()
          .vector("table", &Params::table, "", "output at each breakpoint")
          .required()
          .string("method", &Params::method,
                  "interpolation: linear, nearest, or cubic (natural spline)",
                  check::one_of({"linear", "nearest", "cubic"}))
          .string("extrapolation", &Params::extrapolation,
                  "outside the breakpoints: clip (hold the end value) or linear (end segment's "
                  "line; cubic: the end tangent)",
                  check::one_of({"clip", "linear"}))
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Lookup1D::Lookup1D(const Params& p) : v_(p.table), cubic_(p.method == "cubic"), width_(p.width) {
  support::check_breakpoints("breakpoints", p.breakpoints);
  if (p.table.size() != p.breakpoints.size())
    throw ParamError("table", "must have as many elements as breakpoints (" +
                                  std::to_string(p.breakpoints.size()) + "), got " +
                                  std::to_string(p.table.size()));
  const bool extrapolate = p.extrapolation == "linear";
  if (p.method == "nearest" && extrapolate)
    throw ParamError("extrapolation", "nearest interpolation is always clipped",
                     "use extrapolation = \"clip\" or method = \"linear\"");
  add_axis(std::make_unique<LookupAxis>(
      p.breakpoints, p.method == "nearest" ? LookupAxis::Kind::Nearest : LookupAxis::Kind::Linear,
      extrapolate));
  if (cubic_) {  // modes -1 .. n-1: below, the n-1 spline segments, above
    const auto& bp = p.breakpoints;
    const std::size_t n = bp.size();
    const auto seg = natural_spline(bp, v_);
    const double h = bp[n - 1] - bp[n - 2];
    const auto& e = seg[n - 2];  // the tangent at bp[n-1]: derivative of the last piece at h
    const double end_slope = e[1] + (2.0 * e[2] + 3.0 * e[3] * h) * h;
    poly_.push_back({v_[0], extrapolate ? seg[0][1] : 0.0, 0.0, 0.0});
    base_.push_back(bp[0]);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      poly_.push_back(seg[i]);
      base_.push_back(bp[i]);
    }
    poly_.push_back({v_[n - 1], extrapolate ? end_slope : 0.0, 0.0, 0.0});
    base_.push_back(bp[n - 1]);
  }
  add_input("u", width_);
  add_output("y", width_);
  for (int k = 0; k < width_; ++k)
    watch(0, 0, k, width_ == 1 ? "" : "u[" + std::to_string(k) + "] ");
  declare_diagonal(Of::output(0), Wrt::input(0), width_);
  provide_partials();
}

void Lookup1D::eval(double u, int m, double& y, double& dy) const {
  if (cubic_) {
    const auto& c = poly_[m + 1];
    const double d = u - base_[m + 1];
    y = ((c[3] * d + c[2]) * d + c[1]) * d + c[0];
    dy = (3.0 * c[3] * d + 2.0 * c[2]) * d + c[1];
    return;
  }
  const auto w = axis(0).weight(u, m);
  y = (1.0 - w.w) * v_[w.i] + w.w * v_[w.i + 1];  // exact table values at w = 0 and w = 1
  dy = w.dw * (v_[w.i + 1] - v_[w.i]);
}

void Lookup1D::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  double dy;
  for (int k = 0; k < width_; ++k) eval(u[k], static_cast<int>(m[k]), y[k], dy);
}

void Lookup1D::calc_partials(const Context& ctx, double* values) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  double y;
  for (int k = 0; k < width_; ++k) eval(u[k], static_cast<int>(m[k]), y, values[k]);
}

}  // namespace blocksim
