#pragma once
/// \file spelling.hpp
/// "Did you mean ...?" for misspelt names: suite keys, choices, Ipopt option names.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tcbench {

/// Optimal-string-alignment distance: Levenshtein plus adjacent transpositions ("stpes" -> "steps" is 1).
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` when it is close enough to be a plausible typo (at most a third of
/// the word's letters, and at most 3, differ); none for words of one or two letters, where any
/// suggestion would be a guess.
[[nodiscard]] std::optional<std::string> closest_name(std::string_view word,
                                                      const std::vector<std::string>& candidates);

/// What a message about an unknown name appends: " (did you mean 'x'?)" when closest_name finds one,
/// else " (VALID_WORD: a, b, c)"; "" without candidates. The suite parser, the registries and the
/// command line all say it so.
[[nodiscard]] std::string name_hint(std::string_view word, const std::vector<std::string>& candidates,
                                    std::string_view valid_word = "valid");

}  // namespace tcbench
