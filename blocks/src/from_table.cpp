#include "blocksim/blocks/from_table.hpp"

#include "blocksim/files.hpp"
#include "csv_table.hpp"
#include "lookup_axis.hpp"

namespace blocksim {

using support::LookupAxis;

const ParamTable<FromTable::Params>& FromTable::param_table() {
  static const auto t =
      ParamTable<Params>()
          .vector("time", &Params::time, "s", "times, strictly increasing (or use file)")
          .matrix("values", &Params::values, "", "one row per time, one column per element")
          .string("file", &Params::file,
                  "CSV file with a header row t,name1,...: instead of time and values (a "
                  "relative path starts at the diagram's folder)",
                  check::input_file())
          .string("interpolation", &Params::interpolation,
                  "between times: linear, or zoh (hold each row until the next time)",
                  check::one_of({"linear", "zoh"}))
          .string("extrapolation", &Params::extrapolation,
                  "outside the times: hold the end row, linear (end segments' lines), or zero",
                  check::one_of({"hold", "linear", "zero"}));
  return t;
}

FromTable::FromTable(const Params& p)
    : zoh_(p.interpolation == "zoh"), zero_(p.extrapolation == "zero") {
  std::vector<double> time = p.time;
  values_ = p.values;
  if (!p.file.empty()) {
    if (!time.empty() || values_.size() != 0)
      throw ParamError("file", "give either file or time and values, not both");
    declare_file_read(p.file, "file");
    const auto csv = support::read_csv_table(p.file, "file");
    if (csv.header.size() < 2 || csv.header[0] != "t")
      throw ParamError("file", "\"" + excerpt(p.file, 200) +
                                   "\": the header must be t,name1,... (got " +
                                   std::to_string(csv.header.size()) + " columns" +
                                   (csv.header[0] == "t" ? "" : ", the first not named t") + ")");
    time.assign(csv.data.col(0).data(), csv.data.col(0).data() + csv.data.rows());
    values_ = csv.data.rightCols(csv.data.cols() - 1);
  }
  support::check_breakpoints(p.file.empty() ? "time" : "file", time);
  const auto n = static_cast<Eigen::Index>(time.size());
  if (values_.rows() == 1 && values_.cols() == n && n > 1) values_.transposeInPlace();
  if (values_.rows() != n || values_.cols() < 1)
    throw ParamError("values", "must have one row per time (" + std::to_string(n) + "), got " +
                                   std::to_string(values_.rows()) + " x " +
                                   std::to_string(values_.cols()));
  if (!values_.allFinite()) throw ParamError("values", "must be finite");
  axis_ = std::make_unique<LookupAxis>(time, LookupAxis::Kind::Linear,
                                       p.extrapolation == "linear" && !zoh_);
  add_output("y", static_cast<int>(values_.cols()), Feedthrough::none());
  add_discrete_states({-1.0});
  provide_partials();  // depends on no input and no continuous state
}

FromTable::~FromTable() = default;

void FromTable::calc_output(const Context& ctx, int, double* y) const {
  const int m = static_cast<int>(ctx.xd()[0]);
  const int n = axis_->num_breakpoints();
  const auto width = values_.cols();
  if (zero_ && (m < 0 || m >= n - 1)) {
    for (Eigen::Index k = 0; k < width; ++k) y[k] = 0.0;
    return;
  }
  auto w = axis_->weight(ctx.time(), m);
  if (zoh_ && m >= 0 && m < n - 1) w.w = 0.0;  // the row at the segment's start
  for (Eigen::Index k = 0; k < width; ++k)
    y[k] = (1.0 - w.w) * values_(w.i, k) + w.w * values_(w.i + 1, k);
}

void FromTable::initialize(EventContext& ctx) const {
  ctx.xd_mut()[0] = axis_->mode_for(ctx.time(), -2);  // -2: no current mode to keep
}

double FromTable::next_time_event(const Context& ctx) const {
  const int next = static_cast<int>(ctx.xd()[0]) + 1;
  return next < axis_->num_breakpoints() ? axis_->breakpoints()[next] : kInfinity;
}

void FromTable::on_time_event(EventContext& ctx) const {
  double* m = ctx.xd_mut();
  // Past the breakpoint now due (and any others at this time): the half-open interval of t.
  m[0] = axis_->mode_for(ctx.time(), -2);
}

}  // namespace blocksim
