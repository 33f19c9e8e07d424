#include "suggest.hpp"

#include <algorithm>
#include <cctype>

namespace blocksim {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      const std::size_t next = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = row[j];
      row[j] = next;
    }
  }
  return row[b.size()];
}

thread_local SuggestionBudget* current_budget = nullptr;
constexpr std::size_t kMaxSuggestedLength = 64;
constexpr long kMaxCellsPerCall = 2000000;

}  // namespace

SuggestionBudget::SuggestionBudget(long cells) : cells_(cells), previous_(current_budget) {
  current_budget = this;
}
SuggestionBudget::~SuggestionBudget() { current_budget = previous_; }

// Takes `cells` from the thread's budget; false when it cannot (nothing is taken then).
bool spend_suggestion_cells(long cells) {
  if (!current_budget) return true;
  if (current_budget->cells_ < cells) {
    current_budget->cells_ = 0;  // spent: later callers skip gathering candidates at all
    return false;
  }
  current_budget->cells_ -= cells;
  return true;
}

bool suggestions_available() { return !current_budget || current_budget->cells_ > 0; }

std::string closest_match(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  if (name.size() > kMaxSuggestedLength) return best;  // nobody misspells 65 characters
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 3) + 1;
  if (name.size() >= 3)  // a prefix ("clamp" for "clamping") is plainly meant
    for (const auto& c : candidates)
      if (c.size() > name.size() && c.compare(0, name.size(), name) == 0) return c;
  long cells = 0;
  for (const auto& c : candidates) {
    const std::size_t gap =
        c.size() > name.size() ? c.size() - name.size() : name.size() - c.size();
    if (gap >= best_d) continue;  // the length difference alone is too far
    const long cost = static_cast<long>((name.size() + 1) * (c.size() + 1));
    cells += cost;
    if (cells > kMaxCellsPerCall || !spend_suggestion_cells(cost)) break;
    const std::size_t d = edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string suggestion_hint(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string best = closest_match(name, candidates);
  if (!best.empty()) return "did you mean \"" + best + "\"?";
  if (candidates.empty()) return "";
  std::string list;
  const std::size_t shown = std::min<std::size_t>(candidates.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) list += (i ? ", " : "") + candidates[i];
  if (shown < candidates.size()) list += ", ...";
  return "valid names are " + list;
}

}  // namespace blocksim
