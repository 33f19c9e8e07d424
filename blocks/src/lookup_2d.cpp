#include "blocksim/blocks/lookup_2d.hpp"

#include "lookup_axis.hpp"

namespace blocksim {

using support::LookupAxis;

const ParamTable<Lookup2D::Params>& Lookup2D::param_table() {
  static const auto t =
      ParamTable<Params>()
          .vector("row_breakpoints", &Params::row_breakpoints, "",
                  "values of u1 at the table's rows, strictly increasing")
          .required()
          .vector("column_breakpoints", &Params::column_breakpoints, "",
                  "values of u2 at the table's columns, strictly increasing")
          .required()
          .matrix("table", &Params::table, "", "output at each (row, column) breakpoint pair")
          .required()
          .string("method", &Params::method, "interpolation: linear (bilinear) or nearest",
                  check::one_of({"linear", "nearest"}))
          .string("extrapolation", &Params::extrapolation,
                  "outside the grid, per axis: clip (hold the end breakpoint) or linear (continue "
                  "the end cell)",
                  check::one_of({"clip", "linear"}));
  return t;
}

Lookup2D::Lookup2D(const Params& p) : table_(p.table) {
  support::check_breakpoints("row_breakpoints", p.row_breakpoints);
  support::check_breakpoints("column_breakpoints", p.column_breakpoints);
  const auto rows = static_cast<Eigen::Index>(p.row_breakpoints.size());
  const auto cols = static_cast<Eigen::Index>(p.column_breakpoints.size());
  if (table_.rows() != rows || table_.cols() != cols)
    throw ParamError("table", "must be " + std::to_string(rows) + " x " + std::to_string(cols) +
                                  " (row_breakpoints x column_breakpoints), got " +
                                  std::to_string(table_.rows()) + " x " +
                                  std::to_string(table_.cols()));
  if (!table_.allFinite()) throw ParamError("table", "must be finite");
  const bool extrapolate = p.extrapolation == "linear";
  const bool nearest = p.method == "nearest";
  if (nearest && extrapolate)
    throw ParamError("extrapolation", "nearest interpolation is always clipped",
                     "use extrapolation = \"clip\" or method = \"linear\"");
  const auto kind = nearest ? LookupAxis::Kind::Nearest : LookupAxis::Kind::Linear;
  add_axis(std::make_unique<LookupAxis>(p.row_breakpoints, kind, extrapolate));
  add_axis(std::make_unique<LookupAxis>(p.column_breakpoints, kind, extrapolate));
  add_input("u1");
  add_input("u2");
  add_output("y");
  watch(0, 0, 0, "row ");
  watch(1, 1, 0, "column ");
  declare_partial(Of::output(0), Wrt::input(0));
  declare_partial(Of::output(0), Wrt::input(1));
  provide_partials();
}

void Lookup2D::eval(const Context& ctx, double& y, double& dy1, double& dy2) const {
  const double* m = ctx.xd();
  const auto r = axis(0).weight(ctx.in(0), static_cast<int>(m[0]));
  const auto c = axis(1).weight(ctx.in(1), static_cast<int>(m[1]));
  const double t00 = table_(r.i, c.i), t01 = table_(r.i, c.i + 1);
  const double t10 = table_(r.i + 1, c.i), t11 = table_(r.i + 1, c.i + 1);
  const double lo = (1.0 - c.w) * t00 + c.w * t01;  // along the row r.i, then r.i + 1
  const double hi = (1.0 - c.w) * t10 + c.w * t11;
  y = (1.0 - r.w) * lo + r.w * hi;
  dy1 = r.dw * (hi - lo);
  dy2 = c.dw * ((1.0 - r.w) * (t01 - t00) + r.w * (t11 - t10));
}

void Lookup2D::calc_output(const Context& ctx, int, double* y) const {
  double dy1, dy2;
  eval(ctx, y[0], dy1, dy2);
}

void Lookup2D::calc_partials(const Context& ctx, double* values) const {
  double y;
  eval(ctx, y, values[0], values[1]);
}

}  // namespace blocksim
