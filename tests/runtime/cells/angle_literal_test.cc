// angle_between(u, v) <= c as containment decides it (docs/semantics.md 3, lang/lower_cond.cc:
// the constraint as written or its equivalent form over u . v): on the UR5 and Panda specs,
//  - an inside verdict is never contradicted by the angle as written, sampled in the box;
//  - the decomposition proves at least as many cells inside as the same task written with
//    the dot product, dot(u, v) >= cos(c) * norm(u) * norm(v).

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ir/units.h"
#include "lang/compiler.h"
#include "runtime/cells/containment.h"
#include "runtime/cells/decompose.h"
#include "runtime/eval/tape_eval.h"

namespace lc::runtime {
namespace {

std::string specPath(const std::string& name) {
  return std::string(LC_SOURCE_DIR) + "/specs/" + name;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The spec `name` compiled with `sets`; with `dot_form`, its angle_between literal `angle`
/// replaced by the same constraint over the dot product.
lang::CompileResult compile(const std::string& name, const std::string& angle, bool dot_form,
                            std::vector<std::string> sets = {}) {
  lang::CompileOptions options;
  for (std::string& s : sets) options.overrides.push_back({std::move(s)});
  std::string text = readFile(specPath(name));
  if (dot_form) {
    const std::string u = angle.substr(14, angle.find(", [") - 14);  // angle_between(u, v)
    const std::string dot = "dot(" + u + ", [0, 0, -1]) >= cos(cone) * norm(" + u + ")";
    const std::size_t at = text.find(angle);
    EXPECT_NE(at, std::string::npos) << name;
    if (at != std::string::npos) text.replace(at, angle.size(), dot);
  }
  return lang::compileSpecText(specPath(name), text, options);
}

const Formula::Node* angleLiteral(const CompiledSpec& spec) {
  for (const Formula::Node& n : spec.task.nodes) {
    if (n.kind == Formula::Kind::kLiteral && n.text.find("angle_between") != std::string::npos)
      return &n;
  }
  return nullptr;
}

struct Case {
  const char* spec;
  const char* angle;  ///< the literal as the spec writes it
  /// A random configuration (deg) with the tool within about 50 deg of straight down.
  std::vector<double> (*near_down)(std::mt19937* rng);
};

double uniform(std::mt19937* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

const Case kCases[] = {
    {"ur5_pick.lc", "angle_between(axis(tool, 3), [0, 0, -1]) <= cone",
     [](std::mt19937* rng) {
       const double q2 = uniform(rng, -170, -10), q3 = uniform(rng, 10, 150);
       return std::vector<double>{q2, q3, -90 - q2 - q3 + uniform(rng, -50, 50),
                                  -90 + uniform(rng, -50, 50)};
     }},
    {"panda_reach.lc", "angle_between(axis(hand, 3), [0, 0, -1]) <= cone",
     [](std::mt19937* rng) {
       const double q2 = uniform(rng, -90, 90), q4 = uniform(rng, -160, -10);
       return std::vector<double>{uniform(rng, -90, 90), q2, q4, q2 - q4 + uniform(rng, -40, 40)};
     }},
};

TEST(AngleLiteral, InsideVerdictsHoldAtEverySampledPoint) {
  for (const Case& c : kCases) {
    const lang::CompileResult r = compile(c.spec, c.angle, false);
    ASSERT_TRUE(r.ok()) << c.spec;
    const CompiledSpec& spec = r.spec;
    const Formula::Node* lit = angleLiteral(spec);
    ASSERT_NE(lit, nullptr);
    bool alternative = false;
    for (const Formula::Node& n : spec.task.nodes) alternative = alternative || n.alternative;
    ASSERT_TRUE(alternative) << "the literal is decided in its equivalent form too";
    ContainmentEngine engine(spec, ContainmentOptions{});
    ValueEvaluator value(spec.tape);
    std::vector<double> out(spec.tape.outputs.size()), x(spec.joints.size());
    std::vector<Interval> box(spec.joints.size());
    std::mt19937 rng(28);
    int inside = 0, not_inside = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const std::vector<double> centre = c.near_down(&rng);
      for (std::size_t j = 0; j < box.size(); ++j) {
        const double half = uniform(&rng, 0.5, 8);
        const double lo = std::max(centre[j] - half, degrees(spec.joints[j].lo));
        const double hi = std::min(centre[j] + half, degrees(spec.joints[j].hi));
        box[j] = Interval(radians(std::min(lo, hi)), radians(std::max(lo, hi)));
      }
      const ContainmentVerdict v = engine.classify(spec.task, box);
      if (v.status != CellStatus::kInside) {  // outside, mixed or unknown
        ++not_inside;
        continue;
      }
      ++inside;
      for (int s = 0; s < 2000; ++s) {
        for (std::size_t j = 0; j < x.size(); ++j) x[j] = uniform(&rng, box[j].lo, box[j].hi);
        value.eval(x, out);
        ASSERT_LE(out[lit->output], 0) << c.spec << " box " << trial << " sample " << s;
      }
    }
    // Both verdicts occur, so the test can fail either way.
    EXPECT_GT(inside, 20) << c.spec;
    EXPECT_GT(not_inside, 20) << c.spec;
  }
}

uint64_t insideCells(const CompiledSpec& spec) {
  RunControl control;
  control.threads = 2;
  CellTable table;
  DecomposeStats stats;
  EXPECT_TRUE(decompose(spec, DecomposeOptions{}, control, &table, &stats).ok());
  return stats.inside;
}

TEST(AngleLiteral, ProvesAtLeastAsManyCellsAsTheDotProductForm) {
  for (const Case& c : kCases) {
    const lang::CompileResult angle = compile(c.spec, c.angle, false, {"n_d=18", "cone=60deg"});
    const lang::CompileResult dot = compile(c.spec, c.angle, true, {"n_d=18", "cone=60deg"});
    ASSERT_TRUE(angle.ok() && dot.ok()) << c.spec;
    ASSERT_EQ(angleLiteral(dot.spec), nullptr);
    const uint64_t by_angle = insideCells(angle.spec), by_dot = insideCells(dot.spec);
    EXPECT_GT(by_dot, 0u) << c.spec;
    EXPECT_GE(by_angle, by_dot) << c.spec;
  }
}

}  // namespace
}  // namespace lc::runtime
