// Bad input as a user meets it: the real `armtwin` executable is run on files written for one case,
// and its exit code and the words of its message are checked. Tables of cases instantiate
// BadInput below (bad_input_*_test.cpp); each case runs in a directory of its own.
#pragma once

#include "tests/support/test_files.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace armtwin::test {

struct BadInputCase {
  std::string name;  // test name: letters, digits and '_'
  // Files written into the case's directory before the run: {relative path, contents}. "{dir}"
  // and "{data}" in the contents are replaced as in `args`.
  std::vector<std::pair<std::string, std::string>> files{};
  // Arguments after `armtwin`. "{dir}" is the case's directory, "{data}" the build's data folder
  // (the six BROAD trials), "{models}" the source tree's models/.
  std::vector<std::string> args;
  int exit_code = 2;
  std::vector<std::string> words;  // each must appear in stdout + stderr
  // Paths (relative to {dir}) that must not exist after the run: nothing written for a bad input.
  std::vector<std::string> absent = {};
};

inline void PrintTo(const BadInputCase& c, std::ostream* os) { *os << c.name; }

inline std::string substitute(std::string s, const std::string& dir) {
  const std::pair<std::string, std::string> subs[] = {
      {"{dir}", dir}, {"{data}", ARMTWIN_BAD_INPUT_DATA}, {"{models}", ARMTWIN_BAD_INPUT_MODELS}};
  for (const auto& [from, to] : subs)
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
  return s;
}

// Runs the executable with stdout and stderr into one file; returns the exit code (128 + signal
// for a killed child, -1 if it could not start). A case that runs longer than 120 s is killed
// by `timeout`, which shows as exit 124.
inline int run_armtwin(const std::vector<std::string>& args, const std::string& log) {
  // Built before fork(): the child calls only async-signal-safe functions.
  const std::string exe = ARMTWIN_BAD_INPUT_EXE;
  std::vector<std::string> argv_s = {"timeout", "120", exe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0) _exit(127);
    execvp("timeout", argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

// GIVEN the case's files WHEN armtwin runs on them THEN its exit code and message are the case's,
// and nothing the case names as absent was written.
inline void check_bad_input(const BadInputCase& c) {
  const std::string dir = test_dir("bad_input", /*fresh=*/true).string();
  for (const auto& [rel, text] : c.files) {
    const auto p = std::filesystem::path(dir) / rel;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << substitute(text, dir);
  }
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(substitute(a, dir));
  const std::string log = dir + "/armtwin.log";
  const int rc = run_armtwin(args, log);
  const std::string out = read_test_file(log);
  EXPECT_EQ(rc, c.exit_code) << out;
  for (const auto& w : c.words) EXPECT_NE(out.find(substitute(w, dir)), std::string::npos)
      << "missing \"" << substitute(w, dir) << "\" in:\n" << out;
  for (const auto& a : c.absent)
    EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(dir) / substitute(a, dir)))
        << a << " was written";
}

inline std::string case_name(const ::testing::TestParamInfo<BadInputCase>& info) {
  return info.param.name;
}

}  // namespace armtwin::test
