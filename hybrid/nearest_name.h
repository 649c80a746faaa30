// "Did you mean ...?": the known name nearest to a mistyped one, for scene keys, subcommands and
// flags alike.
#pragma once

#include <string>
#include <vector>

namespace thicket::hybrid {

// Levenshtein distance (insertions, deletions and substitutions each cost 1).
size_t edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `word`, if it is nearer than `limit` edits (a near miss, not any
// name); "" otherwise. Ties go to the first candidate.
std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates,
                         size_t limit = 3);

}  // namespace thicket::hybrid
