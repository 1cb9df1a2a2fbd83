// Usage errors of the command line as a user meets them: an unknown option, a missing or
// malformed argument, a file that is not there, no or an unknown command. Each is bad input like
// any other: exit 2 with CLI11's message naming what was wrong; --help and --version exit 0.
#include "tests/experiments/cli/bad_input.hpp"

namespace armtwin::test {
namespace {

const std::string kScenario =
    "[scenario]\nname = \"a\"\n[truth]\nscene = \"arm\"\n[motion]\nkind = \"hold\"\n"
    "duration = \"1 s\"\n";

const BadInputCase kCases[] = {
    {.name = "UnknownOption",
     .files = {{"a.toml", kScenario}},
     .args = {"run", "{dir}/a.toml", "--bogus", "-o", "{dir}/out"},
     .words = {"--bogus"},
     .absent = {"out"}},
    {.name = "MissingRequiredArgument",
     .args = {"run"},
     .words = {"scenario is required"}},
    {.name = "OptionWithoutItsValue",
     .files = {{"a.toml", kScenario}},
     .args = {"run", "{dir}/a.toml", "--series-every"},
     .words = {"--series-every"}},
    {.name = "ValueThatIsNotANumber",
     .files = {{"a.toml", kScenario}},
     .args = {"run", "{dir}/a.toml", "--series-every", "ten", "-o", "{dir}/out"},
     .words = {"--series-every", "ten"},
     .absent = {"out"}},
    {.name = "ValueOutsideItsCheck",
     .files = {{"a.toml", kScenario}},
     .args = {"run", "{dir}/a.toml", "--series-every", "0", "-o", "{dir}/out"},
     .words = {"--series-every"},
     .absent = {"out"}},
    {.name = "FileThatDoesNotExist",
     .args = {"run", "{dir}/nope.toml"},
     .words = {"nope.toml"}},
    {.name = "ChoiceNotAmongTheChoices",
     .args = {"scene", "--kind", "leg"},
     .words = {"--kind", "leg"}},
    {.name = "UnknownCommand",
     .args = {"rnu"},
     .words = {"unknown command 'rnu'"}},
    {.name = "NoCommand",
     .args = {},
     .words = {"subcommand"}},
    {.name = "UpdateBaselineWithoutBaseline",
     .args = {"gates", "{dir}/g.toml", "--update-baseline"},
     .words = {"--update-baseline requires --baseline"}},
    {.name = "HelpExitsZero",
     .args = {"run", "--help"},
     .exit_code = 0,
     .words = {"Usage:", "--quiet", "--json"}},
    {.name = "VersionExitsZero",
     .args = {"--version"},
     .exit_code = 0,
     .words = {"armtwin ", " (git "}},
};

TEST_P(BadInput, GivenAUsageErrorWhenArmtwinParsesItThenExit2NamingIt) {
  check_bad_input(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Usage, BadInput, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace armtwin::test
