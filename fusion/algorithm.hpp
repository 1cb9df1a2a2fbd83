// The filters of fusion/ by name, and one choice of them with every filter's parameters: what a
// [fusion] table's `algorithm` selects, what the firmware node runs and what `armtwin log` scores.
#pragma once

#include <cstdint>
#include <cstring>

#include "fusion/madgwick.hpp"
#include "fusion/mahony_ekf.hpp"
#include "fusion/vqf.hpp"

namespace armtwin::fusion {

enum class Algorithm : uint8_t {
  kMahonyEkf = 0,  // the firmware's Mahony-EKF (its robust default or the paper's preset)
  kMahony = 1,     // the Mahony-EKF's Mahony alone ("before" the EKF)
  kMadgwick = 2,
  kVqf = 3,
};

inline constexpr Algorithm kAlgorithms[] = {Algorithm::kMahonyEkf, Algorithm::kMahony,
                                            Algorithm::kMadgwick, Algorithm::kVqf};

// "mahony_ekf", "mahony", "madgwick", "vqf".
inline constexpr const char* algorithmName(Algorithm a) {
  switch (a) {
    case Algorithm::kMahonyEkf:
      return "mahony_ekf";
    case Algorithm::kMahony:
      return "mahony";
    case Algorithm::kMadgwick:
      return "madgwick";
    case Algorithm::kVqf:
      return "vqf";
  }
  return "mahony_ekf";
}

// The algorithm of `name`; false (out unchanged) if none has it.
inline bool parseAlgorithm(const char* name, Algorithm& out) {
  for (Algorithm a : kAlgorithms) {
    if (std::strcmp(name, algorithmName(a)) == 0) {
      out = a;
      return true;
    }
  }
  return false;
}

// A filter and the parameters of every filter (only the chosen one's are used; kMahony uses
// mahony_ekf.mahony).
template <typename T>
struct FilterSettings {
  Algorithm algorithm = Algorithm::kMahonyEkf;
  MahonyEkfParams<T> mahony_ekf{};
  MadgwickParams<T> madgwick{};
  VqfParams<T> vqf{};
};

}  // namespace armtwin::fusion
