// armtwin_filters_tool: host side of the Madgwick/VQF host-vs-target run (filter_replay.hpp in
// firmware/ports/stm32f405/, docs/firmware.md).
//   armtwin_filters_tool record <trial.csv|.mat> <dir> [max_samples]
//       converts a recorded trial (read_trial) to <dir>/filters_in.bin, the first max_samples
//       rows (all if absent) with each step's dt from the rows' times (the first one the step
//       between rows 1 and 2) and the magnetometer fresh where the row has one; then runs the
//       host build of run_filter_replay on those bytes into <dir>/host_out.bin.
//   armtwin_filters_tool stats <filters_icount.bin>
//       prints the instructions per Madgwick and per VQF update counted on the target.
//   armtwin_filters_tool compare <a.bin> <b.bin>
//       compares two outputs; on a difference prints the first differing sample and field.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "experiments/recordings/imu_log.hpp"
#include "firmware/ports/host/byte_buffers.hpp"
#include "firmware/ports/stm32f405/filter_replay.hpp"
#include "firmware/tools/target_run_files.hpp"

namespace flt = armtwin::firmware::filters;
namespace tools = armtwin::firmware::tools;

namespace {

using armtwin::firmware::host::VecSink;
using armtwin::firmware::host::VecSource;
using tools::write_bytes;

int record(const std::string& trial, const std::string& dir, long long max_samples) {
  const armtwin::experiments::ImuLog log = armtwin::experiments::read_trial(trial);
  const auto& rows = log.rows;
  const std::size_t n =
      max_samples > 0 ? std::min(rows.size(), static_cast<std::size_t>(max_samples)) : rows.size();
  const double dt_nominal = rows[1].t_s - rows[0].t_s;
  std::vector<uint8_t> in(flt::kInHeaderBytes + n * flt::kInSampleBytes);
  flt::write_input_header(in.data(), static_cast<float>(dt_nominal));
  for (std::size_t k = 0; k < n; ++k) {
    flt::FilterSample s;
    s.dt_s = static_cast<float>(k == 0 ? dt_nominal : rows[k].t_s - rows[k - 1].t_s);
    s.omega_S = rows[k].omega_S.cast<float>();
    s.f_S = rows[k].f_S.cast<float>();
    s.m_S = rows[k].m_S.cast<float>();
    s.m_fresh = rows[k].has_mag;
    flt::encode_sample(s, in.data() + flt::kInHeaderBytes + k * flt::kInSampleBytes);
  }
  write_bytes(dir + "/filters_in.bin", in);
  VecSource src(in);
  VecSink out;
  const flt::FilterReplayError err = flt::run_filter_replay(src, out, nullptr, nullptr);
  write_bytes(dir + "/host_out.bin", out.v);
  std::printf("record: %s, %zu of %zu samples, %zu input bytes, %zu output bytes, host run %s\n",
              trial.c_str(), n, rows.size(), in.size(), out.v.size(),
              err == flt::FilterReplayError::kOk ? "ok" : "FAILED");
  return err == flt::FilterReplayError::kOk ? 0 : 1;
}

int stats(const std::string& path) {
  constexpr std::size_t kRow = flt::kFilters;  // one count per filter and sample
  const std::vector<uint32_t> c = tools::read_counts(path, kRow);
  if (c.empty()) return 1;
  const std::size_t n = c.size() / kRow;
  const char* names[flt::kFilters] = {"Mahony (Mahony<float>::update, robust defaults)",
                                      "the paper's Mahony-EKF (MahonyEkf<float>::update)",
                                      "Madgwick (Madgwick<float>::update)",
                                      "VQF (Vqf<float>::update)"};
  for (int f = 0; f < flt::kFilters; ++f) {
    std::vector<uint32_t> of_filter(n);
    for (std::size_t i = 0; i < n; ++i) of_filter[i] = c[kRow * i + static_cast<std::size_t>(f)];
    tools::print_instruction_stats(names[f], "", of_filter);
  }
  return 0;
}

int compare(const std::string& a_path, const std::string& b_path) {
  return tools::compare_outputs(a_path, b_path, flt::kOutHeaderBytes, flt::kOutSampleBytes,
                                "sample",
                                "q_mahony[4],q_paper_mahony_ekf[4],q_madgwick[4],q_vqf[4]");
}

}  // namespace

int main(int argc, char** argv) {
  return tools::run_tool("armtwin_filters_tool", [&] {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "record" && (argc == 4 || argc == 5)) {
      return record(argv[2], argv[3], argc == 5 ? std::stoll(argv[4]) : 0);
    }
    if (cmd == "stats" && argc == 3) return stats(argv[2]);
    if (cmd == "compare" && argc == 4) return compare(argv[2], argv[3]);
    std::fprintf(stderr,
                 "usage: armtwin_filters_tool record <trial> <dir> [max_samples] | "
                 "stats <icount.bin> | compare <a.bin> <b.bin>\n");
    return 2;
  });
}
