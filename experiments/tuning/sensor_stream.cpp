#include "experiments/tuning/sensor_stream.hpp"

#include "fusion/mahony_ekf_fields.hpp"

#include "sim/io/text_io.hpp"

#include "firmware/ports/host/simulated_system.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace armtwin::experiments {
namespace {

static_assert(std::endian::native == std::endian::little,
              "stream files are little-endian; add byte swapping for this host");

constexpr char kMagic[8] = {'A', 'R', 'M', 'T', 'W', 'S', 'T', 'R'};
constexpr uint32_t kVersion = 3;

// Sequential binary writer/reader of plain values.
class Writer {
 public:
  explicit Writer(std::FILE* f) : f_(f) {}
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    raw(&v, sizeof v);
  }
  void raw(const void* p, size_t n) {
    if (std::fwrite(p, 1, n, f_) != n) ok_ = false;
  }
  void vec3(const fusion::Vec3<float>& v) {
    for (int i = 0; i < 3; ++i) put<float>(v[i]);
  }
  bool ok() const { return ok_; }

 private:
  std::FILE* f_;
  bool ok_ = true;
};

class Reader {
 public:
  Reader(std::FILE* f, std::string path) : f_(f), path_(std::move(path)) {}
  template <typename T>
  T get() {
    T v{};
    raw(&v, sizeof v);
    return v;
  }
  void raw(void* p, size_t n) {
    if (std::fread(p, 1, n, f_) != n)
      throw std::runtime_error(path_ + ": truncated stream file (at byte " +
                               std::to_string(std::ftell(f_)) + ")");
  }
  void vec3(fusion::Vec3<float>& v) {
    for (int i = 0; i < 3; ++i) v[i] = get<float>();
  }
  const std::string& path() const { return path_; }

 private:
  std::FILE* f_;
  std::string path_;
};

// Fields are written in the order of fusion/mahony_ekf_fields.hpp: floats as they are, Vec3 and
// Mat3 element by element, bools as one byte.
template <typename V>
void put_field(Writer& w, const V& v) {
  if constexpr (std::is_same_v<V, bool>) {
    w.put<uint8_t>(v ? 1 : 0);
  } else if constexpr (std::is_same_v<V, float>) {
    w.put(v);
  } else {
    for (int i = 0; i < v.size(); ++i) w.put<float>(v.data()[i]);
  }
}

template <typename V>
void get_field(Reader& r, V& v) {
  if constexpr (std::is_same_v<V, bool>) {
    v = r.get<uint8_t>() != 0;
  } else if constexpr (std::is_same_v<V, float>) {
    v = r.get<float>();
  } else {
    for (int i = 0; i < v.size(); ++i) v.data()[i] = r.get<float>();
  }
}

void put_params(Writer& w, const fusion::MahonyEkfParams<float>& p) {
  fusion::forEachParam(p, [&](const char*, const auto& v, fusion::FieldRole) { put_field(w, v); });
}

fusion::MahonyEkfParams<float> get_params(Reader& r) {
  fusion::MahonyEkfParams<float> p;
  fusion::forEachParam(p, [&](const char*, auto& v, fusion::FieldRole) { get_field(r, v); });
  return p;
}

void put_state(Writer& w, const fusion::MahonyEkfState<float>& s) {
  fusion::forEachStateField(s, [&](const char*, const auto& v) { put_field(w, v); });
}

fusion::MahonyEkfState<float> get_state(Reader& r) {
  fusion::MahonyEkfState<float> s;
  fusion::forEachStateField(s, [&](const char*, auto& v) { get_field(r, v); });
  return s;
}

using Output = ReplayOutput;

using V = fusion::Vec3<float>;

// How a node is replayed: Mahony alone (the "before" objective; the EKF is not even run), the
// whole Mahony-EKF, or the EKF alone on a MahonyCache's Mahony outputs.
enum class Replay { kMahonyOnly, kFull, kCachedMahony };

// Adds one scored tick of one node, as the runner scores it.
void score_node_tick(const Output& o, const StreamTruth& tr, double t, const bool m_on[2],
                     const StreamScoreOptions& opt, std::array<NodeScore, 2>& score) {
  const Eigen::Quaterniond q_true(tr.q_WS[0], tr.q_WS[1], tr.q_WS[2], tr.q_WS[3]);
  for (int meth = 0; meth < 2; ++meth) {
    if (!m_on[meth]) continue;
    Eigen::Quaterniond q_est;  // read only for the quaternion part
    if (opt.quaternion)
      q_est = meth == kBefore ? Eigen::Quaterniond(o.q_before_WS[0], o.q_before_WS[1],
                                                   o.q_before_WS[2], o.q_before_WS[3])
                              : from_rpy(o.rpy_rad[kAfter]);
    score_tick(score[meth], t, o.rpy_rad[meth], q_est, tr.rpy_rad, q_true,
               TickParts{opt.euler, opt.quaternion});
  }
}

// Replays one node as NodeCore::update runs its fusion and calls on_tick(k, o) on every tick the
// runner scores. `run_after`: the EKF runs (kFull and kCachedMahony; kMahonyOnly never runs it).
template <Replay kMode, typename OnTick>
void replay_node(const SensorStream& s, int node, const fusion::MahonyEkfParams<float>& params,
                 bool run_after, const MahonyCache* cache, OnTick&& on_tick) {
  const StreamNode& nd = s.node[static_cast<size_t>(node)];
  if (nd.start_tick < 0) return;
  fusion::MahonyEkf<float> mekf;  // kFull
  fusion::Mahony<float> mahony;   // kMahonyOnly
  fusion::EulerEkf<float> ekf;    // kCachedMahony
  const MahonyCache::Tick* cached = cache ? cache->ticks(node).data() : nullptr;
  V z_rad = V::Zero();  // Mahony's Euler angles (MahonyEkf keeps the same)
  Output o;
  const size_t n = s.ticks();
  for (size_t k = static_cast<size_t>(nd.start_tick); k < n; ++k) {
    const StreamTick& tk = nd.ticks[k];
    if (!(tk.flags & StreamTick::kRunning)) continue;
    if (static_cast<int64_t>(k) == nd.start_tick) {
      if constexpr (kMode == Replay::kFull) {
        mekf.setup(params, nd.dt_s);
        mekf.setState(nd.start_state);
      } else if constexpr (kMode == Replay::kMahonyOnly) {
        mahony.setup(params.mahony, nd.dt_s);
        mahony.setState(nd.start_state.mahony);
        z_rad = fusion::toVector(fusion::toEuler(mahony.quat_WS()));
      } else {
        ekf.setup(params.ekf, nd.dt_s);
        ekf.setState(nd.start_state.ekf);
        const V x = ekf.x_rad();
        for (int a = 0; a < 3; ++a) o.rpy_rad[kAfter][a] = x[a];
      }
    }
    if (tk.flags & StreamTick::kUpdated) {
      if constexpr (kMode == Replay::kCachedMahony) {
        // MahonyEkf::update with Mahony's part read from the cache.
        const MahonyCache::Tick& c = cached[k];
        if (run_after && c.ekf_runs) {
          ekf.update(V(c.omega_ekf[0], c.omega_ekf[1], c.omega_ekf[2]),
                     V(c.z_rad[0], c.z_rad[1], c.z_rad[2]), V(tk.f_S[0], tk.f_S[1], tk.f_S[2]),
                     nd.dt_s, c.tilt_rejected != 0, c.heading_rejected != 0);
          const V& x = ekf.x_rad();
          for (int a = 0; a < 3; ++a) o.rpy_rad[kAfter][a] = x[a];
        }
        for (int a = 0; a < 3; ++a) o.rpy_rad[kBefore][a] = c.z_rad[a];
        for (int a = 0; a < 4; ++a) o.q_before_WS[a] = c.q_WS[a];
      } else {
        const V omega(tk.omega_S[0], tk.omega_S[1], tk.omega_S[2]);
        const V f(tk.f_S[0], tk.f_S[1], tk.f_S[2]);
        const V m(tk.m_S[0], tk.m_S[1], tk.m_S[2]);
        const bool fresh = (tk.flags & StreamTick::kMagFresh) != 0;
        fusion::Quat<float> q;
        fusion::EulerAngles<float> before;
        if constexpr (kMode == Replay::kFull) {
          mekf.update(omega, f, m, nd.dt_s, fresh);
          before = mekf.eulerBefore();
          const auto after = mekf.eulerAfter();
          o.rpy_rad[kAfter][0] = after.roll_rad;
          o.rpy_rad[kAfter][1] = after.pitch_rad;
          o.rpy_rad[kAfter][2] = after.yaw_rad;
          q = mekf.quatBefore_WS();
        } else {
          mahony.update(omega, f, m, nd.dt_s, fresh);
          if (mahony.getState().initialised)
            z_rad = fusion::toVector(fusion::toEuler(mahony.quat_WS()));
          before = fusion::toEulerAngles(z_rad);
          q = mahony.quat_WS();
        }
        o.rpy_rad[kBefore][0] = before.roll_rad;
        o.rpy_rad[kBefore][1] = before.pitch_rad;
        o.rpy_rad[kBefore][2] = before.yaw_rad;
        o.q_before_WS[0] = q.w;
        o.q_before_WS[1] = q.x;
        o.q_before_WS[2] = q.y;
        o.q_before_WS[3] = q.z;
      }
    }
    // As the runner: a node is scored from its first fusion update on.
    if (!(tk.flags & StreamTick::kUpdated)) continue;
    on_tick(k, o);
  }
}

template <Replay kMode>
void evaluate_node(const SensorStream& s, int node, const fusion::MahonyEkfParams<float>& params,
                   const StreamScoreOptions& opt, const MahonyCache* cache,
                   std::array<NodeScore, 2>& score) {
  const bool m_on[2] = {opt.method[kBefore], kMode != Replay::kMahonyOnly && opt.method[kAfter]};
  const StreamNode& nd = s.node[static_cast<size_t>(node)];
  replay_node<kMode>(s, node, params, m_on[kAfter], cache, [&](size_t k, const Output& o) {
    if (opt.score_every > 1 && k % static_cast<size_t>(opt.score_every) != 0) return;
    const double t = s.t_s[k];
    if (!s.window.contains(t)) return;
    score_node_tick(o, nd.truth[k], t, m_on, opt, score);
  });
}

// Every field of `roles` in a and b agrees bit for bit.
// The fields whose role `in(role)` holds, compared bit for bit.
template <typename InRole>
bool same_fields(const fusion::MahonyEkfParams<float>& a, const fusion::MahonyEkfParams<float>& b,
                 InRole in) {
  bool same = true;
  fusion::forEachParamPair(a, b, [&](const char*, const auto& va, const auto& vb,
                                     fusion::FieldRole role) {
    if (in(role)) same = same && std::memcmp(&va, &vb, sizeof va) == 0;
  });
  return same;
}

// The Mahony part of the parameters (everything a MahonyCache depends on), compared bit for bit.
bool same_mahony(const fusion::MahonyEkfParams<float>& a, const fusion::MahonyEkfParams<float>& b) {
  return same_fields(a, b, fusion::setsMahony);
}

}  // namespace

bool same_mahony_setup(const fusion::MahonyEkfParams<float>& a,
                       const fusion::MahonyEkfParams<float>& b) {
  return same_fields(a, b,
                     [](fusion::FieldRole r) { return r == fusion::FieldRole::kMahonySetup; });
}

bool same_shared_setup(const fusion::MahonyEkfParams<float>& a,
                       const fusion::MahonyEkfParams<float>& b) {
  return same_fields(a, b, fusion::sharedAcrossLanes);
}

StreamRecorder::StreamRecorder(const Scenario& sc, const RunConfig& rc) {
  // The stream holds the Mahony-EKF's parameters and state only: tuning it for a scenario that
  // runs another filter would tune the wrong one.
  for (const auto& n : rc.system.node) {
    if (n.firmware.algorithm == firmware::node::FusionAlgorithm::kMahonyEkf) continue;
    const toml::node* key = sc.source.at_path("fusion.algorithm").node();
    const int line = key ? static_cast<int>(key->source().begin.line) : 0;
    const int column = key ? static_cast<int>(key->source().begin.column) : 0;
    throw ScenarioError(sc.path, line, column, "fusion.algorithm",
                        "scenario '" + sc.name + "' runs " +
                            fusion::algorithmName(n.firmware.algorithm) +
                            ", but a sensor stream (armtwin tune) records and replays only the "
                            "Mahony-EKF (algorithm = \"mahony_ekf\")");
  }
  out_.scenario = sc.name;
  out_.seed = rc.system.seed;
  out_.window = rc.window;
  // Worn nodes are scored from the time they are on, as run_scenario scores them.
  if (sc.wear) out_.window.t_begin_s = std::max(out_.window.t_begin_s, sc.wear->worn_from_s());
  rig_ = sc.truth.scene == sim::SceneKind::kRig;
  if (rig_) out_.rig_axis = static_cast<int>(sc.truth.rig.axis);
}

std::function<void(const TickView&)> StreamRecorder::on_tick() {
  return [this](const TickView& v) {
    const sim::TruthSample& s = v.truth;
    const size_t k = out_.t_s.size();
    out_.t_s.push_back(static_cast<double>(s.t_ns) * 1e-9);
    if (rig_) {
      out_.rig_command_rad.push_back(v.rig_command_rad);
      out_.rig_angle_rad.push_back(s.q_joint[0]);
    }
    for (int n = 0; n < 2; ++n) {
      StreamNode& nd = out_.node[n];
      const auto& core = v.system.core(static_cast<sim::Node>(n));
      const auto& truth = s.node[static_cast<size_t>(n)];
      StreamTruth tr;
      tr.q_WS[0] = truth.q_WS.w();
      tr.q_WS[1] = truth.q_WS.x();
      tr.q_WS[2] = truth.q_WS.y();
      tr.q_WS[3] = truth.q_WS.z();
      for (int a = 0; a < 3; ++a) tr.rpy_rad[a] = truth.rpy[a];
      nd.truth.push_back(tr);
      StreamTick tk;
      if (core.phase() == firmware::node::NodePhase::kRunning) {
        tk.flags |= StreamTick::kRunning;
        if (nd.start_tick < 0) {
          nd.start_tick = static_cast<int64_t>(k);
          nd.start_state = core.fusion().getState();
          nd.params = core.fusion().params();
          nd.dt_s = core.params().dt_s;
        }
        if (core.output().updated) {
          const auto& smp = core.last_sample();
          tk.flags |= StreamTick::kUpdated;
          if (smp.m_fresh) tk.flags |= StreamTick::kMagFresh;
          for (int i = 0; i < 3; ++i) {
            tk.omega_S[i] = smp.omega_S[i];
            tk.f_S[i] = smp.f_S[i];
            tk.m_S[i] = smp.m_S[i];
          }
        }
      }
      nd.ticks.push_back(tk);
    }
  };
}

SensorStream StreamRecorder::take() {
  return std::move(out_);
}

SensorStream record_stream(const Scenario& sc, const RunConfig& rc, const RecordedTruth* truth) {
  StreamRecorder recorder(sc, rc);
  RunOutputs outputs;
  outputs.on_tick = recorder.on_tick();
  const RunResult r = run_scenario(sc, rc, outputs, truth);
  // A stream of a failed run would score as perfect over the ticks it lacks.
  if (r.faults.failed())
    throw std::runtime_error(sc.path + ": the run failed: " + r.faults.failures.front() +
                             "; its sensor stream cannot be scored");
  return recorder.take();
}

void save_stream(const SensorStream& s, const std::string& path) {
  sim::io::AtomicFile file(path);  // removes the temporary file if anything below throws
  Writer w(file.get());
  w.raw(kMagic, sizeof kMagic);
  w.put(kVersion);
  w.put<uint32_t>(static_cast<uint32_t>(s.scenario.size()));
  w.raw(s.scenario.data(), s.scenario.size());
  w.put(s.seed);
  w.put(s.window.t_begin_s);
  w.put(s.window.t_end_s);
  const uint64_t n = s.ticks();
  w.put(n);
  for (const auto& nd : s.node) {
    put_params(w, nd.params);
    w.put(nd.dt_s);
    w.put(nd.start_tick);
    put_state(w, nd.start_state);
  }
  w.raw(s.t_s.data(), n * sizeof(double));
  const bool rig = s.rig_axis >= 0;
  if (rig && (s.rig_command_rad.size() != n || s.rig_angle_rad.size() != n))
    throw std::invalid_argument("save_stream: the rig's series do not have the stream's " +
                                std::to_string(n) + " ticks");
  w.put<int32_t>(s.rig_axis);
  if (rig) {
    w.raw(s.rig_command_rad.data(), n * sizeof(double));
    w.raw(s.rig_angle_rad.data(), n * sizeof(double));
  }
  for (const auto& nd : s.node) {
    for (const auto& tk : nd.ticks) {
      w.raw(tk.omega_S, sizeof tk.omega_S);
      w.raw(tk.f_S, sizeof tk.f_S);
      w.raw(tk.m_S, sizeof tk.m_S);
      w.put(tk.flags);
    }
    for (const auto& tr : nd.truth) {
      w.raw(tr.q_WS, sizeof tr.q_WS);
      w.raw(tr.rpy_rad, sizeof tr.rpy_rad);
    }
  }
  if (!w.ok()) throw std::runtime_error("cannot write " + file.tmp_path());
  file.commit();
}

SensorStream load_stream(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error(path + ": cannot open stream file");
  struct Closer {
    std::FILE* f;
    ~Closer() { std::fclose(f); }
  } closer{f};
  Reader r(f, path);
  char magic[8];
  r.raw(magic, sizeof magic);
  if (std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw std::runtime_error(path + ": not an armtwin stream file (bad magic)");
  const uint32_t version = r.get<uint32_t>();
  if (version != kVersion)
    throw std::runtime_error(path + ": stream format version " + std::to_string(version) +
                             ", this build reads " + std::to_string(kVersion));
  SensorStream s;
  const uint32_t len = r.get<uint32_t>();
  if (len > 4096) throw std::runtime_error(path + ": corrupt stream file (name length)");
  s.scenario.resize(len);
  r.raw(s.scenario.data(), len);
  s.seed = r.get<uint64_t>();
  s.window.t_begin_s = r.get<double>();
  s.window.t_end_s = r.get<double>();
  const uint64_t n = r.get<uint64_t>();
  if (n > (uint64_t{1} << 32)) throw std::runtime_error(path + ": corrupt stream file (length)");
  for (auto& nd : s.node) {
    nd.params = get_params(r);
    nd.dt_s = r.get<float>();
    nd.start_tick = r.get<int64_t>();
    nd.start_state = get_state(r);
    if (nd.start_tick >= static_cast<int64_t>(n))
      throw std::runtime_error(path + ": corrupt stream file (start tick)");
  }
  s.t_s.resize(n);
  r.raw(s.t_s.data(), n * sizeof(double));
  s.rig_axis = r.get<int32_t>();
  if (s.rig_axis < -1 || s.rig_axis > 2)
    throw std::runtime_error(path + ": corrupt stream file (rig axis)");
  if (s.rig_axis >= 0) {
    s.rig_command_rad.resize(n);
    s.rig_angle_rad.resize(n);
    r.raw(s.rig_command_rad.data(), n * sizeof(double));
    r.raw(s.rig_angle_rad.data(), n * sizeof(double));
  }
  for (auto& nd : s.node) {
    nd.ticks.resize(n);
    for (auto& tk : nd.ticks) {
      r.raw(tk.omega_S, sizeof tk.omega_S);
      r.raw(tk.f_S, sizeof tk.f_S);
      r.raw(tk.m_S, sizeof tk.m_S);
      tk.flags = r.get<uint8_t>();
    }
    nd.truth.resize(n);
    for (auto& tr : nd.truth) {
      r.raw(tr.q_WS, sizeof tr.q_WS);
      r.raw(tr.rpy_rad, sizeof tr.rpy_rad);
    }
  }
  if (std::fgetc(f) != EOF) throw std::runtime_error(path + ": trailing bytes after the stream");
  return s;
}

MahonyCache::MahonyCache(const SensorStream& s,
                         const std::array<fusion::MahonyEkfParams<float>, 2>& params)
    : stream_(&s), params_(params) {
  for (size_t n = 0; n < 2; ++n) {
    const StreamNode& nd = s.node[n];
    if (nd.start_tick < 0) continue;
    std::vector<Tick>& out = ticks_[n];
    out.resize(s.ticks());
    const fusion::MahonyEkfParams<float>& p = params[n];
    // What MahonyEkf::setup/setState/update do on Mahony's side, in the same order.
    fusion::Mahony<float> mahony(p.mahony, nd.dt_s);
    mahony.setState(nd.start_state.mahony);
    V z_rad = fusion::toVector(fusion::toEuler(mahony.quat_WS()));
    for (size_t k = static_cast<size_t>(nd.start_tick); k < s.ticks(); ++k) {
      const StreamTick& tk = nd.ticks[k];
      if ((tk.flags & StreamTick::kRunning) == 0 || (tk.flags & StreamTick::kUpdated) == 0)
        continue;
      const V omega(tk.omega_S[0], tk.omega_S[1], tk.omega_S[2]);
      mahony.update(omega, V(tk.f_S[0], tk.f_S[1], tk.f_S[2]), V(tk.m_S[0], tk.m_S[1], tk.m_S[2]),
                    nd.dt_s, (tk.flags & StreamTick::kMagFresh) != 0);
      Tick& c = out[k];
      c.ekf_runs = mahony.getState().initialised ? 1 : 0;
      V omega_ekf = omega;
      if (c.ekf_runs) {
        const fusion::EkfInput<float> in =
            fusion::ekfInput(mahony, omega, p.ekf_uses_bias_corrected_gyro);
        z_rad = in.z_rad;
        omega_ekf = in.omega_S;
      }
      c.tilt_rejected = mahony.lastAccelRejected() ? 1 : 0;
      c.heading_rejected = mahony.lastMagRejected() ? 1 : 0;
      const fusion::Quat<float>& q = mahony.quat_WS();
      for (int a = 0; a < 3; ++a) {
        c.z_rad[a] = z_rad[a];
        c.omega_ekf[a] = omega_ekf[a];
      }
      c.q_WS[0] = q.w;
      c.q_WS[1] = q.x;
      c.q_WS[2] = q.y;
      c.q_WS[3] = q.z;
    }
  }
}

bool MahonyCache::matches(const std::array<fusion::MahonyEkfParams<float>, 2>& params) const {
  for (size_t n = 0; n < 2; ++n)
    if (stream_->node[n].start_tick >= 0 && !same_mahony(params[n], params_[n])) return false;
  return true;
}

namespace {
void check_cache(const char* who, const SensorStream& s,
                 const std::array<fusion::MahonyEkfParams<float>, 2>& params,
                 const MahonyCache* cache) {
  if (cache && &cache->stream() != &s)
    throw std::invalid_argument(std::string(who) + ": the Mahony cache is of another stream");
  if (cache && !cache->matches(params))
    throw std::invalid_argument(std::string(who) +
                                ": the Mahony cache was made with other Mahony parameters");
}
}  // namespace

void replay_stream(const SensorStream& s, int node, const fusion::MahonyEkfParams<float>& params,
                   const std::function<void(size_t k, const ReplayOutput& out)>& on_tick,
                   const MahonyCache* cache) {
  if (node < 0 || node > 1) throw std::invalid_argument("replay_stream: node must be 0 or 1");
  if (cache) {
    // Only this node's Mahony part has to match.
    if (&cache->stream() != &s)
      throw std::invalid_argument("replay_stream: the Mahony cache is of another stream");
    if (!same_mahony(params, cache->params(node)))
      throw std::invalid_argument(
          "replay_stream: the Mahony cache was made with other Mahony parameters");
    replay_node<Replay::kCachedMahony>(s, node, params, true, cache, on_tick);
  } else {
    replay_node<Replay::kFull>(s, node, params, true, nullptr, on_tick);
  }
}

StreamScore evaluate_stream(const SensorStream& s,
                            const std::array<fusion::MahonyEkfParams<float>, 2>& params,
                            const StreamScoreOptions& opt, const MahonyCache* cache) {
  check_cache("evaluate_stream", s, params, cache);
  StreamScore score;
  for (int n = 0; n < 2; ++n) {
    if (cache)
      evaluate_node<Replay::kCachedMahony>(s, n, params[n], opt, cache, score[n]);
    else if (opt.method[kAfter])
      evaluate_node<Replay::kFull>(s, n, params[n], opt, nullptr, score[n]);
    else
      evaluate_node<Replay::kMahonyOnly>(s, n, params[n], opt, nullptr, score[n]);
  }
  return score;
}

}  // namespace armtwin::experiments
