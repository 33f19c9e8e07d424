#include "blocksim/ensemble/cases.hpp"

#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <string_view>

#include "blocksim/diagram_file.hpp"
#include "blocksim/ensemble/random.hpp"
#include "blocksim/files.hpp"

namespace blocksim {

namespace {

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

// A whole-field finite number (leading '+' allowed); false when the field is anything else.
// from_chars is locale-independent and exact (correctly rounded).
bool to_double(std::string_view s, double& x) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return ec == std::errc() && end == s.data() + s.size() && std::isfinite(x);
}

// User text or a file's field quoted in a message: a short, printable excerpt (the file may be
// anything, and a huge input must not make a huge message).
std::string in_quotes(std::string_view s) { return "\"" + excerpt(s, 40) + "\""; }

// A ParamError naming `param`, placed in `where` ("grid", "cases.csv:4") the way errors.hpp
// composes locations: "where: parameter "x": what".
[[noreturn]] void fail(const std::string& where, const std::string& param, const std::string& what,
                       const std::string& hint) {
  ParamError e(param, what, hint);
  e.add_context(where);
  throw e;
}

std::string num(double x) { return format_number(x, 17); }

// Names non-empty and distinct.
void check_names(const std::vector<std::string>& names, const char* what) {
  std::set<std::string> seen;
  for (const auto& name : names) {
    if (name.empty())
      throw ParamError("", std::string(what) + ": a parameter name is empty", "name every axis");
    if (!seen.insert(name).second)
      fail(what, name, "the name appears twice",
           "give each parameter one axis (zip them to vary together)");
  }
}

std::atomic<std::size_t> memory_budget{std::size_t{2} << 30};

// total * k, refused beyond kMaxCases; divides before multiplying so it cannot overflow.
std::size_t times(std::size_t total, std::size_t k, const char* what) {
  if (k != 0 && total > static_cast<std::size_t>(kMaxCases) / k)
    throw ParamError("",
                     std::string(what) + ": more than " + std::to_string(kMaxCases) + " cases (" +
                         std::to_string(total) + " x " + std::to_string(k) + ")",
                     "sweep fewer values or sample instead of a full grid");
  return total * k;
}

std::vector<std::string> axis_names(const Axes& axes, const char* what) {
  std::vector<std::string> names;
  for (const auto& [name, values] : axes) {
    names.push_back(name);
    if (values.empty()) fail(what, name, "the axis has no values", "give at least one value");
  }
  check_names(names, what);
  return names;
}

}  // namespace

std::vector<Json> parse_values(const std::string& text_in) {
  const std::string_view text = trim(text_in);
  const std::string where = "values " + in_quotes(text_in);
  if (text.empty())
    throw ParamError("", where + ": empty", "write a value, a list [1, 2] or a range 1:2:11");
  if (text.front() == '[') {
    Json list;
    try {  // the strict reader: nesting depth, duplicate keys and number range are limited
      list = parse_json_text(std::string(text), where);
    } catch (const Error& e) {
      throw ParamError("", std::string(e.what()) + " (not a valid JSON list)",
                       "write a list as [1, 2.5, 4], array values as [[1, 2], [1, 3]]");
    }
    if (!list.is_array())
      throw ParamError("", where + ": not a valid JSON list",
                       "write a list as [1, 2.5, 4], array values as [[1, 2], [1, 3]]");
    if (list.empty())
      throw ParamError("", where + ": the list is empty", "give at least one value");
    for (const auto& v : list)
      if (v.is_null())
        throw ParamError("", where + ": null in the list", "give every case a value");
    return list.get<std::vector<Json>>();
  }
  if (text.find(':') != std::string_view::npos) {
    std::vector<std::string_view> parts;
    for (std::size_t start = 0;;) {
      const std::size_t colon = text.find(':', start);
      parts.push_back(text.substr(start, colon - start));
      if (colon == std::string_view::npos) break;
      start = colon + 1;
    }
    const char* form = "a range is start:stop:count, e.g. 12:22:101 for 101 values";
    if (parts.size() != 3)
      throw ParamError(
          "", where + ": a range needs three parts, got " + std::to_string(parts.size()), form);
    double a, b, n;
    const char* which[3] = {"start", "stop", "count"};
    double* out[3] = {&a, &b, &n};
    for (int i = 0; i < 3; ++i)
      if (!to_double(parts[i], *out[i]))
        throw ParamError("",
                         where + ": the " + which[i] + " " + in_quotes(trim(parts[i])) +
                             " is not a finite number",
                         form);
    if (n != std::floor(n) || n < 1)
      throw ParamError("", where + ": the count must be a whole number >= 1, got " + num(n), form);
    if (n > static_cast<double>(kMaxCases))
      throw ParamError("",
                       where + ": the count " + num(n) + " exceeds the limit of " +
                           std::to_string(kMaxCases) + " values",
                       "sweep fewer values");
    const long count = static_cast<long>(n);
    if (count == 1) return {a};
    std::vector<Json> values(static_cast<std::size_t>(count));
    const double div = static_cast<double>(count - 1), delta = b - a, step = delta / div;
    for (long k = 0; k < count; ++k) {
      const double kd = static_cast<double>(k);
      // As numpy.linspace: k*step + a; when the step underflows to 0, (k/div)*delta + a.
      values[static_cast<std::size_t>(k)] = step != 0.0 ? kd * step + a : kd / div * delta + a;
    }
    values.back() = b;
    return values;
  }
  Json value = value_from_text(std::string(text));
  if (value.is_null()) throw ParamError("", where + ": null", "give the case a value");
  return {std::move(value)};
}

std::size_t ensemble_memory_budget() { return memory_budget.load(); }
void set_ensemble_memory_budget(std::size_t bytes) { memory_budget = bytes; }

void check_case_table_memory(std::size_t rows, std::size_t columns, const char* what) {
  // A row is a vector of JSON values: its header and one Json (16 bytes) per column.
  const double bytes = static_cast<double>(rows) *
                       (sizeof(std::vector<Json>) + static_cast<double>(columns) * sizeof(Json));
  if (bytes > static_cast<double>(ensemble_memory_budget()))
    throw ParamError("",
                     std::string(what) + ": " + std::to_string(rows) + " cases of " +
                         std::to_string(columns) + " values would take about " +
                         format_number(bytes / 1e9, 3) + " GB, more than the budget of " +
                         format_number(static_cast<double>(ensemble_memory_budget()) / 1e9, 3) +
                         " GB",
                     "run fewer cases (in chunks), or raise the budget (sweep --max-memory GB, "
                     "sweep(max_memory=...))");
}

CaseTable grid(const Axes& axes) {
  CaseTable t;
  t.names = axis_names(axes, "grid");
  if (axes.empty()) return t;
  std::size_t total = 1;
  for (const auto& axis : axes) total = times(total, axis.second.size(), "grid");
  check_case_table_memory(total, axes.size(), "grid");
  t.rows.assign(total, std::vector<Json>(axes.size()));
  // Column j repeats each value `inner` times (the product of the later axes' sizes).
  std::size_t inner = total;
  for (std::size_t j = 0; j < axes.size(); ++j) {
    const auto& values = axes[j].second;
    inner /= values.size();
    for (std::size_t i = 0; i < total; ++i) t.rows[i][j] = values[(i / inner) % values.size()];
  }
  return t;
}

CaseTable zip(const Axes& axes) {
  CaseTable t;
  t.names = axis_names(axes, "zip");
  std::size_t n = 1;
  const std::string* longest = nullptr;
  for (const auto& [name, values] : axes) {
    if (values.size() == 1) continue;
    if (longest && values.size() != n)
      fail("zip", name,
           std::to_string(values.size()) + " values but " + in_quotes(*longest) + " has " +
               std::to_string(n),
           "zipped axes need the same number of values (or exactly one)");
    n = values.size();
    longest = &name;
  }
  if (axes.empty()) return t;
  check_case_table_memory(n, axes.size(), "zip");
  t.rows.assign(n, std::vector<Json>(axes.size()));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < axes.size(); ++j) {
      const auto& values = axes[j].second;
      t.rows[i][j] = values.size() == 1 ? values[0] : values[i];
    }
  return t;
}

CaseTable product(const CaseTable& a, const CaseTable& b) {
  if (a.names.empty() && a.rows.empty()) return b;
  if (b.names.empty() && b.rows.empty()) return a;
  CaseTable t;
  t.names = a.names;
  t.names.insert(t.names.end(), b.names.begin(), b.names.end());
  check_names(t.names, "product");
  const std::size_t rows = times(a.size(), b.size(), "product");
  check_case_table_memory(rows, t.names.size(), "product");
  t.rows.reserve(rows);
  for (const auto& ra : a.rows)
    for (const auto& rb : b.rows) {
      auto& row = t.rows.emplace_back(ra);
      row.insert(row.end(), rb.begin(), rb.end());
    }
  return t;
}

namespace {
const char* kind_name(Distribution::Kind k) {
  switch (k) {
    case Distribution::Kind::Uniform:
      return "uniform";
    case Distribution::Kind::Normal:
      return "normal";
    case Distribution::Kind::LogUniform:
      return "loguniform";
    case Distribution::Kind::TruncatedNormal:
      return "truncnormal";
  }
  return "?";
}

// Truncated normal in standard units: the lower-tail orientation (mirrored when the range lies
// mostly above the mean) and its CDF values at the ends.
struct Truncation {
  bool mirrored;
  double p_lo, p_hi;  // Phi at the ends of the (possibly mirrored) standardized range
};
Truncation truncation(const Distribution& d) {
  const double alpha = (d.lo - d.a) / d.b, beta = (d.hi - d.a) / d.b;
  if (alpha + beta <= 0) return {false, normal_cdf(alpha), normal_cdf(beta)};
  return {true, normal_cdf(-beta), normal_cdf(-alpha)};
}
}  // namespace

double Distribution::quantile(double u) const {
  if (!(u > 0.0 && u < 1.0))
    throw ParamError("",
                     "distribution " + to_string() + ": quantile needs u in (0, 1), got " + num(u),
                     "draw u with Rng::uniform(), which never returns 0 or 1");
  const auto clamp = [](double x, double l, double h) { return x < l ? l : (x > h ? h : x); };
  switch (kind) {
    case Kind::Uniform:
      return clamp(a + u * (b - a), a, b);
    case Kind::Normal:
      return a + b * normal_quantile(u);
    case Kind::LogUniform: {
      const double la = portable_log(a), lb = portable_log(b);
      return clamp(portable_exp(la + u * (lb - la)), a, b);
    }
    case Kind::TruncatedNormal: {
      const Truncation t = truncation(*this);
      const double x = t.mirrored ? a - b * normal_quantile(t.p_hi - u * (t.p_hi - t.p_lo))
                                  : a + b * normal_quantile(t.p_lo + u * (t.p_hi - t.p_lo));
      return clamp(x, lo, hi);
    }
  }
  return 0.0;
}

std::string Distribution::to_string() const {
  char buf[160];
  if (kind == Kind::TruncatedNormal)
    std::snprintf(buf, sizeof buf, "truncnormal(%.17g, %.17g, %.17g, %.17g)", a, b, lo, hi);
  else
    std::snprintf(buf, sizeof buf, "%s(%.17g, %.17g)", kind_name(kind), a, b);
  return buf;
}

Distribution parse_distribution(const std::string& text_in) {
  const std::string_view text = trim(text_in);
  const std::string where = "distribution " + in_quotes(text_in);
  const char* forms =
      "write uniform(a, b), normal(mean, std), loguniform(a, b) or truncnormal(mean, std, lo, "
      "hi) with plain numbers";
  const std::size_t open = text.find('(');
  if (open == std::string_view::npos || text.back() != ')')
    throw ParamError("", where + ": not of the form name(arguments)", forms);
  const std::string_view name = trim(text.substr(0, open));
  Distribution d;
  std::size_t arity = 2;
  if (name == "uniform")
    d.kind = Distribution::Kind::Uniform;
  else if (name == "normal")
    d.kind = Distribution::Kind::Normal;
  else if (name == "loguniform")
    d.kind = Distribution::Kind::LogUniform;
  else if (name == "truncnormal") {
    d.kind = Distribution::Kind::TruncatedNormal;
    arity = 4;
  } else
    throw ParamError("", where + ": unknown distribution " + in_quotes(name), forms);
  std::vector<double> args;
  const std::string_view inside = text.substr(open + 1, text.size() - open - 2);
  for (std::size_t start = 0;;) {
    const std::size_t comma = inside.find(',', start);
    const std::string_view arg = inside.substr(start, comma - start);
    double x;
    if (!to_double(arg, x))
      throw ParamError("", where + ": argument " + in_quotes(trim(arg)) + " is not a finite number",
                       forms);
    args.push_back(x);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (args.size() != arity)
    throw ParamError("",
                     where + ": " + std::string(name) + " takes " + std::to_string(arity) +
                         " arguments, got " + std::to_string(args.size()),
                     forms);
  d.a = args[0];
  d.b = args[1];
  if (d.kind == Distribution::Kind::Uniform || d.kind == Distribution::Kind::LogUniform) {
    if (!(d.a < d.b))
      throw ParamError("", where + ": the lower bound must be below the upper bound",
                       "write the bounds as (low, high)");
    if (!std::isfinite(d.b - d.a))
      throw ParamError("", where + ": the width b - a overflows", "narrow the bounds");
    if (d.kind == Distribution::Kind::LogUniform && !(d.a > 0))
      throw ParamError("", where + ": loguniform bounds must be > 0, got " + num(d.a),
                       "use uniform() for ranges reaching 0 or below");
    return d;
  }
  if (!(d.b > 0))
    throw ParamError("", where + ": the standard deviation must be > 0, got " + num(d.b),
                     "the second argument is the standard deviation (not the variance)");
  if (d.kind == Distribution::Kind::TruncatedNormal) {
    d.lo = args[2];
    d.hi = args[3];
    if (!(d.lo < d.hi))
      throw ParamError("", where + ": the truncation bounds need lo < hi",
                       "write truncnormal(mean, std, lo, hi)");
    const Truncation t = truncation(d);
    if (!(t.p_hi - t.p_lo > 0 && t.p_hi - t.p_lo >= 1e-8 * t.p_hi))
      throw ParamError("",
                       where +
                           ": the range [lo, hi] holds a negligible part of the normal's "
                           "probability (it lies too far out in a tail or is too narrow)",
                       "move the range towards the mean, widen it, or use uniform(lo, hi)");
  }
  return d;
}

CaseTable sample(const std::vector<std::pair<std::string, Distribution>>& dims, long n,
                 std::uint64_t seed, Sampling method) {
  if (n < 1 || n > kMaxCases)
    throw ParamError("",
                     "sample: the number of cases must be in [1, " + std::to_string(kMaxCases) +
                         "], got " + std::to_string(n),
                     "ask for fewer cases");
  if (dims.empty())
    throw ParamError("", "sample: no distributions given", "give at least one parameter");
  CaseTable t;
  for (const auto& dim : dims) t.names.push_back(dim.first);
  check_names(t.names, "sample");
  const auto count = static_cast<std::size_t>(n);
  check_case_table_memory(count, dims.size(), "sample");
  t.rows.assign(count, std::vector<Json>(dims.size()));
  Rng rng(seed);
  if (method == Sampling::Random) {
    for (auto& row : t.rows)
      for (std::size_t j = 0; j < dims.size(); ++j) row[j] = dims[j].second.quantile(rng.uniform());
    return t;
  }
  std::vector<std::size_t> p(count);
  const double nd = static_cast<double>(n);
  for (std::size_t j = 0; j < dims.size(); ++j) {
    for (std::size_t k = 0; k < count; ++k) p[k] = k;
    for (std::size_t k = count - 1; k >= 1; --k) std::swap(p[k], p[rng.next() % (k + 1)]);
    for (std::size_t i = 0; i < count; ++i) {
      const double pi = static_cast<double>(p[i]);
      const double top = (pi + 1.0) / nd;
      double u = (pi + rng.uniform()) / nd;
      if (u >= top) u = std::nextafter(top, 0.0);
      t.rows[i][j] = dims[j].second.quantile(u);
    }
  }
  return t;
}

namespace {
// Splits at commas, trimming each field.
std::vector<std::string_view> fields(std::string_view line) {
  std::vector<std::string_view> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}
}  // namespace

CaseTable parse_case_csv(const std::string& text, const std::string& origin) {
  const char* layout = "the first row names the parameters, each further row is one case";
  if (text.size() > static_cast<std::size_t>(kMaxCsvBytes))
    throw ParamError(
        "", origin + ": " + std::to_string(text.size()) + " bytes exceeds the limit of 256 MiB",
        "split the cases");
  // Calls fn(line number, trimmed line) for each line that is neither blank nor a comment.
  const auto each_data_line = [&text](auto&& fn) {
    std::size_t number = 0;
    for (std::size_t start = 0; start < text.size();) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      const std::string_view line = trim(std::string_view(text).substr(start, end - start));
      ++number;
      start = end + 1;
      if (!line.empty() && line.front() != '#') fn(number, line);
    }
  };
  // A counting pass first, so the row limit is checked before anything is allocated.
  std::size_t count = 0;
  each_data_line([&](std::size_t, std::string_view) { ++count; });
  if (count == 0) throw ParamError("", origin + ": no header row", layout);
  if (count - 1 > static_cast<std::size_t>(kMaxCsvRows))
    throw ParamError("", origin + ": more than " + std::to_string(kMaxCsvRows) + " case rows",
                     "split the cases into several files");
  const auto at = [&](std::size_t line) { return origin + ":" + std::to_string(line); };
  CaseTable t;
  std::size_t header_line = 0;
  each_data_line([&](std::size_t number, std::string_view line) {
    const auto row = fields(line);
    if (header_line == 0) {
      header_line = number;
      if (row.size() > static_cast<std::size_t>(kMaxCsvColumns))
        throw ParamError("",
                         at(number) + ": " + std::to_string(row.size()) +
                             " columns exceeds the limit of " + std::to_string(kMaxCsvColumns),
                         "sweep fewer parameters per file");
      std::set<std::string_view> seen;
      for (std::size_t j = 0; j < row.size(); ++j) {
        std::string_view name = row[j];
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
          name = trim(name.substr(1, name.size() - 2));
        if (name.empty())
          throw ParamError(
              "", at(number) + ": column " + std::to_string(j + 1) + " has an empty name", layout);
        if (!seen.insert(name).second)
          fail(at(number), excerpt(name, 40),
               "column " + std::to_string(j + 1) + " repeats the name", "name each parameter once");
        t.names.emplace_back(name);
      }
      check_case_table_memory(count - 1, t.names.size(), "cases");
      t.rows.reserve(count - 1);
      return;
    }
    if (row.size() != t.names.size())
      throw ParamError("",
                       at(number) + ": " + std::to_string(row.size()) + " values but " +
                           std::to_string(t.names.size()) + " columns",
                       "give every case one value per header name");
    auto& values = t.rows.emplace_back(row.size());
    for (std::size_t j = 0; j < row.size(); ++j) {
      double x;
      const std::string_view cell = row[j];
      if (to_double(cell, x)) {
        values[j] = x;
        continue;
      }
      // Text in double quotes ("none", for a text parameter) and true/false, read as --set
      // reads them; a bare word is a typo of a number, refused here where it is located.
      const bool quoted = cell.size() >= 2 && cell.front() == '"' && cell.back() == '"';
      const Json v =
          quoted || cell == "true" || cell == "false" ? value_from_text(std::string(cell)) : Json();
      if (!(v.is_string() && quoted) && !v.is_boolean())
        fail(at(number), t.names[j], in_quotes(cell) + " is not a finite number",
             "case values in a CSV file are numbers, true/false, or text in double quotes "
             "(\"none\")");
      values[j] = v;
    }
  });
  if (t.rows.empty()) throw ParamError("", at(header_line) + ": a header but no cases", layout);
  return t;
}

CaseTable read_case_csv(const std::string& path) {
  const auto ends_with = [&path](const std::string& ext) {
    return path.size() >= ext.size() &&
           path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (ends_with(".parquet") || ends_with(".pq"))
    throw ParamError("", "cannot read cases from Parquet here: " + in_quotes(path),
                     "convert it to CSV, or pass it from Python: blocksim.sweep(..., cases=path)");
  std::string text;
  const std::string why = read_regular_file(path, kMaxCsvBytes, text);
  if (!why.empty())
    throw ParamError("", "cannot read case file " + in_quotes(path) + ": " + why, "check the path");
  return parse_case_csv(text, path);
}

}  // namespace blocksim
