#include "lang/robot_model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>

namespace lc::lang {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Writes `yaml` to a temporary file, loads it, and keeps the rendered diagnostics.
struct Loaded {
  bool ok = false;
  RobotModel model;
  std::string path;
  std::string rendered;
  DiagnosticEngine diags;
  SourceFile source{"", ""};
};

std::unique_ptr<Loaded> loadText(const std::string& yaml, const std::string& name = "r.yaml") {
  auto out = std::make_unique<Loaded>();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("lc_robot_model_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  out->path = (dir / name).string();
  std::ofstream(out->path, std::ios::binary) << yaml;
  out->ok = loadRobotModel(out->path, &out->source, out->diags, &out->model);
  out->rendered = renderAll(out->diags);
  return out;
}

const std::string kJoint2 = "  - { name: j2, d: 0, a: 800, alpha: 0, min: -180, max: 180 }\n";
const std::string kHead = "name: arm\nunits: { length: mm, angle: deg }\nconvention: standard_dh\n";

/// A valid two-joint arm whose first joint line is `joint1` (line 5 of the file).
std::string armWith(const std::string& joint1) { return kHead + "joints:\n" + joint1 + kJoint2; }

/// The first diagnostic's header without the file path: "line:col: error: message".
std::string firstError(const Loaded& l) {
  EXPECT_FALSE(l.ok);
  EXPECT_TRUE(l.diags.hasErrors()) << l.rendered;
  if (l.diags.all().empty()) return "";
  const std::string r = renderDiagnostic(l.diags.all()[0]);
  const std::string head = r.substr(0, r.find('\n'));
  if (head.rfind(l.path + ":", 0) == 0) return head.substr(l.path.size() + 1);
  return head;
}

TEST(RobotModel, LoadsThePumaAndConvertsToRadians) {
  DiagnosticEngine diags;
  SourceFile src("", "");
  RobotModel m;
  ASSERT_TRUE(
      loadRobotModel(std::string(LC_SOURCE_DIR) + "/specs/robots/puma560.yaml", &src, diags, &m))
      << renderAll(diags);
  EXPECT_EQ(m.name, "puma560");
  EXPECT_EQ(m.convention, DhConvention::kStandard);
  ASSERT_EQ(m.joints.size(), 6u);
  EXPECT_EQ(m.joints[1].name, "shoulder");
  EXPECT_DOUBLE_EQ(m.joints[0].d, 660.4);
  EXPECT_DOUBLE_EQ(m.joints[1].a, 432);
  EXPECT_DOUBLE_EQ(m.joints[0].alpha, 90 * kDeg);
  EXPECT_DOUBLE_EQ(m.joints[2].alpha, -90 * kDeg);
  EXPECT_DOUBLE_EQ(m.joints[1].min, -225 * kDeg);
  EXPECT_DOUBLE_EQ(m.joints[5].max, 266 * kDeg);
  EXPECT_EQ(m.joints[3].theta_offset, 0);
  EXPECT_FALSE(diags.hasErrors());
}

TEST(RobotModel, LoadsThePlanarTestArms) {
  for (const auto& [file, n] : {std::pair{"planar2r", 2u}, std::pair{"planar3r", 3u}}) {
    DiagnosticEngine diags;
    SourceFile src("", "");
    RobotModel m;
    ASSERT_TRUE(loadRobotModel(std::string(LC_SOURCE_DIR) + "/specs/robots/" + file + ".yaml", &src,
                               diags, &m))
        << renderAll(diags);
    EXPECT_EQ(m.name, file);
    ASSERT_EQ(m.joints.size(), n);
    EXPECT_DOUBLE_EQ(m.joints[0].a, 1000);
    EXPECT_DOUBLE_EQ(m.joints[1].a, 800);
    EXPECT_DOUBLE_EQ(m.joints[0].min, -std::numbers::pi);
  }
}

TEST(RobotModel, MetresRadiansModifiedAndOffset) {
  const auto l = loadText(
      "name: m\nunits: { length: m, angle: rad }\nconvention: modified_dh\njoints:\n"
      "  - name: a\n    d: 0.5\n    a: 1.25\n    alpha: 1.5\n    min: -3\n    max: 3\n"
      "    offset: 0.25\n");
  ASSERT_TRUE(l->ok) << l->rendered;
  EXPECT_EQ(l->model.convention, DhConvention::kModified);
  EXPECT_DOUBLE_EQ(l->model.joints[0].d, 500);
  EXPECT_DOUBLE_EQ(l->model.joints[0].a, 1250);
  EXPECT_DOUBLE_EQ(l->model.joints[0].alpha, 1.5);
  EXPECT_DOUBLE_EQ(l->model.joints[0].theta_offset, 0.25);
  EXPECT_DOUBLE_EQ(l->model.joints[0].min, -3);
  EXPECT_EQ(l->model.path, l->path);
}

TEST(RobotModel, AcceptsNumberForms) {
  const auto l = loadText(
      armWith("  - { name: j1, d: +1e3, a: .5, alpha: -0, min: -180.0, max: 180, offset: 5. }\n"));
  ASSERT_TRUE(l->ok) << l->rendered;
  EXPECT_DOUBLE_EQ(l->model.joints[0].d, 1000);
  EXPECT_DOUBLE_EQ(l->model.joints[0].a, 0.5);
  EXPECT_DOUBLE_EQ(l->model.joints[0].theta_offset, 5 * kDeg);
}

/// `continuous: true` (docs/semantics.md 3): no min/max, the joint spans one turn -180..180.
TEST(RobotModel, ContinuousJointHasOneTurnAndNoLimits) {
  const auto l = loadText(armWith("  - { name: j1, d: 0, a: 1000, alpha: 0, continuous: true }\n"));
  ASSERT_TRUE(l->ok) << l->rendered;
  ASSERT_EQ(l->model.joints.size(), 2u);
  EXPECT_TRUE(l->model.joints[0].continuous);
  EXPECT_DOUBLE_EQ(l->model.joints[0].min, -std::numbers::pi);
  EXPECT_DOUBLE_EQ(l->model.joints[0].max, std::numbers::pi);
  EXPECT_FALSE(l->model.joints[1].continuous);
  EXPECT_DOUBLE_EQ(l->model.joints[1].max, 180 * kDeg);
  const auto f =
      loadText(armWith("  - { name: j1, d: 0, a: 1, alpha: 0, continuous: false, "
                       "min: -10, max: 10 }\n"));
  ASSERT_TRUE(f->ok) << f->rendered;
  EXPECT_FALSE(f->model.joints[0].continuous);
  EXPECT_DOUBLE_EQ(f->model.joints[0].min, -10 * kDeg);
}

TEST(RobotModel, EqualLimitsAreAllowed) {
  const auto l = loadText(armWith("  - { name: j1, d: 0, a: 1, alpha: 0, min: 10, max: 10 }\n"));
  EXPECT_TRUE(l->ok) << l->rendered;
}

TEST(RobotModel, LoadsFromTextInMemory) {
  DiagnosticEngine diags;
  const SourceFile src("mem.yaml", kHead + "joints: []\n");
  RobotModel m;
  EXPECT_FALSE(loadRobotModelText(src, diags, &m));
  EXPECT_EQ(m.path, "mem.yaml");
  EXPECT_EQ(renderAll(diags),
            "mem.yaml:4:9: error: robot model has no joints\n"
            "    4 | joints: []\n"
            "      |         ^\n"
            "1 error generated\n");
}

TEST(RobotModel, FileNotFound) {
  DiagnosticEngine diags;
  SourceFile src("", "");
  RobotModel m;
  EXPECT_FALSE(loadRobotModel("/nonexistent/robot.yaml", &src, diags, &m));
  EXPECT_EQ(renderAll(diags),
            "error: cannot open robot model '/nonexistent/robot.yaml'\n1 error generated\n");
}

// ---- bad input: each case pins the exact message and line:col ----

struct BadCase {
  const char* what;
  std::string yaml;
  std::string expected;  ///< "line:col: error: message"
};

/// A file that is no robot YAML at all may be any file a spec names: one error without a
/// location (so no line of it is rendered) that says what the file is not.
TEST(RobotModel, AFileThatIsNoRobotYamlIsNotQuoted) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"- a\n- b\n", "this file is a list"},
      {"secret: hunter2\n", "this file is a mapping without any of them"},
      {"hunter2\n", "this file is a single value"},
      {"a: [hunter2\n", "it is not YAML"},
      {std::string("HOME=/\0hunter2", 15),
       "it is not a text file (a NUL byte at line 1, column 7)"},
      {"hunter2 \xff\n", "it is not a text file (a byte that is not UTF-8 text at line 1"},
      {"<robot name='hunter2'/>\n", "is XML, not a robot YAML"},
      {"<robot xmlns:xacro='x'/>\n", "is a xacro file: run xacro first"},
  };
  for (const auto& [text, says] : cases) {
    SCOPED_TRACE(says);
    const auto l = loadText(text);
    EXPECT_FALSE(l->ok);
    ASSERT_FALSE(l->diags.all().empty());
    if (says.find("xacro") == std::string::npos) {
      EXPECT_EQ(l->diags.all()[0].file, nullptr);
    }
    EXPECT_NE(l->rendered.find("robot model '" + l->path + "' "), std::string::npos) << l->rendered;
    EXPECT_NE(l->rendered.find(says), std::string::npos) << l->rendered;
    if (says.find("xacro") == std::string::npos) {
      EXPECT_EQ(l->rendered.find("hunter2"), std::string::npos) << l->rendered;
    }
  }
}

class BadRobotYaml : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadRobotYaml, ReportsLocatedError) {
  const auto l = loadText(GetParam().yaml);
  EXPECT_EQ(firstError(*l), GetParam().expected) << l->rendered;
  if (getenv("SHOW")) std::cout << l->rendered;
}

const BadCase kBadCases[] = {
    {"empty file", "",
     "1:1: error: robot model is empty (expected keys name, units, "
     "convention and joints)"},
    {"only a comment", "# nothing\n",
     "1:1: error: robot model is empty (expected keys name, "
     "units, convention and joints)"},
    {"limits too wide", armWith("  - { name: j1, d: 0, a: 1000, alpha: 0, min: -9e8, max: 9e8 }\n"),
     "5:47: error: the limits of joint 'j1' (-1.5708e+07 .. 1.5708e+07 rad) are too wide: lcrun "
     "takes joint limits within +-100 turns (+-628.319 rad)"},
    {"unclosed flow map", kHead + "joints:\n  - { name: j1, d: 0\n",
     "6:1: error: invalid YAML: end of map flow not found"},
    {"bad indentation", "name: arm\n units: 3\n", "2:7: error: invalid YAML: illegal map value"},
    {"tab indentation", "name: arm\njoints:\n\t- a\n",
     "3:2: error: invalid YAML: illegal block entry"},
    {"undefined alias", "name: *x\n",
     "1:7: error: invalid YAML: the referenced anchor is not defined"},
    {"missing name",
     "units: { length: mm, angle: deg }\nconvention: standard_dh\njoints:\n" + kJoint2,
     "1:1: error: missing key 'name' in robot model"},
    {"missing joints", kHead, "1:1: error: missing key 'joints' in robot model"},
    {"missing units", "name: arm\nconvention: standard_dh\njoints:\n" + kJoint2,
     "1:1: error: missing key 'units' in robot model"},
    {"missing angle unit",
     "name: arm\nunits: { length: mm }\nconvention: standard_dh\njoints:\n" + kJoint2,
     "2:8: error: missing key 'angle' in units"},
    {"missing alpha", armWith("  - { name: j1, d: 0, a: 1000, min: -180, max: 180 }\n"),
     "5:5: error: missing key 'alpha' in joint 1 'j1'"},
    {"continuous with min",
     armWith("  - { name: j1, d: 0, a: 1000, alpha: 0, continuous: true, min: -90 }\n"),
     "5:65: error: key 'min' of joint 1 'j1' is not allowed: the joint is continuous (it turns "
     "freely; its lattice spans one turn and wraps around, docs/semantics.md section 3); remove "
     "'min', or drop 'continuous: true' to give it limits"},
    {"continuous not a boolean",
     armWith("  - { name: j1, d: 0, a: 1000, alpha: 0, continuous: yes }\n"),
     "5:54: error: key 'continuous' of joint 1 'j1' must be true or false, got 'yes'"},
    {"continuous false needs limits",
     armWith("  - { name: j1, d: 0, a: 1000, alpha: 0, continuous: false }\n"),
     "5:5: error: missing key 'min' in joint 1 'j1'"},
    {"missing joint name", armWith("  - { d: 0, a: 1000, alpha: 0, min: -180, max: 180 }\n"),
     "5:5: error: missing key 'name' in joint 1"},
    {"block-style missing max",
     kHead + "joints:\n  - name: j1\n    d: 0\n    a: 1\n    alpha: 0\n    min: 0\n",
     "5:5: error: missing key 'max' in joint 1 'j1'"},
    {"wrong type d", armWith("  - { name: j1, d: abc, a: 1000, alpha: 0, min: -180, max: 180 }\n"),
     "5:20: error: key 'd' of joint 1 'j1' must be a number, got 'abc'"},
    {"quoted number",
     armWith("  - { name: j1, d: \"12\", a: 1000, alpha: 0, min: -180, max: 180 }\n"),
     "5:20: error: key 'd' of joint 1 'j1' must be a number, got the string '12'"},
    {"empty value", armWith("  - { name: j1, d: 0, a: 1000, alpha: , min: -180, max: 180 }\n"),
     "5:32: error: key 'alpha' of joint 1 'j1' must be a number, got an empty value"},
    {"list as number",
     armWith("  - { name: j1, d: [1, 2], a: 1000, alpha: 0, min: -180, max: 180 }\n"),
     "5:20: error: key 'd' of joint 1 'j1' must be a number, got a list"},
    {"trailing junk",
     armWith("  - { name: j1, d: 12mm, a: 1000, alpha: 0, min: -180, max: 180 }\n"),
     "5:20: error: key 'd' of joint 1 'j1' must be a number, got '12mm'"},
    {"infinite", armWith("  - { name: j1, d: 0, a: 1000, alpha: 0, min: -.inf, max: 180 }\n"),
     "5:47: error: key 'min' of joint 1 'j1' must be finite, got '-.inf'"},
    {"nan", armWith("  - { name: j1, d: .nan, a: 1000, alpha: 0, min: -180, max: 180 }\n"),
     "5:20: error: key 'd' of joint 1 'j1' must be finite, got '.nan'"},
    {"overflow", armWith("  - { name: j1, d: 1e999, a: 1000, alpha: 0, min: -180, max: 180 }\n"),
     "5:20: error: key 'd' of joint 1 'j1' must be finite, got '1e999'"},
    {"inf spelt as C",
     armWith("  - { name: j1, d: inf, a: 1000, alpha: 0, min: -180, max: 180 }\n"),
     "5:20: error: key 'd' of joint 1 'j1' must be a number, got 'inf'"},
    {"unknown joint key",
     armWith("  - { name: j1, d: 0, a: 1000, alpah: 0, min: -180, max: 180 }\n"),
     "5:32: error: unknown key 'alpah' in joint 1 'j1'; did you mean 'alpha'?"},
    {"unknown top key", "nmae: arm\n" + kHead.substr(10) + "joints:\n" + kJoint2,
     "1:1: error: unknown key 'nmae' in robot model; did you mean 'name'?"},
    {"unknown key far from any",
     armWith("  - { name: j1, d: 0, a: 1, alpha: 0, min: 0, max: 1, "
             "velocity: 3 }\n"),
     "5:55: error: unknown key 'velocity' in joint 1 'j1' (expected name, d, a, alpha, min, "
     "max, offset or continuous)"},
    {"duplicate key",
     kHead + "joints:\n  - name: j1\n    d: 0\n    d: 1\n    a: 1\n    alpha: 0\n    min: 0\n"
             "    max: 1\n",
     "7:5: error: duplicate key 'd' in joint 1 'j1'"},
    {"unknown convention",
     "name: arm\nunits: { length: mm, angle: deg }\nconvention: standrd_dh\n"
     "joints:\n" +
         kJoint2,
     "3:13: error: unknown convention 'standrd_dh'; did you mean 'standard_dh'?"},
    {"convention far off",
     "name: arm\nunits: { length: mm, angle: deg }\nconvention: craig\n"
     "joints:\n" +
         kJoint2,
     "3:13: error: unknown convention 'craig' (expected standard_dh or modified_dh)"},
    {"unknown length unit",
     "name: arm\nunits: { length: inch, angle: deg }\n"
     "convention: standard_dh\njoints:\n" +
         kJoint2,
     "2:18: error: unknown length unit 'inch' (expected mm or m)"},
    {"misspelt angle unit",
     "name: arm\nunits: { length: mm, angle: degs }\n"
     "convention: standard_dh\njoints:\n" +
         kJoint2,
     "2:29: error: unknown angle unit 'degs'; did you mean 'deg'?"},
    {"units not a map", "name: arm\nunits: mm\nconvention: standard_dh\njoints:\n" + kJoint2,
     "2:8: error: key 'units' of robot model must be a mapping like { length: mm, angle: deg }, "
     "got 'mm'"},
    {"min greater than max",
     armWith("  - { name: j1, d: 0, a: 1000, alpha: 0, min: 170, max: 160 }\n"),
     "5:47: error: min (170) is greater than max (160) in joint 1 'j1'"},
    {"empty joints list", kHead + "joints: []\n", "4:9: error: robot model has no joints"},
    {"joints not a list", kHead + "joints: 3\n",
     "4:9: error: key 'joints' of robot model must be a list of joints, got '3'"},
    {"joints null", kHead + "joints:\n",
     "4:1: error: key 'joints' of robot model must be a list of joints, got an empty value"},
    {"joint not a map", kHead + "joints:\n  - 5\n" + kJoint2,
     "5:5: error: joint 1 must be a mapping with keys name, d, a, alpha, min, max, offset and "
     "continuous, got '5'"},
    {"duplicate joint names", kHead + "joints:\n" + kJoint2 + kJoint2,
     "6:13: error: duplicate joint name 'j2'"},
    {"name is a list", "name: [a, b]\n" + kHead.substr(10) + "joints:\n" + kJoint2,
     "1:7: error: key 'name' of robot model must be a name, got a list"},
    {"empty joint name", armWith("  - { name: '', d: 0, a: 1, alpha: 0, min: 0, max: 1 }\n"),
     "5:13: error: key 'name' of joint 1 must be a name, got the string ''"},
    {"map as key", armWith("  - { name: j1, {x: 1}: 0, d: 0, a: 1, alpha: 0, min: 0, max: 1 }\n"),
     "5:17: error: keys of joint 1 'j1' must be names, got a mapping"},
};

INSTANTIATE_TEST_SUITE_P(Cases, BadRobotYaml, ::testing::ValuesIn(kBadCases), [](const auto& p) {
  std::string n = p.param.what;
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
});

TEST(RobotModel, RendersYamlLineWithCaretAndNote) {
  const auto l = loadText(
      armWith("  - { name: j1, d: 0, a: 1000, alpha: 0, min: 170, max: 160 }\n"), "minmax.yaml");
  EXPECT_EQ(l->rendered,
            l->path +
                ":5:47: error: min (170) is greater than max (160) in joint 1 'j1'\n"
                "    5 |   - { name: j1, d: 0, a: 1000, alpha: 0, min: 170, max: 160 }\n"
                "      |                                               ^~~\n" +
                l->path +
                ":5:57: note: max given here\n"
                "    5 |   - { name: j1, d: 0, a: 1000, alpha: 0, min: 170, max: 160 }\n"
                "      |                                                         ^~~\n"
                "1 error generated\n");
}

TEST(RobotModel, ReportsEveryProblemNotJustTheFirst) {
  const auto l = loadText(
      "name: arm\nunits: { length: mm, angle: dgr }\nconvention: standard_dh\njoints:\n"
      "  - { name: j1, d: x, a: 1000, alpha: 0, min: 10, max: 0 }\n"
      "  - { name: j1, d: 0, a: 1000, alpha: 0, min: 0, max: 1, colour: red }\n");
  EXPECT_FALSE(l->ok);
  // dgr, x, min > max, colour (joint 2 is rejected for its key, so its name is not compared).
  EXPECT_EQ(l->diags.errorCount(), 4) << l->rendered;
}

TEST(RobotModel, MisspeltKeyIsNotAlsoReportedMissing) {
  const auto l =
      loadText(armWith("  - { name: j1, d: 0, a: 1000, alpah: 0, min: -180, max: 180 }\n"));
  EXPECT_FALSE(l->ok);
  EXPECT_EQ(l->diags.errorCount(), 1) << l->rendered;
}

TEST(RobotModel, HugeScalarsAreShortenedInMessages) {
  const auto l = loadText(armWith("  - { name: j1, d: " + std::string(5000, 'x') +
                                  ", a: 1, alpha: 0, min: 0, max: 1 }\n"));
  EXPECT_EQ(firstError(*l), "5:20: error: key 'd' of joint 1 'j1' must be a number, got '" +
                                std::string(40, 'x') + "...'");
}

TEST(RobotModel, DuplicateJointNameNotesTheFirst) {
  const auto l = loadText(kHead + "joints:\n" + kJoint2 + kJoint2);
  ASSERT_EQ(l->diags.all().size(), 1u);
  ASSERT_EQ(l->diags.all()[0].notes.size(), 1u);
  EXPECT_EQ(l->source.where(l->diags.all()[0].notes[0].range.begin), l->path + ":5:13");
}

TEST(RobotModel, DeepNestingIsAnErrorNotACrash) {
  const auto l = loadText("name: " + std::string(20000, '[') + "\n");
  EXPECT_FALSE(l->ok);
  EXPECT_TRUE(l->diags.hasErrors());
}

TEST(RobotModel, FailsEvenWhenTheErrorLimitIsReached) {
  DiagnosticEngine diags;
  diags.setErrorLimit(1);
  diags.error(nullptr, {}, "earlier");
  diags.error(nullptr, {}, "earlier still");  // the engine is now stopped
  const auto path = std::filesystem::temp_directory_path() / "lc_robot_limit.yaml";
  std::ofstream(path) << kHead + "joints: []\n";
  SourceFile src("", "");
  RobotModel m;
  EXPECT_FALSE(loadRobotModel(path.string(), &src, diags, &m));
}

}  // namespace
}  // namespace lc::lang
