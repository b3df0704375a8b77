// The chain of a URDF from its base link to its tip link, as a RobotModel (lang/urdf_model.h).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <locale>
#include <numbers>

#include "ir/compiled_spec.h"
#include "lang/kinematics.h"
#include "lang/urdf_loader.h"

namespace lc::lang::urdf_loader {
namespace {

/// Rz(yaw) Ry(pitch) Rx(roll), the URDF's fixed-axis rpy, with exact quarter turns.
std::array<double, 9> rpyMatrix(double roll, double pitch, double yaw) {
  double cr, sr, cp, sp, cy, sy;
  constantTrig(roll, &cr, &sr);
  constantTrig(pitch, &cp, &sp);
  constantTrig(yaw, &cy, &sy);
  return {cy * cp,
          cy * sp * sr - sy * cr,
          cy * sp * cr + sy * sr,
          sy * cp,
          sy * sp * sr + cy * cr,
          sy * sp * cr - cy * sr,
          -sp,
          cp * sr,
          cp * cr};
}

/// Parses "a b c" (three numbers, spaces between) as liburdfdom does; false if it is not.
bool parseTriple(const std::string& text, std::array<double, 3>* out) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  for (double& v : *out) {
    std::string word;
    if (!(in >> word)) return false;
    const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
    if (ec != std::errc() || end != word.data() + word.size()) return false;
  }
  std::string extra;
  return !(in >> extra);
}

}  // namespace

bool UrdfLoader::chooseEnds(const urdf::ModelInterface& model, std::string* base,
                            std::string* tip) {
  std::vector<std::string> names;
  for (const auto& [name, link] : model.links_) names.push_back(name);
  const auto unknown = [&](const std::string& name, SourceRange r, const char* what) {
    const std::string guess = closestName(name, names);
    specError(r, std::string(what) + " link '" + name + "' is not a link of " + src_.path() +
                     (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
  };
  *base = options_.base.empty() ? model.getRoot()->name : options_.base;
  if (!model.getLink(*base)) {
    unknown(*base, options_.base_range, "base");
    return false;
  }
  if (!options_.tip.empty()) {
    *tip = options_.tip;
    if (!model.getLink(*tip)) {
      unknown(*tip, options_.tip_range, "tip");
      return false;
    }
    return true;
  }
  const std::vector<Leaf> leaves = leavesBelow(model.getLink(*base));
  if (failed_) return false;
  if (leaves.size() == 1 && leaves[0].name != *base) {
    *tip = leaves[0].name;
    return true;
  }
  if (leaves.size() == 1) {
    specError(options_.at,
              "base link '" + *base + "' of " + src_.path() + " has no links below it");
    return false;
  }
  // The deepest leaf first (most moving joints above it: the arm's end, not a sensor frame
  // fixed to the base), then by name; a few are listed, not 100,000.
  constexpr std::size_t kListed = 5;
  std::vector<std::string> listed;
  for (std::size_t i = 0; i < std::min(kListed, leaves.size()); ++i) {
    listed.push_back(leaves[i].name);
  }
  if (leaves.size() > kListed) listed.push_back(std::to_string(leaves.size() - kListed) + " more");
  std::string list = quotedList(listed);
  if (leaves.size() > kListed) list.erase(list.rfind('\''), 1).erase(list.rfind('\''), 1);
  const bool deepest = leaves[0].moving != leaves[1].moving || leaves[0].depth != leaves[1].depth;
  const std::string why = " (the deepest, " + std::to_string(leaves[0].moving) + " moving joint" +
                          (leaves[0].moving == 1 ? "" : "s") + " below the base)";
  specError(options_.at, "which tip? " + src_.path() + " has " + std::to_string(leaves.size()) +
                             " leaf links below '" + *base + "': " + list +
                             "; choose one with { tip = \"" + leaves[0].name + "\" }" +
                             (deepest ? why : ""));
  return false;
}

std::vector<UrdfLoader::Leaf> UrdfLoader::leavesBelow(const urdf::LinkConstSharedPtr& base) {
  std::vector<Leaf> leaves;
  std::vector<std::pair<urdf::LinkConstSharedPtr, Leaf>> todo = {{base, Leaf{}}};
  while (!todo.empty()) {
    if (stopRequested()) return {};
    const auto [l, at] = todo.back();
    todo.pop_back();
    if (l->child_links.empty()) leaves.push_back(Leaf{l->name, at.moving, at.depth});
    for (const auto& c : l->child_links) {
      const urdf::JointConstSharedPtr& j = c->parent_joint;
      const bool moving =
          j && (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS);
      todo.push_back({c, Leaf{"", at.moving + (moving ? 1 : 0), at.depth + 1}});
    }
  }
  std::sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
    if (a.moving != b.moving) return a.moving > b.moving;
    if (a.depth != b.depth) return a.depth > b.depth;
    return a.name < b.name;
  });
  return leaves;
}

RigidTransform UrdfLoader::jointOrigin(const urdf::Joint& j) {
  const urdf::Pose& pose = j.parent_to_joint_origin_transform;
  RigidTransform t;
  t.t = {pose.position.x * kMmPerMetre, pose.position.y * kMmPerMetre,
         pose.position.z * kMmPerMetre};
  // The rotation from the rpy text itself (liburdfdom keeps a quaternion): quarter turns then
  // give exact zeros and ones, which the tape never evaluates.
  std::array<double, 3> rpy = {0, 0, 0};
  const auto it = joints_.find(j.name);
  const std::string text =
      it == joints_.end() ? "" : childAttribute(it->second.element, "origin", "rpy");
  if (!text.empty() && parseTriple(text, &rpy)) {
    t.r = rpyMatrix(rpy[0], rpy[1], rpy[2]);
  } else {
    double x, y, z, w;
    pose.rotation.getQuaternion(x, y, z, w);
    t.r = {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
           2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
           2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
  }
  return t;
}

bool UrdfLoader::loadRevolute(const urdf::Joint& j, RobotJoint* out) {
  const std::string what = "joint '" + j.name + "'";
  if (!j.limits) {  // liburdfdom requires them for revolute joints; kept as a guard
    errorAtJoint(j.name, what + " has no <limit>: a revolute joint needs lower and upper");
    return false;
  }
  const double lo = j.limits->lower, hi = j.limits->upper;
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    errorAtJoint(j.name, "limits of " + what + " must be finite, got lower " + formatValue(lo) +
                             " and upper " + formatValue(hi));
    return false;
  }
  if (lo > hi) {
    errorAtJoint(j.name, "limits of " + what + " are reversed: lower (" + formatValue(lo) +
                             ") is greater than upper (" + formatValue(hi) + ")");
    return false;
  }
  if (const std::string why = jointRangeProblem(j.name, lo, hi); !why.empty()) {
    errorAtJoint(j.name, why);
    return false;
  }
  out->min = lo;
  out->max = hi;
  return loadAxis(j, out);
}

bool UrdfLoader::loadContinuous(const urdf::Joint& j, RobotJoint* out) {
  // The URDF specification says a continuous joint's lower and upper are not used; they are
  // ignored here too. The joint spans one turn with a wrapping lattice (docs/semantics.md 3).
  out->continuous = true;
  out->min = -std::numbers::pi;
  out->max = std::numbers::pi;
  return loadAxis(j, out);
}

bool UrdfLoader::loadAxis(const urdf::Joint& j, RobotJoint* out) {
  const double ax = j.axis.x, ay = j.axis.y, az = j.axis.z;
  const double norm = std::sqrt(ax * ax + ay * ay + az * az);
  if (!(norm > 0) || !std::isfinite(norm)) {
    errorAtJoint(j.name, "axis of joint '" + j.name + "' must be a nonzero finite vector, got (" +
                             formatValue(ax) + ", " + formatValue(ay) + ", " + formatValue(az) +
                             ")");
    return false;
  }
  out->name = j.name;
  out->axis = {ax / norm, ay / norm, az / norm};
  return true;
}

bool UrdfLoader::chainJoints(const urdf::ModelInterface& model, const std::string& base,
                             const std::string& tip,
                             std::vector<urdf::JointConstSharedPtr>* chain) {
  for (std::string at = tip; at != base;) {
    if (stopRequested()) return false;
    const urdf::LinkConstSharedPtr link = model.getLink(at);
    if (!link->parent_joint) {
      specError(options_.tip.empty() ? options_.at : options_.tip_range,
                "tip link '" + tip + "' is not below base link '" + base + "' in " + src_.path());
      return false;
    }
    chain->push_back(link->parent_joint);
    at = link->parent_joint->parent_link_name;
  }
  std::reverse(chain->begin(), chain->end());
  return true;
}

void UrdfLoader::loadChain(const urdf::ModelInterface& model, RobotModel* out) {
  std::string base, tip;
  std::vector<urdf::JointConstSharedPtr> chain;
  if (!chooseEnds(model, &base, &tip) || !chainJoints(model, base, tip, &chain)) return;
  const auto moving_joints = static_cast<std::size_t>(
      std::count_if(chain.begin(), chain.end(), [](const urdf::JointConstSharedPtr& j) {
        return j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS;
      }));
  RigidTransform pending;  // fixed joints since the last moving joint
  for (const urdf::JointConstSharedPtr& j : chain) {
    if (stopRequested()) return;
    const std::string what = "joint '" + j->name + "'";
    if (j->mimic) {
      errorAtJoint(j->name, what + " mimics joint '" + j->mimic->joint_name +
                                "': mimic joints are not supported (each joint of the chain "
                                "must move on its own)");
      continue;
    }
    const RigidTransform origin = composeRigid(pending, jointOrigin(*j));
    switch (j->type) {
      case urdf::Joint::FIXED:
        pending = origin;
        continue;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        RobotJoint rj;
        const bool ok =
            j->type == urdf::Joint::REVOLUTE ? loadRevolute(*j, &rj) : loadContinuous(*j, &rj);
        if (!ok) continue;
        rj.origin = origin;
        out->joints.push_back(std::move(rj));
        if (out->joints.size() == static_cast<std::size_t>(runtime::kMaxJoints) + 1) {
          errorAtJoint(j->name, "the chain from '" + base + "' to '" + tip + "' has " +
                                    jointCountProblem(moving_joints) + " (" + what +
                                    " is moving joint " + std::to_string(runtime::kMaxJoints + 1) +
                                    ")");
          return;
        }
        pending = RigidTransform{};
        continue;
      }
      case urdf::Joint::PRISMATIC:
        errorAtJoint(j->name, what +
                                  " is prismatic: lcrun supports revolute, continuous and "
                                  "fixed joints only (a sliding joint would need a length "
                                  "cell width)");
        continue;
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
      case urdf::Joint::UNKNOWN:
        errorAtJoint(
            j->name,
            what + " is of type '" +
                attribute(joints_.count(j->name) ? joints_.at(j->name).element : nullptr, "type") +
                "': lcrun supports revolute, continuous and fixed joints only");
        continue;
    }
  }
  if (failed_) return;
  if (out->joints.empty()) {
    specError(options_.at, "the chain from '" + base + "' to '" + tip + "' in " + src_.path() +
                               " has no revolute or continuous joint");
    return;
  }
  out->tip = pending;
  out->base_link = base;
  out->tip_link = tip;
  out->name = model.getName();
}

}  // namespace lc::lang::urdf_loader
