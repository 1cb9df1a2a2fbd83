// The filters of fusion/ as Python classes (armtwin.MahonyEkf, Mahony, Madgwick, Vqf): the
// firmware's float code itself, parameters by keyword from each filter's parameter table
// (fusion/*_fields.hpp), one sample per update() or a whole array per update_batch().
#include "experiments/python/py_common.hpp"

// GCC 12 warns, wrongly, of a write past the end when a filter's reset() inlines through its
// FiniteGuard base into the bindings' step (-Wstringop-overflow on MahonyState).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wstringop-overflow"
#include "experiments/recordings/log_run.hpp"
#include "firmware/tools/fusion_file.hpp"
#include "fusion/madgwick_fields.hpp"
#include "fusion/mahony_ekf_fields.hpp"
#include "fusion/vqf_fields.hpp"
#pragma GCC diagnostic pop

#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

namespace armtwin::python {
namespace {

using T = float;
using V3 = fusion::Vec3<T>;

// One keyword of a filter's constructor: an entry of its parameter table.
template <typename P>
struct Keyword {
  std::string name;              // the member path, "." as "_", without the filter's prefix
  const fusion::ParamField<P, T>* field;
};

template <typename P>
struct KeywordTable {
  std::vector<Keyword<P>> keywords;
  std::map<std::string, const Keyword<P>*> by_name;  // names and [fusion] keys
};

// The keywords of a filter's table entries whose path starts with Tr::prefix() (dropped), built
// once per filter (Mahony and the Mahony-EKF share one table).
template <typename Tr>
const KeywordTable<typename Tr::Params>& keyword_table() {
  using P = typename Tr::Params;
  static KeywordTable<P> t;
  static const bool built = [] {
    const std::string prefix = Tr::prefix();
    for (const auto& e : Tr::Table::kFields) {
      std::string path = e.path;
      if (path.rfind(prefix, 0) != 0) continue;
      path = path.substr(prefix.size());
      for (char& c : path)
        if (c == '.') c = '_';
      t.keywords.push_back({path, &e});
    }
    for (const auto& k : t.keywords) {
      t.by_name[k.name] = &k;
      if (k.field->key && !t.by_name.count(k.field->key)) t.by_name[k.field->key] = &k;
    }
    return true;
  }();
  (void)built;
  return t;
}

template <typename P>
double checked(const Keyword<P>& k, double v) {
  const auto& e = *k.field;
  const bool low = e.min_strict ? !(v > e.min) : !(v >= e.min);
  if (!std::isfinite(v) || low || v > e.max) {
    std::string why = k.name + ": " + std::to_string(v) + " is not a finite value " +
                      (e.min_strict ? "above " : "of at least ") + std::to_string(e.min);
    if (std::isfinite(e.max)) why += " and at most " + std::to_string(e.max);
    throw py::value_error(why + (e.unit[0] ? std::string(" [") + e.unit + "]" : ""));
  }
  return v;
}

template <typename P>
void set_keyword(P& p, const Keyword<P>& k, const py::handle& v) {
  const auto& e = *k.field;
  switch (e.kind) {
    case fusion::FieldKind::kNumber:
      if (py::isinstance<py::bool_>(v)) throw py::type_error(k.name + ": a number, not a bool");
      *e.number(p) = static_cast<T>(checked(k, py::cast<double>(v)));
      break;
    case fusion::FieldKind::kFlag:
      if (!py::isinstance<py::bool_>(v)) throw py::type_error(k.name + ": True or False");
      *e.flag(p) = py::cast<bool>(v);
      break;
    case fusion::FieldKind::kVector: {
      const auto a = py::cast<std::vector<double>>(v);
      if (a.size() != 3) throw py::value_error(k.name + ": three values (roll, pitch, yaw)");
      for (int i = 0; i < 3; ++i) (*e.vector(p))(i) = static_cast<T>(checked(k, a[i]));
      break;
    }
  }
}

template <typename P>
py::dict params_dict(const KeywordTable<P>& t, const P& p_const) {
  P p = p_const;
  py::dict d;
  for (const auto& k : t.keywords) {
    const auto& e = *k.field;
    switch (e.kind) {
      case fusion::FieldKind::kNumber:
        d[py::str(k.name)] = static_cast<double>(*e.number(p));
        break;
      case fusion::FieldKind::kFlag:
        d[py::str(k.name)] = *e.flag(p);
        break;
      case fusion::FieldKind::kVector: {
        const V3& v = *e.vector(p);
        d[py::str(k.name)] = std::vector<double>{v(0), v(1), v(2)};
        break;
      }
    }
  }
  return d;
}

// A float as its shortest decimal up to float precision ("0.1745", not 0.17450000345...).
std::string short_number(T v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.7g", static_cast<double>(v));
  return b;
}

template <typename P>
std::string keyword_doc(const KeywordTable<P>& t, const P& defaults) {
  P p = defaults;
  std::string s;
  for (const auto& k : t.keywords) {
    const auto& e = *k.field;
    s += "  " + k.name;
    if (e.key && k.name != e.key) s += " (or " + std::string(e.key) + ")";
    s += " = ";
    switch (e.kind) {
      case fusion::FieldKind::kNumber:
        s += short_number(*e.number(p));
        break;
      case fusion::FieldKind::kFlag:
        s += *e.flag(p) ? "True" : "False";
        break;
      case fusion::FieldKind::kVector: {
        const V3& v = *e.vector(p);
        s += "[" + short_number(v(0)) + ", " + short_number(v(1)) + ", " + short_number(v(2)) + "]";
        break;
      }
    }
    if (e.unit[0]) s += std::string("  [") + e.unit + "]";
    s += "\n";
  }
  return s;
}

// One step's outputs. The Mahony-EKF fills both estimates; every other filter has one.
struct Output {
  std::array<double, 4> q_WS{};
  std::array<double, 3> rpy_rad{};
  bool initialised = false;
  std::array<double, 4> q_before_WS{};
  std::array<double, 3> rpy_before_rad{};
};

std::array<double, 4> row(const fusion::Quat<T>& q) { return {q.w, q.x, q.y, q.z}; }
std::array<double, 3> row(const fusion::EulerAngles<T>& e) {
  return {e.roll_rad, e.pitch_rad, e.yaw_rad};
}

// The per-filter parts: its parameters, their table, presets and outputs.
struct MahonyEkfTraits {
  static constexpr const char* kName = "MahonyEkf";
  static constexpr bool kTwoOutputs = true;
  using Filter = fusion::MahonyEkf<T>;
  using Params = fusion::MahonyEkfParams<T>;
  using Table = fusion::MahonyEkfFields<T>;
  static const char* prefix() { return ""; }
  static Params preset(const std::string& name) {
    if (name == "robust") return Params{};
    if (name == "paper") return fusion::paperMahonyEkfParams<T>();
    if (name == "broad_benchmark") return experiments::broad_benchmark_mahony();
    throw py::value_error("preset '" + name + "': robust, paper or broad_benchmark");
  }
  static void from_file(const firmware::tools::FilterSettings& s, Params& p) { p = s.mahony_ekf; }
  static Filter make(const Params& p, T dt_s, T) { return Filter(p, dt_s); }
  static void read(const Filter& f, Output& o) {
    o.q_WS = row(f.quatAfter_WS());
    o.rpy_rad = row(f.eulerAfter());
    o.q_before_WS = row(f.quatBefore_WS());
    o.rpy_before_rad = row(f.eulerBefore());
    o.initialised = f.initialised();
  }
  // The table's holder is the Params itself.
  static Params& holder(Params& p) { return p; }
};

// Mahony alone: the "mahony." entries of the Mahony-EKF's table, held in a MahonyEkfParams.
struct MahonyTraits {
  static constexpr const char* kName = "Mahony";
  static constexpr bool kTwoOutputs = false;
  using Filter = fusion::Mahony<T>;
  using Params = fusion::MahonyEkfParams<T>;
  using Table = fusion::MahonyEkfFields<T>;
  static const char* prefix() { return "mahony."; }
  static Params preset(const std::string& name) { return MahonyEkfTraits::preset(name); }
  static void from_file(const firmware::tools::FilterSettings& s, Params& p) { p = s.mahony_ekf; }
  static Filter make(const Params& p, T dt_s, T) { return Filter(p.mahony, dt_s); }
  static void read(const Filter& f, Output& o) {
    o.q_WS = row(f.quat_WS());
    o.rpy_rad = row(f.euler());
    o.initialised = f.getState().initialised;
  }
};

struct MadgwickTraits {
  static constexpr const char* kName = "Madgwick";
  static constexpr bool kTwoOutputs = false;
  using Filter = fusion::Madgwick<T>;
  using Params = fusion::MadgwickParams<T>;
  using Table = fusion::MadgwickFields<T>;
  static const char* prefix() { return ""; }
  static Params preset(const std::string& name) {
    if (name == "default") return Params{};
    throw py::value_error("preset '" + name + "': default");
  }
  static void from_file(const firmware::tools::FilterSettings& s, Params& p) { p = s.madgwick; }
  static Filter make(const Params& p, T dt_s, T) { return Filter(p, dt_s); }
  static void read(const Filter& f, Output& o) {
    o.q_WS = row(f.quat_WS());
    o.rpy_rad = row(f.euler());
    o.initialised = f.getState().initialised;
  }
};

struct VqfTraits {
  static constexpr const char* kName = "Vqf";
  static constexpr bool kTwoOutputs = false;
  using Filter = fusion::Vqf<T>;
  using Params = fusion::VqfParams<T>;
  using Table = fusion::VqfFields<T>;
  static const char* prefix() { return ""; }
  static Params preset(const std::string& name) {
    if (name == "default") return Params{};
    throw py::value_error("preset '" + name + "': default");
  }
  static void from_file(const firmware::tools::FilterSettings& s, Params& p) { p = s.vqf; }
  static Filter make(const Params& p, T dt_s, T mag_dt_s) { return Filter(p, dt_s, mag_dt_s); }
  static void read(const Filter& f, Output& o) {
    o.q_WS = row(f.quat_WS());
    o.rpy_rad = row(f.euler());
    o.initialised = true;  // VQF has an attitude from its first sample
  }
};

V3 vec3(const py::handle& v, const char* what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
  if (!a || a.size() != 3) throw py::value_error(std::string(what) + ": three values");
  const double* d = a.data();
  return V3(static_cast<T>(d[0]), static_cast<T>(d[1]), static_cast<T>(d[2]));
}

using Rows = py::array_t<double, py::array::c_style | py::array::forcecast>;

Rows rows3(const py::handle& v, const char* what, py::ssize_t n) {
  Rows a = Rows::ensure(v);
  if (!a || a.ndim() != 2 || a.shape(1) != 3 || (n >= 0 && a.shape(0) != n))
    throw py::value_error(std::string(what) + ": an (N, 3) array" +
                          (n >= 0 ? " with N = " + std::to_string(n) : std::string()));
  return a;
}

// A magnetometer sample is fresh when given and finite; otherwise the filter's step goes without
// it (as a log without a magnetometer, or a repeated sample).
bool finite(const V3& m) {
  return std::isfinite(m.x()) && std::isfinite(m.y()) && std::isfinite(m.z());
}

template <typename Tr>
class PyFilter {
 public:
  using Filter = typename Tr::Filter;
  using Params = typename Tr::Params;
  using Table = typename Tr::Table;

  explicit PyFilter(const py::kwargs& kw) {
    const auto& table = keywords();
    std::string preset = std::is_same_v<Tr, MadgwickTraits> || std::is_same_v<Tr, VqfTraits>
                             ? "default"
                             : "robust";
    std::optional<std::string> file;
    double dt = 0.001, mag_dt = 0.0;
    bool preset_given = false;
    for (const auto& [k, v] : kw)
      if (py::cast<std::string>(py::str(k)) == "preset") {
        preset = py::cast<std::string>(v);
        preset_given = true;
      }
    params_ = Tr::preset(preset);
    for (const auto& [k, v] : kw) {
      const std::string name = py::str(k);
      if (name == "preset") continue;
      if (name == "fusion") {
        // The file starts from its own `preset` key, as every reader of it does.
        if (preset_given)
          throw py::type_error(std::string(Tr::kName) +
                               "(): preset and fusion both given; a fusion file has its own "
                               "`preset` key");
        firmware::tools::FilterSettings s;
        firmware::tools::read_filter_file(py::cast<std::string>(v), s);
        firmware::tools::share_site(s);
        Tr::from_file(s, params_);
      }
    }
    std::map<const Keyword<Params>*, std::string> given;
    for (const auto& [k, v] : kw) {
      const std::string name = py::str(k);
      if (name == "preset" || name == "fusion") continue;
      if (name == "dt_s") {
        dt = py::cast<double>(v);
        continue;
      }
      if (name == "mag_dt_s" && std::is_same_v<Tr, VqfTraits>) {
        mag_dt = py::cast<double>(v);
        continue;
      }
      const auto it = table.by_name.find(name);
      if (it == table.by_name.end())
        throw py::type_error(std::string(Tr::kName) + "(): unknown parameter '" + name +
                             "'; help(armtwin." + Tr::kName + ") lists them");
      if (given.count(it->second))
        throw py::type_error(std::string(Tr::kName) + "(): '" + name + "' and '" +
                             given[it->second] + "' set the same parameter");
      given[it->second] = name;
      set_keyword(params_, *it->second, v);
    }
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw py::value_error("dt_s: the nominal sample period, above 0 s");
    dt_s_ = static_cast<T>(dt);
    mag_dt_s_ = static_cast<T>(mag_dt);
    filter_ = Tr::make(params_, dt_s_, mag_dt_s_);
  }

  static const KeywordTable<Params>& keywords() { return keyword_table<Tr>(); }

  static std::string doc() {
    Params p = Tr::preset(std::is_same_v<Tr, MadgwickTraits> || std::is_same_v<Tr, VqfTraits>
                              ? "default"
                              : "robust");
    return keyword_doc(keywords(), p);
  }

  void update(const py::handle& gyr, const py::handle& acc, const py::handle& mag,
              const py::handle& dt) {
    const V3 m = mag.is_none() ? V3::Zero() : vec3(mag, "mag_uT");
    const T dt_s = dt.is_none() ? dt_s_ : static_cast<T>(py::cast<double>(dt));
    step(vec3(gyr, "gyr_rad_s"), vec3(acc, "acc_m_s2"), mag.is_none() ? nullptr : &m, dt_s);
  }

  py::dict update_batch(const py::handle& gyr, const py::handle& acc, const py::handle& mag,
                        const py::handle& dt) {
    const Rows g = rows3(gyr, "gyr_rad_s", -1);
    const py::ssize_t n = g.shape(0);
    const Rows a = rows3(acc, "acc_m_s2", n);
    std::optional<Rows> m;
    if (!mag.is_none()) m = rows3(mag, "mag_uT", n);
    std::optional<Rows> dts;
    T dt_const = dt_s_;
    if (!dt.is_none()) {
      if (py::isinstance<py::float_>(dt) || py::isinstance<py::int_>(dt)) {
        dt_const = static_cast<T>(py::cast<double>(dt));
      } else {
        dts = Rows::ensure(dt);
        if (!*dts || dts->ndim() != 1 || dts->shape(0) != n)
          throw py::value_error("dt_s: a number or an (N,) array with N = " + std::to_string(n));
      }
    }
    std::vector<Output> out(static_cast<size_t>(n));
    {
      py::gil_scoped_release unlocked;
      const double* pg = g.data();
      const double* pa = a.data();
      const double* pm = m ? m->data() : nullptr;
      const double* pd = dts ? dts->data() : nullptr;
      for (py::ssize_t i = 0; i < n; ++i) {
        auto v = [](const double* p, py::ssize_t r) {
          return V3(static_cast<T>(p[3 * r]), static_cast<T>(p[3 * r + 1]),
                    static_cast<T>(p[3 * r + 2]));
        };
        const V3 m_S = pm ? v(pm, i) : V3::Zero();
        step(v(pg, i), v(pa, i), pm ? &m_S : nullptr, pd ? static_cast<T>(pd[i]) : dt_const);
        Tr::read(filter_, out[static_cast<size_t>(i)]);
      }
    }
    std::vector<std::array<double, 4>> q(out.size()), qb;
    std::vector<std::array<double, 3>> e(out.size()), eb;
    std::vector<bool> init(out.size());
    for (size_t i = 0; i < out.size(); ++i) {
      q[i] = out[i].q_WS;
      e[i] = out[i].rpy_rad;
      init[i] = out[i].initialised;
      if (Tr::kTwoOutputs) {
        qb.push_back(out[i].q_before_WS);
        eb.push_back(out[i].rpy_before_rad);
      }
    }
    py::dict d;
    d["q_WS"] = to_array(q);
    d["rpy_rad"] = to_array(e);
    d["initialised"] = to_bool_array(init);
    if (Tr::kTwoOutputs) {
      d["q_before_WS"] = to_array(qb);
      d["rpy_before_rad"] = to_array(eb);
      d["q_after_WS"] = d["q_WS"];
      d["rpy_after_rad"] = d["rpy_rad"];
    }
    return d;
  }

  Output output() const {
    Output o;
    Tr::read(filter_, o);
    return o;
  }
  void reset() { filter_.reset(); }
  py::dict params() const { return params_dict(keywords(), params_); }
  double dt_s() const { return dt_s_; }

 private:
  // m_S null: no magnetometer sample this step.
  void step(const V3& omega_S, const V3& f_S, const V3* m_S, T dt_s) {
    const bool m_fresh = m_S && finite(*m_S);
    filter_.update(omega_S, f_S, m_fresh ? *m_S : V3::Zero(), dt_s, m_fresh);
  }

  Params params_{};
  T dt_s_ = T(0.001), mag_dt_s_ = T(0);
  Filter filter_{};
};

template <std::size_t C>
py::array_t<double> array_of(const std::array<double, C>& a) {
  py::array_t<double> out(static_cast<py::ssize_t>(C));
  for (std::size_t i = 0; i < C; ++i) out.mutable_data()[i] = a[i];
  return out;
}

template <typename Tr>
void bind_filter(py::module_& m, const char* summary) {
  using F = PyFilter<Tr>;
  static const std::string doc =
      std::string(summary) +
      "\n\nKeyword arguments: dt_s = 0.001 (the nominal sample period [s], as the firmware's "
      "setup takes it)" +
      (std::is_same_v<Tr, VqfTraits> ? ", mag_dt_s = 0 (the magnetometer's; 0: dt_s)" : "") +
      ", preset (" +
      (std::is_same_v<Tr, MadgwickTraits> || std::is_same_v<Tr, VqfTraits>
           ? std::string("\"default\"")
           : std::string("\"robust\", \"paper\" or \"broad_benchmark\"")) +
      "), or fusion = a [fusion] file (best.toml; its own `preset` key), then the parameters "
      "(SI units):\n" +
      F::doc();
  auto c = py::class_<F>(m, Tr::kName, doc.c_str());
  c.def(py::init([](const py::kwargs& kw) { return F(kw); }));
  c.def("update", &F::update, py::arg("gyr_rad_s"), py::arg("acc_m_s2"),
        py::arg("mag_uT") = py::none(), py::arg("dt_s") = py::none(),
        "One sample: gyro [rad/s], accelerometer (specific force) [m/s^2] and magnetometer "
        "[uT] in the sensor frame S; no (or a non-finite) magnetometer sample: the step goes "
        "without one. dt_s: the step [s], default the nominal period.");
  static const std::string batch_doc =
      std::string("update() over (N, 3) arrays from the present state (dt_s: None, a number or "
                  "(N,)); returns q_WS (N, 4, w x y z), rpy_rad (N, 3, z-y-x roll pitch yaw) "
                  "and initialised (N,) after each sample") +
      (Tr::kTwoOutputs ? "; q_WS is the EKF's (after, also q_after_WS), q_before_WS and "
                         "rpy_before_rad Mahony's alone"
                       : "");
  c.def("update_batch", &F::update_batch, py::arg("gyr_rad_s"), py::arg("acc_m_s2"),
        py::arg("mag_uT") = py::none(), py::arg("dt_s") = py::none(), batch_doc.c_str());
  c.def_property_readonly("q_WS", [](const F& f) { return array_of(f.output().q_WS); },
                          "The attitude q_WS (w, x, y, z), sensor to world (ENU).");
  c.def_property_readonly("rpy_rad", [](const F& f) { return array_of(f.output().rpy_rad); },
                          "z-y-x Euler angles (roll, pitch, yaw) [rad].");
  c.def_property_readonly("initialised", [](const F& f) { return f.output().initialised; });
  if constexpr (Tr::kTwoOutputs) {
    c.def_property_readonly("q_before_WS",
                            [](const F& f) { return array_of(f.output().q_before_WS); });
    c.def_property_readonly("rpy_before_rad",
                            [](const F& f) { return array_of(f.output().rpy_before_rad); });
    c.def_property_readonly("q_after_WS", [](const F& f) { return array_of(f.output().q_WS); });
    c.def_property_readonly("rpy_after_rad",
                            [](const F& f) { return array_of(f.output().rpy_rad); });
  }
  c.def_property_readonly("params", &F::params, "Every parameter by its keyword.");
  c.def_property_readonly("dt_s", &F::dt_s);
  c.def("reset", &F::reset, "Back to the start state (the parameters stay).");
}

py::dict read_fusion_file(const std::string& path) {
  firmware::tools::FilterSettings s;
  firmware::tools::read_filter_file(path, s);
  firmware::tools::share_site(s);
  py::dict d;
  d["algorithm"] = fusion::algorithmName(s.algorithm);
  d["mahony_ekf"] = params_dict(keyword_table<MahonyEkfTraits>(), s.mahony_ekf);
  d["madgwick"] = params_dict(keyword_table<MadgwickTraits>(), s.madgwick);
  d["vqf"] = params_dict(keyword_table<VqfTraits>(), s.vqf);
  return d;
}

}  // namespace

void bind_filters(py::module_& m) {
  m.def("read_fusion_file", &read_fusion_file, py::arg("path"),
        "A [fusion] file (best.toml, --fusion FILE) read by the project's reader: algorithm, and "
        "every filter's parameters in SI units by the filter classes' keywords.");
  bind_filter<MahonyEkfTraits>(
      m, "The firmware's Mahony-EKF (fusion/mahony_ekf.hpp, float): Mahony's quaternion filter, "
         "its Euler angles the measurement of the Euler-angle EKF; q_WS is after the EKF.");
  bind_filter<MahonyTraits>(m, "Mahony's filter alone (fusion/mahony.hpp, float).");
  bind_filter<MadgwickTraits>(m, "Madgwick's gradient-descent filter (fusion/madgwick.hpp, float).");
  bind_filter<VqfTraits>(m, "VQF (fusion/vqf.hpp, float).");
}

}  // namespace armtwin::python
