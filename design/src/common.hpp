// Helpers shared by the design tools' sources (not installed).
#pragma once

#include <string>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/registry.hpp"

namespace blocksim::design_detail {

inline std::string num(double x) { return format_number(x, 10); }

// `base`, or base_2, base_3, ... when taken.
inline std::string unique_name(const Diagram& d, const std::string& base) {
  if (!d.has_block(base)) return base;
  for (int k = 2;; ++k) {
    const std::string name = base + "_" + std::to_string(k);
    if (!d.has_block(name)) return name;
  }
}

// The block's canonical parameters (defaults filled in, values checked by its table).
inline Json block_params(const std::string& type, const Json& params) {
  return default_registry().get(type).normalize(params);
}

}  // namespace blocksim::design_detail
