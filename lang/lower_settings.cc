// The `settings` block (the run's settings, then the reports' after the params) and the
// `output` block.

#include <array>
#include <cmath>
#include <numbers>

#include "lang/spec_builder.h"

namespace lc::lang {

void SpecBuilder::lowerSettings() {
  std::vector<const Setting*> seen;
  for (const SettingsItem* item : itemsOf<SettingsItem>("settings", true)) {
    for (const Setting& s : item->settings) {
      if (!checkKey(s,
                    {"horizon", "horizon_s", "goal_tol", "joint_limits", "longevity", "goal",
                     "distance_scale", "reproduces"},
                    "settings", &seen)) {
        continue;
      }
      if (s.key.text == "goal" || s.key.text == "distance_scale" || s.key.text == "reproduces") {
        continue;  // lowerReport, after the params they may name
      }
      if (s.key.text == "joint_limits") {
        if (const auto b = boolSetting(s)) joint_limits_ = *b;
        continue;
      }
      if (s.key.text == "longevity") {  // docs/semantics.md 5: which L the paths use
        const std::string word = s.value->kind == ExprKind::kName ? s.value->text : "";
        if (word == "paper" || word == "guaranteed") {
          spec_.longevity =
              word == "paper" ? runtime::Longevity::kPaper : runtime::Longevity::kGuaranteed;
        } else {
          const std::string guess = word.empty() ? "" : closestName(word, {"paper", "guaranteed"});
          settingError(s, "longevity must be 'paper' or 'guaranteed'" +
                              (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"));
        }
        continue;
      }
      const auto v = constantSetting(s, "a setting");
      if (!v) continue;
      if (!(*v > 0) || !std::isfinite(*v) || (s.key.text == "goal_tol" && *v >= 1)) {
        settingError(s, "'" + s.key.text + "' must be " +
                            (s.key.text == "goal_tol" ? "in (0, 1)" : "> 0") + ", got " +
                            formatNumber(*v));
        continue;
      }
      if (s.key.text == "horizon_s") {
        spec_.time.horizon_s = *v;
        horizon_s_setting_ = &s;
        continue;
      }
      (s.key.text == "horizon" ? spec_.horizon : spec_.goal_tol) = *v;
      if (s.key.text == "horizon") horizon_setting_ = &s;
    }
  }
  spec_.joint_limits = joint_limits_;
  if (!joint_limits_) {
    // Without joint limits the lattice covers one turn of every joint.
    for (runtime::JointSpec& j : spec_.joints) {
      j.lo = -std::numbers::pi;
      j.hi = std::numbers::pi;
    }
  }
}

/// settings { goal = [x, y, z], distance_scale = d, reproduces = paper_section5 }: what the
/// reports use (docs/language.md); lowered after the params the first two usually name.
void SpecBuilder::lowerReport() {
  for (const SettingsItem* item : itemsOf<SettingsItem>("settings", true)) {
    for (const Setting& s : item->settings) {
      const std::string& key = s.key.text;
      if (key == "reproduces") {
        const std::string word = s.value->kind == ExprKind::kName ? s.value->text : "";
        if (word == "paper_section5") {
          spec_.report.reproduces = runtime::Reproduction::kPaperSection5;
          spec_.report.reproduces_where = file_.where(s.key.range.begin);
        } else {
          const std::string guess = word.empty() ? "" : closestName(word, {"paper_section5"});
          settingError(s,
                       "reproduces must be 'paper_section5' (Ralph & Pai's Puma 560 "
                       "experiment)" +
                           (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"));
        }
        continue;
      }
      if (key != "goal" && key != "distance_scale") continue;
      LowerContext ctx;
      ctx.allow_q = ctx.allow_t = false;
      ctx.construct = "a setting";
      const Value v = lowerer_->lower(*s.value, nullptr, ctx);
      if (!v.ok()) continue;  // reported, or waits for a computed param (next round)
      const bool point = key == "goal";
      const std::size_t want = point ? 3 : 1;
      std::array<double, 3> x{};
      bool ok = v.size() == want && (point ? v.kind == Value::Kind::kVector : v.isScalar());
      for (std::size_t i = 0; ok && i < want; ++i) {
        const Elem& e = v.elems[i];
        ok = dag_.isConstant(e.node, &x[i]) && std::isfinite(x[i]) &&
             (e.dim == Dim::kFree || e.dim == Dim::kLength);
      }
      if (!ok) {
        settingError(s, point ? "'goal' must be a constant point [x, y, z] in mm, got " +
                                    (v.isScalar() ? std::string("a number") : v.shapePhrase())
                              : "'distance_scale' must be a constant length in mm");
        continue;
      }
      if (point) {
        spec_.report.goal_mm = x;
      } else if (x[0] > 0) {
        spec_.report.distance_scale_mm = x[0];
      } else {
        settingError(
            s, "'distance_scale' must be > 0 (mm per unit of utility), got " + formatNumber(x[0]));
      }
    }
  }
}

void SpecBuilder::lowerOutput() {
  std::vector<const Setting*> seen;
  for (const OutputItem* item : itemsOf<OutputItem>("output", true)) {
    for (const Setting& s : item->settings) {
      if (!checkKey(s, {"directory", "export_cells", "report"}, "output", &seen)) continue;
      spec_.output.where = file_.where(s.key.range.begin);
      if (s.key.text == "export_cells") {
        if (const auto b = boolSetting(s)) spec_.output.export_cells = *b;
      } else if (s.key.text == "report") {
        if (const auto b = boolSetting(s)) spec_.output.report = *b;
      } else if (s.value->kind == ExprKind::kString && !s.value->text.empty()) {
        spec_.output.directory = s.value->text;
      } else {
        settingError(s, "'directory' must be a non-empty string, e.g. \"out/puma560\"");
      }
    }
  }
}

}  // namespace lc::lang
