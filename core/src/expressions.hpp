// Parameter expressions (internal): a diagram's table of named values, evaluated on demand with
// muParser, with dependency resolution, cycle detection and "did you mean" for unknown names.
#pragma once

#include <map>
#include <string>

#include "blocksim/params.hpp"

namespace blocksim {

// Throws ParamError for names that would hide a built-in constant or function (pi, e, sin...).
void check_parameter_name(const std::string& name);

class DiagramParameters {
 public:
  // Values: numbers, arrays, or expression strings of other entries.
  void define(const std::string& name, Json value);
  bool has(const std::string& name) const { return raw_.count(name) != 0; }
  std::vector<std::string> names() const;
  // The value of a named entry, evaluated (numbers and arrays of numbers). Throws ParamError
  // ("" as the parameter) with the reason.
  Json value(const std::string& name);
  // A scalar expression over the table ("2*zeta*wn - lambda").
  double evaluate(const std::string& expression);
  // Replaces expression strings in `v` (a number, string or nested array) by their values; a
  // string that names an entry is replaced by that entry's value (which may be an array).
  Json resolve(const Json& v);
  Json evaluated_table();

 private:
  std::map<std::string, Json> raw_, done_;
  std::map<std::string, ParamError> failed_;
  static constexpr int kMaxDependencyDepth = 256;  // value() recurses along a dependency chain
  std::map<std::string, bool> busy_;
  int depth_ = 0;
};

}  // namespace blocksim
