// The progress reporter's output in each mode, written into a temporary file: what a terminal
// and a log file get, and that -q (kOff) gets nothing. No times are asserted.
#include "experiments/runner/progress.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace armtwin::experiments {
namespace {

using ::testing::HasSubstr;

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[512];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
  return s;
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(Progress, GivenLinesModeWhenTwoStagesRunThenOneLinePerStage) {
  std::FILE* f = std::tmpfile();
  {
    Progress p(ProgressMode::kLines, "tune", f, 0.0);
    p.stage("streams", 3, "streams");
    for (int i = 0; i < 3; ++i) p.step("s" + std::to_string(i));
    p.stage("search", 0);
    p.step();
  }
  EXPECT_EQ(contents(f), "tune: streams (3 streams)\ntune: search\n");
  std::fclose(f);
}

TEST(Progress, GivenBarModeWhenStepsComeThenTheLineIsRedrawnInPlaceAndEndedOnce) {
  std::FILE* f = std::tmpfile();
  {
    Progress p(ProgressMode::kBar, "log", f, 0.0);
    p.stage("logs", 4, "logs");
    p.step("a.csv");
    p.step("b.csv");
    p.end_stage();
  }
  const std::string s = contents(f);
  // Drawn at the start (0/4), at each step (1/4, 2/4) and complete at the end (4/4), each
  // redraw starting at the line's beginning; one newline, at the stage's end.
  EXPECT_EQ(count(s, "\r\033[K"), 4u);
  EXPECT_THAT(s, HasSubstr("log logs [" + std::string(30, '.') + "] 0/4 logs"));
  EXPECT_THAT(s, HasSubstr("log logs [" + std::string(15, '#') + std::string(15, '.') +
                           "] 2/4 logs"));
  EXPECT_THAT(s, HasSubstr("b.csv"));
  EXPECT_THAT(s, HasSubstr("[" + std::string(30, '#') + "] 4/4 logs"));
  EXPECT_EQ(count(s, "\n"), 1u);
  EXPECT_EQ(s.back(), '\n');
  std::fclose(f);
}

TEST(Progress, GivenABarWhenOtherOutputIsPrintedThroughItThenTheLineIsClearedAndRedrawn) {
  std::FILE* bar = std::tmpfile();
  std::FILE* table = std::tmpfile();
  {
    Progress p(ProgressMode::kBar, "log", bar, 0.0);
    p.stage("logs", 2, "logs");
    p.print(table, "row one");
  }
  EXPECT_EQ(contents(table), "row one\n");
  const std::string s = contents(bar);
  // start, cleared for the row, redrawn, complete at the end.
  EXPECT_EQ(count(s, "\r\033[K"), 4u);
  EXPECT_EQ(count(s, "0/2 logs"), 2u);
  std::fclose(bar);
  std::fclose(table);
}

TEST(Progress, GivenOffModeWhenAJobRunsThenNothingIsWritten) {
  std::FILE* f = std::tmpfile();
  std::FILE* table = std::tmpfile();
  {
    Progress p(ProgressMode::kOff, "suite", f, 0.0);
    p.stage("runs", 10, "runs");
    for (int i = 0; i < 10; ++i) p.step();
    p.print(table, "still printed");
  }
  EXPECT_EQ(contents(f), "");
  EXPECT_EQ(contents(table), "still printed\n");
  EXPECT_EQ(progress_mode(true), ProgressMode::kOff);
  std::fclose(f);
  std::fclose(table);
}

}  // namespace
}  // namespace armtwin::experiments
