// Bad scenario files through `armtwin check` and `armtwin run`: each is a clear error naming the
// file, line and key with exit 2, or a correct result; never a silent wrong one.
#include "tests/experiments/cli/bad_input.hpp"

namespace armtwin::test {
namespace {

const char* const kHold = R"([scenario]
name = "rest"
seed = 1
[truth]
scene = "arm"
[motion]
kind = "hold"
)";

const BadInputCase kCases[] = {
    {.name = "ElbowBeyondItsLimit",
     .files = {{"bad.toml", std::string(kHold) + "duration = \"2 s\"\n[motion.joints]\n"
                                                 "elbow_flexion = \"150 deg\"\n"}},
     .args = {"check", "{dir}/bad.toml"},
     .exit_code = 2,
     .words = {"bad.toml:10:", "motion.joints.elbow_flexion"}},
};

TEST_P(BadInput, GivenABadScenarioWhenArmtwinReadsItThenAClearErrorAndExitCode) {
  check_bad_input(GetParam());
}
INSTANTIATE_TEST_SUITE_P(Scenario, BadInput, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace armtwin::test
