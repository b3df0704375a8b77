// `param p = max_over_q(e)` / `min_over_q(e)` in the front end: the request it hands to the
// solver (a tape of e over the task joints, the joint-limit box, the call's text and place),
// the second compile round that uses the answer, --set skipping the solver, chained computed
// params, and the mistakes (anywhere but a param's whole value, vector, time, no solver, a
// failed solve). The solver here is a stand-in; runtime/optim/extremum.h has its own tests.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lang/compiler.h"
#include "runtime/eval/tape_eval.h"
#include "tests/lang/compile_helpers.h"

namespace lc::lang {
namespace {

using testing::firstError;
using testing::joined;
using testing::messages;

const std::string kPlanar =
    "robot arm = \"robots/planar2r.yaml\"\n"
    "joints 1..2\n"
    "param goal = [300, 400, 0]\n";

/// Records every request; answers value = 1000 + 100 * (requests so far), at = box centre.
struct FakeSolver {
  std::vector<ExtremumRequest> requests;
  bool fail = false;
  ExtremumAnswer operator()(const ExtremumRequest& r) {
    requests.push_back(r);
    ExtremumAnswer a;
    a.ok = !fail;
    a.error = "the expression is not finite at any of the 577 points sampled in the joint limits";
    a.value = 1000 + 100 * static_cast<double>(requests.size());
    a.bound = a.value + 0.5;
    a.certified = true;
    for (std::size_t i = 0; i < r.lo.size(); ++i) a.at.push_back(0.5 * (r.lo[i] + r.hi[i]));
    return a;
  }
};

CompileResult compileWith(const std::string& text, FakeSolver* solver,
                          std::vector<std::string> sets = {}) {
  CompileOptions options;
  for (std::string& s : sets) options.overrides.push_back({std::move(s)});
  if (solver) options.extremum = [solver](const ExtremumRequest& r) { return (*solver)(r); };
  return compileSpecText(std::string(LC_SOURCE_DIR) + "/specs/test_spec.lc", text, options);
}

const runtime::ParamValue* param(const CompileResult& r, const std::string& name) {
  for (const runtime::ParamValue& p : r.spec.params) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

TEST(ExtremumParam, RequestCarriesTheExpressionTapeAndTheJointLimitBox) {
  FakeSolver solver;
  const CompileResult r =
      compileWith(kPlanar +
                      "param d_max = max_over_q(norm(position(q) - goal))\n"
                      "task { (d_max - norm(position(q) - goal)) / d_max >= t }\n",
                  &solver);
  ASSERT_TRUE(r.ok()) << joined(r);
  ASSERT_EQ(solver.requests.size(), 1u);
  const ExtremumRequest& req = solver.requests[0];
  EXPECT_EQ(req.param, "d_max");
  EXPECT_TRUE(req.maximise);
  EXPECT_EQ(req.text, "max_over_q(norm(position(q) - goal))");
  EXPECT_EQ(req.where.substr(req.where.size() - 5), ":4:15");
  ASSERT_EQ(req.lo.size(), 2u);
  EXPECT_DOUBLE_EQ(req.lo[0], -std::numbers::pi);
  EXPECT_DOUBLE_EQ(req.hi[1], std::numbers::pi);
  // The tape is |p(q) - goal| of the planar arm: p = (1000 c1 + 800 c12, 1000 s1 + 800 s12).
  ASSERT_EQ(req.tape.n_vars, 2u);
  ASSERT_EQ(req.tape.outputs.size(), 1u);
  runtime::ValueEvaluator ev(req.tape);
  const double q[2] = {0.3, -1.1};
  double v = 0;
  ASSERT_TRUE(ev.eval(q, std::span<double>(&v, 1)).ok);
  const double x = 1000 * std::cos(0.3) + 800 * std::cos(0.3 - 1.1);
  const double y = 1000 * std::sin(0.3) + 800 * std::sin(0.3 - 1.1);
  EXPECT_NEAR(v, std::hypot(x - 300, y - 400), 1e-9);
  // The answer is the param's value in the final compile, and is reported with its bound.
  const runtime::ParamValue* p = param(r, "d_max");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->value, std::vector<double>{1100});
  EXPECT_EQ(p->computed, "max_over_q");
  EXPECT_DOUBLE_EQ(p->bound, 1100.5);
  EXPECT_TRUE(p->certified);
  EXPECT_EQ(p->at_deg, (std::vector<double>{0, 0}));
  EXPECT_TRUE(r.pending.empty());
  // util at q = 0: tip (1800, 0), |tip - goal| = sqrt(1500^2 + 400^2).
  EXPECT_NEAR(testing::evalOutput(r, "util", {0, 0}), (1100 - std::hypot(1500, 400)) / 1100, 1e-12);
}

TEST(ExtremumParam, MinOverQAndAnglesKeepTheirUnit) {
  FakeSolver solver;
  const CompileResult r = compileWith(
      kPlanar + "param lowest = min_over_q(q[1] + q[2])\ntask { q[1] <= lowest + 400deg }\n",
      &solver);
  ASSERT_TRUE(r.ok()) << joined(r);
  ASSERT_EQ(solver.requests.size(), 1u);
  EXPECT_FALSE(solver.requests[0].maximise);
  const runtime::ParamValue* p = param(r, "lowest");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->computed, "min_over_q");
  // The answer is in radians (1100 rad), reported in degrees like every angle param.
  EXPECT_NEAR(p->value[0], 1100 * 180 / std::numbers::pi, 1e-9);
}

TEST(ExtremumParam, SetOverridesWithoutSolving) {
  FakeSolver solver;
  const CompileResult r = compileWith(kPlanar +
                                          "param d_max = max_over_q(norm(position(q) - goal))\n"
                                          "task { norm(position(q) - goal) <= d_max }\n",
                                      &solver, {"d_max=1826"});
  ASSERT_TRUE(r.ok()) << joined(r);
  EXPECT_TRUE(solver.requests.empty());
  const runtime::ParamValue* p = param(r, "d_max");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->value, std::vector<double>{1826});
  EXPECT_TRUE(p->overridden);
  EXPECT_EQ(p->computed, "");
}

TEST(ExtremumParam, ComputedParamsMayUseEachOther) {
  FakeSolver solver;
  const CompileResult r = compileWith(kPlanar +
                                          "param a = max_over_q(norm(position(q)))\n"
                                          "param b = max_over_q(a - norm(position(q) - goal))\n"
                                          "task { norm(position(q) - goal) <= b }\n",
                                      &solver);
  ASSERT_TRUE(r.ok()) << joined(r);
  ASSERT_EQ(solver.requests.size(), 2u);
  EXPECT_EQ(solver.requests[0].param, "a");
  EXPECT_EQ(solver.requests[1].param, "b");
  // b's tape has a = 1100 folded in: at q = 0, 1100 - sqrt(1500^2 + 400^2).
  runtime::ValueEvaluator ev(solver.requests[1].tape);
  const double q[2] = {0, 0};
  double v = 0;
  ev.eval(q, std::span<double>(&v, 1));
  EXPECT_NEAR(v, 1100 - std::hypot(1500, 400), 1e-9);
  EXPECT_EQ(param(r, "b")->value, std::vector<double>{1200});
}

TEST(ExtremumParam, Mistakes) {
  FakeSolver solver;
  auto error = [&](const std::string& body) {
    const CompileResult r = compileWith(kPlanar + body, &solver);
    const std::vector<std::string> m = messages(r);
    return m.empty() ? std::string("(no error)") : m.front();
  };
  EXPECT_EQ(error("let d = max_over_q(q[1])\ntask { q[1] <= d }\n"),
            "4:9: max_over_q(...) can only be the whole value of a param, as in `param d_max = "
            "max_over_q(norm(position(q) - goal))`");
  EXPECT_EQ(error("param d = 2 * max_over_q(q[1])\ntask { q[1] <= d }\n"),
            "4:15: max_over_q(...) can only be the whole value of a param, as in `param d_max = "
            "max_over_q(norm(position(q) - goal))`");
  EXPECT_EQ(error("task { q[1] <= min_over_q(q[2]) }\n"),
            "4:16: min_over_q(...) can only be the whole value of a param, as in `param d_max = "
            "min_over_q(norm(position(q) - goal))`");
  EXPECT_EQ(error("param d = max_over_q(position(q))\ntask { q[1] <= 1 }\n"),
            "4:22: max_over_q(...) needs a scalar expression; got a vector of 3");
  EXPECT_EQ(error("param d = max_over_q(q[1] * t)\ntask { q[1] <= 1 }\n"),
            "4:29: 't' cannot be used in max_over_q(...) (it must not depend on time)");
  EXPECT_EQ(error("param d = max_over_q(q[1], q[2])\ntask { q[1] <= 1 }\n"),
            "4:11: max_over_q expects 1 argument, got 2");
  EXPECT_TRUE(solver.requests.empty());
}

TEST(ExtremumParam, WithoutASolverOrWhenItFailsTheCallIsNamed) {
  const std::string text =
      kPlanar + "param d_max = max_over_q(norm(position(q) - goal))\ntask { q[1] <= d_max }\n";
  const CompileResult none = compileWith(text, nullptr);
  EXPECT_FALSE(none.ok());
  EXPECT_EQ(messages(none).front(),
            "4:15: max_over_q needs the optimiser, which this tool does not provide; set the "
            "param with --set");
  FakeSolver failing;
  failing.fail = true;
  const CompileResult failed = compileWith(text, &failing);
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(messages(failed).front(),
            "4:15: cannot compute 'd_max': the expression is not finite at any of the 577 points "
            "sampled in the joint limits");
  EXPECT_TRUE(failed.pending.empty());
}

TEST(ExtremumParam, OtherErrorsAreReportedBeforeAnySolve) {
  FakeSolver solver;
  const CompileResult r = compileWith(
      kPlanar + "param d_max = max_over_q(norm(position(q) - goal))\ntask { q[1] <= nope }\n",
      &solver);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(solver.requests.empty());
  EXPECT_NE(firstError(r).find("nope"), std::string::npos) << joined(r);
}

}  // namespace
}  // namespace lc::lang
