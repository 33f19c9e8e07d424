// Strict JSON reading for files that users are sent: nlohmann's parser (iterative) driven into
// our own DOM builder, which rejects what a plain parse would accept silently or fail on later:
// nesting deeper than kMaxJsonDepth (checked before the value is built, so nothing recurses
// deeper later), duplicate object keys (both places named), numbers out of double range and
// integers beyond 2^53 (not exact as doubles, and Python would keep them exact: one rule for
// both). Every problem carries line:column.
#pragma once

#include <string>

#include "blocksim/params.hpp"

namespace blocksim {

inline constexpr int kMaxJsonDepth = 256;

struct JsonReadError {
  std::string where;  // "line:column"
  std::string what;
};

// Parses `text`; returns false and fills `error` on any problem.
bool read_json(const std::string& text, Json& out, JsonReadError& error);

// line:column of a byte offset (1-based, counting bytes).
std::string line_column(const std::string& text, std::size_t byte);

}  // namespace blocksim
