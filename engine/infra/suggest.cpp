#include "engine/infra/suggest.h"

#include <algorithm>
#include <cstdlib>

#include "engine/infra/text.h"

namespace engine {

namespace {

using text::lower;

// Edit distance of `a` and `b` if it is at most `limit`, else limit + 1: only the diagonal band
// |i - j| <= limit of the table is computed, so the work is O(min(|a|, |b|) * limit).
int edit_distance_within(const std::string& a, const std::string& b, int limit) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  if (std::abs(n - m) > limit)
    return limit + 1;
  const int big = limit + 1;
  std::vector<int> prev(m + 1, big), cur(m + 1, big);
  for (int j = 0; j <= std::min(m, limit); ++j) prev[j] = j;
  for (int i = 1; i <= n; ++i) {
    const int lo = std::max(1, i - limit), hi = std::min(m, i + limit);
    std::fill(cur.begin(), cur.end(), big);
    if (i <= limit)
      cur[0] = i;
    int row_min = cur[0];
    for (int j = lo; j <= hi; ++j) {
      const int subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst, big});
      row_min = std::min(row_min, cur[j]);
    }
    if (row_min > limit)
      return big;  // every path through this row is already too long
    std::swap(prev, cur);
  }
  return std::min(prev[m], big);
}

}  // namespace

int edit_distance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::vector<std::string> closest_names(const std::string& name,
                                       const std::vector<std::string>& candidates, int max_distance,
                                       int max_count) {
  // Bounded work: no suggestion for a name longer than kSuggestMaxLength, a candidate whose
  // length differs by more than max_distance is skipped unread, and the distance is computed
  // only in the band that can stay within max_distance.
  if (name.size() > kSuggestMaxLength || max_distance < 0)
    return {};
  max_distance = std::min(max_distance, static_cast<int>(kSuggestMaxLength));
  const std::string key = lower(name);
  std::vector<std::pair<int, std::size_t>> scored;  // (distance, candidate index)
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const std::string& c = candidates[i];
    const long diff = static_cast<long>(c.size()) - static_cast<long>(name.size());
    if (diff > max_distance || -diff > max_distance || c == name)
      continue;
    const int d = edit_distance_within(key, lower(c), max_distance);
    if (d <= max_distance)
      scored.emplace_back(d, i);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (const auto& [d, i] : scored) {
    if (static_cast<int>(out.size()) >= max_count)
      break;
    out.push_back(candidates[i]);
  }
  return out;
}

std::string did_you_mean(const std::vector<std::string>& names) {
  if (names.empty())
    return "";
  std::string s = "did you mean ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0)
      s += (i + 1 == names.size()) ? " or " : ", ";
    s += "'" + names[i] + "'";
  }
  return s + "?";
}

}  // namespace engine
