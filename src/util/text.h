// Small text helpers: edit distance, "did you mean" suggestions, doubles written as Python does.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace util {

// edit distance (insert, delete, substitute) between a and b
size_t edit_distance(const std::string& a, const std::string& b);

// the candidates near `word`, closest first, at most `max_count`: a few edits away
// (<= max(2, |word| / 3)) or sharing a part of two letters or more, parts split at any character
// of `separators`; as " (did you mean: a, b?)", or "" when none is near
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates,
                         const char* separators = "-_", size_t max_count = 5);

// a double as Python's repr() writes it: the shortest decimal that reads back as the same double,
// fixed notation for exponents -5 < e < 16 ("0.0", "0.6000000238418579", "-0.1"), else
// scientific with a signed two-digit exponent ("8.400041699966213e-05"); "nan", "inf", "-inf"
std::string repr_double(double x);

}  // namespace util
