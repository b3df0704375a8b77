// Tape cost per joint of the forward kinematics (issue 12 benchmark): position(q) of the Panda
// read from URDF (7 joints) against the Puma 560's DH table (6 joints) and the Puma's URDF, every
// joint a variable: instructions, value and reverse-mode gradient time per evaluation, and per
// joint. Prints one table; docs/benchmarks.md quotes it.
//   bench/run_robot_tape_bench.sh
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "lang/kinematics.h"
#include "lang/robot_model.h"
#include "lang/urdf_model.h"
#include "runtime/eval/tape_eval.h"

namespace {

using namespace lc;

lang::RobotModel load(const std::string& file) {
  const std::string path = std::string(LC_SOURCE_DIR) + "/specs/robots/" + file;
  lang::DiagnosticEngine diags;
  lang::SourceFile src("", "");
  lang::RobotModel m;
  const bool ok = lang::isUrdfPath(path) ? lang::loadUrdfModel(path, {}, &src, diags, &m)
                                         : lang::loadRobotModel(path, &src, diags, &m);
  if (!ok) {
    std::fprintf(stderr, "%s", lang::renderAll(diags).c_str());
    std::exit(1);
  }
  return m;
}

/// The tape of position(q) plus x^2 + y^2 + z^2 as one scalar output (the gradient needs one).
runtime::Tape positionTape(const lang::RobotModel& m) {
  lang::Dag dag;
  std::vector<lang::NodeId> q;
  std::vector<std::string> vars;
  for (uint32_t i = 0; i < m.joints.size(); ++i) {
    q.push_back(dag.variable(i));
    vars.push_back("q[" + std::to_string(i + 1) + "]");
  }
  const auto p = lang::lowerPosition(dag, m, q);
  lang::NodeId s = dag.unary(runtime::Op::kSqr, p[0]);
  s = dag.binary(runtime::Op::kAdd, s, dag.unary(runtime::Op::kSqr, p[1]));
  s = dag.binary(runtime::Op::kAdd, s, dag.unary(runtime::Op::kSqr, p[2]));
  const std::vector<lang::NodeId> outs = {s, p[0], p[1], p[2]};
  const std::vector<std::string> names = {"r2", "x", "y", "z"};
  return dag.emit(outs, names, static_cast<uint32_t>(m.joints.size()), vars);
}

template <class F>
double nsPerCall(int n, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) f(i);
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
}

}  // namespace

int main() {
  constexpr int kPoints = 1024, kRounds = 400;
  std::printf("%-22s %6s %7s %8s %9s %9s %10s %10s\n", "robot (position(q))", "joints", "instr",
              "instr/j", "value ns", "grad ns", "value ns/j", "grad ns/j");
  for (const char* file : {"puma560.yaml", "puma560.urdf", "panda.urdf"}) {
    const lang::RobotModel m = load(file);
    const runtime::Tape tape = positionTape(m);
    const std::size_t n = m.joints.size();
    std::mt19937_64 rng(1);
    std::vector<double> xs(kPoints * n);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const auto& j = m.joints[i % n];
      xs[i] = std::uniform_real_distribution(j.min, j.max)(rng);
    }
    runtime::ValueEvaluator ev(tape);
    runtime::GradientEvaluator ge(tape);
    std::vector<double> out(tape.outputs.size()), grad(n);
    double sink = 0, value = 0;
    const double v_ns = nsPerCall(kPoints * kRounds, [&](int i) {
      ev.eval(std::span<const double>(&xs[(i % kPoints) * n], n), out);
      sink += out[0];
    });
    const double g_ns = nsPerCall(kPoints * kRounds, [&](int i) {
      ge.eval(std::span<const double>(&xs[(i % kPoints) * n], n), 0, &value, grad);
      sink += grad[0];
    });
    const double nj = static_cast<double>(n);
    std::printf("%-22s %6zu %7zu %8.1f %9.1f %9.1f %10.1f %10.1f\n", file, n, tape.code.size(),
                static_cast<double>(tape.code.size()) / nj, v_ns, g_ns, v_ns / nj, g_ns / nj);
    if (sink == 42.4242) std::printf(" ");
  }
  return 0;
}
