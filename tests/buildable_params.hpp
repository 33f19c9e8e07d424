// Parameters that build a block of every built-in type: its defaults, with values for those
// whose defaults are not a valid block (required tables, sample times, an expression).
#pragma once

#include <map>
#include <string>

#include "blocksim/registry.hpp"

inline blocksim::Json buildable_params(const blocksim::BlockType& type) {
  using blocksim::Json;
  static const std::map<std::string, Json> minimal = {
      {"TimeTable", {{"time", {0.0, 1.0}}, {"values", {0.0, 1.0}}}},
      {"Lookup1D", {{"breakpoints", {0.0, 1.0}}, {"table", {0.0, 1.0}}}},
      {"Lookup2D",
       {{"row_breakpoints", {0.0, 1.0}},
        {"column_breakpoints", {0.0, 1.0}},
        {"table", {{0.0, 1.0}, {1.0, 2.0}}}}},
      {"UnitDelay", {{"sample_time", 0.1}}},
      {"DiscreteTransferFunction", {{"sample_time", 0.1}}},
      {"DiscreteStateSpace", {{"sample_time", 0.1}}},
      {"DiscreteIntegrator", {{"sample_time", 0.1}}},
      {"Fcn", {{"expr", "sin(u) * t"}}},
      {"FromTable", {{"time", {0.0, 1.0}}, {"values", {0.0, 1.0}}}},
      {"ToFile", {{"file", "unused.csv"}}},
      {"ZeroOrderHold", {{"sample_time", 0.1}}},
      {"RateLimiter", {{"sample_time", 0.1}}},
      {"Backlash", {{"sample_time", 0.1}}},
  };
  Json params = type.defaults;
  if (auto it = minimal.find(type.name); it != minimal.end())
    for (const auto& [k, v] : it->second.items()) params[k] = v;
  return params;
}
