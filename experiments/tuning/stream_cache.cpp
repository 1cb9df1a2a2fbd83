#include "experiments/tuning/stream_cache.hpp"

#include "experiments/runner/parallel.hpp"
#include "experiments/scenario/scenario.hpp"
#include "sim/io/text_io.hpp"

#include <cstdio>
#include <filesystem>
#include <variant>

namespace armtwin::experiments::tuning {

SensorStream record_scenario_stream(const std::string& scenario_path, std::optional<uint64_t> seed,
                                    const std::string& fusion_file) {
  Scenario sc = load_scenario(scenario_path);
  if (seed) {
    // A seed replaces the scenario's everywhere it was used: chips, and a random motion that
    // had no seed of its own.
    if (auto* m = std::get_if<sim::SmoothRandom>(&sc.truth.motion); m && m->seed == sc.seed)
      m->seed = *seed;
    sc.seed = *seed;
  }
  RunConfig rc = load_run_config(sc);
  rc.system.seed = sc.seed;
  if (!fusion_file.empty()) apply_fusion_file(fusion_file, rc);
  return record_stream(sc, rc);
}

std::string stream_file_name(const StreamRef& r) {
  const uint64_t h = file_fnv1a(r.scenario_path);
  char hash[20];
  std::snprintf(hash, sizeof hash, "%08llx", static_cast<unsigned long long>(h & 0xffffffffull));
  std::string name = std::filesystem::path(r.scenario_path).stem().string();
  if (r.seed_given) {
    name += "_seed";
    name += std::to_string(r.seed);
  }
  name += '_';
  name += hash;
  name += ".stream";
  return name;
}

std::vector<SensorStream> load_or_record_streams(const std::vector<StreamRef>& refs,
                                                 const std::string& dir, int jobs, bool quiet,
                                                 Progress* progress) {
  std::vector<SensorStream> out(refs.size());
  sim::io::prepare_output_dir(dir);
  parallel_for(refs.size(), jobs, [&](size_t i) {
    const std::string file = dir + "/" + stream_file_name(refs[i]);
    if (std::filesystem::exists(file)) {
      out[i] = load_stream(file);
      if (progress) progress->step(stream_file_name(refs[i]));
      return;
    }
    if (!quiet) {
      if (progress)
        progress->print(stderr, "recording " + file);
      else
        std::fprintf(stderr, "recording %s\n", file.c_str());
    }
    out[i] = record_scenario_stream(
        refs[i].scenario_path,
        refs[i].seed_given ? std::optional<uint64_t>(refs[i].seed) : std::nullopt);
    save_stream(out[i], file);
    if (progress) progress->step(stream_file_name(refs[i]));
  });
  return out;
}

MahonyCaches mahony_caches(const TuneDefinition& def, const std::vector<SensorStream>& streams,
                           bool on, int jobs) {
  MahonyCaches out(streams.size());
  if (!on || !tunes_only_ekf(def)) return out;
  parallel_for(streams.size(), jobs, [&](size_t i) {
    const SensorStream& s = streams[i];
    out[i] = std::make_unique<MahonyCache>(
        s, std::array<fusion::MahonyEkfParams<float>, 2>{s.node[0].params, s.node[1].params});
  });
  return out;
}

}  // namespace armtwin::experiments::tuning
