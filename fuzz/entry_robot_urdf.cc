#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz/fuzz_bytes.h"
#include "fuzz/fuzz_entries.h"
#include "lang/kinematics.h"
#include "lang/urdf_model.h"

namespace lc::fuzz {

// Any bytes must load or be rejected with located diagnostics (liburdfdom's messages captured,
// nothing printed); a chain that loads has finite unit axes and forward kinematics at q = 0
// that is finite when its lengths are moderate, and lowers to the DAG; a continuous joint has
// the one-turn range -pi..pi.
int robotUrdfOneInput(const uint8_t* data, std::size_t size) {
  const lang::SourceFile source("fuzz.urdf", fuzzBytes(data, size));
  lang::DiagnosticEngine diags;
  lang::RobotModel model;
  const bool ok = lang::loadUrdfModelText(source, {}, diags, &model);
  (void)lang::renderAll(diags);
  if (ok == diags.hasErrors()) std::abort();  // success and errors must agree
  if (!ok) return 0;
  if (model.joints.empty()) std::abort();
  if (model.joints.size() > 64) return 0;
  bool moderate = true;
  for (const auto& j : model.joints) {
    const double n = std::hypot(j.axis[0], j.axis[1], j.axis[2]);
    if (!(std::fabs(n - 1) < 1e-9) || !(j.min <= j.max)) std::abort();
    // A continuous joint spans exactly one turn (docs/semantics.md 3), whatever its <limit>.
    if (j.continuous && !(j.min == -M_PI && j.max == M_PI)) std::abort();
    for (double t : j.origin.t) moderate &= std::fabs(t) < 1e150;
  }
  for (double t : model.tip.t) moderate &= std::fabs(t) < 1e150;
  const std::vector<double> q(model.joints.size(), 0.0);
  for (double v : lang::positionOf(model, q)) {
    if (moderate && !std::isfinite(v)) std::abort();
  }
  lang::Dag dag;
  std::vector<lang::NodeId> nodes;
  for (uint32_t i = 0; i < model.joints.size(); ++i) nodes.push_back(dag.variable(i));
  (void)lang::lowerPosition(dag, model, nodes);
  (void)lang::lowerFrame(dag, model, nodes, static_cast<int>(model.joints.size()));
  return 0;
}

}  // namespace lc::fuzz
