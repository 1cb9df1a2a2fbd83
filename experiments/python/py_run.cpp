// armtwin.run and armtwin.truth: a scenario through the runner (experiments/runner), every kept
// tick's truth, estimates and errors as NumPy arrays, the metrics as a dict.
#include "experiments/python/py_common.hpp"

#include "experiments/runner/run_config.hpp"
#include "experiments/runner/runner.hpp"
#include "experiments/scoring/metrics.hpp"
#include "experiments/scoring/tick_score.hpp"
#include "sim/truth/truth_generator.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

namespace armtwin::python {
namespace {

using experiments::kAngleKeys;
using experiments::kMethodKeys;
using experiments::kNodeKeys;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// A Python value as a TOML node: bool, int, float, str, a list of them or a dict (a table).
toml::table to_toml_table(const py::dict& d, const std::string& key);
void insert_toml(toml::table& t, const std::string& name, const py::handle& v,
                 const std::string& key) {
  if (py::isinstance<py::bool_>(v)) {
    t.insert_or_assign(name, v.cast<bool>());
  } else if (py::isinstance<py::int_>(v)) {
    t.insert_or_assign(name, v.cast<int64_t>());
  } else if (py::isinstance<py::float_>(v)) {
    t.insert_or_assign(name, v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    t.insert_or_assign(name, v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    t.insert_or_assign(name, to_toml_table(v.cast<py::dict>(), key));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    // Each element through a scratch table, so that lists take what a value takes.
    toml::array a;
    for (const auto& e : v) {
      toml::table one;
      insert_toml(one, "v", e, key);
      a.push_back(*one.get("v"));
    }
    t.insert_or_assign(name, std::move(a));
  } else {
    throw py::type_error("override '" + key + "': a bool, int, float, str, list or dict, not " +
                         py::str(py::type::of(v)).cast<std::string>());
  }
}
toml::table to_toml_table(const py::dict& d, const std::string& key) {
  toml::table t;
  for (const auto& [k, v] : d) {
    const std::string name = py::str(k);
    insert_toml(t, name, v, key + "." + name);
  }
  return t;
}

// The scenario file with `overrides` ({"scenario.duration": "5 s", ...}: dotted keys, each
// replacing or adding one value) applied, read by the scenario reader. With overrides, errors
// name the lines of the overridden scenario as TOML writes it, not the file's own.
experiments::Scenario load_with_overrides(const std::string& path, const py::dict& overrides) {
  if (overrides.empty()) return experiments::load_scenario(path);
  toml::table root = sim::io::parse_toml_file(path);
  for (const auto& [k, v] : overrides) {
    const std::string key = py::str(k);
    toml::table* t = &root;
    std::string rest = key;
    for (size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
      const std::string part = rest.substr(0, dot);
      if (part.empty()) throw py::value_error("override '" + key + "': an empty key part");
      toml::node* n = t->get(part);
      if (!n) n = &t->insert_or_assign(part, toml::table{}).first->second;
      if (!n->is_table())
        throw py::value_error("override '" + key + "': '" + part + "' is not a table");
      t = n->as_table();
    }
    if (rest.empty()) throw py::value_error("override '" + key + "': an empty key part");
    insert_toml(*t, rest, v, key);
  }
  std::ostringstream os;
  os << root;
  return experiments::parse_scenario(os.str(), path);
}

// One node's and one method's estimate and its errors per kept tick (NaN without an estimate).
struct MethodRows {
  std::vector<std::array<double, 4>> q_WS;
  std::vector<std::array<double, 3>> rpy_rad, err_rpy_rad;
  std::vector<double> err_total_rad, err_heading_rad, err_inclination_rad;
};
std::array<double, 3> row3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
std::array<double, 4> row4(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

struct NodeRows {
  std::vector<std::array<double, 4>> q_WS;
  std::vector<std::array<double, 3>> rpy_rad, omega_S, alpha_S, f_S, m_S, p_WS_W, v_WS_W;
  std::vector<bool> valid, scored;
  std::array<MethodRows, 2> method;

  void add_truth(const sim::NodeTruth& tr) {
    q_WS.push_back(row4(tr.q_WS));
    rpy_rad.push_back(row3(tr.rpy));
    omega_S.push_back(row3(tr.omega_S));
    alpha_S.push_back(row3(tr.alpha_S));
    f_S.push_back(row3(tr.f_S));
    m_S.push_back(row3(tr.m_S));
    p_WS_W.push_back(row3(tr.p_WS_W));
    v_WS_W.push_back(row3(tr.v_WS_W));
  }
};

// The ticks a run keeps: every `every`-th from the first, as series.csv keeps them.
struct Recorder {
  int every = 1;
  experiments::Window window;
  double worn_from_s = 0.0;
  int joint_count = 0, i_elbow = -1, i_pron = -1;
  int64_t k = 0;
  std::vector<double> t_s, k_index, rig_command_rad;
  std::vector<std::vector<double>> q_joint, qd_joint;  // [joint][tick]
  std::array<std::array<std::vector<double>, 2>, 2> joint_est;  // [way][elbow, pronation]
  std::array<NodeRows, 2> node;

  void add(const experiments::TickView& v) {
    if (k++ % every != 0) return;
    const sim::TruthSample& s = v.truth;
    const double t = static_cast<double>(s.t_ns) * 1e-9;
    t_s.push_back(t);
    k_index.push_back(static_cast<double>(s.k));
    rig_command_rad.push_back(v.rig_command_rad);
    for (int j = 0; j < joint_count; ++j) {
      q_joint[j].push_back(s.q_joint[j]);
      qd_joint[j].push_back(s.qd_joint[j]);
    }
    const bool in_window = window.contains(t) && t >= worn_from_s;
    bool all_running = true;
    for (int n = 0; n < 2; ++n) {
      const sim::NodeTruth& tr = s.node[n];
      NodeRows& r = node[n];
      r.add_truth(tr);
      const auto& core = v.system.core(static_cast<sim::Node>(n));
      const auto& o = core.output();
      const bool valid = core.phase() == firmware::node::NodePhase::kRunning && o.valid;
      all_running = all_running && valid;
      r.valid.push_back(valid);
      r.scored.push_back(valid && in_window);
      // The runner's estimates: Mahony's quaternion before, the EKF's angles after.
      const Eigen::Quaterniond q_est[2] = {
          Eigen::Quaterniond(o.q_before_WS[0], o.q_before_WS[1], o.q_before_WS[2],
                             o.q_before_WS[3]),
          experiments::from_rpy(o.rpy_after)};
      const float* rpy[2] = {o.rpy_before, o.rpy_after};
      for (int m = 0; m < 2; ++m) {
        MethodRows& mr = r.method[m];
        if (!valid) {
          mr.q_WS.push_back({kNan, kNan, kNan, kNan});
          mr.rpy_rad.push_back({kNan, kNan, kNan});
          mr.err_rpy_rad.push_back({kNan, kNan, kNan});
          mr.err_total_rad.push_back(kNan);
          mr.err_heading_rad.push_back(kNan);
          mr.err_inclination_rad.push_back(kNan);
          continue;
        }
        mr.q_WS.push_back(row4(q_est[m]));
        std::array<double, 3> e{}, a{};
        for (int i = 0; i < 3; ++i) {
          a[i] = static_cast<double>(rpy[m][i]);
          e[i] = experiments::wrap_pi(a[i] - tr.rpy[i]);
        }
        mr.rpy_rad.push_back(a);
        mr.err_rpy_rad.push_back(e);
        const experiments::AttitudeError ae = experiments::attitude_error(q_est[m], tr.q_WS);
        mr.err_total_rad.push_back(ae.total_rad);
        mr.err_heading_rad.push_back(ae.heading_rad);
        mr.err_inclination_rad.push_back(ae.inclination_rad);
      }
    }
    // The master's joint angles, signed as the runner scores them (flexion = -b).
    double est[2][2] = {{kNan, kNan}, {kNan, kNan}};
    if (all_running && i_elbow >= 0 && i_pron >= 0 &&
        v.system.master().phase() == firmware::node::MasterPhase::kRunning) {
      const auto& ja = v.system.master().joint();
      est[0][0] = -ja.paper_rad[1];
      est[0][1] = ja.paper_rad[0];
      est[1][0] = -ja.relative_rad[1];
      est[1][1] = ja.relative_rad[0];
    }
    for (int w = 0; w < 2; ++w)
      for (int j = 0; j < 2; ++j) joint_est[w][j].push_back(est[w][j]);
  }
};

py::dict truth_dict(const NodeRows& r) {
  py::dict d;
  d["q_WS"] = to_array(r.q_WS);
  d["rpy_rad"] = to_array(r.rpy_rad);
  d["omega_S_rad_s"] = to_array(r.omega_S);
  d["alpha_S_rad_s2"] = to_array(r.alpha_S);
  d["f_S_m_s2"] = to_array(r.f_S);
  d["m_S_uT"] = to_array(r.m_S);
  d["p_WS_W_m"] = to_array(r.p_WS_W);
  d["v_WS_W_m_s"] = to_array(r.v_WS_W);
  return d;
}

py::dict joints_dict(const std::vector<std::string>& names, const Recorder& rec) {
  py::dict true_rad, true_rate;
  for (size_t j = 0; j < names.size(); ++j) {
    true_rad[py::str(names[j])] = to_array(rec.q_joint[j]);
    true_rate[py::str(names[j])] = to_array(rec.qd_joint[j]);
  }
  py::dict d;
  d["names"] = names;
  d["true_rad"] = true_rad;
  d["true_rate_rad_s"] = true_rate;
  const char* ways[2] = {"paper_rad", "relative_rad"};
  for (int w = 0; w < 2; ++w) {
    py::dict e;
    e["elbow_flexion"] = to_array(rec.joint_est[w][0]);
    e["forearm_pronation"] = to_array(rec.joint_est[w][1]);
    d[ways[w]] = e;
  }
  return d;
}

py::dict run(const std::string& scenario, const py::dict& overrides,
             const std::optional<std::string>& fusion, int every,
             const std::optional<std::string>& out, bool progress) {
  if (every < 1) throw py::value_error("every: a positive tick count, not " + std::to_string(every));
  const experiments::Scenario sc = load_with_overrides(scenario, overrides);
  experiments::RunConfig rc = experiments::load_run_config(sc);
  if (fusion) experiments::apply_fusion_file(*fusion, rc);

  Recorder rec;
  rec.every = every;
  rec.window = rc.window;
  rec.worn_from_s = sc.wear ? sc.wear->worn_from_s() : 0.0;
  const std::vector<std::string> names = sim::TruthGenerator(sc.truth).joint_names();
  rec.joint_count = static_cast<int>(names.size());
  rec.q_joint.resize(names.size());
  rec.qd_joint.resize(names.size());
  for (size_t j = 0; j < names.size(); ++j) {
    if (names[j] == "elbow_flexion") rec.i_elbow = static_cast<int>(j);
    if (names[j] == "forearm_pronation") rec.i_pron = static_cast<int>(j);
  }

  experiments::RunOutputs outs;
  outs.dir = out.value_or("");
  outs.series_every = every;
  outs.progress = progress;
  outs.on_tick = [&rec](const experiments::TickView& v) { rec.add(v); };
  experiments::RunResult r;
  {
    py::gil_scoped_release unlocked;  // the run touches no Python object
    r = experiments::run_scenario(sc, rc, outs);
  }

  py::dict d;
  d["name"] = r.name;
  d["algorithm"] = r.algorithm;
  d["every"] = every;
  d["t_s"] = to_array(rec.t_s);
  d["k"] = to_array(rec.k_index).attr("astype")("int64");
  py::dict truth, valid, scored, errors;
  std::array<py::dict, 2> est;
  for (int m = 0; m < 2; ++m) errors[kMethodKeys[m]] = py::dict();
  for (int n = 0; n < 2; ++n) {
    const NodeRows& nr = rec.node[n];
    truth[kNodeKeys[n]] = truth_dict(nr);
    valid[kNodeKeys[n]] = to_bool_array(nr.valid);
    scored[kNodeKeys[n]] = to_bool_array(nr.scored);
    for (int m = 0; m < 2; ++m) {
      const MethodRows& mr = nr.method[m];
      py::dict e;
      e["q_WS"] = to_array(mr.q_WS);
      e["rpy_rad"] = to_array(mr.rpy_rad);
      est[m][kNodeKeys[n]] = e;
      py::dict err;
      err["rpy_rad"] = to_array(mr.err_rpy_rad);
      err["total_rad"] = to_array(mr.err_total_rad);
      err["heading_rad"] = to_array(mr.err_heading_rad);
      err["inclination_rad"] = to_array(mr.err_inclination_rad);
      errors[kMethodKeys[m]].cast<py::dict>()[kNodeKeys[n]] = err;
    }
  }
  d["truth"] = truth;
  d["valid"] = valid;
  d["scored"] = scored;
  for (int m = 0; m < 2; ++m) d[kMethodKeys[m]] = est[m];
  d["errors"] = errors;
  d["joints"] = joints_dict(names, rec);
  if (sc.truth.scene == sim::SceneKind::kRig) d["rig_command_rad"] = to_array(rec.rig_command_rad);
  nlohmann::json metrics = r.to_json();
  metrics["scenario_file"] = sc.path;
  d["metrics"] = to_python(metrics);
  d["failed"] = r.faults.failed();
  return d;
}

py::dict truth(const std::string& scenario, const py::dict& overrides, int every) {
  if (every < 1) throw py::value_error("every: a positive tick count, not " + std::to_string(every));
  const experiments::Scenario sc = load_with_overrides(scenario, overrides);
  sim::TruthGenerator gen(sc.truth);
  const std::vector<std::string> names = gen.joint_names();
  std::vector<double> t_s, k_index;
  std::array<NodeRows, 2> node;
  std::vector<std::vector<double>> q(names.size()), qd(names.size());
  {
    py::gil_scoped_release unlocked;
    sim::TruthSample s;
    for (int64_t k = 0; gen.next(s); ++k) {
      if (k % every != 0) continue;
      t_s.push_back(static_cast<double>(s.t_ns) * 1e-9);
      k_index.push_back(static_cast<double>(s.k));
      for (int n = 0; n < 2; ++n) {
        node[n].add_truth(s.node[n]);
      }
      for (size_t j = 0; j < names.size(); ++j) {
        q[j].push_back(s.q_joint[j]);
        qd[j].push_back(s.qd_joint[j]);
      }
    }
  }
  py::dict d;
  d["name"] = sc.name;
  d["every"] = every;
  d["t_s"] = to_array(t_s);
  d["k"] = to_array(k_index).attr("astype")("int64");
  py::dict tr;
  for (int n = 0; n < 2; ++n) tr[kNodeKeys[n]] = truth_dict(node[n]);
  d["truth"] = tr;
  py::dict true_rad, true_rate;
  for (size_t j = 0; j < names.size(); ++j) {
    true_rad[py::str(names[j])] = to_array(q[j]);
    true_rate[py::str(names[j])] = to_array(qd[j]);
  }
  py::dict joints;
  joints["names"] = names;
  joints["true_rad"] = true_rad;
  joints["true_rate_rad_s"] = true_rate;
  d["joints"] = joints;
  return d;
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("run", &run, py::arg("scenario"), py::arg("overrides") = py::dict(),
        py::arg("fusion") = py::none(), py::arg("every") = 1, py::arg("out") = py::none(),
        py::arg("progress") = false,
        R"(Runs a scenario end to end through the runner (physics, virtual chips, node firmware,
scores), as `armtwin run` does.

overrides: {"scenario.duration": "5 s", "fusion.kp": 1.0, ...}: dotted keys replacing or adding
  values of the scenario file before it is read (errors then name lines of the overridden text).
fusion: a [fusion] file applied over the scenario's (`armtwin run --fusion`).
every: keep every n-th 1 kHz tick (series.csv's --series-every).
out: also write metrics.json, series.csv, truth.csv, scenario.toml there.
Returns a dict of NumPy arrays per kept tick (t_s; truth, before, after, errors per node; valid
and scored masks; joints) and the run's metrics (metrics.json's keys); docs/python.md.)");
  m.def("truth", &truth, py::arg("scenario"), py::arg("overrides") = py::dict(),
        py::arg("every") = 1,
        "The scenario's physics alone (`armtwin truth`): the truth arrays of run().");
}

}  // namespace armtwin::python
