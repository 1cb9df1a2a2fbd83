// What the suite's tests share: the options of a short, quiet suite run.
#pragma once

#include <filesystem>

#include "experiments/suite/suite.hpp"

namespace armtwin::experiments::suite {

// A short run of the suite file `definition` into `out_dir`: no progress output, revision "test",
// and without plots and stills unless `with_figures` (then the options' defaults).
inline SuiteOptions short_run_options(const std::filesystem::path& definition,
                                      const std::filesystem::path& out_dir,
                                      bool with_figures = false) {
  SuiteOptions o;
  o.definition = definition.string();
  o.short_run = true;
  o.out_dir = out_dir.string();
  o.progress = 0;
  o.revision = "test";
  if (!with_figures) {
    o.plots = false;
    o.stills = false;
  }
  return o;
}

}  // namespace armtwin::experiments::suite
