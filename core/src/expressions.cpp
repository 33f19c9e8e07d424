#include "expressions.hpp"

#include <muParser.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "suggest.hpp"

namespace blocksim {
namespace {

// Collects the names muParser does not know, so they can be resolved from the table.
struct Unknowns {
  std::deque<double> storage;
  std::vector<std::string> names;
};

double* collect_unknown(const mu::char_type* name, void* user) {
  auto* u = static_cast<Unknowns*>(user);
  u->names.emplace_back(name);
  u->storage.push_back(0.0);
  return &u->storage.back();
}

// Names that mean something to expressions already: a parameter must not hide them.
const std::vector<std::string>& reserved_names() {
  static const std::vector<std::string> names = {
      "pi",   "e",     "inf",  "nan",  "Infinity", "NaN",  "sin",   "cos",   "tan",
      "asin", "acos",  "atan", "sinh", "cosh",     "tanh", "asinh", "acosh", "atanh",
      "log2", "log10", "log",  "ln",   "exp",      "sqrt", "sign",  "rint",  "abs",
      "min",  "max",   "sum",  "avg",  "true",     "false"};
  return names;
}

// muParser accepts "a = 3" (assignment) and "3, 4" (several results): neither is a value.
void check_single_value(const std::string& expression) {
  for (std::size_t i = 0; i < expression.size(); ++i) {
    const char c = expression[i];
    const char prev = i ? expression[i - 1] : ' ';
    const char next = i + 1 < expression.size() ? expression[i + 1] : ' ';
    if (c == '=' && prev != '=' && prev != '<' && prev != '>' && prev != '!' && next != '=')
      throw ParamError("", "\"" + expression.substr(0, 80) + "\" is an assignment",
                       "an expression gives a value; write the value itself");
  }
}

}  // namespace

void check_parameter_name(const std::string& name) {
  const auto& r = reserved_names();
  if (std::find(r.begin(), r.end(), name) != r.end())
    throw ParamError("",
                     "parameter name \"" + name +
                         "\" would hide the built-in constant or "
                         "function of that name",
                     "choose another name");
}

void DiagramParameters::define(const std::string& name, Json value) {
  raw_[name] = std::move(value);
  done_.clear();  // values that used the old definition are stale
  failed_.clear();
  deps_.clear();
}

std::vector<std::string> DiagramParameters::names() const {
  std::vector<std::string> out;
  for (const auto& kv : raw_) out.push_back(kv.first);
  return out;
}

void DiagramParameters::note_use(const std::string& name) {
  if (uses_.empty()) return;
  uses_.back().insert(name);
  if (auto d = deps_.find(name); d != deps_.end())
    uses_.back().insert(d->second.begin(), d->second.end());
}

std::set<std::string> DiagramParameters::end_uses() {
  std::set<std::string> out = std::move(uses_.back());
  uses_.pop_back();
  if (!uses_.empty()) uses_.back().insert(out.begin(), out.end());
  return out;
}

Json DiagramParameters::value(const std::string& name) {
  if (auto it = done_.find(name); it != done_.end()) {
    note_use(name);
    return it->second;
  }
  note_use(name);
  if (auto it = failed_.find(name); it != failed_.end())
    throw BrokenParameter(it->second);  // once per name
  auto it = raw_.find(name);
  if (it == raw_.end())
    throw ParamError("", "unknown parameter \"" + name + "\"", suggestion_hint(name, names()));
  if (busy_[name]) throw ParamError("", "parameter \"" + name + "\" is defined in terms of itself");
  if (depth_ >= kMaxDependencyDepth)
    throw ParamError("",
                     "parameter \"" + name + "\" depends on a chain of more than " +
                         std::to_string(kMaxDependencyDepth) + " other parameters",
                     "define some of them as numbers");
  busy_[name] = true;
  ++depth_;
  begin_uses();  // what this entry uses, kept so that later look-ups report it too
  Json v;
  try {
    v = resolve(it->second);
  } catch (const ParamError& e) {
    end_uses();
    busy_[name] = false;
    --depth_;
    // Remembered, so a long broken chain costs linear time: every later look-up of a name on
    // it fails at once instead of walking the chain again.
    failed_.emplace(name, e);
    throw;
  } catch (...) {
    end_uses();
    busy_[name] = false;
    --depth_;
    throw;
  }
  deps_[name] = end_uses();
  busy_[name] = false;
  --depth_;
  done_[name] = v;
  return v;
}

double DiagramParameters::evaluate(const std::string& expression) {
  if (expression.size() > 10000) throw ParamError("", "expression longer than 10000 characters");
  try {
    mu::Parser p;
    p.DefineConst("pi", M_PI);
    p.DefineConst("e", M_E);
    Unknowns unknowns;
    p.SetVarFactory(collect_unknown, &unknowns);
    check_single_value(expression);
    p.SetExpr(expression);
    p.Eval();  // parses, creating every unknown name through the factory
    if (p.GetNumResults() != 1)
      throw ParamError("",
                       "\"" + expression.substr(0, 80) + "\" gives " +
                           std::to_string(p.GetNumResults()) + " values, not one",
                       "for a vector write a JSON array: [3, 4]");
    std::map<std::string, double> values;
    for (const auto& name : unknowns.names) {
      const Json v = value(name);
      if (!v.is_number())
        throw ParamError("", "parameter \"" + name + "\" is not a number and cannot be used in \"" +
                                 expression.substr(0, 80) + "\"");
      values[name] = v.get<double>();
    }
    for (const auto& [name, ptr] : p.GetVar()) *ptr = values[name];
    const double x = p.Eval();
    if (!std::isfinite(x))
      throw ParamError(
          "", "expression \"" + expression.substr(0, 80) + "\" evaluates to " + std::to_string(x));
    return x;
  } catch (const mu::Parser::exception_type& e) {
    throw ParamError("", "bad expression \"" + expression.substr(0, 80) + "\": " + e.GetMsg());
  }
}

Json DiagramParameters::resolve(const Json& v) {
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (has(s)) return value(s);
    if (s == "inf" || s == "+inf" || s == "-inf" || s == "Infinity" || s == "-Infinity")
      return v;  // infinities stay spelt out; the parameter's check decides if they are allowed
    return evaluate(s);
  }
  if (v.is_array()) {
    Json out = Json::array();
    for (const auto& x : v) out.push_back(resolve(x));
    return out;
  }
  return v;
}

Json evaluate_param(const Json& given, const ParamSpec* spec, DiagramParameters& params) {
  const bool numeric = spec && spec->kind != ParamKind::String &&
                       spec->kind != ParamKind::Boolean && spec->kind != ParamKind::Strings;
  return numeric ? params.resolve(given) : given;
}

Json DiagramParameters::evaluated_table() {
  Json out = Json::object();
  for (const auto& kv : raw_) out[kv.first] = value(kv.first);
  return out;
}

}  // namespace blocksim
