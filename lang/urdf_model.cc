#include "lang/urdf_model.h"

#include <console_bridge/console.h>

#include <algorithm>
#include <set>

#include "lang/robot_model_file.h"
#include "lang/urdf_loader.h"
#include "lang/urdf_xml_scan.h"

namespace lc::lang {
namespace urdf_loader {
namespace {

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

}  // namespace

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
    if (stopRequested()) return false;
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
bool UrdfLoader::checkAttributes(const TiXmlElement* e) {
  for (; e; e = e->NextSiblingElement()) {
    for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string value = a->ValueStr();
      if (const std::size_t x = value.find("${"); x != std::string::npos) {
        const SourceRange at = rangeAt(a->Row(), a->Column());
        const std::size_t end = value.find('}', x);
        error({at.begin, at.begin + static_cast<uint32_t>(a->NameTStr().size())},
              "attribute '" + a->NameTStr() + "' of <" + e->ValueStr() +
                  "> holds the xacro "
                  "expression '" +
                  value.substr(x, std::min<std::size_t>(end - x + 1, 40)) +
                  "': run xacro first (xacro FILE > robot.urdf) and name the .urdf it writes");
        return false;
      }
      if (value.find('%') == std::string::npos || a->NameTStr() == "filename") continue;
      error(rangeOf(e), "attribute '" + a->NameTStr() + "' of <" + e->ValueStr() +
                            "> contains '%': lcrun refuses it (liburdfdom would use the text "
                            "as a printf format in its messages)");
      return false;
    }
    if (!checkAttributes(e->FirstChildElement())) return false;
  }
  return true;
}

/// A link that is the child of two joints closes a chain; liburdfdom would keep one of them and
/// report two roots instead.
bool UrdfLoader::checkSingleParents() {
  std::map<std::string, std::string> parent_joint;  // child link -> first joint naming it
  std::map<std::string, std::string> parent_link;   // child link -> its parent link
  for (const TiXmlElement* e = robot_->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    if (stopRequested()) return false;
    const std::string child = childAttribute(e, "child", "link");
    const std::string name = attribute(e, "name");
    if (child.empty()) continue;  // liburdfdom reports it
    const auto [it, fresh] = parent_joint.try_emplace(child, name);
    if (fresh) {
      parent_link.emplace(child, childAttribute(e, "parent", "link"));
      continue;
    }
    error(rangeOf(e), "link '" + child + "' is the child of two joints, '" + it->second +
                          "' and '" + name +
                          "': a closed chain (lcrun reads tree-shaped "
                          "URDFs only)");
    diags_.note(&src_, rangeOf(joints_.at(it->second).element),
                "joint '" + it->second + "' is its first parent");
    return false;
  }
  return checkNoLoop(parent_joint, parent_link);
}

/// With one parent per link, links in a loop are the ones whose chain of parents comes back
/// to them. Refused here, before liburdfdom builds them: it links them to each other with
/// shared pointers, a cycle that it leaks when it then finds no root (found by the robot_urdf
/// fuzzer under LeakSanitizer). Each link is walked up from once (a long chain is linear).
bool UrdfLoader::checkNoLoop(const std::map<std::string, std::string>& parent_joint,
                             const std::map<std::string, std::string>& parent_link) {
  enum class Seen { kOnPath, kDone };
  std::map<std::string, Seen> seen;
  for (const auto& entry : parent_link) {
    std::vector<std::string> path;  // links walked up from entry.first, not yet done
    std::string at = entry.first;
    for (auto up = parent_link.find(at); up != parent_link.end() && !seen.count(at);
         up = parent_link.find(at)) {
      if (stopRequested()) return false;
      seen[at] = Seen::kOnPath;
      path.push_back(at);
      at = up->second;
    }
    const auto found = seen.find(at);
    if (found == seen.end() || found->second == Seen::kDone) {
      for (const std::string& link : path) seen[link] = Seen::kDone;
      continue;
    }
    // `at` is on the path: the links from it to the path's end form the loop.
    std::map<std::string, std::size_t> order;  // joint name -> its place in the document
    for (std::size_t i = 0; i < joint_order_.size(); ++i) order.try_emplace(joint_order_[i], i);
    std::vector<std::string> loop;
    for (auto it = std::find(path.begin(), path.end(), at); it != path.end(); ++it) {
      loop.push_back(parent_joint.at(*it));
    }
    std::sort(loop.begin(), loop.end(),
              [&](const std::string& a, const std::string& b) { return order[a] < order[b]; });
    errorAtJoint(loop.front(), "joint" + std::string(loop.size() > 1 ? "s " : " ") +
                                   quotedList(loop) + (loop.size() > 1 ? " form" : " forms") +
                                   " a loop of links: a closed chain (lcrun reads tree-shaped "
                                   "URDFs only)");
    return false;
  }
  return true;
}

bool UrdfLoader::stopRequested() {
  if (stopped_) return true;
  if (!options_.guard || !*options_.guard || ++guard_steps_ % kGuardEvery != 0) return false;
  const std::optional<std::string> why = (*options_.guard)(0);
  if (!why) return false;
  stopped_ = true;
  specError(options_.at, "the compile stopped here, loading " + src_.path() + ": " + *why);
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
  error(at ? rangeOf(at) : rangeOfValueIn(m), "invalid URDF: " + m);
}

/// liburdfdom's number errors name the value, not the element ("lower value (1e999) is not a
/// valid float"): the first attribute written with a value the message names in () or [].
SourceRange UrdfLoader::rangeOfValueIn(const std::string& message) const {
  const std::string& text = src_.text();
  std::size_t best = std::string::npos;
  for (std::size_t open = message.find_first_of("(["); open != std::string::npos;
       open = message.find_first_of("([", open + 1)) {
    const std::size_t close = message.find(message[open] == '(' ? ')' : ']', open + 1);
    if (close == std::string::npos) break;
    const std::string value = message.substr(open + 1, close - open - 1);
    for (const char quote : {'"', '\''}) {
      std::string written = {'=', quote};
      written.append(value).push_back(quote);
      const std::size_t at = text.find(written);
      if (at != std::string::npos) best = std::min(best, at);
    }
  }
  if (best == std::string::npos) return {0, 0};
  std::size_t name = best;  // back over white space and the attribute's name
  while (name > 0 && (text[name - 1] == ' ' || text[name - 1] == '\t')) --name;
  while (name > 0 && text[name - 1] != ' ' && text[name - 1] != '\t' && text[name - 1] != '\n' &&
         text[name - 1] != '<') {
    --name;
  }
  return {static_cast<uint32_t>(name), static_cast<uint32_t>(best)};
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
    if (stopRequested()) return false;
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
  if (!indexDocument(doc) || !checkAttributes(robot_) || !checkSingleParents()) return;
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

}  // namespace urdf_loader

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
  urdf_loader::UrdfLoader loader(source, options, diags);
  loader.load(out);
  return !loader.failed();
}

}  // namespace lc::lang
