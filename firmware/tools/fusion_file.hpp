// The fusion parameters as a file (a [fusion] table: best.toml of `armtwin tune`, a scenario's
// [fusion]) and as the C++ header the firmware build compiles in (ARMTWIN_FUSION_PARAMS,
// docs/tuning.md "Into the firmware"). One reader for the keys a scenario's [fusion] and a fusion
// file share, so the runner, `--fusion FILE` and the firmware build read a file the same way. A
// host library: the firmware's build runs it (armtwin_fusion_header) before its sources compile.
#pragma once

#include "fusion/algorithm.hpp"
#include "fusion/mahony_ekf.hpp"
#include "sim/io/toml_reader.hpp"

#include <span>
#include <string>

namespace armtwin::firmware::tools {

using sim::io::Dimension;
using sim::io::TableReader;

// One [fusion] key of the Mahony-EKF, taken from its entry of fusion/mahony_ekf_fields.hpp: its
// name, its kind and unit, its bounds, the field it sets, and whether it changes Mahony (a Mahony
// cache serves only EKF keys). The reader, the tuner's parameter keys and best.toml's writer all
// go through it.
struct FusionKey {
  enum class Kind { kNumber, kQuantity, kFlag, kVector };
  const char* name;
  Kind kind;
  Dimension dimension;  // of a kQuantity (read with a unit, written in the SI unit)
  double min;           // lowest allowed value (every kVector element must exceed it)
  bool strict;          // true: the value must exceed min
  double max;           // highest allowed value
  bool mahony;          // true: a Mahony parameter, false: the EKF's
  float* (*number)(fusion::MahonyEkfParams<float>&);  // kNumber, kQuantity
  bool* (*flag)(fusion::MahonyEkfParams<float>&);     // kFlag
  fusion::Vec3<float>* (*vector)(fusion::MahonyEkfParams<float>&);  // kVector: per angle
};

// Every key of the table but `preset` (which the reader applies first) and the scenario-only
// ones, in the table's order.
std::span<const FusionKey> fusion_keys();
const FusionKey* find_fusion_key(const std::string& name);  // null if none

// The key's line of a [fusion] table for a numeric value in SI units (a quantity as
// "<value> <unit>"), e.g. `mag_dip_tol = "0.2617994 rad"`; a kVector takes three values.
std::string fusion_key_toml(const FusionKey& key, const double* values);

// Reads the [fusion] keys of `f` (each optional; docs/fusion.md "Keys") into p: `preset`
// ("robust", the defaults, or "paper") first, then the gains, gates, robust parts and EKF noise.
// A value that is not finite, a negative gain, time or tolerance, a non-positive covariance or
// a band whose minimum exceeds its maximum is an error naming file, line and key.
void read_fusion_gains(TableReader& f, fusion::MahonyEkfParams<float>& p);

// A file with one [fusion] table of those keys and nothing else; applies it to p. Throws
// sim::io::ConfigError naming file, line and key.
void read_fusion_file(const std::string& path, fusion::MahonyEkfParams<float>& p);

// The keys of the other filters of fusion/ (Madgwick, VQF: fusion/madgwick_fields.hpp,
// vqf_fields.hpp), as FusionKey is the Mahony-EKF's.
using FilterSettings = fusion::FilterSettings<float>;
struct FilterKey {
  const char* name;
  FusionKey::Kind kind;  // kNumber, kQuantity or kFlag
  Dimension dimension;
  double min;
  bool strict;
  double max;
  float* (*number)(FilterSettings&);
  bool* (*flag)(FilterSettings&);
  fusion::Algorithm algorithm;  // the filter whose parameter it sets
};
std::span<const FilterKey> filter_keys();
const FilterKey* find_filter_key(const std::string& name);  // null if none
// The key's line of a [fusion] table, as fusion_key_toml.
std::string filter_key_toml(const FilterKey& key, double value);

// The filter named by `key` of `f` ("mahony_ekf", "mahony", "madgwick", "vqf"), `fallback` if the
// key is absent; another name is an error naming the key and the choices.
fusion::Algorithm read_algorithm(TableReader& f, const char* key, fusion::Algorithm fallback);

// A whole [fusion] table: the Mahony-EKF's keys into s.mahony_ekf (read_fusion_gains), then
// `algorithm` ("mahony_ekf", "mahony", "madgwick", "vqf") and the other filters' keys. The
// site's declination and the magnetometer switch of s.mahony_ekf hold for every filter, so a
// caller sets them there (before or after).
void read_filter_settings(TableReader& f, FilterSettings& s);
// A file with one [fusion] table of those keys and nothing else.
void read_filter_file(const std::string& path, FilterSettings& s);
// The Mahony-EKF's declination and magnetometer switch copied to the other filters.
void share_site(FilterSettings& s);

// Header text defining armtwin::firmware::node::build_fusion_params(): the defaults of
// fusion::MahonyEkfParams with the values of `p` that differ from them, as exact hex-float
// literals. `source` names the file in the header's comment ("" for none).
std::string fusion_params_header(const fusion::MahonyEkfParams<float>& p,
                                 const std::string& source);

}  // namespace armtwin::firmware::tools
