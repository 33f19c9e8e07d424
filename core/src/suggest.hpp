// "Did you mean" suggestions for misspelt names (internal).
#pragma once

#include <string>
#include <vector>

namespace blocksim {

// Suggestions cost (name length x candidate length) per candidate; a hostile file can ask for
// thousands of them over thousands of names. Each call is capped (names over 64 characters get
// none, at most 2e6 cells), and while a SuggestionBudget lives its thread's calls together get
// at most `cells`; once spent, hints list names without ranking them.
class SuggestionBudget {
 public:
  explicit SuggestionBudget(long cells);
  ~SuggestionBudget();
  SuggestionBudget(const SuggestionBudget&) = delete;
  SuggestionBudget& operator=(const SuggestionBudget&) = delete;

 private:
  long cells_;
  SuggestionBudget* previous_;
  friend bool spend_suggestion_cells(long cells);
  friend bool suggestions_available();
};

// False once this thread's SuggestionBudget is spent: callers can skip gathering candidates.
bool suggestions_available();

// The candidates closest to `name` by edit distance (all of those at the least distance, or
// every one `name` is a prefix of), in their order; empty when none is plausibly meant.
std::vector<std::string> closest_matches(const std::string& name,
                                         const std::vector<std::string>& candidates);
// The first of closest_matches(), or "".
std::string closest_match(const std::string& name, const std::vector<std::string>& candidates);

// ". Hint: did you mean \"x\"?"-ready text: `did you mean "x" or "y"?` (every closest
// candidate), or a list of the valid names (up to 60).
std::string suggestion_hint(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace blocksim
