#include "sim/truth/truth_io.hpp"

#include "sim/io/text_io.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

namespace armtwin::sim {
namespace {

constexpr const char* kNodePrefix[kNodeCount] = {"ua", "fa"};
constexpr int kNodeCols = 25;  // 4 + 3 * 6 + 3
constexpr int kFixedCols = 2 + kNodeCount * kNodeCols;

void append(std::string& line, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v == 0.0 ? 0.0 : v);  // no "-0"
  line.append(buf, r.ptr);
}
void append(std::string& line, int64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  line.append(buf, r.ptr);
}

// The node's 25 values in column order.
void node_values(const NodeTruth& n, double* v) {
  v[0] = n.q_WS.w(), v[1] = n.q_WS.x(), v[2] = n.q_WS.y(), v[3] = n.q_WS.z();
  const Eigen::Vector3d* vecs[6] = {&n.p_WS_W, &n.v_WS_W, &n.omega_S, &n.alpha_S, &n.f_S, &n.m_S};
  for (int i = 0; i < 6; ++i)
    for (int a = 0; a < 3; ++a) v[4 + 3 * i + a] = (*vecs[i])(a);
  for (int a = 0; a < 3; ++a) v[22 + a] = n.rpy(a);
}
void set_node(NodeTruth& n, const double* v) {
  n.q_WS = Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
  Eigen::Vector3d* vecs[6] = {&n.p_WS_W, &n.v_WS_W, &n.omega_S, &n.alpha_S, &n.f_S, &n.m_S};
  for (int i = 0; i < 6; ++i)
    for (int a = 0; a < 3; ++a) (*vecs[i])(a) = v[4 + 3 * i + a];
  for (int a = 0; a < 3; ++a) n.rpy(a) = v[22 + a];
}

}  // namespace

std::vector<std::string> truth_csv_columns(const std::vector<std::string>& joint_names) {
  std::vector<std::string> c{"k", "t_ns"};
  // Each group with its unit in the name; the quaternion's components have none.
  const char* groups[6] = {"p", "v", "w", "a", "f", "m"};
  const char* units[6] = {"_m", "_m_s", "_rad_s", "_rad_s2", "_m_s2", "_uT"};
  for (const char* p : kNodePrefix) {
    const std::string P(p);
    for (const char* q : {"qw", "qx", "qy", "qz"}) c.push_back(P + "_" + q);
    for (int g = 0; g < 6; ++g)
      for (const char* a : {"x", "y", "z"}) c.push_back(P + "_" + groups[g] + a + units[g]);
    for (const char* e : {"roll", "pitch", "yaw"}) c.push_back(P + "_" + e + "_rad");
  }
  for (const auto& j : joint_names) c.push_back("q_" + j + "_rad");
  for (const auto& j : joint_names) c.push_back("qd_" + j + "_rad_s");
  return c;
}

TruthCsvWriter::TruthCsvWriter(const std::string& path, const std::vector<std::string>& joints)
    : path_(path), joint_count_(static_cast<int>(joints.size())) {
  if (joint_count_ > kMaxJoints) throw std::invalid_argument(path + ": too many joints");
  file_ = std::make_unique<io::AtomicFile>(path);
  std::setvbuf(file_->get(), nullptr, _IOFBF, 1 << 16);
  line_.clear();
  for (const auto& c : truth_csv_columns(joints)) line_ += (line_.empty() ? "" : ",") + c;
  line_ += '\n';
  file_->write(line_);
}

TruthCsvWriter::~TruthCsvWriter() = default;

void TruthCsvWriter::write(const TruthSample& s) {
  if (!file_) throw std::logic_error(path_ + ": write after commit");
  line_.clear();
  append(line_, s.k);
  line_ += ',';
  append(line_, s.t_ns);
  double v[kNodeCols];
  for (const auto& n : s.node) {
    node_values(n, v);
    for (double x : v) line_ += ',', append(line_, x);
  }
  for (int i = 0; i < joint_count_; ++i) line_ += ',', append(line_, s.q_joint[i]);
  for (int i = 0; i < joint_count_; ++i) line_ += ',', append(line_, s.qd_joint[i]);
  line_ += '\n';
  file_->write(line_);
  ++rows_;
}

void TruthCsvWriter::commit() {
  if (!file_) return;
  const std::unique_ptr<io::AtomicFile> f = std::move(file_);
  f->commit();
}

TruthCsvReader::TruthCsvReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  if (!io::read_line(file_, line_)) throw std::runtime_error(path + ":1: empty file, no header");
  line_no_ = 1;
  const auto cols = io::split_csv(line_);
  const int extra = static_cast<int>(cols.size()) - kFixedCols;
  if (extra < 0 || extra % 2 != 0 || extra / 2 > kMaxJoints)
    throw std::runtime_error(path + ":1: not a truth CSV header (" + std::to_string(cols.size()) +
                             " columns)");
  for (int i = 0; i < extra / 2; ++i) {
    const std::string& c = cols[kFixedCols + i];
    const bool joint = c.size() > 6 && c.rfind("q_", 0) == 0 && c.substr(c.size() - 4) == "_rad";
    if (!joint)
      throw std::runtime_error(path + ":1: column '" + c + "': not q_<joint>_rad");
    joint_names_.push_back(c.substr(2, c.size() - 6));
  }
  const auto expect = truth_csv_columns(joint_names_);
  for (size_t i = 0; i < cols.size(); ++i)
    if (cols[i] != expect[i])
      throw std::runtime_error(path + ":1: column " + std::to_string(i + 1) + " is '" + cols[i] +
                               "', expected '" + expect[i] + "'");
}

TruthCsvReader::~TruthCsvReader() {
  if (file_) std::fclose(file_);
}

bool TruthCsvReader::next(TruthSample& out) {
  if (!io::read_line(file_, line_)) return false;
  ++line_no_;
  const int nj = static_cast<int>(joint_names_.size());
  const int ncols = kFixedCols + 2 * nj;
  const char* p = line_.data();
  const char* end = p + line_.size();
  auto where = [&](int col) {
    return path_ + ":" + std::to_string(line_no_) + ": column " + std::to_string(col + 1);
  };
  auto field_end = [&](int col) {
    const char* e = static_cast<const char*>(std::memchr(p, ',', end - p));
    if (!e) e = end;
    if ((e == end) != (col == ncols - 1))
      throw std::runtime_error(where(col) + ": wrong column count");
    return e;
  };
  auto parse_int = [&](int col) {
    const char* e = field_end(col);
    int64_t v = 0;
    auto r = std::from_chars(p, e, v);
    if (r.ec != std::errc() || r.ptr != e)
      throw std::runtime_error(where(col) + ": not an integer");
    p = e + (e != end);
    return v;
  };
  auto parse_dbl = [&](int col) {
    const char* e = field_end(col);
    double v = 0;
    auto r = std::from_chars(p, e, v);
    if (r.ec != std::errc() || r.ptr != e) throw std::runtime_error(where(col) + ": not a number");
    p = e + (e != end);
    return v;
  };
  out.k = parse_int(0);
  out.t_ns = parse_int(1);
  int col = 2;
  double v[kNodeCols];
  for (auto& n : out.node) {
    for (double& x : v) x = parse_dbl(col++);
    set_node(n, v);
  }
  out.joint_count = nj;
  for (int i = 0; i < nj; ++i) out.q_joint[i] = parse_dbl(col++);
  for (int i = 0; i < nj; ++i) out.qd_joint[i] = parse_dbl(col++);
  return true;
}

std::vector<TruthSample> read_truth_csv(const std::string& path, std::vector<std::string>* names) {
  TruthCsvReader r(path);
  if (names) *names = r.joint_names();
  std::vector<TruthSample> out;
  TruthSample s;
  while (r.next(s)) out.push_back(s);
  return out;
}

}  // namespace armtwin::sim
