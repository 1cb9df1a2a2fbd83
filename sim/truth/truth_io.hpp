// The truth stream as CSV: one header row, one row per sample, numbers in shortest round-trip form
// (std::to_chars), so the same scenario gives byte-identical files. Columns and units:
// docs/truth.md.
// Every name carries its unit:
//   k, t_ns, then for node prefix P in {ua, fa} (upper arm, forearm):
//   P_qw P_qx P_qy P_qz (q_WS), P_px_m.. (p_WS_W), P_vx_m_s.. (v_WS_W), P_wx_rad_s.. (omega_S),
//   P_ax_rad_s2.. (alpha_S), P_fx_m_s2.. (f_S), P_mx_uT.. (m_S), P_roll_rad P_pitch_rad
//   P_yaw_rad; then q_<joint>_rad and qd_<joint>_rad_s.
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
