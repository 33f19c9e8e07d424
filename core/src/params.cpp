#include "blocksim/params.hpp"

#include <cmath>
#include <sstream>

#include "blocksim/limits.hpp"
#include "suggest.hpp"

namespace blocksim {

const char* to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::Number:
      return "number";
    case ParamKind::Integer:
      return "integer";
    case ParamKind::Boolean:
      return "boolean";
    case ParamKind::String:
      return "string";
    case ParamKind::Vector:
      return "vector";
    case ParamKind::Matrix:
      return "matrix";
    case ParamKind::Strings:
      return "strings";
  }
  return "?";
}

namespace {

std::string num(double x) { return format_number(x); }

std::string json_kind(const Json& v) {
  if (v.is_boolean()) return "boolean";
  if (v.is_number()) return "number";
  if (v.is_string()) return "string \"" + v.get<std::string>().substr(0, 40) + "\"";
  if (v.is_array()) return "array";
  if (v.is_object()) return "object";
  return "null";
}

void check_range(const std::string& name, double x, const ParamCheck& c) {
  const bool low_ok = c.lo_open ? x > c.lo : x >= c.lo;
  const bool high_ok = c.hi_open ? x < c.hi : x <= c.hi;
  if (!low_ok || !high_ok) throw ParamError(name, "must be " + c.describe() + ", got " + num(x));
}

}  // namespace

std::string ParamCheck::describe() const {
  if (!choices.empty()) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s;
  }
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  std::string s;
  if (has_lo && has_hi)
    s = std::string("in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
        (hi_open ? ")" : "]");
  else if (has_lo)
    s = (lo_open ? "> " : ">= ") + num(lo);
  else if (has_hi)
    s = (hi_open ? "< " : "<= ") + num(hi);
  else
    s = allow_infinite ? "any number or +-inf" : "any finite number";
  return automatic ? s + " or \"auto\"" : s;
}

namespace check {
ParamCheck positive() {
  ParamCheck c;
  c.lo = 0;
  c.lo_open = true;
  return c;
}
ParamCheck nonnegative() {
  ParamCheck c;
  c.lo = 0;
  return c;
}
ParamCheck at_least(double lo) {
  ParamCheck c;
  c.lo = lo;
  return c;
}
ParamCheck range(double lo, double hi) {
  ParamCheck c;
  c.lo = lo;
  c.hi = hi;
  return c;
}
ParamCheck width() { return range(1, kMaxPortWidth); }
ParamCheck open_interval(double lo, double hi) {
  ParamCheck c = range(lo, hi);
  c.lo_open = c.hi_open = true;
  return c;
}
ParamCheck extended() {
  ParamCheck c;
  c.allow_infinite = true;
  return c;
}
ParamCheck automatic(ParamCheck c) {
  c.automatic = true;
  return c;
}
ParamCheck input_file() {
  ParamCheck c;
  c.input_file = true;
  return c;
}
ParamCheck one_of(std::vector<std::string> choices) {
  ParamCheck c;
  c.choices = std::move(choices);
  return c;
}
}  // namespace check

namespace param_value {

double to_number(const std::string& name, const Json& v, const ParamCheck& c) {
  double x;
  if (c.automatic && v == "auto") return kAutomatic;
  if (v.is_number() && !v.is_boolean()) {
    x = v.get<double>();
  } else if (v.is_string() && c.allow_infinite &&
             (v == "inf" || v == "+inf" || v == "-inf" || v == "Infinity" || v == "-Infinity")) {
    x = v.get<std::string>()[0] == '-' ? -INFINITY : INFINITY;
  } else {
    throw ParamError(name, "expected a number, got " + json_kind(v),
                     c.allow_infinite ? "write infinity as \"inf\" or \"-inf\""
                     : c.automatic    ? "or \"auto\""
                                      : "");
  }
  if (std::isnan(x) || (!c.allow_infinite && std::isinf(x)))
    throw ParamError(name, "must be finite, got " + num(x));
  check_range(name, x, c);
  return x;
}

namespace {
// A whole number of magnitude at most `limit`, in range `c`.
double whole_number(const std::string& name, const Json& v, const ParamCheck& c, double limit,
                    const char* what) {
  if (!v.is_number() || v.is_boolean())
    throw ParamError(name, "expected an integer, got " + json_kind(v));
  const double x = v.get<double>();
  if (!std::isfinite(x) || x != std::floor(x) || std::fabs(x) > limit)
    throw ParamError(name, std::string("expected ") + what + ", got " + num(x));
  check_range(name, x, c);
  return x;
}
}  // namespace

int to_integer(const std::string& name, const Json& v, const ParamCheck& c) {
  return static_cast<int>(whole_number(name, v, c, 2147483647.0, "an integer"));
}

long to_count(const std::string& name, const Json& v, const ParamCheck& c) {
  return static_cast<long>(whole_number(name, v, c, 1e15, "an integer of at most 1e15"));
}

bool to_boolean(const std::string& name, const Json& v) {
  if (!v.is_boolean()) throw ParamError(name, "expected true or false, got " + json_kind(v));
  return v.get<bool>();
}

std::string to_string(const std::string& name, const Json& v, const ParamCheck& c) {
  if (!v.is_string()) throw ParamError(name, "expected a string, got " + json_kind(v));
  std::string s = v.get<std::string>();
  // C and the system read text up to a NUL: "u\u0000+1" would compute u, a path would name
  // another file.
  if (const auto nul = s.find('\0'); nul != std::string::npos)
    throw ParamError(name, "contains a NUL byte (at character " + std::to_string(nul) + ")",
                     "remove it: no parameter text may contain one");
  if (!c.choices.empty()) {
    bool ok = false;
    for (const auto& ch : c.choices) ok = ok || ch == s;
    if (!ok)
      throw ParamError(name, "must be " + c.describe() + ", got \"" + s.substr(0, 40) + "\"",
                       suggestion_hint(s, c.choices));
  }
  return s;
}

std::vector<double> to_vector(const std::string& name, const Json& v, const ParamCheck& c) {
  if (v.is_number() && !v.is_boolean()) return {to_number(name, v, c)};
  if (!v.is_array()) throw ParamError(name, "expected an array of numbers, got " + json_kind(v));
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    out.push_back(to_number(name + "[" + std::to_string(i) + "]", v[i], c));
  return out;
}

std::vector<std::string> to_strings(const std::string& name, const Json& v) {
  if (!v.is_array()) throw ParamError(name, "expected an array of strings, got " + json_kind(v));
  std::vector<std::string> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    out.push_back(to_string(name + "[" + std::to_string(i) + "]", v[i], {}));
  return out;
}

Eigen::MatrixXd to_matrix(const std::string& name, const Json& v, const ParamCheck& c) {
  if (v.is_number() && !v.is_boolean())
    return Eigen::MatrixXd::Constant(1, 1, to_number(name, v, c));
  if (!v.is_array())
    throw ParamError(name, "expected a matrix (array of rows), got " + json_kind(v));
  if (v.empty()) return Eigen::MatrixXd(0, 0);
  if (!v[0].is_array()) {  // a flat array is one row, as [1 2 3] in MATLAB
    const auto row = to_vector(name, v, c);
    return Eigen::Map<const Eigen::RowVectorXd>(row.data(), static_cast<Eigen::Index>(row.size()));
  }
  const std::size_t cols = v[0].size();
  Eigen::MatrixXd m(v.size(), cols);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string row_name = name + "[" + std::to_string(i) + "]";
    if (!v[i].is_array() || v[i].size() != cols)
      throw ParamError(name, "rows must all be arrays of " + std::to_string(cols) + " numbers",
                       "row " + std::to_string(i) + " differs");
    for (std::size_t j = 0; j < cols; ++j)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          to_number(row_name + "[" + std::to_string(j) + "]", v[i][j], c);
  }
  return m;
}

Json from_number(double x) {
  if (std::isinf(x)) return x > 0 ? Json("inf") : Json("-inf");
  return Json(x);
}

Json from_matrix(const Eigen::MatrixXd& m) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(from_number(m(i, j)));
    out.push_back(row);
  }
  return out;
}

}  // namespace param_value

void apply_params(const std::vector<ParamSpec>& specs, const Json& given, void* target) {
  const Json none = Json::object();
  const Json& values = given.is_null() ? none : given;
  if (!values.is_object()) throw ParamError("", "parameters must be an object of name: value");
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.name);
  for (auto it = values.begin(); it != values.end(); ++it) {
    const ParamSpec* spec = nullptr;
    for (const auto& s : specs)
      if (s.name == it.key()) spec = &s;
    if (!spec) throw ParamError(it.key(), "unknown parameter", suggestion_hint(it.key(), names));
    spec->assign(target, it.value());
  }
  for (const auto& s : specs)
    if (s.required && !values.contains(s.name))
      throw ParamError(s.name, "missing required parameter");
}

}  // namespace blocksim
