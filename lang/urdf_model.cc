#include "lang/urdf_model.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "lang/kinematics.h"
#include "lang/robot_model_file.h"
#include "lang/urdf_xml_scan.h"

namespace lc::lang {
namespace {

constexpr double kMmPerMetre = 1000.0;

/// liburdfdom reports through console_bridge; while one parse runs, its messages are kept here
/// instead of being printed (they become located diagnostics).
class CapturedLog : public console_bridge::OutputHandler {
 public:
  CapturedLog() { console_bridge::useOutputHandler(this); }
  ~CapturedLog() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

/// One <joint> or <link> element of the document: where it is, and for joints the names its
/// <parent> and <child> give.
struct XmlItem {
  const TiXmlElement* element = nullptr;
  std::string parent, child;
};

std::string attribute(const TiXmlElement* e, const char* name) {
  const char* v = e ? e->Attribute(name) : nullptr;
  return v ? v : "";
}

std::string childAttribute(const TiXmlElement* e, const char* child, const char* name) {
  return attribute(e ? e->FirstChildElement(child) : nullptr, name);
}

/// "a, b and c" of quoted names.
std::string quotedList(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " and " : ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

std::string formatValue(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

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

class UrdfLoader {
 public:
  UrdfLoader(const SourceFile& src, const UrdfChainOptions& options, DiagnosticEngine& diags)
      : src_(src), options_(options), diags_(diags) {}

  void load(RobotModel* out);
  bool failed() const { return failed_; }

 private:
  SourceRange rangeOf(const TiXmlElement* e) const;
  SourceRange rangeAt(int row, int col) const;
  void error(SourceRange r, std::string message) {
    failed_ = true;
    diags_.error(&src_, r, std::move(message));
  }
  void errorAtJoint(const std::string& joint, std::string message) {
    const auto it = joints_.find(joint);
    error(rangeOf(it == joints_.end() ? nullptr : it->second.element), std::move(message));
  }
  /// An error about what the spec asked for: at the spec's text when there is one.
  void specError(SourceRange r, std::string message) {
    failed_ = true;
    if (options_.spec) {
      diags_.error(options_.spec, r, std::move(message));
    } else {
      diags_.error(&src_, {0, 0}, std::move(message));
    }
  }

  /// Before TinyXML parses the text: no nesting deeper than kMaxUrdfNesting (TinyXML would
  /// overflow the stack), no DOCTYPE.
  bool checkXmlStructure();
  bool indexDocument(const TiXmlDocument& doc);
  bool checkSingleParents();
  void reportUrdfdomError(const std::vector<std::string>& messages);
  bool checkTree(const urdf::ModelInterface& model);
  void loadChain(const urdf::ModelInterface& model, RobotModel* out);
  bool chooseEnds(const urdf::ModelInterface& model, std::string* base, std::string* tip);
  RigidTransform jointOrigin(const urdf::Joint& j);
  /// No '%' in the attribute values of e, its siblings after it and their descendants (except
  /// file names); false (reported at the element) otherwise.
  bool checkNoPercent(const TiXmlElement* e);
  /// A revolute joint: its limits, then loadAxis.
  bool loadRevolute(const urdf::Joint& j, RobotJoint* out);
  /// A continuous joint: one turn, no limits (lower/upper ignored, as the URDF spec says).
  bool loadContinuous(const urdf::Joint& j, RobotJoint* out);
  /// The joint's name and unit axis; false (reported) for a zero or non-finite axis.
  bool loadAxis(const urdf::Joint& j, RobotJoint* out);

  const SourceFile& src_;
  const UrdfChainOptions& options_;
  DiagnosticEngine& diags_;
  bool failed_ = false;
  const TiXmlElement* robot_ = nullptr;            ///< the <robot> element
  std::map<std::string, XmlItem> joints_, links_;  ///< the first element of each name
  std::vector<std::string> joint_order_;           ///< joint names in document order
};

SourceRange UrdfLoader::rangeAt(int row, int col) const {
  if (row < 1 || col < 1) return {0, 0};
  const uint32_t b = src_.offsetOf(LineCol{static_cast<uint32_t>(row), static_cast<uint32_t>(col)});
  return {b, b};
}

/// The element's start tag, up to its '>' when that is on the same line.
SourceRange UrdfLoader::rangeOf(const TiXmlElement* e) const {
  if (!e) return {0, 0};
  const SourceRange at = rangeAt(e->Row(), e->Column());
  const std::string_view rest = std::string_view(src_.text()).substr(at.begin);
  const std::string_view line = rest.substr(0, rest.find('\n'));
  const std::size_t close = line.find('>');
  const std::size_t len = close != std::string_view::npos ? close + 1 : line.size();
  return {at.begin, at.begin + static_cast<uint32_t>(len)};
}

bool UrdfLoader::checkXmlStructure() {
  const XmlScanResult scan = scanXmlStructure(src_.text());
  const auto at = static_cast<uint32_t>(scan.offset);
  switch (scan.problem) {
    case XmlScanResult::Problem::kNone:
      return true;
    case XmlScanResult::Problem::kTooDeep:
      error({at, at}, "elements nest deeper than " + std::to_string(kMaxUrdfNesting) +
                          " levels here: lcrun refuses such a URDF (its XML parser would run "
                          "out of stack)");
      return false;
    case XmlScanResult::Problem::kDoctype:
      error({at, at},
            "a DOCTYPE is not supported in a URDF (lcrun reads no DTD and no "
            "entities): remove it, with any entities expanded");
      return false;
  }
  return false;
}

bool UrdfLoader::indexDocument(const TiXmlDocument& doc) {
  const TiXmlElement* robot = doc.RootElement();
  robot_ = robot;
  if (!robot || robot->ValueStr() != "robot") {
    error(rangeOf(robot), "a URDF's top element must be <robot>" +
                              (robot ? ", got <" + robot->ValueStr() + ">" : std::string()));
    return false;
  }
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string name = attribute(e, "name");
    if (e->ValueStr() == "joint") {
      if (!joints_.count(name)) joint_order_.push_back(name);
      joints_.try_emplace(name, XmlItem{e, childAttribute(e, "parent", "link"),
                                        childAttribute(e, "child", "link")});
    } else if (e->ValueStr() == "link") {
      links_.try_emplace(name, XmlItem{e, "", ""});
    }
  }
  return true;
}

/// liburdfdom builds some messages by pasting attribute text into them and hands the result to
/// console_bridge as a printf format ("Unable to parse component [..]"), so a '%' in such a
/// value makes it read arguments that do not exist (a crash found by the robot_urdf fuzzer).
/// Refused before liburdfdom sees the file; mesh and texture file names (URL-escaped paths) are
/// not parsed by it and keep theirs.
bool UrdfLoader::checkNoPercent(const TiXmlElement* e) {
  for (; e; e = e->NextSiblingElement()) {
    for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string value = a->ValueStr();
      if (value.find('%') == std::string::npos || a->NameTStr() == "filename") continue;
      error(rangeOf(e), "attribute '" + a->NameTStr() + "' of <" + e->ValueStr() +
                            "> contains '%': lcrun refuses it (liburdfdom would use the text "
                            "as a printf format in its messages)");
      return false;
    }
    if (!checkNoPercent(e->FirstChildElement())) return false;
  }
  return true;
}

/// A link that is the child of two joints closes a chain; liburdfdom would keep one of them and
/// report two roots instead.
bool UrdfLoader::checkSingleParents() {
  std::map<std::string, std::string> parent_joint;  // child link -> first joint naming it
  for (const TiXmlElement* e = robot_->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    const std::string child = childAttribute(e, "child", "link");
    const std::string name = attribute(e, "name");
    if (child.empty()) continue;  // liburdfdom reports it
    const auto [it, fresh] = parent_joint.try_emplace(child, name);
    if (fresh) continue;
    error(rangeOf(e), "link '" + child + "' is the child of two joints, '" + it->second +
                          "' and '" + name +
                          "': a closed chain (lcrun reads tree-shaped "
                          "URDFs only)");
    diags_.note(&src_, rangeOf(joints_.at(it->second).element),
                "joint '" + it->second + "' is its first parent");
    return false;
  }
  // With one parent per link, links in a loop are the ones whose chain of parents comes back
  // to them. Refused here, before liburdfdom builds them: it links them to each other with
  // shared pointers, a cycle that it leaks when it then finds no root (found by the robot_urdf
  // fuzzer under LeakSanitizer).
  std::map<std::string, std::string> parent_link;  // child link -> its parent link
  for (const TiXmlElement* e = robot_->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    const std::string child = childAttribute(e, "child", "link");
    if (!child.empty()) parent_link.emplace(child, childAttribute(e, "parent", "link"));
  }
  for (const auto& [start, first_parent] : parent_link) {
    std::vector<std::string> loop = {parent_joint.at(start)};
    std::string at = first_parent;
    for (std::size_t steps = 0; steps <= parent_link.size() && at != start; ++steps) {
      const auto up = parent_link.find(at);
      if (up == parent_link.end()) break;
      loop.push_back(parent_joint.at(at));
      at = up->second;
    }
    if (at != start) continue;
    const auto order = [&](const std::string& j) {
      return std::find(joint_order_.begin(), joint_order_.end(), j) - joint_order_.begin();
    };
    std::sort(loop.begin(), loop.end(),
              [&](const std::string& a, const std::string& b) { return order(a) < order(b); });
    errorAtJoint(loop.front(), "joint" + std::string(loop.size() > 1 ? "s " : " ") +
                                   quotedList(loop) + (loop.size() > 1 ? " form" : " forms") +
                                   " a loop of links: a closed chain (lcrun reads tree-shaped "
                                   "URDFs only)");
    return false;
  }
  return true;
}

/// liburdfdom's first message is the specific one ("Joint [j] has no known type [x]"); the
/// ones after it only say that parsing stopped. It is located at the joint or link it names.
void UrdfLoader::reportUrdfdomError(const std::vector<std::string>& messages) {
  if (messages.empty()) {
    error({0, 0}, "invalid URDF (liburdfdom gave no reason)");
    return;
  }
  const std::string& m = messages[0];
  const TiXmlElement* at = nullptr;
  for (std::size_t open = m.find_first_of("['"); open != std::string::npos && !at;
       open = m.find_first_of("['", open + 1)) {
    const char close_char = m[open] == '[' ? ']' : '\'';
    const std::size_t close = m.find(close_char, open + 1);
    if (close == std::string::npos) break;
    const std::string name = m.substr(open + 1, close - open - 1);
    const bool about_link =
        m.find("link") != std::string::npos && m.find("oint") == std::string::npos;
    const auto& first = about_link ? links_ : joints_;
    const auto& second = about_link ? joints_ : links_;
    if (auto it = first.find(name); it != first.end()) {
      at = it->second.element;
    } else if (auto it2 = second.find(name); it2 != second.end()) {
      at = it2->second.element;
    }
  }
  error(rangeOf(at), "invalid URDF: " + m);
}

/// Every link must hang below the root: links that are not form a loop among themselves
/// (liburdfdom finds the root as the one link without a parent and looks no further).
/// And no link may be reached twice from the root: liburdfdom links a child below every joint
/// that names it, so a link reached twice is the child of two joints (a self-loop is one of
/// them), and every walk down the tree after this one relies on there being none.
/// checkSingleParents refuses both from the XML first; this stays as the check on what
/// liburdfdom built: its parse reads the text in TinyXML's legacy encoding and ours in UTF-8,
/// and on text that is not UTF-8 the two disagreed (the robot_urdf fuzzer found a comment that
/// hid a self-loop joint from one of them, and the walk to the leaves never ended). Such text is
/// refused first now (checkRobotFileKind); this check stays as the guard on the model itself.
bool UrdfLoader::checkTree(const urdf::ModelInterface& model) {
  std::set<std::string> reached;
  std::vector<urdf::LinkConstSharedPtr> todo = {model.getRoot()};
  while (!todo.empty()) {
    const urdf::LinkConstSharedPtr l = todo.back();
    todo.pop_back();
    if (!l) continue;
    if (!reached.insert(l->name).second) {
      std::vector<std::string> parents;  // the joints naming l as their child, in file order
      for (const std::string& j : joint_order_) {
        const auto it = model.joints_.find(j);
        if (it != model.joints_.end() && it->second->child_link_name == l->name) {
          parents.push_back(j);
        }
      }
      errorAtJoint(parents.empty() ? std::string() : parents.back(),
                   "link '" + l->name + "' is the child of " +
                       (parents.size() > 1 ? "joints " + quotedList(parents)
                                           : std::string("more than one joint")) +
                       ": a closed chain (lcrun reads tree-shaped URDFs only)");
      return false;
    }
    for (const auto& c : l->child_links) todo.push_back(c);
  }
  std::vector<std::string> loop;
  for (const std::string& j : joint_order_) {
    const auto it = model.joints_.find(j);
    if (it != model.joints_.end() && !reached.count(it->second->child_link_name)) {
      loop.push_back(j);
    }
  }
  if (loop.empty()) return true;
  errorAtJoint(loop[0], "joint" + std::string(loop.size() > 1 ? "s " : " ") + quotedList(loop) +
                            (loop.size() > 1 ? " form" : " forms") +
                            " a loop that does not hang below the root link '" +
                            model.getRoot()->name +
                            "': a closed chain (lcrun reads "
                            "tree-shaped URDFs only)");
  return false;
}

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
  std::vector<std::string> leaves;
  std::vector<urdf::LinkConstSharedPtr> todo = {model.getLink(*base)};
  while (!todo.empty()) {
    const urdf::LinkConstSharedPtr l = todo.back();
    todo.pop_back();
    if (l->child_links.empty()) leaves.push_back(l->name);
    for (const auto& c : l->child_links) todo.push_back(c);
  }
  std::sort(leaves.begin(), leaves.end());
  if (leaves.size() == 1 && leaves[0] != *base) {
    *tip = leaves[0];
    return true;
  }
  if (leaves.size() == 1) {
    specError(options_.at,
              "base link '" + *base + "' of " + src_.path() + " has no links below it");
    return false;
  }
  specError(options_.at, "which tip? " + src_.path() + " has " + std::to_string(leaves.size()) +
                             " leaf links below '" + *base + "': " + quotedList(leaves) +
                             "; choose one with { tip = \"" + leaves[0] + "\" }");
  return false;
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

void UrdfLoader::loadChain(const urdf::ModelInterface& model, RobotModel* out) {
  std::string base, tip;
  if (!chooseEnds(model, &base, &tip)) return;
  std::vector<urdf::JointConstSharedPtr> chain;  // tip to base
  std::string at = tip;
  while (at != base) {
    const urdf::LinkConstSharedPtr link = model.getLink(at);
    if (!link->parent_joint) {
      specError(options_.tip.empty() ? options_.at : options_.tip_range,
                "tip link '" + tip + "' is not below base link '" + base + "' in " + src_.path());
      return;
    }
    chain.push_back(link->parent_joint);
    at = link->parent_joint->parent_link_name;
  }
  std::reverse(chain.begin(), chain.end());
  RigidTransform pending;  // fixed joints since the last moving joint
  for (const urdf::JointConstSharedPtr& j : chain) {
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

void UrdfLoader::load(RobotModel* out) {
  // TinyXML 2.6 steps over a UTF-8 sequence by the length its lead byte announces, so a file
  // ending in a lead byte (e.g. 0xC6) makes it read past the string's terminating NUL (found by
  // the robot_urdf fuzzer under AddressSanitizer). Both parses (ours and liburdfdom's) get the
  // text followed by NUL padding longer than any sequence; they stop at the first NUL.
  if (!checkRobotFileKind(src_, RobotFormat::kUrdf, diags_) || !checkXmlStructure()) {
    failed_ = true;
    return;
  }
  const std::string padded = src_.text() + std::string(8, '\0');
  TiXmlDocument doc;
  doc.SetTabSize(1);
  doc.Parse(padded.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    error(rangeAt(std::max(doc.ErrorRow(), 1), std::max(doc.ErrorCol(), 1)),
          std::string("invalid XML: ") + doc.ErrorDesc());
    return;
  }
  if (!indexDocument(doc) || !checkNoPercent(robot_) || !checkSingleParents()) return;
  urdf::ModelInterfaceSharedPtr model;
  // Links in a loop (which checkTree refuses) hold each other through child_links, a cycle of
  // shared pointers that would outlive the model: the links' edges are dropped on every way
  // out. Found by the robot_urdf fuzzer (LeakSanitizer) on tests/diag/robot/models/loop.urdf.
  struct ReleaseLinks {
    const urdf::ModelInterfaceSharedPtr& model;
    ~ReleaseLinks() {
      if (!model) return;
      for (const auto& [name, link] : model->links_) {
        if (!link) continue;
        link->child_links.clear();
        link->child_joints.clear();
        link->parent_joint.reset();
      }
    }
  } release{model};
  {
    CapturedLog log;
    try {
      model = urdf::parseURDF(padded);
    } catch (const std::exception& e) {
      log.errors.insert(log.errors.begin(), e.what());
    }
    if (!model) {
      reportUrdfdomError(log.errors);
      return;
    }
  }
  if (!model->getRoot()) {
    error({0, 0}, "invalid URDF: no root link");
    return;
  }
  if (!checkTree(*model)) return;
  loadChain(*model, out);
}

}  // namespace

bool isUrdfPath(const std::string& path) {
  if (path.size() < 5) return false;
  std::string ext = path.substr(path.size() - 5);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".urdf";
}

bool loadUrdfModel(const std::string& path, const UrdfChainOptions& options, SourceFile* source,
                   DiagnosticEngine& diags, RobotModel* out) {
  std::string why;
  if (!SourceFile::load(path, source, &why)) {
    diags.error(nullptr, {}, "cannot open robot model '" + path + "'");
    return false;
  }
  return loadUrdfModelText(*source, options, diags, out);
}

bool loadUrdfModelText(const SourceFile& source, const UrdfChainOptions& options,
                       DiagnosticEngine& diags, RobotModel* out) {
  *out = RobotModel{};
  out->path = source.path();
  out->convention = DhConvention::kUrdf;
  UrdfLoader loader(source, options, diags);
  loader.load(out);
  return !loader.failed();
}

}  // namespace lc::lang
