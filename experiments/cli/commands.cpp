#include "experiments/cli/commands.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/cli/gates_command.hpp"
#include "experiments/cli/log_command.hpp"
#include "experiments/cli/realism_command.hpp"
#include "experiments/cli/render_command.hpp"
#include "experiments/cli/run_command.hpp"
#include "experiments/cli/suite_command.hpp"
#include "experiments/cli/truth_command.hpp"
#include "experiments/cli/tune_command.hpp"
#include "experiments/cli/twin_command.hpp"
#include "experiments/runner/run_config.hpp"
#include "experiments/scenario/scenario.hpp"
#include "models/scene.hpp"
#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>

namespace armtwin::experiments::cli {
namespace {

std::map<const CLI::App*, std::function<int()>>& actions() {
  static std::map<const CLI::App*, std::function<int()>> a;
  return a;
}

void add(CLI::App* sub, std::function<int()> run) {
  actions()[sub] = std::move(run);
}

}  // namespace

void register_commands(CLI::App& app) {
  register_log_commands(app, add);
  register_realism_command(app, add);
  register_run_command(app, add);
  register_render_command(app, add);
  register_suite_command(app, add);
  register_tune_commands(app, add);
  register_gates_command(app, add);
  register_twin_commands(app, add);
  {
    auto opts = std::make_shared<TruthOptions>();
    auto* sub = app.add_subcommand(
        "truth",
        "Run a scenario's physics and write its 1 kHz ground truth for both nodes as CSV.");
    add_scenario_argument(sub, opts->scenario);
    add_out_option(sub, opts->output,
                   "Output CSV (default: out/<scenario name>/truth.csv); written to a temporary "
                   "file and renamed, so an earlier output is never half-overwritten",
                   /*also_output=*/true);
    add_quiet_flag(sub, opts->quiet, "Print no summary");
    add_json_option(sub, opts->json, "Also write the summary (samples, rates, ranges) here");
    add(sub, [opts] { return run_truth(*opts); });
  }
  {
    struct CheckOpts {
      std::vector<std::string> files;
      std::string json;
      bool quiet = false;
    };
    auto o = std::make_shared<CheckOpts>();
    auto* sub = app.add_subcommand(
        "check",
        "Validate scenario files (keys, units, ranges; every table `run` reads) without running "
        "them. Exit 2 if any is invalid.");
    sub->add_option("scenarios", o->files, "Scenario files (TOML), or directories of them (*.toml)")
        ->required();
    add_quiet_flag(sub, o->quiet, "Print only the invalid files (on stderr)");
    add_json_option(sub, o->json, "Also write each file's result ({file, ok, error}) here");
    add(sub, [o] {
      int bad = 0;
      nlohmann::json results = nlohmann::json::array();
      auto check_one = [&](const std::string& f) {
        try {
          const Scenario sc = load_scenario(f);
          (void)load_run_config(
              sc);  // [sensors], [fusion], [clocks], [scoring], as `run` reads them
          if (!o->quiet) std::printf("ok      %s (%s)\n", f.c_str(), sc.name.c_str());
          results.push_back({{"file", f}, {"ok", true}, {"scenario", sc.name}});
        } catch (const std::exception& e) {
          std::fprintf(stderr, "invalid %s\n", e.what());
          results.push_back({{"file", f}, {"ok", false}, {"error", e.what()}});
          ++bad;
        }
      };
      for (const auto& f : o->files) {
        std::error_code ec;
        if (!std::filesystem::is_directory(f, ec)) {
          check_one(f);
          continue;
        }
        std::vector<std::string> inside;
        for (const auto& e : std::filesystem::directory_iterator(f, ec))
          if (e.path().extension() == ".toml" && !e.is_directory())
            inside.push_back(e.path().string());
        std::sort(inside.begin(), inside.end());
        if (ec || inside.empty()) {
          std::fprintf(stderr, "invalid %s: a directory with no scenario files (*.toml)%s\n",
                       f.c_str(), ec ? (": " + ec.message()).c_str() : "");
          results.push_back({{"file", f}, {"ok", false}, {"error", "no scenario files"}});
          ++bad;
        }
        for (const auto& p : inside) check_one(p);
      }
      write_json_file(o->json, results.dump(2));
      return bad == 0 ? 0 : 2;
    });
  }
  {
    struct SceneOpts {
      std::string urdf = sim::io::data_path("models/arm.urdf"), output, kind = "arm", axis = "z";
      bool quiet = false;
    };
    auto o = std::make_shared<SceneOpts>();
    auto* sub = app.add_subcommand(
        "scene", "Write the MuJoCo scene (MJCF) derived from an arm URDF, or the stepper rig's.");
    sub->add_option("--urdf", o->urdf, "Arm URDF (another subject's arm)")->capture_default_str();
    sub->add_option("--kind", o->kind, "arm or rig")
        ->check(CLI::IsMember({"arm", "rig"}))
        ->capture_default_str();
    sub->add_option("--axis", o->axis, "Rig axis of W: x, y or z")
        ->check(CLI::IsMember({"x", "y", "z"}))
        ->capture_default_str();
    add_out_option(sub, o->output, "Output MJCF file (default: standard output)",
                   /*also_output=*/true);
    add_quiet_flag(sub, o->quiet, "No \"wrote\" line");
    add(sub, [o] {
      models::SceneOptions so;
      std::string xml;
      if (o->kind == "arm") {
        xml = models::arm_scene_mjcf(models::load_arm_urdf(o->urdf), so);
      } else {
        models::RigParams rig;
        rig.axis = o->axis == "x"   ? models::RigAxis::kX
                   : o->axis == "y" ? models::RigAxis::kY
                                    : models::RigAxis::kZ;
        xml = models::rig_scene_mjcf(rig, so);
      }
      models::load_mjcf_string(xml, o->kind + " scene");  // the scene must compile
      if (o->output.empty()) {
        std::fwrite(xml.data(), 1, xml.size(), stdout);
      } else {
        write_output_file(o->output, xml, o->quiet);
      }
      return 0;
    });
  }
  {
    struct MainOpts {
      std::string out = "out", json;
      bool quick = false, quiet = false;
    };
    auto o = std::make_shared<MainOpts>();
    auto* sub = app.add_subcommand(
        "main",
        "The main job: the paper's experiment suite in its default configuration (as `armtwin "
        "suite`), report in <out>/suite/index.html.");
    add_out_option(sub, o->out, "Output directory")->capture_default_str();
    sub->add_flag("--short", o->quick, "The suite's short configuration (about 20 s)");
    add_quiet_flag(sub, o->quiet, "No progress; print only the report's path");
    add_json_option(sub, o->json, "Also write the suite's summary (summary.json's content) here");
    add(sub, [o] {
      suite::SuiteOptions so;
      so.out_dir = o->out + "/suite";
      so.short_run = o->quick;
      return run_suite_and_print(so, {o->quiet, o->json});
    });
  }
}

int run_selected(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands()) {
    auto it = actions().find(sub);
    if (it != actions().end()) return it->second();
  }
  return 2;
}

}  // namespace armtwin::experiments::cli
