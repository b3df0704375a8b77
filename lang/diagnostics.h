#pragma once
// Diagnostics as data (clang's split): the front end reports Diagnostic values into a
// DiagnosticEngine; a separate renderer prints them like clang:
//
//   specs/arm.lc:12:9: error: unknown name 'prx'; did you mean 'prox'?
//      12 |   prx >= t
//         |   ^~~
//   specs/arm.lc:9:5: note: 'prox' defined here
//
// Messages are lowercase with no trailing period.
//
// Rendering rules (golden files in tests/diag/ pin them; keep them stable):
// - Header: "path:line:col: error: msg" (line, col 1-based, col in bytes of the raw line), or
//   "error: msg" / "warning: msg" / "note: msg" when the diagnostic or note has no file.
// - Source snippet (for every located diagnostic and note): the gutter is one space, then the
//   line number right-aligned in a field of width max(4, digits), then " | " and the line.
//   The caret line has the same width of spaces, then " | ", the caret under the range begin
//   and '~' under the rest of the range on that line. A range spanning lines is underlined to
//   the end of its first line; a zero-width range shows just '^'. Trailing spaces are trimmed.
// - Tabs expand to the next multiple of 8 display columns (in the line and the caret line);
//   a UTF-8 multi-byte character counts as one display column.
// - renderAll appends "1 error generated" / "N errors generated" when there are errors
//   (warnings are not counted in that line).
// - Colour (optional): ANSI bold location, red "error", magenta "warning", cyan "note",
//   green caret line, as clang does.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "lang/source_file.h"

namespace lc::lang {

enum class Severity { kError, kWarning, kNote };

struct Note {
  const SourceFile* file = nullptr;  ///< nullptr: a note without a location
  SourceRange range;
  std::string message;
};

struct Diagnostic {
  Severity severity = Severity::kError;
  const SourceFile* file = nullptr;  ///< nullptr: no location (e.g. a command-line problem)
  SourceRange range;
  std::string message;
  std::vector<Note> notes;
};

class DiagnosticEngine {
 public:
  Diagnostic& error(const SourceFile* file, SourceRange range, std::string message);
  Diagnostic& warning(const SourceFile* file, SourceRange range, std::string message);
  /// Adds a note to the most recent diagnostic.
  void note(const SourceFile* file, SourceRange range, std::string message);

  bool hasErrors() const { return error_count_ > 0; }
  /// True once the next error would not be shown (the limit is reached): work that only
  /// improves a message, such as a "did you mean" search, can be skipped.
  bool full() const { return stopped_ || (error_limit_ > 0 && error_count_ >= error_limit_); }
  int errorCount() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return diags_; }
  /// Stop recording after this many errors (one more "too many errors" is added). 0 or a
  /// negative limit means no limit. Once stopped, later errors, warnings and notes are dropped
  /// (the returned reference then points at a scratch diagnostic that is never rendered).
  void setErrorLimit(int limit) { error_limit_ = limit; }

 private:
  Diagnostic& add(Severity severity, const SourceFile* file, SourceRange range,
                  std::string message);

  std::vector<Diagnostic> diags_;
  Diagnostic dropped_;  ///< target of reports after the limit
  bool stopped_ = false;
  bool last_dropped_ = false;  ///< notes attach to nothing when the last report was dropped
  int error_count_ = 0;
  int error_limit_ = 50;
};

/// Renders one diagnostic (with its notes) in clang style. `color` adds ANSI colours.
std::string renderDiagnostic(const Diagnostic& d, bool color = false);
/// Renders all, in order, plus a final "N errors generated" line when there were errors.
std::string renderAll(const DiagnosticEngine& engine, bool color = false);

/// Names longer than this get no "did you mean" (nobody mistypes a 100-character name, and
/// the search must stay cheap for any input), and are clipped where a message quotes them.
inline constexpr std::size_t kMaxSuggestedNameLength = 64;

/// `'name'` for a message; a name longer than kMaxSuggestedNameLength is clipped to its start
/// and says how long it is ("'abc...' (a name of 10485760 characters)"), so that one error
/// does not print megabytes.
std::string quotedName(std::string_view name);

/// A "did you mean" answer: the candidate and its edit distance (empty name: none).
struct Suggestion {
  std::string name;
  std::size_t distance = 0;
};

/// How many cells of the edit-distance matrices one "did you mean" search may compute: the
/// search then answers with the best candidate seen so far, so a query costs a bounded time
/// however many names a spec defines.
inline constexpr uint64_t kSuggestionBudget = uint64_t{1} << 22;

/// The closest candidate to `name` by edit distance (for "did you mean"), or "" if none is
/// close enough. Distance is Damerau-Levenshtein (optimal string alignment: insert, delete,
/// substitute, swap adjacent), case-sensitive. Accepted when 0 < distance <= max(1, len/3) and
/// distance < len (len = name's length), so one-letter names never get suggestions; "" when
/// len > kMaxSuggestedNameLength. Ties go to the lexicographically smallest candidate, so the
/// answer does not depend on the order of `candidates`. Cost: O(len^2) per candidate at most
/// (only distances up to len/3 are computed), so O(kMaxSuggestedNameLength^2) per candidate.
std::string closestName(const std::string& name, const std::vector<std::string>& candidates);
/// The same, with the distance, for merging answers from several candidate sets.
Suggestion closestSuggestion(const std::string& name, const std::vector<std::string>& candidates);

/// Candidates for "did you mean" indexed by length: a query looks only at names whose length is
/// within its distance bound (the distance is at least the length difference), nearest lengths
/// first and in name order, tightening the bound as better answers turn up, and stops after
/// `budget` matrix cells. Within the budget the answer is closestSuggestion's.
class NameIndex {
 public:
  NameIndex() = default;
  explicit NameIndex(std::vector<std::string> names);
  Suggestion closest(const std::string& name, uint64_t budget = kSuggestionBudget) const;

 private:
  std::vector<std::vector<std::string>> by_length_;  ///< [length]: the names, sorted
};

}  // namespace lc::lang
