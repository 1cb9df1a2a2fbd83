// Where armtwin's shipped data is read at run time: the arm's URDF (models/), the scenarios, the
// suite and gate files, the plot scripts and the BROAD trials. An installed armtwin finds them
// under <prefix>/share/armtwin, whatever the working directory; a build finds its source tree.
// Paths under the data directory are the repository's (models/arm.urdf,
// experiments/scenarios/static.toml), plus data/broad for the trials the build extracts.
#pragma once

#include <string>
#include <string_view>

namespace armtwin::sim::io {

// The rule data_dir() applies, on given inputs: env_value if not null and not empty; else
// <folder of exe_path>/<the install's bin-to-data path> (../share/armtwin) if that is a
// directory; else source_dir.
std::string find_data_dir(const char* env_value, const std::string& exe_path,
                          const std::string& source_dir);

// The data directory of this process: find_data_dir($ARMTWIN_DATA_DIR, /proc/self/exe, the
// source tree the program was built from). Evaluated on each call (it is cheap and rare).
std::string data_dir();

// `relative` (a repository path such as "models/arm.urdf") under data_dir().
std::string data_path(std::string_view relative);

// The shipped BROAD trials: <data_dir>/data/broad when the data directory is not the source tree
// (an installed armtwin, or ARMTWIN_DATA_DIR), else the build tree's <build>/data/broad.
std::string broad_dir();

// The source tree the program was built from (it may be absent where the program runs).
std::string source_dir();

// Whether `path` names something, without throwing: a name the system refuses (longer than its
// limit, a loop of links) is a path that is not there, and the reader that wanted it says so.
bool path_exists(const std::string& path);

}  // namespace armtwin::sim::io
