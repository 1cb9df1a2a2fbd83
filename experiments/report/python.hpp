// The Python interpreter that draws the plots of experiments/report/*.py (and the other plot
// scripts the studies run): one that imports matplotlib.
#pragma once

#include <stdexcept>
#include <string>

namespace armtwin::experiments::report {

class PythonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `python` if it runs and imports matplotlib, else (for the default "python3") Debian's
// /usr/bin/python3 if that does: a python3 earlier on PATH (pyenv, a venv) may lack the system's
// matplotlib. Throws PythonError saying what to install, or to run with --no-plots.
std::string plotting_python(const std::string& python);

}  // namespace armtwin::experiments::report
