// Parameter tables: one table per block type drives JSON loading, Python keyword arguments,
// `blocksim describe`, the generated docs and the JSON Schema, so they cannot drift apart.
//
//   struct Params { double k = 1.0; int width = 1; };
//   static const ParamTable<Params>& param_table() {
//     static const auto t = ParamTable<Params>()
//         .number("k", &Params::k, "", "gain")
//         .integer("width", &Params::width, "", "signal width", check::positive());
//     return t;
//   }
//
// Values travel as nlohmann::json. Unknown keys are errors with a "did you mean" hint.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "blocksim/errors.hpp"

namespace blocksim {

using Json = nlohmann::json;

// The value of a number parameter set to "auto" (check::automatic): a setting that the engine
// works out from others (max_step). Negative, so never a value of the nonnegative settings
// that take it.
inline constexpr double kAutomatic = -1.0;

enum class ParamKind { Number, Integer, Boolean, String, Vector, Matrix, Strings };
const char* to_string(ParamKind kind);

// A range or choice a value must satisfy; checked when a value is assigned.
struct ParamCheck {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool allow_infinite = false;       // numbers: accept "inf"/"-inf"
  bool automatic = false;            // numbers: accept "auto", held as kAutomatic
  std::vector<std::string> choices;  // strings: allowed values (empty = any)
  // Strings: the path of a file the block reads; a diagram's loader resolves a relative one
  // from the diagram's folder, as it does subsystem files.
  bool input_file = false;
  std::string describe() const;  // "> 0", "in [0, 1]", "one of a, b"
};

namespace check {
ParamCheck positive();
ParamCheck nonnegative();
ParamCheck at_least(double lo);
ParamCheck range(double lo, double hi);
ParamCheck width();                              // a port width: [1, kMaxPortWidth]
ParamCheck open_interval(double lo, double hi);  // lo < x < hi
ParamCheck extended();  // any number including +-inf (e.g. saturation limits)
ParamCheck one_of(std::vector<std::string> choices);
ParamCheck input_file();  // a path read by the block (ParamCheck::input_file)
// `c`, and also the text "auto" (held as kAutomatic).
ParamCheck automatic(ParamCheck c);
}  // namespace check

// Type-erased description of one parameter; `assign` and `read` act on a Params struct.
struct ParamSpec {
  std::string name;
  ParamKind kind;
  std::string unit;
  std::string doc;
  ParamCheck check;
  bool required = false;
  std::function<void(void*, const Json&)> assign;  // throws ParamError
  std::function<Json(const void*)> read;
  // Checks the value held by a Params struct (set from C++) as `assign` checks JSON; throws
  // ParamError. Absent for kinds whose every value is valid.
  std::function<void(const void*)> validate;
};

// Conversions shared by every table; throw ParamError(name, ...) on a wrong kind or range.
namespace param_value {
double to_number(const std::string& name, const Json& v, const ParamCheck& c);
int to_integer(const std::string& name, const Json& v, const ParamCheck& c);
long to_count(const std::string& name, const Json& v, const ParamCheck& c);  // |x| <= 1e15
bool to_boolean(const std::string& name, const Json& v);
std::string to_string(const std::string& name, const Json& v, const ParamCheck& c);
std::vector<double> to_vector(const std::string& name, const Json& v, const ParamCheck& c);
std::vector<std::string> to_strings(const std::string& name, const Json& v);
Eigen::MatrixXd to_matrix(const std::string& name, const Json& v, const ParamCheck& c);
Json from_number(double x);  // +-inf become "inf"/"-inf"
Json from_matrix(const Eigen::MatrixXd& m);
}  // namespace param_value

// Applies `values` (a JSON object) to `target` through `specs`: unknown keys, missing required
// keys and bad values throw ParamError.
void apply_params(const std::vector<ParamSpec>& specs, const Json& values, void* target);

template <class P>
class ParamTable {
 public:
  ParamTable& number(const char* name, double P::*m, const char* unit, const char* doc,
                     ParamCheck c = {}) {
    return add(
        name, ParamKind::Number, unit, doc, c,
        [m](void* p, const Json& v, const std::string& n, const ParamCheck& ck) {
          static_cast<P*>(p)->*m = param_value::to_number(n, v, ck);
        },
        [m, c](const void* p) {
          const double x = static_cast<const P*>(p)->*m;
          return c.automatic && x == kAutomatic ? Json("auto") : param_value::from_number(x);
        },
        [m](const void* p, const std::string& n, const ParamCheck& ck) {
          const double x = static_cast<const P*>(p)->*m;
          if (!(ck.automatic && x == kAutomatic)) param_value::to_number(n, Json(x), ck);
        });
  }
  // int, or long for counts that may exceed int (at most 1e15).
  template <class I>
  ParamTable& integer(const char* name, I P::*m, const char* unit, const char* doc,
                      ParamCheck c = {}) {
    static_assert(std::is_same_v<I, int> || std::is_same_v<I, long>);
    auto convert = [](const std::string& n, const Json& v, const ParamCheck& ck) -> I {
      if constexpr (std::is_same_v<I, int>) return param_value::to_integer(n, v, ck);
      return param_value::to_count(n, v, ck);
    };
    return add(
        name, ParamKind::Integer, unit, doc, c,
        [m, convert](void* p, const Json& v, const std::string& n, const ParamCheck& ck) {
          static_cast<P*>(p)->*m = convert(n, v, ck);
        },
        [m](const void* p) { return Json(static_cast<const P*>(p)->*m); },
        [m, convert](const void* p, const std::string& n, const ParamCheck& ck) {
          convert(n, Json(static_cast<const P*>(p)->*m), ck);
        });
  }
  ParamTable& boolean(const char* name, bool P::*m, const char* doc) {
    return add(
        name, ParamKind::Boolean, "", doc, {},
        [m](void* p, const Json& v, const std::string& n, const ParamCheck&) {
          static_cast<P*>(p)->*m = param_value::to_boolean(n, v);
        },
        [m](const void* p) { return Json(static_cast<const P*>(p)->*m); });
  }
  ParamTable& string(const char* name, std::string P::*m, const char* doc, ParamCheck c = {}) {
    return add(
        name, ParamKind::String, "", doc, c,
        [m](void* p, const Json& v, const std::string& n, const ParamCheck& ck) {
          static_cast<P*>(p)->*m = param_value::to_string(n, v, ck);
        },
        [m](const void* p) { return Json(static_cast<const P*>(p)->*m); });
  }
  // An enumeration written as one of `names` (a string with those choices).
  template <class E>
  ParamTable& choice(const char* name, E P::*m, const char* doc,
                     std::vector<std::pair<std::string, E>> names) {
    std::vector<std::string> choices;
    for (const auto& n : names) choices.push_back(n.first);
    return add(
        name, ParamKind::String, "", doc, check::one_of(choices),
        [m, names](void* p, const Json& v, const std::string& n, const ParamCheck& ck) {
          const std::string s = param_value::to_string(n, v, ck);
          for (const auto& [text, value] : names)
            if (text == s) static_cast<P*>(p)->*m = value;
        },
        [m, names](const void* p) {
          for (const auto& [text, value] : names)
            if (value == static_cast<const P*>(p)->*m) return Json(text);
          return Json();
        });
  }
  ParamTable& strings(const char* name, std::vector<std::string> P::*m, const char* doc) {
    return add(
        name, ParamKind::Strings, "", doc, {},
        [m](void* p, const Json& v, const std::string& n, const ParamCheck&) {
          static_cast<P*>(p)->*m = param_value::to_strings(n, v);
        },
        [m](const void* p) { return Json(static_cast<const P*>(p)->*m); });
  }
  ParamTable& vector(const char* name, std::vector<double> P::*m, const char* unit, const char* doc,
                     ParamCheck c = {}) {
    return add(
        name, ParamKind::Vector, unit, doc, c,
        [m](void* p, const Json& v, const std::string& n, const ParamCheck& ck) {
          static_cast<P*>(p)->*m = param_value::to_vector(n, v, ck);
        },
        [m](const void* p) {
          Json out = Json::array();
          for (double x : static_cast<const P*>(p)->*m) out.push_back(param_value::from_number(x));
          return out;
        },
        [m](const void* p, const std::string& n, const ParamCheck& ck) {
          for (double x : static_cast<const P*>(p)->*m) param_value::to_number(n, Json(x), ck);
        });
  }
  ParamTable& matrix(const char* name, Eigen::MatrixXd P::*m, const char* unit, const char* doc,
                     ParamCheck c = {}) {
    return add(
        name, ParamKind::Matrix, unit, doc, c,
        [m](void* p, const Json& v, const std::string& n, const ParamCheck& ck) {
          static_cast<P*>(p)->*m = param_value::to_matrix(n, v, ck);
        },
        [m](const void* p) { return param_value::from_matrix(static_cast<const P*>(p)->*m); });
  }
  // Marks the parameter added last as required (no usable default).
  ParamTable& required() {
    specs_.back().required = true;
    return *this;
  }

  P parse(const Json& values) const {
    P p{};
    apply_params(specs_, values, &p);
    return p;
  }
  Json to_json(const P& p) const {
    Json out = Json::object();
    for (const auto& s : specs_) out[s.name] = s.read(&p);
    return out;
  }
  // Only the values that differ from a default-constructed P (what a saved file needs).
  Json changed_to_json(const P& p) const {
    const P defaults{};
    Json out = Json::object();
    for (const auto& s : specs_) {
      Json v = s.read(&p);
      if (v != s.read(&defaults)) out[s.name] = std::move(v);
    }
    return out;
  }
  // The spec called `name`, or nullptr.
  const ParamSpec* find(const std::string& name) const {
    for (const auto& s : specs_)
      if (s.name == name) return &s;
    return nullptr;
  }
  // Checks every value of `p` against its row, as reading it from JSON would: throws
  // ParamError naming the first bad one (for values set from C++).
  void check(const P& p) const {
    for (const auto& s : specs_)
      if (s.validate) s.validate(&p);
  }
  const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  using Validate = std::function<void(const void*, const std::string&, const ParamCheck&)>;
  template <class Set, class Read>
  ParamTable& add(const char* name, ParamKind kind, const char* unit, const char* doc, ParamCheck c,
                  Set set, Read read, Validate validate = nullptr) {
    ParamSpec s;
    s.name = name;
    s.kind = kind;
    s.unit = unit;
    s.doc = doc;
    s.check = c;
    s.assign = [set, n = s.name, c](void* p, const Json& v) { set(p, v, n, c); };
    s.read = read;
    if (validate) s.validate = [validate, n = s.name, c](const void* p) { validate(p, n, c); };
    specs_.push_back(std::move(s));
    return *this;
  }
  std::vector<ParamSpec> specs_;
};

}  // namespace blocksim
