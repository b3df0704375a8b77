#include "lang/diagnostics.h"

#include <algorithm>
#include <cstddef>
#include <string_view>

namespace lc::lang {
namespace {

constexpr int kTabStop = 8;
constexpr int kMinLineNumberWidth = 4;
/// Source lines longer than this are shown as a window of this many bytes around the caret,
/// starting kSnippetContext bytes before it.
constexpr std::size_t kMaxSnippetBytes = 320;
constexpr std::size_t kSnippetContext = 100;

constexpr const char* kReset = "\033[0m";
constexpr const char* kBold = "\033[1m";
constexpr const char* kRed = "\033[1;31m";
constexpr const char* kMagenta = "\033[1;35m";
constexpr const char* kCyan = "\033[1;36m";
constexpr const char* kGreen = "\033[1;32m";

const char* severityName(Severity s) {
  switch (s) {
    case Severity::kError:
      return "error";
    case Severity::kWarning:
      return "warning";
    case Severity::kNote:
      return "note";
  }
  return "error";
}

const char* severityColor(Severity s) {
  switch (s) {
    case Severity::kError:
      return kRed;
    case Severity::kWarning:
      return kMagenta;
    case Severity::kNote:
      return kCyan;
  }
  return kRed;
}

bool isUtf8Continuation(char c) { return (static_cast<unsigned char>(c) & 0xC0) == 0x80; }

/// The line with tabs expanded; display_col[i] is the display column (0-based) at which byte i
/// of the raw line starts (display_col[size] is the width of the whole line).
struct ExpandedLine {
  std::string text;
  std::vector<int> display_col;
};

ExpandedLine expandLine(std::string_view raw) {
  ExpandedLine out;
  out.display_col.reserve(raw.size() + 1);
  int col = 0;
  for (char c : raw) {
    out.display_col.push_back(col);
    if (c == '\t') {
      const int next = (col / kTabStop + 1) * kTabStop;
      out.text.append(static_cast<std::size_t>(next - col), ' ');
      col = next;
    } else {
      out.text.push_back(c);
      if (!isUtf8Continuation(c)) ++col;
    }
  }
  out.display_col.push_back(col);
  return out;
}

std::string header(Severity severity, const SourceFile* file, SourceRange range,
                   const std::string& message, bool color) {
  std::string out;
  if (file != nullptr) {
    if (color) out += kBold;
    out += file->where(range.begin) + ": ";
    if (color) out += kReset;
  }
  if (color) out += severityColor(severity);
  out += severityName(severity);
  out += ":";
  if (color) out += kReset;
  out += " ";
  if (color) out += kBold;
  out += message;
  if (color) out += kReset;
  out += "\n";
  return out;
}

/// The source line of range.begin and the caret / underline beneath it.
std::string snippet(const SourceFile& file, SourceRange range, bool color) {
  const LineCol begin = file.lineCol(range.begin);
  std::string_view raw = file.lineText(begin.line);
  std::size_t b = std::min<std::size_t>(begin.col - 1, raw.size());
  std::size_t e = b;  // end byte on this line (exclusive)
  if (range.end > range.begin) {
    const LineCol end = file.lineCol(range.end);
    e = end.line == begin.line ? std::min<std::size_t>(end.col - 1, raw.size()) : raw.size();
  }
  // A very long line (generated specs: one line of megabytes) is shown as a window around the
  // caret, "..." marking what is cut, so that one error does not print the whole line.
  std::string before, after;
  if (raw.size() > kMaxSnippetBytes) {
    std::size_t ws = b > kSnippetContext ? b - kSnippetContext : 0;
    std::size_t we = std::min(raw.size(), ws + kMaxSnippetBytes);
    while (ws > 0 && isUtf8Continuation(raw[ws])) --ws;
    while (we < raw.size() && isUtf8Continuation(raw[we])) ++we;
    if (ws > 0) before = "...";
    if (we < raw.size()) after = "...";
    raw = raw.substr(ws, we - ws);
    b -= ws;
    e = std::min(e, we) - ws;
  }
  const ExpandedLine line = expandLine(raw);
  const int shift = static_cast<int>(before.size());
  const int caret_col = line.display_col[b] + shift;
  const int end_col = std::max(line.display_col[e] + shift, caret_col + 1);

  std::string caret_line(static_cast<std::size_t>(caret_col), ' ');
  caret_line += '^';
  caret_line.append(static_cast<std::size_t>(end_col - caret_col - 1), '~');

  const std::string number = std::to_string(begin.line);
  const int width = std::max<int>(kMinLineNumberWidth, static_cast<int>(number.size()));
  std::string out(static_cast<std::size_t>(1 + width) - number.size(), ' ');
  out += number;
  out += " |";
  if (!line.text.empty()) out += " " + before + line.text + after;
  while (!out.empty() && out.back() == ' ') out.pop_back();
  out += "\n";
  out.append(static_cast<std::size_t>(1 + width), ' ');
  out += " | ";
  if (color) out += kGreen;
  out += caret_line;
  if (color) out += kReset;
  out += "\n";
  return out;
}

/// Optimal-string-alignment distance (Damerau-Levenshtein with adjacent swaps) of x and y if
/// it is at most `bound`, else bound + 1. Only the band |i - j| <= bound of the matrix is
/// computed (a cell outside it is more than bound: the distance is at least the length
/// difference), three rows at a time, and the scan stops once a whole row exceeds bound:
/// O(|x| * bound) time and O(|y|) memory, where the full matrix of two long names would not fit.
/// The rows are kept between calls; `cells` counts the matrix cells computed.
class EditDistance {
 public:
  std::size_t bounded(std::string_view x, std::string_view y, std::size_t bound);
  uint64_t cells = 0;

 private:
  std::vector<std::size_t> before_, prev_, cur_;
};

std::size_t EditDistance::bounded(std::string_view x, std::string_view y, std::size_t bound) {
  const std::size_t n = x.size(), m = y.size();
  const std::size_t over = bound + 1;
  ++cells;
  if ((n > m ? n - m : m - n) > bound) return over;
  // Entries outside the band stay `over`, which is <= their true value, so no path through
  // them can come out at or below bound.
  before_.assign(m + 1, over);
  prev_.assign(m + 1, over);
  cur_.assign(m + 1, over);
  for (std::size_t j = 0; j <= std::min(m, bound); ++j) prev_[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    std::fill(cur_.begin(), cur_.end(), over);
    if (i <= bound) cur_[0] = i;
    const std::size_t lo = i > bound ? i - bound : 1;
    const std::size_t hi = std::min(m, i + bound);
    std::size_t row_min = cur_[0];
    for (std::size_t j = lo; j <= hi; ++j) {
      const std::size_t cost = x[i - 1] == y[j - 1] ? 0 : 1;
      std::size_t d = std::min({prev_[j] + 1, cur_[j - 1] + 1, prev_[j - 1] + cost});
      if (i > 1 && j > 1 && x[i - 1] == y[j - 2] && x[i - 2] == y[j - 1]) {
        d = std::min(d, before_[j - 2] + 1);
      }
      cur_[j] = std::min(d, over);
      row_min = std::min(row_min, cur_[j]);
    }
    cells += m + 1;
    if (row_min > bound) return over;
    std::swap(before_, prev_);
    std::swap(prev_, cur_);
  }
  return std::min(prev_[m], over);
}

/// One "did you mean" search: candidates are offered one at a time, the best kept (smallest
/// distance, then smallest name), and the bound shrinks to the best distance so far.
class SuggestionSearch {
 public:
  explicit SuggestionSearch(const std::string& name)
      : name_(name), limit_(std::max<std::size_t>(1, name.size() / 3)) {}

  /// False when the name gets no suggestion at all (too long).
  bool searching() const { return name_.size() <= kMaxSuggestedNameLength; }
  /// The largest distance a candidate may have and still win (or tie).
  std::size_t bound() const { return best_.name.empty() ? limit_ : best_.distance; }
  uint64_t cells() const { return distance_.cells; }

  void offer(const std::string& c) {
    const std::size_t len_diff =
        c.size() > name_.size() ? c.size() - name_.size() : name_.size() - c.size();
    if (len_diff > bound()) return;
    const std::size_t dist = distance_.bounded(name_, c, bound());
    if (dist == 0 || dist > bound() || dist >= name_.size()) return;
    if (best_.name.empty() || dist < best_.distance || (dist == best_.distance && c < best_.name)) {
      best_ = {c, dist};
    }
  }

  const Suggestion& best() const { return best_; }

 private:
  const std::string& name_;
  std::size_t limit_;
  Suggestion best_;
  EditDistance distance_;
};

}  // namespace

Diagnostic& DiagnosticEngine::add(Severity severity, const SourceFile* file, SourceRange range,
                                  std::string message) {
  if (stopped_) {
    last_dropped_ = true;
    dropped_ = Diagnostic{};
    return dropped_;
  }
  if (severity == Severity::kError && error_limit_ > 0 && error_count_ >= error_limit_) {
    // Like clang's -ferror-limit: one final error, then silence.
    stopped_ = true;
    last_dropped_ = true;
    Diagnostic stop;
    stop.message = "too many errors emitted, stopping now";
    diags_.push_back(std::move(stop));
    ++error_count_;
    dropped_ = Diagnostic{};
    return dropped_;
  }
  last_dropped_ = false;
  Diagnostic d;
  d.severity = severity;
  d.file = file;
  d.range = range;
  d.message = std::move(message);
  diags_.push_back(std::move(d));
  if (severity == Severity::kError) ++error_count_;
  return diags_.back();
}

Diagnostic& DiagnosticEngine::error(const SourceFile* file, SourceRange range,
                                    std::string message) {
  return add(Severity::kError, file, range, std::move(message));
}

Diagnostic& DiagnosticEngine::warning(const SourceFile* file, SourceRange range,
                                      std::string message) {
  return add(Severity::kWarning, file, range, std::move(message));
}

void DiagnosticEngine::note(const SourceFile* file, SourceRange range, std::string message) {
  if (last_dropped_ || diags_.empty()) return;
  diags_.back().notes.push_back(Note{file, range, std::move(message)});
}

std::string renderDiagnostic(const Diagnostic& d, bool color) {
  std::string out = header(d.severity, d.file, d.range, d.message, color);
  if (d.file != nullptr) out += snippet(*d.file, d.range, color);
  for (const Note& n : d.notes) {
    out += header(Severity::kNote, n.file, n.range, n.message, color);
    if (n.file != nullptr) out += snippet(*n.file, n.range, color);
  }
  return out;
}

std::string renderAll(const DiagnosticEngine& engine, bool color) {
  std::string out;
  for (const Diagnostic& d : engine.all()) out += renderDiagnostic(d, color);
  const int n = engine.errorCount();
  if (n == 1) {
    out += "1 error generated\n";
  } else if (n > 1) {
    out += std::to_string(n) + " errors generated\n";
  }
  return out;
}

std::string quotedName(std::string_view name) {
  if (name.size() <= kMaxSuggestedNameLength) return "'" + std::string(name) + "'";
  constexpr std::size_t kShown = 32;
  std::size_t cut = kShown;
  while (cut > 0 && isUtf8Continuation(name[cut])) --cut;
  return "'" + std::string(name.substr(0, cut)) + "...' (a name of " + std::to_string(name.size()) +
         " characters)";
}

Suggestion closestSuggestion(const std::string& name, const std::vector<std::string>& candidates) {
  SuggestionSearch search(name);
  if (!search.searching()) return {};
  for (const std::string& c : candidates) search.offer(c);
  return search.best();
}

std::string closestName(const std::string& name, const std::vector<std::string>& candidates) {
  return closestSuggestion(name, candidates).name;
}

NameIndex::NameIndex(std::vector<std::string> names) {
  for (std::string& n : names) {
    if (n.size() > kMaxSuggestedNameLength + kMaxSuggestedNameLength / 3) continue;
    if (by_length_.size() <= n.size()) by_length_.resize(n.size() + 1);
    by_length_[n.size()].push_back(std::move(n));
  }
  for (auto& bucket : by_length_) std::sort(bucket.begin(), bucket.end());
}

Suggestion NameIndex::closest(const std::string& name, uint64_t budget) const {
  SuggestionSearch search(name);
  if (!search.searching()) return {};
  const std::size_t n = name.size();
  for (std::size_t diff = 0; diff <= search.bound(); ++diff) {
    for (const std::size_t len : {n - diff, n + diff}) {
      if (len > n + diff || len >= by_length_.size() || (diff == 0 && len != n)) continue;
      for (const std::string& c : by_length_[len]) {
        if (search.cells() >= budget || diff > search.bound()) return search.best();
        search.offer(c);
      }
      if (diff == 0) break;
    }
  }
  return search.best();
}

}  // namespace lc::lang
