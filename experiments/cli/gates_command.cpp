#include "experiments/cli/gates_command.hpp"

#include "experiments/gates/gates.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace armtwin::experiments::cli {

void register_gates_command(CLI::App& app,
                            std::function<void(CLI::App*, std::function<int()>)> add) {
  struct Opts {
    std::string file, fusion;
    int jobs = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand(
      "gates",
      "Run accuracy gates (docs/gates.md): prints a table of each gate's value, threshold and "
      "margin; exit 0 all passed, 1 a gate failed, 2 bad input.");
  sub->add_option("gates", o->file, "Gates file (TOML)")->required();
  sub->add_option("--fusion", o->fusion, "A [fusion] TOML file applied to every run");
  sub->add_option("-j,--jobs", o->jobs, "Scenarios run in parallel (default: every core)");
  sub->add_flag("-q,--quiet", o->quiet, "No progress lines");
  add(sub, [o] {
    try {
      if (!std::filesystem::exists(o->file))
        throw std::runtime_error(o->file + ": no such gates file");
      if (!o->fusion.empty() && !std::filesystem::exists(o->fusion))
        throw std::runtime_error(o->fusion + ": no such fusion file");
      const auto gf = gates::load_gates(o->file);
      gates::GatesOptions opt;
      opt.jobs = o->jobs;
      opt.fusion_file = o->fusion;
      opt.quiet = o->quiet;
      const auto results = gates::run_gates(gf, opt);
      std::fputs(gates::gates_table(results).c_str(), stdout);
      return gates::all_passed(results) ? 0 : 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "gates: %s\n", e.what());
      return 2;
    }
  });
}

}  // namespace armtwin::experiments::cli
