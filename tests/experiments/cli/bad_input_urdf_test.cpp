// Bad URDFs, through `armtwin scene` and a scenario's [truth] urdf: each is a clear error naming
// the URDF, its line and the link or joint with exit 2, never a silent wrong model.
#include "tests/experiments/cli/bad_input.hpp"

#include <algorithm>
#include <functional>
#include <sstream>

namespace armtwin::test {
namespace {

using Files = std::vector<std::pair<std::string, std::string>>;

// ---- URDFs -----------------------------------------------------------------------------------
// The shipped arm with `from` replaced by `to` (both must be there once), as written by the case.
std::string arm_urdf() { return read_test_file(std::string(ARMTWIN_BAD_INPUT_MODELS) + "/arm.urdf"); }
std::string urdf_with(const std::string& from, const std::string& to) {
  std::string s = arm_urdf();
  const size_t at = s.find(from);
  if (at == std::string::npos || s.find(from, at + 1) != std::string::npos)
    throw std::logic_error("arm.urdf holds '" + from + "' not exactly once");
  return s.replace(at, from.size(), to);
}
// The line of arm.urdf on which `text` first appears.
int urdf_line(const std::string& text) {
  const std::string s = arm_urdf();
  const size_t at = s.find(text);
  if (at == std::string::npos) throw std::logic_error("arm.urdf lacks '" + text + "'");
  return 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<long>(at), '\n'));
}
std::string at_urdf_line(const std::string& text) {
  return "{dir}/a.urdf:" + std::to_string(urdf_line(text)) + ":";
}
Files urdf_file(const std::string& text) { return {{"a.urdf", text}}; }
const std::vector<std::string> kScene = {"scene", "--urdf", "{dir}/a.urdf", "-o", "{dir}/a.xml"};
const char* const kForearmMass = "<mass value=\"1.12\"/>";
const char* const kForearmInertia = "ixx=\"0.001070460\" iyy=\"0.006712512\" izz=\"0.006712512\"";
const char* const kWristOrigin = "<origin xyz=\"0.2555 0 0\" rpy=\"0 0 0\"/>";
const char* const kElbowLimit = "lower=\"0\" upper=\"2.4434609528\"";


const BadInputCase kCases[] = {
    // ---- URDFs: armtwin scene ----
    {.name = "UrdfForearmMassNegative",
     .files = urdf_file(urdf_with(kForearmMass, "<mass value=\"-1.12\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmMass), "link 'forearm'", "mass -1.12 kg", "[0.001, 50] kg"},
     .absent = {"a.xml"}},
    {.name = "UrdfHandMassNegativeIsNotDropped",
     .files = urdf_file(urdf_with("<mass value=\"0.42\"/>", "<mass value=\"-0.42\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line("<mass value=\"0.42\"/>"), "link 'hand'", "mass -0.42 kg"},
     .absent = {"a.xml"}},
    {.name = "UrdfHandMassZero",
     .files = urdf_file(urdf_with("<mass value=\"0.42\"/>", "<mass value=\"0\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line("<mass value=\"0.42\"/>"), "link 'hand'", "leave out <inertial>"}},
    {.name = "UrdfForearmMass1e300",
     .files = urdf_file(urdf_with(kForearmMass, "<mass value=\"1e300\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmMass), "link 'forearm'", "mass 1e+300 kg"}},
    {.name = "UrdfForearmMass500",
     .files = urdf_file(urdf_with(kForearmMass, "<mass value=\"500\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmMass), "link 'forearm'", "mass 500 kg"}},
    {.name = "UrdfForearmMassNan",
     .files = urdf_file(urdf_with(kForearmMass, "<mass value=\"nan\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmMass), "link 'forearm'", "<mass value=\"nan\">", "finite"}},
    {.name = "UrdfForearmMassInfinite",
     .files = urdf_file(urdf_with(kForearmMass, "<mass value=\"inf\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmMass), "link 'forearm'", "finite"}},
    {.name = "UrdfForearmMassOverflows",
     .files = urdf_file(urdf_with(kForearmMass, "<mass value=\"1e400\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmMass), "link 'forearm'", "out of range"}},
    {.name = "UrdfForearmMassText",
     .files = urdf_file(urdf_with(kForearmMass, "<mass value=\"heavy\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmMass), "'heavy' is not a number"}},
    {.name = "UrdfForearmInertiaZero",
     .files = urdf_file(urdf_with(kForearmInertia, "ixx=\"0\" iyy=\"0\" izz=\"0\"")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmInertia), "link 'forearm'", "not positive definite"}},
    {.name = "UrdfForearmInertiaNegative",
     .files = urdf_file(urdf_with("ixx=\"0.001070460\"", "ixx=\"-0.001070460\"")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmInertia), "link 'forearm'", "not positive definite"}},
    {.name = "UrdfForearmInertiaOffDiagonalTooLarge",
     .files = urdf_file(urdf_with(std::string(kForearmInertia) + " ixy=\"0\"",
                                  std::string(kForearmInertia) + " ixy=\"0.01\"")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmInertia), "link 'forearm'", "not positive definite"}},
    {.name = "UrdfForearmInertiaBreaksTriangleInequality",
     .files = urdf_file(urdf_with("ixx=\"0.001070460\"", "ixx=\"0.1\"")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmInertia), "link 'forearm'", "triangle inequality"}},
    // A flat plate (A + B = C) is a body.
    {.name = "UrdfForearmInertiaFlatPlateIsABody",
     .files = urdf_file(
         urdf_with(kForearmInertia, "ixx=\"0.001\" iyy=\"0.002\" izz=\"0.003\"")),
     .args = kScene,
     .exit_code = 0,
     .words = {"wrote {dir}/a.xml"}},
    {.name = "UrdfForearmGyrationRadiusOfMetres",
     .files = urdf_file(urdf_with(kForearmMass, "<mass value=\"0.001\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kForearmInertia), "link 'forearm'", "radii of gyration"}},
    {.name = "UrdfForearmCentreOfMassFar",
     .files = urdf_file(urdf_with("<origin xyz=\"0.109865 0 0\" rpy=\"0 0 0\"/>",
                                  "<origin xyz=\"5 0 0\" rpy=\"0 0 0\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line("<origin xyz=\"0.109865 0 0\""), "link 'forearm'", "centre of mass 5 m"}},
    {.name = "UrdfForearmCentreOfMassInfinite",
     .files = urdf_file(urdf_with("<origin xyz=\"0.109865 0 0\" rpy=\"0 0 0\"/>",
                                  "<origin xyz=\"inf 0 0\" rpy=\"0 0 0\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line("<origin xyz=\"0.109865 0 0\""), "<origin xyz=\"inf 0 0\">"}},
    {.name = "UrdfWristOriginNan",
     .files = urdf_file(urdf_with(kWristOrigin, "<origin xyz=\"nan 0 0\" rpy=\"0 0 0\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kWristOrigin), "joint 'wrist'", "finite"}},
    {.name = "UrdfWristOrigin1e300",
     .files = urdf_file(urdf_with(kWristOrigin, "<origin xyz=\"1e300 0 0\" rpy=\"0 0 0\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kWristOrigin), "joint 'wrist'", "origin 1e+300 m", "at most 1 m"}},
    {.name = "UrdfWristOriginTwoNumbers",
     .files = urdf_file(urdf_with(kWristOrigin, "<origin xyz=\"0.2555 0\" rpy=\"0 0 0\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kWristOrigin), "joint 'wrist'", "expected 3 numbers, found 2"}},
    {.name = "UrdfForearmShorterThan5cm",
     .files = urdf_file(urdf_with(kWristOrigin, "<origin xyz=\"0.03 0 0\" rpy=\"0 0 0\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf:" + std::to_string(urdf_line("<joint name=\"wrist\"")) + ":",
               "joint 'wrist'", "longer than 5 cm"}},
    {.name = "UrdfElbowOriginRpyNan",
     .files = urdf_file(urdf_with("<origin xyz=\"0.3255 0 0\" rpy=\"0 0 0\"/>",
                                  "<origin xyz=\"0.3255 0 0\" rpy=\"nan 0 0\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line("<origin xyz=\"0.3255 0 0\""), "joint 'elbow_flexion'", "rpy"}},
    {.name = "UrdfElbowLimitNan",
     .files = urdf_file(urdf_with(kElbowLimit, "lower=\"nan\" upper=\"2.4434609528\"")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kElbowLimit), "joint 'elbow_flexion'", "<limit lower=\"nan\">"}},
    {.name = "UrdfElbowLimitBeyondATurn",
     .files = urdf_file(urdf_with(kElbowLimit, "lower=\"0\" upper=\"1000\"")),
     .args = kScene,
     .exit_code = 2,
     .words = {at_urdf_line(kElbowLimit), "joint 'elbow_flexion'", "2 pi"}},
    {.name = "UrdfElbowLimitsSwapped",
     .files = urdf_file(urdf_with(kElbowLimit, "lower=\"2.4\" upper=\"0\"")),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf:" + std::to_string(urdf_line("<joint name=\"elbow_flexion\"")) + ":",
               "joint 'elbow_flexion'", "lower limit above upper limit"}},
    {.name = "UrdfElbowFixed",
     .files = urdf_file(urdf_with("<joint name=\"elbow_flexion\" type=\"revolute\">",
                                  "<joint name=\"elbow_flexion\" type=\"fixed\">")),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf:" + std::to_string(urdf_line("<joint name=\"elbow_flexion\"")) + ":",
               "joint 'elbow_flexion'", "not fixed"}},
    {.name = "UrdfForearmMassless",
     .files = urdf_file(urdf_with(
         "    <inertial>\n      <origin xyz=\"0.109865 0 0\" rpy=\"0 0 0\"/>\n      " +
             std::string(kForearmMass) + "\n      <inertia " + kForearmInertia +
             " ixy=\"0\" ixz=\"0\" iyz=\"0\"/>\n    </inertial>\n",
         "")),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf:" + std::to_string(urdf_line("<link name=\"forearm\"")) + ":",
               "link 'forearm'", "needs an <inertial>"}},
    {.name = "UrdfJointMovesOnlyMasslessLinks",
     .files = urdf_file(urdf_with("</robot>",
                                  "  <link name=\"tip\"/>\n  <joint name=\"finger\" "
                                  "type=\"continuous\"><parent link=\"hand\"/><child "
                                  "link=\"tip\"/><axis xyz=\"0 1 0\"/></joint>\n</robot>")),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf:" + std::to_string(urdf_line("</robot>") + 1) + ":",
               "joint 'finger'", "moves only massless links"}},
    {.name = "UrdfMissingJoint",
     .files = urdf_file(urdf_with("<joint name=\"elbow_flexion\"", "<joint name=\"elbow\"")),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf: missing required joint 'elbow_flexion'"}},
    {.name = "UrdfJointParentUnknown",
     .files = urdf_file(urdf_with("<parent link=\"forearm\"/>", "<parent link=\"forarm\"/>")),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf: not a valid URDF", "forarm"}},
    {.name = "UrdfNotWellFormed",
     .files = urdf_file(arm_urdf().substr(0, arm_urdf().find("<joint name=\"wrist\""))),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf:", "not well-formed XML"}},
    {.name = "UrdfNoRobot",
     .files = urdf_file("<?xml version=\"1.0\"?>\n<model name=\"x\"/>\n"),
     .args = kScene,
     .exit_code = 2,
     .words = {"{dir}/a.urdf: no <robot> element"}},
    // Through a scenario: the scenario's key and the URDF's line.
    {.name = "UrdfOfAScenarioForearmMassNegative",
     .files = {{"a.urdf", urdf_with(kForearmMass, "<mass value=\"-1.12\"/>")},
               {"s.toml",
                "[scenario]\nname = \"t\"\nseed = 1\n[truth]\nscene = \"arm\"\nurdf = "
                "\"{dir}/a.urdf\"\n[motion]\nkind = \"hold\"\nduration = \"2 s\"\n"}},
     .args = {"run", "{dir}/s.toml", "-o", "{dir}/out"},
     .exit_code = 2,
     .words = {"{dir}/s.toml:6:", "key 'truth.urdf'", at_urdf_line(kForearmMass),
               "link 'forearm'", "mass -1.12 kg"},
     .absent = {"out/metrics.json"}},
    // A name longer than the system's 255 bytes: the path lookup fails, and the reader says so.
    {.name = "UrdfOfAScenarioNameTooLong",
     .files = {{"s.toml", "[scenario]\nname = \"t\"\nseed = 1\n[truth]\nscene = \"arm\"\nurdf = \"" +
                              std::string(300, 's') +
                              "\"\n[motion]\nkind = \"hold\"\nduration = \"2 s\"\n"}},
     .args = {"check", "{dir}/s.toml"},
     .exit_code = 2,
     .words = {"{dir}/s.toml:6:", "key 'truth.urdf'", "no such file"}},
    {.name = "UrdfEndlessDevice",
     .args = {"scene", "--urdf", "/dev/zero", "-o", "{dir}/a.xml"},
     .exit_code = 2,
     .words = {"/dev/zero: not a regular file"},
     .absent = {"a.xml"}},
};

TEST_P(BadInput, GivenABadUrdfWhenArmtwinReadsItThenAClearErrorAndExitCode) {
  check_bad_input(GetParam());
}
INSTANTIATE_TEST_SUITE_P(Urdfs, BadInput, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace armtwin::test
