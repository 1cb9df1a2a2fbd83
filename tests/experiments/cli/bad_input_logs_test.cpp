// Bad logs, URDFs, gates files and options: each is a clear error naming the
// file, line and key with exit 2, or a correct result; never a silent wrong one.
#include "tests/experiments/cli/bad_input.hpp"

namespace armtwin::test {
namespace {

const BadInputCase kCases[] = {
    {.name = "LogGainNotANumber",
     .args = {"log", "{data}/02_undisturbed_slow_rotation_B.csv", "--kp", "nan"},
     .exit_code = 2,
     .words = {"--kp: a finite gain >= 0 is needed"}},
};

TEST_P(BadInput, GivenABadLogUrdfOrGateWhenArmtwinReadsItThenAClearErrorAndExitCode) {
  check_bad_input(GetParam());
}
INSTANTIATE_TEST_SUITE_P(Logs, BadInput, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace armtwin::test
