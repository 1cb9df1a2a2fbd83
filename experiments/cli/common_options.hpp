// The options every armtwin command spells the same way (docs/cli.md "Common options"):
// the scenario argument, -o/--out (where the command writes), -q/--quiet (no progress, no table:
// only what a script needs) and --json FILE (the command's result as JSON). One place adds them, so
// their names, short forms and wording agree across commands.
#pragma once

#include "sim/io/text_io.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <functional>
#include <string>

namespace armtwin::experiments::cli {

// How a command's register function binds a subcommand to its action: add(sub, run) makes
// `run` the body of `armtwin <sub>`, its result the exit code.
using AddAction = std::function<void(CLI::App*, std::function<int()>)>;

// The scenario file a command runs: its positional argument, required and existing.
inline CLI::Option* add_scenario_argument(CLI::App* sub, std::string& scenario) {
  return sub->add_option("scenario", scenario, "Scenario file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
}

// -o,--out with `what` as its help text. `also_output`: --output is accepted as well (the
// spelling of the commands that write one file).
inline CLI::Option* add_out_option(CLI::App* sub, std::string& out, const std::string& what,
                                   bool also_output = false) {
  return sub->add_option(also_output ? "-o,--out,--output" : "-o,--out", out, what);
}

// -q,--quiet: `what` says what is left out.
inline CLI::Option* add_quiet_flag(CLI::App* sub, bool& quiet,
                                   const std::string& what = "No progress and no table") {
  return sub->add_flag("-q,--quiet", quiet, what);
}

// --json FILE: `what` says what the JSON holds; written by write_json_file.
inline CLI::Option* add_json_option(CLI::App* sub, std::string& json, const std::string& what) {
  return sub->add_option("--json", json, what + " (JSON; written to a temporary file and renamed)");
}

// Writes `text` (a JSON document) to `path` atomically when `path` is not empty.
inline void write_json_file(const std::string& path, const std::string& text) {
  if (path.empty()) return;
  sim::io::write_file_atomically(path, text.empty() || text.back() != '\n' ? text + "\n" : text);
}

// Writes `text` to `path` atomically and, unless `quiet`, says so ("wrote <path>").
inline void write_output_file(const std::string& path, const std::string& text, bool quiet) {
  sim::io::write_file_atomically(path, text);
  if (!quiet) std::printf("wrote %s\n", path.c_str());
}

// The line `armtwin --version` prints: "armtwin <version> (git <revision>)".
inline std::string version_line(const std::string& version, const std::string& revision) {
  return "armtwin " + version + " (git " + revision + ")";
}

}  // namespace armtwin::experiments::cli
