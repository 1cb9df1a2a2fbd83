#include "experiments/suite/text.hpp"

#include <cctype>
#include <cstdio>
#include <cstdlib>

namespace armtwin::experiments::suite {

std::string fixed(double v, int digits) {
  char b[64];
  const int n = std::snprintf(b, sizeof b, "%.*f", digits, v);
  if (n < static_cast<int>(sizeof b)) return b;
  std::string s(static_cast<size_t>(n) + 1, '\0');
  std::snprintf(s.data(), s.size(), "%.*f", digits, v);
  s.pop_back();
  return s;
}

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      o += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!o.empty() && o.back() != '_')
      o += '_';
  }
  while (!o.empty() && o.back() == '_') o.pop_back();
  return o.empty() ? "point" : o;
}

double csv_number(std::string_view cell) {
  return std::strtod(cell.data(), nullptr);
}

}  // namespace armtwin::experiments::suite
