#include "util/text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace util {

size_t edit_distance(const std::string& a, const std::string& b) {
  // one row of the dynamic-programming table at a time
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {

// the parts of a word split at the separators, two letters or more
std::vector<std::string> parts(const std::string& word, const char* separators) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : word + separators[0]) {
    if (std::string(separators).find(c) != std::string::npos) {
      if (cur.size() >= 2) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return out;
}

}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates,
                         const char* separators, size_t max_count) {
  const std::vector<std::string> mine = parts(word, separators);
  std::vector<std::pair<size_t, std::string>> near;
  for (const std::string& c : candidates) {
    const size_t d = edit_distance(word, c);
    bool shares = false;
    for (const std::string& p : parts(c, separators))
      shares = shares || std::find(mine.begin(), mine.end(), p) != mine.end();
    if (d <= std::max<size_t>(2, word.size() / 3) || shares) near.emplace_back(d, c);
  }
  // closest first; equal distances keep the candidates' order
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::string text;
  for (size_t i = 0; i < near.size() && i < max_count; ++i)
    text += (i ? ", " : "") + near[i].second;
  return text.empty() ? "" : " (did you mean: " + text + "?)";
}

std::string repr_double(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x < 0 ? "-inf" : "inf";
  // the shortest round-trip digits and exponent: d.ddd e±x
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), x, std::chars_format::scientific);
  std::string sci(buf, res.ptr);
  std::string sign;
  if (sci[0] == '-') sign = "-", sci.erase(0, 1);
  const size_t e_at = sci.find('e');
  const int exp10 = std::atoi(sci.c_str() + e_at + 1);
  std::string digits = sci.substr(0, e_at);
  digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
  // Python's rule: the decimal point sits after `point` digits; scientific below -4 or above 16
  const int point = exp10 + 1, n = (int)digits.size();
  std::string out;
  if (point <= -4 || point > 16) {
    out = digits.substr(0, 1);
    if (n > 1) out += "." + digits.substr(1);
    char e[16];
    std::snprintf(e, sizeof(e), "e%c%02d", exp10 < 0 ? '-' : '+', std::abs(exp10));
    out += e;
  } else if (point <= 0) {
    out = "0." + std::string(-point, '0') + digits;
  } else if (point >= n) {
    out = digits + std::string(point - n, '0') + ".0";
  } else {
    out = digits.substr(0, point) + "." + digits.substr(point);
  }
  return sign + out;
}

}  // namespace util
