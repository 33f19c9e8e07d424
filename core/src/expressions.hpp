// Parameter expressions (internal): a diagram's table of named values, evaluated on demand with
// muParser, with dependency resolution, cycle detection and "did you mean" for unknown names.
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "blocksim/params.hpp"

namespace blocksim {

// Throws ParamError for names that would hide a built-in constant or function (pi, e, sin...).
void check_parameter_name(const std::string& name);

// Thrown when an evaluation reaches an entry that already failed (and was reported once, where
// it is defined): callers that report problems skip it, so one bad --set is one message.
class BrokenParameter : public ParamError {
 public:
  explicit BrokenParameter(const ParamError& cause) : ParamError(cause) {}
};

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

  // Records the entries that evaluations use, directly or through other entries, from
  // begin_uses() to end_uses() (what a block's parameters depend on: rebind.hpp).
  void begin_uses() { uses_.emplace_back(); }
  std::set<std::string> end_uses();

 private:
  void note_use(const std::string& name);

  std::map<std::string, Json> raw_, done_;
  std::map<std::string, ParamError> failed_;
  static constexpr int kMaxDependencyDepth = 256;  // value() recurses along a dependency chain
  std::map<std::string, bool> busy_;
  int depth_ = 0;
  std::map<std::string, std::set<std::string>> deps_;  // entry -> entries it used
  std::vector<std::set<std::string>> uses_;            // open recordings
};

// A parameter's value as given in a file's "params" or "simulation", by --set, overrides=,
// params= or a sweep, evaluated for its row: numeric kinds (number, integer, vector, matrix)
// through the table; text (strings, choices), booleans, lists of strings and names the block
// does not have (its table rejects them) as they are. The one reading of every front end.
Json evaluate_param(const Json& given, const ParamSpec* spec, DiagramParameters& params);

}  // namespace blocksim
