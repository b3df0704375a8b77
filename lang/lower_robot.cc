// The `robot` item: the model file (a robot YAML or a URDF chain) that q drives.

#include <filesystem>

#include "lang/robot_model_file.h"
#include "lang/spec_builder.h"

namespace lc::lang {

void SpecBuilder::lowerRobot() {
  const auto robots = itemsOf<RobotItem>("robot", true);
  if (robots.empty()) return;
  const RobotItem& r = *robots[0];
  std::filesystem::path path(r.path);
  if (path.is_relative() && !spec_dir_.empty()) path = std::filesystem::path(spec_dir_) / path;
  const std::string resolved = path.lexically_normal().string();
  env_.joints.robot_failed = true;  // until the model has loaded
  if (!options_.robot_root.empty()) {
    if (const std::string why = robotPathOutsideRoot(resolved, options_.robot_root); !why.empty()) {
      error(r.path_range, "robot model '" + r.path + "' may not be read: " + why);
      return;
    }
  }
  // Looked at, not opened: opening a FIFO would wait for a writer forever.
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(resolved, ec);
  if (ec || !std::filesystem::exists(st)) {
    error(r.path_range, "cannot open robot model '" + r.path + "' (looked for " + resolved +
                            "; a robot path is relative to the spec's folder)");
    return;
  }
  if (!std::filesystem::is_regular_file(st)) {
    error(r.path_range, "robot model '" + r.path + "' is not a regular file (" + resolved +
                            (std::filesystem::is_directory(st) ? " is a folder)"
                             : std::filesystem::is_fifo(st)    ? " is a FIFO)"
                                                               : " is a device or socket)"));
    return;
  }
  result_.files.push_back(std::make_unique<SourceFile>(resolved, ""));
  SourceFile* model_file = result_.files.back().get();
  if (isUrdfPath(r.path)) {
    UrdfChainOptions chain;
    if (!urdfOptions(r, &chain)) return;
    if (options_.guard) chain.guard = &options_.guard;
    has_robot_ = loadUrdfModel(resolved, chain, model_file, diags_, &robot_);
  } else {
    if (!r.options.empty()) {
      error(r.options[0].key.range, "'" + r.options[0].key.text +
                                        "' selects the chain of a "
                                        "URDF robot (a file ending in .urdf); a robot YAML is one "
                                        "chain already");
      return;
    }
    has_robot_ = loadRobotModel(resolved, model_file, diags_, &robot_);
  }
  robot_text_ = model_file->text();
  if (!has_robot_) {
    // An error about the chain options is already at the spec's robot item.
    const auto& all = diags_.all();
    if (all.empty() || all.back().file != &file_) note(r.path_range, "robot model named here");
    return;
  }
  env_.joints.robot_failed = false;
  spec_.robot_name = robot_.name.empty() ? r.name.text : robot_.name;
}

bool SpecBuilder::urdfOptions(const RobotItem& r, UrdfChainOptions* out) {
  std::vector<const Setting*> seen;
  bool ok = true;
  out->spec = &file_;
  out->at = r.path_range;
  for (const Setting& s : r.options) {
    if (!checkKey(s, {"base", "tip"}, "robot", &seen)) {
      ok = false;
      continue;
    }
    if (s.value->kind != ExprKind::kString || s.value->text.empty()) {
      settingError(s, "'" + s.key.text + "' must be a link name in quotes, as in " + s.key.text +
                          " = \"" + (s.key.text == "base" ? "base_link" : "tool0") + "\"");
      ok = false;
      continue;
    }
    (s.key.text == "base" ? out->base : out->tip) = s.value->text;
    (s.key.text == "base" ? out->base_range : out->tip_range) = s.value->range;
  }
  return ok;
}

}  // namespace lc::lang
