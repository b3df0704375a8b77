#pragma once
// A scan of a URDF's XML structure before any parser sees it. TinyXML 2.6, which both lcrun's
// own parse and liburdfdom's use, parses nested elements by recursion without a bound, so a
// deeply nested file (50,000 elements inside an ignored <gazebo>) overflows the stack. The scan
// finds the first element that would nest deeper than a bound, without recursion.
//
// It reads the text as TinyXML does (comments, CDATA sections, declarations, processing
// instructions and other `<!...>` / `<?...>` items, start tags with quoted or unquoted
// attribute values, end tags), so that its depth is never below the parser's: it must be given
// text that is valid UTF-8 without U+FEFF after the start and without U+FFFE / U+FFFF, where
// TinyXML's UTF-8 and legacy readings (lcrun's and liburdfdom's) agree on every '<' and '>'
// (checkRobotFileKind, lang/robot_model_file.h, refuses the rest). It stops where TinyXML would
// stop with an error, or at a NUL.

#include <cstddef>
#include <string_view>

namespace lc::lang {

/// How deep elements may nest in a URDF (the <robot> element is depth 1). Real URDFs nest
/// fewer than 10 levels; TinyXML's recursion takes a few hundred bytes of stack per level.
inline constexpr int kMaxUrdfNesting = 256;

struct XmlScanResult {
  enum class Problem {
    kNone,
    kTooDeep,  ///< the element at `offset` is nested deeper than the bound
    kDoctype,  ///< a <!DOCTYPE ...> at `offset` (entities are not supported)
  };
  Problem problem = Problem::kNone;
  std::size_t offset = 0;
  int max_depth = 0;  ///< the deepest nesting seen (up to the problem, if any)
};

/// Scans `text` (see above) for nesting deeper than `max_depth` and for a DOCTYPE.
XmlScanResult scanXmlStructure(std::string_view text, int max_depth = kMaxUrdfNesting);

}  // namespace lc::lang
