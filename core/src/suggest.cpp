#include "suggest.hpp"

#include <algorithm>
#include <cctype>

namespace blocksim {
namespace {

// Optimal string alignment distance, case-insensitive: insertions, deletions, substitutions and
// transpositions of neighbours ("Gian" is one edit from "Gain", two from "Sign").
std::size_t edit_distance(const std::string& a, const std::string& b) {
  auto same = [](char x, char y) {
    return std::tolower(static_cast<unsigned char>(x)) ==
           std::tolower(static_cast<unsigned char>(y));
  };
  std::vector<std::size_t> before(b.size() + 1), prev(b.size() + 1), row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t d =
          std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + (same(a[i - 1], b[j - 1]) ? 0 : 1)});
      if (i > 1 && j > 1 && same(a[i - 1], b[j - 2]) && same(a[i - 2], b[j - 1]))
        d = std::min(d, before[j - 2] + 1);
      row[j] = d;
    }
    std::swap(before, prev);
    std::swap(prev, row);
  }
  return prev[b.size()];
}

thread_local SuggestionBudget* current_budget = nullptr;
constexpr std::size_t kMaxSuggestedLength = 64;
constexpr long kMaxCellsPerCall = 2000000;
constexpr std::size_t kMaxMatches = 8;  // "did you mean" lists at most these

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

std::vector<std::string> closest_matches(const std::string& name,
                                         const std::vector<std::string>& candidates) {
  std::vector<std::string> best;
  if (name.size() > kMaxSuggestedLength) return best;  // nobody misspells 65 characters
  if (name.size() >= 3) {  // a prefix ("clamp" for "clamping") is plainly meant
    for (const auto& c : candidates)
      if (c.size() > name.size() && c.compare(0, name.size(), name) == 0 &&
          best.size() < kMaxMatches)
        best.push_back(c);
    if (!best.empty()) return best;
  }
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 3) + 1;
  long cells = 0;
  for (const auto& c : candidates) {
    const std::size_t gap =
        c.size() > name.size() ? c.size() - name.size() : name.size() - c.size();
    if (gap > best_d) continue;  // the length difference alone is too far
    const long cost = static_cast<long>((name.size() + 1) * (c.size() + 1));
    cells += cost;
    if (cells > kMaxCellsPerCall || !spend_suggestion_cells(cost)) break;
    const std::size_t d = edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best.clear();
    }
    if (d == best_d && best.size() < kMaxMatches) best.push_back(c);
  }
  // Only the plausible: fewer edits than a third of the name, at least 2.
  if (best_d > std::max<std::size_t>(2, name.size() / 3)) best.clear();
  return best;
}

std::string closest_match(const std::string& name, const std::vector<std::string>& candidates) {
  const auto all = closest_matches(name, candidates);
  return all.empty() ? std::string() : all.front();
}

std::string suggestion_hint(const std::string& name, const std::vector<std::string>& candidates) {
  constexpr std::size_t kMaxListed = 60;  // a hostile file's 10^5 names are not listed
  const std::vector<std::string> best = closest_matches(name, candidates);
  auto quoted_list = [](const std::vector<std::string>& names, std::size_t shown,
                        const char* last_sep) {
    std::string out;
    for (std::size_t i = 0; i < shown; ++i)
      out += (i == 0 ? "" : i + 1 == shown ? last_sep : ", ") + ("\"" + names[i] + "\"");
    return out;
  };
  if (!best.empty())
    return "did you mean " + quoted_list(best, std::min<std::size_t>(best.size(), 8), " or ") + "?";
  if (candidates.empty()) return "";
  constexpr std::size_t kMaxListChars = 360;  // a message line stays readable
  std::string list;
  std::size_t shown = 0;
  for (; shown < candidates.size() && shown < kMaxListed; ++shown) {
    if (list.size() + candidates[shown].size() > kMaxListChars) break;
    list += (shown ? ", " : "") + candidates[shown];
  }
  if (shown < candidates.size())
    list += ", ... (" + std::to_string(candidates.size() - shown) + " more)";
  return "valid names are " + list;
}

}  // namespace blocksim
