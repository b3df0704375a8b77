#include "lang/urdf_xml_scan.h"

#include <algorithm>
#include <string_view>

namespace lc::lang {
namespace {

/// TinyXML's IsWhiteSpace in the C locale.
bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

/// TinyXML's IsAlpha / IsAlphaNum: ASCII letters (and digits), and every byte from 127 up.
bool isAlpha(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 127 || (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z');
}
bool isNameChar(char c) {
  return isAlpha(c) || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.' || c == ':';
}

bool startsWith(std::string_view s, std::size_t at, std::string_view word, bool any_case) {
  if (s.size() - std::min(at, s.size()) < word.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i) {
    char a = s[at + i], b = word[i];
    if (any_case && a >= 'A' && a <= 'Z') a = static_cast<char>(a - 'A' + 'a');
    if (a != b) return false;
  }
  return true;
}

constexpr std::size_t kEnd = std::string_view::npos;

/// One reading of the text in TinyXML's steps. Every step returns where TinyXML goes on, or
/// kEnd where it stops (the end of the text, or an error of its own).
class Scanner {
 public:
  Scanner(std::string_view text, int max_depth)
      : s_(text.substr(0, text.find('\0'))), max_depth_(max_depth) {}

  XmlScanResult run();

 private:
  std::size_t skipSpace(std::size_t p) const {
    while (p < s_.size() && isSpace(s_[p])) ++p;
    return p;
  }
  std::size_t after(std::string_view end, std::size_t from) const {
    const std::size_t at = s_.find(end, std::min(from, s_.size()));
    return at == kEnd ? kEnd : at + end.size();
  }
  std::size_t readName(std::size_t p) const {
    if (p >= s_.size() || !(isAlpha(s_[p]) || s_[p] == '_')) return kEnd;
    while (p < s_.size() && isNameChar(s_[p])) ++p;
    return p;
  }
  /// name = "value" | name = 'value' | name = value (TiXmlAttribute::Parse).
  std::size_t attribute(std::size_t p) const;
  /// <?xml ... > (TiXmlDeclaration::Parse): version, encoding and standalone are attributes,
  /// anything else is stepped over up to white space or '>'.
  std::size_t declaration(std::size_t p) const;
  /// A start tag from its '<' (TiXmlElement::Parse); *opens: it is not an empty element.
  std::size_t startTag(std::size_t p, bool* opens) const;
  /// The item at a '<': where the scan goes on; updates the depth.
  std::size_t item(std::size_t p, XmlScanResult* out);

  std::string_view s_;
  int max_depth_;
  int depth_ = 0;
};

std::size_t Scanner::attribute(std::size_t p) const {
  p = readName(p);
  if (p == kEnd) return kEnd;
  p = skipSpace(p);
  if (p >= s_.size() || s_[p] != '=') return kEnd;
  p = skipSpace(p + 1);
  if (p >= s_.size()) return kEnd;
  if (s_[p] == '"' || s_[p] == '\'') return after(s_.substr(p, 1), p + 1);
  for (; p < s_.size() && !isSpace(s_[p]) && s_[p] != '/' && s_[p] != '>'; ++p) {
    if (s_[p] == '"' || s_[p] == '\'') return kEnd;
  }
  return p < s_.size() ? p : kEnd;
}

std::size_t Scanner::declaration(std::size_t p) const {
  while (p < s_.size()) {
    if (s_[p] == '>') return p + 1;
    p = skipSpace(p);
    if (startsWith(s_, p, "version", true) || startsWith(s_, p, "encoding", true) ||
        startsWith(s_, p, "standalone", true)) {
      p = attribute(p);
      if (p == kEnd) return kEnd;
    } else {
      while (p < s_.size() && s_[p] != '>' && !isSpace(s_[p])) ++p;
    }
  }
  return kEnd;
}

std::size_t Scanner::startTag(std::size_t p, bool* opens) const {
  p = readName(skipSpace(p + 1));
  while (p != kEnd) {
    p = skipSpace(p);
    if (p >= s_.size()) return kEnd;
    if (s_[p] == '/') {
      *opens = false;
      return p + 1 < s_.size() && s_[p + 1] == '>' ? p + 2 : kEnd;
    }
    if (s_[p] == '>') {
      *opens = true;
      return p + 1;
    }
    p = attribute(p);
  }
  return kEnd;
}

std::size_t Scanner::item(std::size_t p, XmlScanResult* out) {
  const char next = p + 1 < s_.size() ? s_[p + 1] : '\0';
  if (next == '/') {  // an end tag (TinyXML checks its name; a wrong one stops it)
    depth_ = std::max(0, depth_ - 1);
    return after(">", p);
  }
  if (startsWith(s_, p, "<?xml", true)) return declaration(p + 5);
  if (startsWith(s_, p, "<!--", false)) return after("-->", p + 4);
  if (startsWith(s_, p, "<![CDATA[", false)) return after("]]>", p + 9);
  if (startsWith(s_, p, "<!doctype", true)) {
    out->problem = XmlScanResult::Problem::kDoctype;
    out->offset = p;
    return kEnd;
  }
  if (next != '!' && (isAlpha(next) || next == '_')) {
    bool opens = false;
    const std::size_t end = startTag(p, &opens);
    // TinyXML is one level deeper from the start tag on, also when the tag then fails.
    out->max_depth = std::max(out->max_depth, depth_ + 1);
    if (depth_ + 1 > max_depth_) {
      out->problem = XmlScanResult::Problem::kTooDeep;
      out->offset = p;
      return kEnd;
    }
    if (end != kEnd && opens) ++depth_;
    return end;
  }
  return after(">", p + 1);  // anything else up to its '>' (TiXmlUnknown)
}

XmlScanResult Scanner::run() {
  XmlScanResult out;
  std::size_t p = startsWith(s_, 0, "\xEF\xBB\xBF", false) ? 3 : 0;
  while (p != kEnd && p < s_.size()) {
    p = s_.find('<', p);  // text runs to the next '<'
    if (p != kEnd) p = item(p, &out);
  }
  return out;
}

}  // namespace

XmlScanResult scanXmlStructure(std::string_view text, int max_depth) {
  return Scanner(text, max_depth).run();
}

}  // namespace lc::lang
