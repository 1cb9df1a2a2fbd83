#include "experiments/report/python.hpp"

#include "sim/io/data_dir.hpp"
#include "sim/io/text_io.hpp"

#include <cstdlib>

namespace armtwin::experiments::report {

std::string plotting_python(const std::string& python) {
  using sim::io::shell_quote;
  const auto can_plot = [](const std::string& py) {
    const std::string imp = shell_quote(py) +
                            " -c 'import matplotlib; matplotlib.use(\"Agg\"); "
                            "import matplotlib.pyplot' >/dev/null 2>&1";
    return std::system(imp.c_str()) == 0;
  };
  const std::string probe = "command -v " + shell_quote(python) + " >/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0)
    throw PythonError("'" + python +
                      "' not found on PATH: the plots need python3 with matplotlib "
                      "(Debian: apt install python3-matplotlib), or run with --no-plots");
  if (can_plot(python)) return python;
  const std::string debian = "/usr/bin/python3";
  if (python == "python3" && sim::io::path_exists(debian) && can_plot(debian)) return debian;
  throw PythonError("'" + python +
                    "' cannot import matplotlib (Debian: apt install python3-matplotlib, which "
                    "serves /usr/bin/python3), or run with --no-plots");
}

}  // namespace armtwin::experiments::report
