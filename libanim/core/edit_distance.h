// The distance between two names, for "did you mean" suggestions: one definition for the tools'
// option names (tools/common/suggest.h) and libanim's animation names (ops/common.h).
#pragma once

#include <cstddef>
#include <string_view>

namespace anim {

// Optimal string alignment distance (Damerau-Levenshtein without repeated edits of one substring):
// insertions, deletions, substitutions and swaps of two neighbouring characters count 1 each.
// O(|a| x |b|) time, O(|b|) memory.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace anim
