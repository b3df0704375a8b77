// specs/puma560_links.lc as a user runs it: the Puma's forearm must clear a pillar
// (segments_distance, docs/language.md 7). The pillar takes cells away from the reachable
// task (some cells inside without it are outside with it, none the other way), and sampled
// configurations of every inside cell keep the forearm at least `clearance` from the pillar,
// measured independently (double forward kinematics, the forearm sampled densely).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lang/kinematics.h"
#include "lang/robot_model.h"
#include "tests/src/e2e/lcrun_process.h"

namespace lc::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The spec's pillar and clearance (specs/puma560_links.lc).
constexpr double kPillarX = 400, kPillarY = 400, kPillarTop = 2500, kClearance = 150;

struct Cell {
  std::vector<int> x;
  std::string status;
};

/// `lcrun decompose` of the links spec at n_d = 8 (extra --set arguments appended).
std::map<std::vector<int>, std::string> decompose(const TempDir& dir, const std::string& name,
                                                  const std::vector<std::string>& sets,
                                                  nlohmann::json* results) {
  const fs::path out = dir.path() / name;
  std::vector<std::string> args = {
      "decompose", std::string(LC_SOURCE_DIR) + "/specs/puma560_links.lc",
      "--set",     "n_d=8",
      "--quiet",   "--out",
      out.string()};
  for (const std::string& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  const ProcessResult r = runLcrun(args, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  *results = nlohmann::json::parse(readFile(out / "results.json"));
  std::istringstream in(readFile(out / "cells.csv"));
  std::string line;
  std::getline(in, line);  // id,x1..x5,status,...
  std::map<std::vector<int>, std::string> cells;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsvLine(line);
    std::vector<int> x;
    for (int j = 1; j <= 5; ++j) x.push_back(std::stoi(f.at(static_cast<std::size_t>(j))));
    cells[x] = f.at(6);
  }
  return cells;
}

/// The forearm's (elbow = frame 3's origin to wrist = frame 4's) distance to the pillar's
/// axis, the forearm sampled at 401 points (an upper bound of the true distance, tight to
/// well under a millimetre at this spacing).
double forearmToPillar(const lang::RobotModel& m, const std::vector<double>& q5) {
  std::vector<double> q = q5;
  q.push_back(0);
  const auto f3 = lang::frameOf(m, q, 3), f4 = lang::frameOf(m, q, 4);
  double best = INFINITY;
  for (int i = 0; i <= 400; ++i) {
    const double s = i / 400.0;
    const double x = f3[3] + s * (f4[3] - f3[3]), y = f3[7] + s * (f4[7] - f3[7]);
    const double z = f3[11] + s * (f4[11] - f3[11]);
    const double dz = z < 0 ? -z : z > kPillarTop ? z - kPillarTop : 0;
    best = std::min(best, std::hypot(x - kPillarX, y - kPillarY, dz));
  }
  return best;
}

TEST(LinksE2e, ThePillarTakesCellsAndInsideCellsClearIt) {
  TempDir dir("links");
  nlohmann::json with_pillar, without_pillar;
  const auto cells = decompose(dir, "pillar", {}, &with_pillar);
  // clearance = -1: the link constraint holds everywhere, the reachable task alone remains.
  const auto free_cells = decompose(dir, "free", {"clearance=-1"}, &without_pillar);
  ASSERT_EQ(cells.size(), free_cells.size());
  int taken = 0, inside = 0;
  for (const auto& [x, status] : cells) {
    const std::string& free_status = free_cells.at(x);
    if (status == "inside") {
      ++inside;
      EXPECT_EQ(free_status, "inside");  // the pillar only removes configurations
    }
    if (status != "inside" && free_status == "inside") ++taken;
  }
  EXPECT_GE(taken, 1) << "no cell is outside because of the pillar";
  EXPECT_GE(inside, 1);

  // Sample every inside cell (the cell's box within the joint limits) and measure.
  lang::DiagnosticEngine diags;
  lang::SourceFile src("", "");
  lang::RobotModel m;
  ASSERT_TRUE(lang::loadRobotModel(std::string(LC_SOURCE_DIR) + "/specs/robots/puma560.yaml", &src,
                                   diags, &m));
  const nlohmann::json& lattice = with_pillar["lattice"];
  ASSERT_EQ(lattice.size(), 5u);
  std::mt19937_64 rng(7);
  int sampled = 0;
  for (const auto& [x, status] : cells) {
    if (status != "inside") continue;
    for (int s = 0; s < 50; ++s) {
      std::vector<double> q;
      for (std::size_t j = 0; j < 5; ++j) {
        const double w = lattice[j]["width_deg"].get<double>();
        const double lo =
            std::max(lattice[j]["lo_deg"].get<double>() + x[j] * w, m.joints[j].min * 180 / kPi);
        const double hi = std::min(lattice[j]["lo_deg"].get<double>() + (x[j] + 1) * w,
                                   m.joints[j].max * 180 / kPi);
        q.push_back(std::uniform_real_distribution(lo, hi)(rng) * kPi / 180);
      }
      EXPECT_GE(forearmToPillar(m, q), kClearance - 1e-6);
      ++sampled;
    }
  }
  EXPECT_GE(sampled, 50);
}

}  // namespace
}  // namespace lc::testing
