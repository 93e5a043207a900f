#pragma once
/// "Did you mean": the closest names to a misspelt one, for every such hint of blocksim.

#include <cstddef>
#include <string>
#include <vector>

namespace engine {

/// Levenshtein distance, used for suggestions.
int edit_distance(const std::string& a, const std::string& b);

/// Names longer than this get no "did you mean" (the work of closest_names stays bounded).
inline constexpr std::size_t kSuggestMaxLength = 256;

/// Candidates within `max_distance` edits of `name` (case-insensitive), best first (ties keep
/// the candidates' order), at most `max_count`. Used for every "did you mean" in the engine.
/// Bounded work: nothing for a `name` longer than kSuggestMaxLength; candidates whose length
/// differs by more than `max_distance` are skipped; the distance is computed in a band of
/// width 2 * max_distance + 1, so a call costs O(candidates * |name| * max_distance).
std::vector<std::string> closest_names(const std::string& name,
                                       const std::vector<std::string>& candidates,
                                       int max_distance, int max_count = 3);

/// "did you mean 'a'?", "did you mean 'a' or 'b'?", "did you mean 'a', 'b' or 'c'?"; "" when
/// `names` is empty.
std::string did_you_mean(const std::vector<std::string>& names);

}  // namespace engine
