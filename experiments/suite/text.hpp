// Text helpers the suite's tables, notes, sweep and report share.
#pragma once

#include <string>
#include <string_view>

namespace armtwin::experiments::suite {

// `v` with `digits` decimals ("%.*f").
std::string fixed(double v, int digits);

// A label as part of a file name: lower-case letters and digits, every other run of characters
// one '_', none at the ends; "point" when nothing is left.
std::string slug(const std::string& s);

// The number a CSV cell holds, read as strtod reads it (0 when none). The cell is a view into a
// NUL-terminated line (sim::io::split_csv of a std::string): strtod stops at the ',' or the end.
double csv_number(std::string_view cell);

}  // namespace armtwin::experiments::suite
