// Robot files as lcrun reads them from a spec, generated at test time: files too deep or too
// large for the parsers, files that are no robot model at all (never quoted), and
// --robot-root, which confines the robot path (symlinks followed).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

namespace fs = std::filesystem;

const char* const kOneJointSpec =
    "robot arm = \"arm.urdf\"\n"
    "joints 1..1\n"
    "task {\n  q[1] >= 0deg\n}\n"
    "grid { n_d = 8 }\n";

/// A URDF chain of `joints` revolute joints (links l0 .. l<joints>), each with the limits
/// `lower`..`upper` (text as written); `extra` goes inside <robot> after the chain.
std::string chainUrdf(int joints, const std::string& lower = "-1", const std::string& upper = "1",
                      const std::string& extra = "") {
  std::string s = "<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n  <link name=\"l0\"/>\n";
  for (int i = 1; i <= joints; ++i) {
    const std::string n = std::to_string(i);
    s += "  <link name=\"l" + n + "\"/>\n  <joint name=\"j" + n +
         "\" type=\"revolute\">"
         "<parent link=\"l" +
         std::to_string(i - 1) + "\"/><child link=\"l" + n +
         "\"/>"
         "<origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/><limit lower=\"" +
         lower + "\" upper=\"" + upper + "\" effort=\"1\" velocity=\"1\"/></joint>\n";
  }
  return s + extra + "</robot>\n";
}

ProcessResult checkIn(const TempDir& dir, const std::string& urdf,
                      const std::vector<std::string>& more = {}) {
  writeFile(dir.path() / "arm.urdf", urdf);
  writeFile(dir.path() / "s.lc", kOneJointSpec);
  std::vector<std::string> args = {"check", (dir.path() / "s.lc").string()};
  args.insert(args.end(), more.begin(), more.end());
  return runLcrun(args, dir.path());
}

TEST(UrdfE2e, FiftyThousandNestedElementsAreRefusedNotACrash) {
  TempDir dir("urdf_deep");
  std::string gazebo = "  <gazebo>\n";
  for (int i = 0; i < 50000; ++i) gazebo += "<g>";
  for (int i = 0; i < 50000; ++i) gazebo += "</g>";
  const ProcessResult r = checkIn(dir, chainUrdf(1, "-1", "1", gazebo + "\n  </gazebo>\n"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("arm.urdf:7:763: error: elements nest deeper than 256 levels here"),
            std::string::npos)
      << r.err;
}

/// A chain of 100,000 links (one revolute joint, the rest fixed) loads in linear time: the
/// loader's closed-chain check once walked up from every link (10,000 links 10.5 s). Run by
/// tests/robot_scale.cmake under a ctest TIMEOUT (DISABLED_ here: not twice, not without it).
TEST(UrdfE2e, DISABLED_HundredThousandLinkChainLoads) {
  TempDir dir("urdf_chain");
  std::string urdf = chainUrdf(1);
  std::string links;
  for (int i = 2; i <= 100000; ++i) {
    const std::string n = std::to_string(i);
    links += "  <link name=\"l" + n + "\"/><joint name=\"f" + n +
             "\" type=\"fixed\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" +
             n +
             "\"/>"
             "<origin xyz=\"0 0 0.001\"/></joint>\n";
  }
  urdf.insert(urdf.rfind("</robot>"), links);
  const ProcessResult r = checkIn(dir, urdf);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("joints   1: j1"), std::string::npos) << r.out;
}

/// One joint limit for robot YAMLs and URDFs, refused before anything runs: 127 URDF joints
/// once ran and wrote a recovery.lcrec that lcrun then called corrupted.
TEST(UrdfE2e, MoreThan64JointsAreRefusedBeforeRunning) {
  TempDir dir("urdf_joints");
  const ProcessResult r = checkIn(dir, chainUrdf(127));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("arm.urdf:133:3: error: the chain from 'l0' to 'l127' has 127 joints; "
                       "lcrun handles at most 64 (joint 'j65' is moving joint 65)"),
            std::string::npos)
      << r.err;
}

/// Limits of +-1e308 once made the lattice convert a double to int32 out of range (UB).
TEST(UrdfE2e, HugeLimitsNameTheJoint) {
  TempDir dir("urdf_limits");
  for (const char* limit : {"1e308", "9e8"}) {
    const ProcessResult r = checkIn(dir, chainUrdf(1, std::string("-") + limit, limit));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("arm.urdf:5:3: error: the limits of joint 'j1' ("), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("rad) are too wide: lcrun takes joint limits within +-100 turns"),
              std::string::npos)
        << r.err;
  }
}

TEST(RobotFileE2e, AFileThatIsNoRobotModelIsNotQuoted) {
  TempDir dir("robot_not_robot");
  writeFile(dir.path() / "secret.yaml", "password: hunter2\ntoken: s3cr3t\n");
  writeFile(dir.path() / "environ.yaml", std::string("HOME=/root\0SECRET=s3cr3t\0", 25));
  writeFile(dir.path() / "notes.urdf", "password hunter2\ntoken s3cr3t\n");
  for (const char* file : {"secret.yaml", "environ.yaml", "notes.urdf"}) {
    SCOPED_TRACE(file);
    writeFile(dir.path() / "s.lc", std::string("robot arm = \"") + file +
                                       "\"\njoints 1..1\n"
                                       "task {\n  q[1] >= 0deg\n}\n");
    const ProcessResult r = runLcrun({"check", (dir.path() / "s.lc").string()}, dir.path());
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("error: robot model '" + (dir.path() / file).string() + "' is not a"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("s3cr3t"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("hunter2"), std::string::npos) << r.err;
  }
}

/// --robot-root on every command that compiles a spec: a robot path that resolves outside the
/// folder (here through a symlink inside it) is refused at the robot item.
TEST(RobotFileE2e, RobotRootRefusesPathsThatResolveOutsideIt) {
  TempDir dir("robot_root");
  writeFile(dir.path() / "outside" / "arm.urdf", chainUrdf(1));
  writeFile(dir.path() / "root" / "arm.urdf", chainUrdf(1));
  fs::create_symlink(dir.path() / "outside" / "arm.urdf", dir.path() / "root" / "link.urdf");
  const std::string root = (dir.path() / "root").string();
  const std::string out = (dir.path() / "out").string();
  for (const char* robot : {"link.urdf", "../outside/arm.urdf", "missing/../../outside/x.urdf"}) {
    SCOPED_TRACE(robot);
    const std::string spec = (dir.path() / "root" / "s.lc").string();
    writeFile(spec, std::string("robot arm = \"") + robot +
                        "\"\njoints 1..1\n"
                        "task {\n  q[1] >= 0deg\n}\ngrid { n_d = 8 }\n");
    const std::vector<std::vector<std::string>> commands = {{"check", spec},
                                                            {"eval", spec, "--at", "10"},
                                                            {"run", spec, "--out", out},
                                                            {"decompose", spec, "--out", out},
                                                            {"recover", spec, "--out", out}};
    for (std::vector<std::string> args : commands) {
      args.insert(args.end(), {"--robot-root", root});
      const ProcessResult r = runLcrun(args, dir.path());
      EXPECT_EQ(r.exit_code, 1) << args[0] << ": " << r.err;
      EXPECT_NE(r.err.find(spec + ":1:13: error: robot model '" + robot +
                           "' may not be read: it is outside the robot root '" + root + "'"),
                std::string::npos)
          << args[0] << ": " << r.err;
    }
  }
  writeFile(dir.path() / "root" / "s.lc",
            "robot arm = \"arm.urdf\"\njoints 1..1\n"
            "task {\n  q[1] >= 0deg\n}\n");
  const ProcessResult ok = runLcrun(
      {"check", (dir.path() / "root" / "s.lc").string(), "--robot-root", root}, dir.path());
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

}  // namespace
}  // namespace lc::testing
