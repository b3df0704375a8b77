#pragma once
// The URDF reader's parts (lang/urdf_model.h): the document checks and liburdfdom's parse in
// lang/urdf_model.cc, the chain from base to tip in lang/urdf_chain.cc. Internal to them.

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lang/diagnostics.h"
#include "lang/robot_model.h"
#include "lang/source_file.h"
#include "lang/urdf_model.h"

namespace lc::lang::urdf_loader {

inline constexpr double kMmPerMetre = 1000.0;

/// One <joint> or <link> element of the document: where it is, and for joints the names its
/// <parent> and <child> give.
struct XmlItem {
  const TiXmlElement* element = nullptr;
  std::string parent, child;
};

inline std::string attribute(const TiXmlElement* e, const char* name) {
  const char* v = e ? e->Attribute(name) : nullptr;
  return v ? v : "";
}

inline std::string childAttribute(const TiXmlElement* e, const char* child, const char* name) {
  return attribute(e ? e->FirstChildElement(child) : nullptr, name);
}

/// "a, b and c" of quoted names.
inline std::string quotedList(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " and " : ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

inline std::string formatValue(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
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
  bool checkNoLoop(const std::map<std::string, std::string>& parent_joint,
                   const std::map<std::string, std::string>& parent_link);
  /// Asks the compile's guard (UrdfChainOptions::guard) every kGuardEvery calls; true (and
  /// reported at the robot item, once) when the compile must stop.
  bool stopRequested();
  void reportUrdfdomError(const std::vector<std::string>& messages);
  bool checkTree(const urdf::ModelInterface& model);
  /// The joints from base to tip, in that order; false (reported) if tip is not below base.
  bool chainJoints(const urdf::ModelInterface& model, const std::string& base,
                   const std::string& tip, std::vector<urdf::JointConstSharedPtr>* chain);
  void loadChain(const urdf::ModelInterface& model, RobotModel* out);
  /// A leaf link below the base: how many moving joints and links lie above it.
  struct Leaf {
    std::string name;
    int moving = 0, depth = 0;
  };
  /// The leaves below `base`, the deepest first (then by name).
  std::vector<Leaf> leavesBelow(const urdf::LinkConstSharedPtr& base);
  bool chooseEnds(const urdf::ModelInterface& model, std::string* base, std::string* tip);
  RigidTransform jointOrigin(const urdf::Joint& j);
  /// No '%' (except in file names) and no xacro `${...}` in the attribute values of e, its
  /// siblings after it and their descendants; false (reported at the element) otherwise.
  bool checkAttributes(const TiXmlElement* e);
  SourceRange rangeOfValueIn(const std::string& message) const;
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
  bool stopped_ = false;
  uint64_t guard_steps_ = 0;
  const TiXmlElement* robot_ = nullptr;            ///< the <robot> element
  std::map<std::string, XmlItem> joints_, links_;  ///< the first element of each name
  std::vector<std::string> joint_order_;           ///< joint names in document order
};

}  // namespace lc::lang::urdf_loader
