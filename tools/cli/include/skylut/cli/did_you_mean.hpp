// "Did you mean ...?" for a mistyped command or option: the closest known word by edit
// distance, when it is close enough to be what was meant.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace skylut::cli {

// Optimal-string-alignment distance (Damerau 1964, Levenshtein 1966): the fewest insertions,
// deletions, substitutions and swaps of two adjacent characters that turn `a` into `b`, no
// substring edited twice. "sampels" -> "samples": 1 (a swap); "rendr" -> "render": 1.
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate closest to `word`, if at most a third of the longer word's characters (and at
// least one) must change: "rendr" -> "render", "--view-zenit" -> "--view-zenith"; none for
// "xyz" among the commands. Ties go to the earlier candidate; an exact match is returned too.
std::optional<std::string> closest_word(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace skylut::cli
