#include "scenario/key_suggestion.hpp"

#include <algorithm>
#include <cctype>

namespace dfcov::sim::scenario_read {

namespace {

// Levenshtein distance with adjacent transpositions counted as one edit ("sigam" → "sigma").
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::size_t> before(m + 1), previous(m + 1), current(m + 1);
  for (std::size_t j = 0; j <= m; ++j) previous[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    before.swap(previous);
    previous.swap(current);
  }
  return previous[m];
}

}  // namespace

std::string closest_key(std::string_view typo, const std::vector<std::string_view>& known) {
  // A key cut short ("max_turn" for "max_turn_radps") is as common a slip as a misspelling.
  if (typo.size() >= 3) {
    for (std::string_view k : known) {
      if (k.size() > typo.size() && k.substr(0, typo.size()) == typo) return std::string(k);
    }
  }
  // Two edits catch the usual slips; a third would start suggesting unrelated short keys.
  const std::size_t limit = std::min<std::size_t>(2, typo.size() / 2);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (std::string_view k : known) {
    const std::size_t d = edit_distance(typo, k);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(k);
    }
  }
  return best;
}

}  // namespace dfcov::sim::scenario_read
