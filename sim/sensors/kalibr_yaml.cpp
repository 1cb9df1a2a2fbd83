#include "sim/sensors/kalibr_yaml.hpp"

#include "sim/io/text_io.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>

namespace armtwin::sim::sensors {
namespace {

// yaml-cpp's marks count from 0; messages count lines and columns from 1 like every other file.
int line_of(const YAML::Mark& m) {
  return m.line < 0 ? 0 : m.line + 1;
}
int column_of(const YAML::Mark& m) {
  return m.column < 0 ? 0 : m.column + 1;
}

const char* type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "a string";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined value";
  }
}

bool is_imu_block_key(const std::string& k) {
  return k.size() > 3 && k.compare(0, 3, "imu") == 0 &&
         std::all_of(k.begin() + 3, k.end(), [](unsigned char c) { return std::isdigit(c); });
}

// One mapping of Kalibr keys; errors name the file, the mark and the dotted key.
class MapReader {
 public:
  MapReader(const YAML::Node& map, std::string file, std::string prefix)
      : map_(map), file_(std::move(file)), prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(const YAML::Mark& m, const std::string& key,
                         const std::string& why) const {
    throw ParamError(file_, line_of(m), column_of(m), key.empty() ? "" : prefix_ + key, why);
  }

  // Every key once, each a known one; the values by key.
  std::map<std::string, YAML::Node> entries(const std::array<std::string_view, 9>& known) const {
    std::map<std::string, YAML::Node> out;
    std::map<std::string, int> first_line;
    for (const auto& kv : map_) {  // by value: yaml-cpp's iterators hand out temporaries
      const YAML::Node& k = kv.first;
      if (!k.IsScalar())
        fail(k.Mark(), "", "expected a key name, got " + std::string(type_name(k)));
      const std::string name = k.Scalar();
      if (std::find(known.begin(), known.end(), name) == known.end())
        fail(k.Mark(), name, "unknown key (a Kalibr imu.yaml has " + known_list(known) + ")");
      if (auto [at, fresh] = first_line.emplace(name, line_of(k.Mark())); !fresh)
        fail(k.Mark(), name, "given twice (first at line " + std::to_string(at->second) + ")");
      out.emplace(name, kv.second);
    }
    return out;
  }

  // A plain (unquoted) finite number >= 0; `positive` also excludes 0.
  double number(const YAML::Node& v, const std::string& key, bool positive = false) const {
    if (!v.IsScalar() || v.Tag() == "!")
      fail(v.Mark(), key,
           "expected a plain number, got " +
               std::string(v.IsScalar() ? "the quoted string \"" + v.Scalar() + "\""
                                        : type_name(v)));
    double x = 0.0;
    if (!YAML::convert<double>::decode(v, x))
      fail(v.Mark(), key, "expected a plain number, got \"" + v.Scalar() + "\"");
    if (!std::isfinite(x)) fail(v.Mark(), key, "must be finite, got " + v.Scalar());
    if (positive ? !(x > 0.0) : !(x >= 0.0))
      fail(v.Mark(), key,
           std::string(positive ? "must be > 0" : "must be >= 0") + ", got " + v.Scalar());
    return x;
  }

  const YAML::Node& map() const { return map_; }

 private:
  static std::string known_list(const std::array<std::string_view, 9>& known) {
    std::string s;
    for (std::string_view k : known) s += (s.empty() ? "" : ", ") + std::string(k);
    return s;
  }

  YAML::Node map_;
  std::string file_, prefix_;
};

constexpr std::array<std::string_view, 9> kKeys = {"accelerometer_noise_density",
                                                   "accelerometer_random_walk",
                                                   "gyroscope_noise_density",
                                                   "gyroscope_random_walk",
                                                   "update_rate",
                                                   "rostopic",
                                                   "time_offset",
                                                   "T_i_b",
                                                   "model"};

Icm20602Params read_imu(const MapReader& r, const Icm20602Params& base) {
  const std::map<std::string, YAML::Node> e = r.entries(kKeys);
  Icm20602Params p = base;
  auto required = [&](const char* key, double& out) {
    const auto it = e.find(key);
    if (it == e.end())
      r.fail(r.map().Mark(), key, "missing: a Kalibr imu.yaml gives all four noise figures");
    out = r.number(it->second, key);
  };
  required("gyroscope_noise_density", p.gyro.noise_density);
  required("gyroscope_random_walk", p.gyro.random_walk);
  required("accelerometer_noise_density", p.accel.noise_density);
  required("accelerometer_random_walk", p.accel.random_walk);

  if (auto it = e.find("update_rate"); it != e.end()) {
    const double hz = r.number(it->second, "update_rate", /*positive=*/true);
    const std::optional<int> div = smplrt_div_for_update_rate(p.config, hz);
    if (!div)
      r.fail(it->second.Mark(), "update_rate",
             "the ICM-20602 cannot output " + it->second.Scalar() +
                 " Hz: must be 1000 Hz / (1 + n), n = 0..255, with DLPF_CFG 1..6 (without "
                 "update_rate the chip keeps its rate; the densities do not depend on it)");
    p.config.smplrt_div = *div;
  }
  if (auto it = e.find("rostopic"); it != e.end() && !it->second.IsScalar())
    r.fail(it->second.Mark(), "rostopic",
           "expected a topic name, got " + std::string(type_name(it->second)));
  if (auto it = e.find("time_offset"); it != e.end()) {
    const YAML::Node& v = it->second;
    double x = 0.0;
    if (!v.IsScalar() || v.Tag() == "!" || !YAML::convert<double>::decode(v, x) ||
        !std::isfinite(x))
      r.fail(v.Mark(), "time_offset", "expected a plain finite number [s]");
  }
  if (auto it = e.find("T_i_b"); it != e.end()) {
    const YAML::Node& v = it->second;
    bool ok = v.IsSequence() && v.size() == 4;
    for (std::size_t i = 0; ok && i < 4; ++i) {
      ok = v[i].IsSequence() && v[i].size() == 4;
      for (std::size_t j = 0; ok && j < 4; ++j) {
        double x = 0.0;
        ok = v[i][j].IsScalar() && YAML::convert<double>::decode(v[i][j], x) && std::isfinite(x);
      }
    }
    if (!ok) r.fail(v.Mark(), "T_i_b", "expected a 4x4 matrix: four rows of four numbers");
  }
  if (auto it = e.find("model"); it != e.end()) {
    const YAML::Node& v = it->second;
    if (!v.IsScalar() || v.Scalar() != "calibrated")
      r.fail(v.Mark(), "model",
             "only \"calibrated\" is read (the noise figures alone); got " +
                 (v.IsScalar() ? "\"" + v.Scalar() + "\"" : std::string(type_name(v))));
  }
  return p;
}

std::string shortest(double x) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), res.ptr);
}

}  // namespace

bool is_kalibr_yaml_path(const std::string& path) {
  auto ends_with = [&](std::string_view ext) {
    if (path.size() < ext.size()) return false;
    for (std::size_t i = 0; i < ext.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) != ext[i])
        return false;
    return true;
  };
  return ends_with(".yaml") || ends_with(".yml");
}

Icm20602Params parse_kalibr_imu_yaml(const std::string& text, const std::string& file,
                                     const Icm20602Params& base) {
  // YAML::Load reads the first document. yaml-cpp 0.7's LoadAll never returns on some text (a
  // lone ","), so a second document is found by its "---" marker, which YAML puts at the start
  // of a line, after some content.
  YAML::Node first;
  try {
    first = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(file, line_of(e.mark), column_of(e.mark), "", "YAML: " + e.msg);
  }
  if (first.IsNull()) throw ParamError(file, 1, 1, "", "empty: expected Kalibr's imu.yaml keys");
  {
    // Named where the second document's content begins (its marker's line if it has none).
    const char* const why = "holds more than one YAML document; a Kalibr imu.yaml is one";
    std::istringstream lines(text);
    std::string line;
    bool content = false;
    int second_at = 0;
    for (int n = 1; std::getline(lines, line); ++n) {
      const bool marker = line.rfind("---", 0) == 0 &&
                          (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
      const auto c = line.find_first_not_of(" \t\r");
      const bool has_content = c != std::string::npos && line[c] != '#' && line[c] != '%';
      if (marker && content && second_at == 0) second_at = n;
      if (second_at != 0 && has_content && !marker)
        throw ParamError(file, n, static_cast<int>(c) + 1, "", why);
      if (has_content && !marker) content = true;
    }
    if (second_at != 0) throw ParamError(file, second_at, 1, "", why);
  }
  const std::vector<YAML::Node> docs{first};
  const YAML::Node& root = docs[0];
  if (!root.IsMap())
    throw ParamError(file, line_of(root.Mark()), column_of(root.Mark()), "",
                     std::string("expected a mapping of Kalibr's keys, got ") + type_name(root));

  // Kalibr's output layout: one "imuN:" mapping holding the keys.
  std::optional<YAML::Node> block;
  std::string block_name;
  for (const auto& kv : root) {
    if (!kv.first.IsScalar() || !is_imu_block_key(kv.first.Scalar())) continue;
    if (block)
      throw ParamError(file, line_of(kv.first.Mark()), column_of(kv.first.Mark()),
                       kv.first.Scalar(),
                       "a second IMU (after " + block_name +
                           "): a sensors file describes one chip, keep one IMU per file");
    block = kv.second;
    block_name = kv.first.Scalar();
  }
  if (!block) return read_imu(MapReader(root, file, ""), base);
  for (const auto& kv : root)
    if (!kv.first.IsScalar() || kv.first.Scalar() != block_name)
      throw ParamError(
          file, line_of(kv.first.Mark()), column_of(kv.first.Mark()),
          kv.first.IsScalar() ? kv.first.Scalar() : "",
          "unknown key beside " + block_name + ": " + block_name + "'s keys belong inside it");
  if (!block->IsMap())
    throw ParamError(file, line_of(block->Mark()), column_of(block->Mark()), block_name,
                     std::string("expected a mapping of Kalibr's keys, got ") + type_name(*block));
  return read_imu(MapReader(*block, file, block_name + "."), base);
}

Icm20602Params load_kalibr_imu_yaml(const std::string& path, const Icm20602Params& base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParamError(path, 0, 0, "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_kalibr_imu_yaml(text.str(), path, base);
}

void write_kalibr_imu_yaml(const Icm20602Params& imu, double update_rate_hz,
                           const std::string& path, const std::string& comment) {
  std::ostringstream o;
  o << "# Kalibr IMU noise model (imu.yaml), continuous-time densities; written by armtwin.\n";
  std::istringstream lines(comment);
  for (std::string l; std::getline(lines, l);) o << "# " << l << "\n";
  o << "accelerometer_noise_density: " << shortest(imu.accel.noise_density)
    << "  # [m/s^2/sqrt(Hz)] white noise\n";
  o << "accelerometer_random_walk: " << shortest(imu.accel.random_walk)
    << "  # [m/s^3/sqrt(Hz)] bias random walk\n";
  o << "gyroscope_noise_density: " << shortest(imu.gyro.noise_density)
    << "  # [rad/s/sqrt(Hz)] white noise\n";
  o << "gyroscope_random_walk: " << shortest(imu.gyro.random_walk)
    << "  # [rad/s^2/sqrt(Hz)] bias random walk\n";
  o << "rostopic: /imu0\n";
  o << "update_rate: " << shortest(update_rate_hz) << "  # [Hz]\n";
  io::write_file_atomically(path, o.str());
}

}  // namespace armtwin::sim::sensors
