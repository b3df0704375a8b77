#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz/fuzz_bytes.h"
#include "fuzz/fuzz_entries.h"
#include "lang/kinematics.h"
#include "lang/robot_model.h"

namespace lc::fuzz {

// Any bytes must load or be rejected with located diagnostics; a model that loads must give
// finite forward kinematics at q = 0 (every number in it is finite) and lower to the DAG.
int robotYamlOneInput(const uint8_t* data, std::size_t size) {
  const lang::SourceFile source("fuzz.yaml", fuzzBytes(data, size));
  lang::DiagnosticEngine diags;
  lang::RobotModel model;
  const bool ok = lang::loadRobotModelText(source, diags, &model);
  (void)lang::renderAll(diags);
  if (ok == diags.hasErrors()) std::abort();  // success and errors must agree
  if (!ok || model.joints.size() > 64) return 0;
  const std::vector<double> q(model.joints.size(), 0.0);
  // Lengths below 1e150 cannot overflow in at most 64 links: the position must be finite.
  bool moderate = true;
  for (const auto& j : model.joints) moderate &= std::fabs(j.a) < 1e150 && std::fabs(j.d) < 1e150;
  for (double v : lang::positionOf(model, q)) {
    if (moderate && !std::isfinite(v)) std::abort();
  }
  lang::Dag dag;
  std::vector<lang::NodeId> nodes;
  for (uint32_t i = 0; i < model.joints.size(); ++i) nodes.push_back(dag.variable(i));
  (void)lang::lowerPosition(dag, model, nodes);
  return 0;
}

}  // namespace lc::fuzz
