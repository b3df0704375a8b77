// --slice-joints: the command line's words (src/cli/decompose_options.h) resolved against the
// spec's task joints (src/pipeline/slice_joints.h).
#include "src/pipeline/slice_joints.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "src/cli/decompose_options.h"

namespace lc::cli {
namespace {

using runtime::JointSpec;

/// --slice-joints: robot joint numbers (1-based; here the task joints are robot joints 1, 2, 4)
/// or names, two different task joints; everything else refused with what the spec has.
TEST(SliceJoints, ByNumberOrName) {
  runtime::CompiledSpec spec;
  spec.source_path = "arm.lc";
  for (const auto& [name, robot] :
       {std::pair<const char*, int>{"waist", 0}, {"shoulder", 1}, {"wrist", 3}}) {
    spec.joints.push_back(JointSpec{name, robot, -M_PI, M_PI});
  }
  std::pair<int, int> axes;
  std::string error;
  ASSERT_TRUE(resolveSliceJoints(spec, sliceJointWords("4,1"), &axes, &error)) << error;
  EXPECT_EQ(axes, (std::pair<int, int>{0, 2}));
  ASSERT_TRUE(resolveSliceJoints(spec, sliceJointWords("shoulder, 4"), &axes, &error)) << error;
  EXPECT_EQ(axes, (std::pair<int, int>{1, 2}));
  const std::pair<const char*, const char*> bad[] = {
      {"3,1",
       "'3' is not a task joint of arm.lc (robot joint numbers are 1-based); its task "
       "joints: 1 (waist), 2 (shoulder), 4 (wrist)"},
      {"elbow,1", "'elbow' is not a task joint of arm.lc; its task joints"},
      {"2,shoulder", "names joint 2 (shoulder) twice"},
      {"2", "'2' is not two joints J1,J2"},
      {"1,2,4", "is not two joints"},
      {"1,", "is not two joints"},
  };
  for (const auto& [text, message] : bad) {
    error.clear();
    EXPECT_FALSE(resolveSliceJoints(spec, sliceJointWords(text), &axes, &error)) << text;
    EXPECT_NE(error.find(message), std::string::npos) << text << ": " << error;
    EXPECT_EQ(error.rfind("--slice-joints: ", 0), 0u) << error;
  }
  spec.joints.resize(1);
  EXPECT_FALSE(resolveSliceJoints(spec, sliceJointWords("1,2"), &axes, &error));
  EXPECT_NE(error.find("arm.lc has one task joint (1 (waist)); a slice needs two"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace lc::cli
