// The truth stream as CSV: one header row, one row per sample, numbers in shortest round-trip form
// (std::to_chars), so the same scenario gives byte-identical files. Columns and units:
// docs/truth.md.
//   k, t_ns, then for node prefix P in {ua, fa} (upper arm, forearm):
//   P_qw P_qx P_qy P_qz (q_WS), P_px P_py P_pz (p_WS_W, m), P_vx P_vy P_vz (v_WS_W, m/s),
//   P_wx P_wy P_wz (omega_S, rad/s), P_ax P_ay P_az (alpha_S, rad/s^2), P_fx P_fy P_fz (f_S,
//   m/s^2), P_mx P_my P_mz (m_S, uT), P_roll P_pitch P_yaw (rad); then q_<joint> (rad) and
//   qd_<joint> (rad/s).
#pragma once

#include "sim/truth/truth_sample.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace armtwin::sim {

namespace io {
class AtomicFile;
}  // namespace io

std::vector<std::string> truth_csv_columns(const std::vector<std::string>& joint_names);

// Streams rows into "<path>.tmp" and renames it to `path` on commit() (sim::io::AtomicFile);
// destroyed without commit, it removes the temporary file, so an earlier output is never
// half-overwritten.
class TruthCsvWriter {
 public:
  TruthCsvWriter(const std::string& path, const std::vector<std::string>& joint_names);
  ~TruthCsvWriter();
  TruthCsvWriter(const TruthCsvWriter&) = delete;
  TruthCsvWriter& operator=(const TruthCsvWriter&) = delete;
  void write(const TruthSample& s);
  void commit();  // flush, close, rename; throws std::runtime_error on I/O failure
  int64_t rows() const { return rows_; }

 private:
  std::string path_;
  std::unique_ptr<io::AtomicFile> file_;  // null after commit
  int joint_count_ = 0;
  int64_t rows_ = 0;
  std::string line_;
};

// Reads a truth CSV written by TruthCsvWriter, one row at a time; errors name the file and line.
class TruthCsvReader {
 public:
  explicit TruthCsvReader(const std::string& path);
  ~TruthCsvReader();
  TruthCsvReader(const TruthCsvReader&) = delete;
  TruthCsvReader& operator=(const TruthCsvReader&) = delete;
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  bool next(TruthSample& out);  // false at end of file

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<std::string> joint_names_;
  int64_t line_no_ = 0;
  std::string line_;
};

// Whole-file convenience (tests, small runs).
std::vector<TruthSample> read_truth_csv(const std::string& path,
                                        std::vector<std::string>* joint_names = nullptr);

}  // namespace armtwin::sim
