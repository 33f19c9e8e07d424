// "Did you mean" suggestions for misspelt names (internal).
#pragma once

#include <string>
#include <vector>

namespace blocksim {

// The candidate closest to `name` by edit distance, or "" when none is plausibly meant.
std::string closest_match(const std::string& name, const std::vector<std::string>& candidates);

// ". Hint: did you mean \"x\"?"-ready text: `did you mean "x"?`, or a list of the valid names.
std::string suggestion_hint(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace blocksim
