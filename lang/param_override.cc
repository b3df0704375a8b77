#include "lang/param_override.h"

#include <cctype>
#include <cstdlib>

namespace lc::lang {
namespace {

/// Recursive descent over one override's text. Grammar:
///   override -> NAME '=' value
///   value    -> number | '[' value { ',' value } ']'     (at most two levels: a matrix)
///   number   -> [ '+' | '-' ] digits [ '.' digits ] [ ('e'|'E') [sign] digits ] [ deg | rad ]
class OverrideParser {
 public:
  OverrideParser(const SourceFile& file, DiagnosticEngine& diags, ParsedOverride* out)
      : file_(file), text_(file.text()), diags_(diags), out_(out) {}

  bool run() {
    skipSpace();
    const uint32_t name_begin = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
      ++pos_;
    }
    out_->name = text_.substr(name_begin, pos_ - name_begin);
    out_->name_range = {name_begin, pos_};
    skipSpace();
    if (out_->name.empty() || std::isdigit(static_cast<unsigned char>(out_->name[0])) ||
        pos_ >= text_.size() || text_[pos_] != '=') {
      return fail({0, static_cast<uint32_t>(text_.size())},
                  "expected NAME=VALUE (e.g. --set n_d=14 or --set goal=[1,2,3])");
    }
    ++pos_;
    skipSpace();
    const uint32_t value_begin = pos_;
    Item root;
    if (!value(0, &root)) return false;
    out_->value_range = {value_begin, pos_};
    skipSpace();
    if (pos_ < text_.size())
      return fail({pos_, static_cast<uint32_t>(text_.size())}, "unexpected text after the value");
    return shape(root);
  }

 private:
  bool fail(SourceRange r, const std::string& message) {
    diags_.error(&file_, r, message);
    return false;
  }
  void skipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }

  // One parsed value: a number (index into out_->numbers) or a bracketed list.
  struct Item {
    bool is_list = false;
    std::vector<Item> items;
    SourceRange range;
  };

  bool value(int level, Item* item) {
    skipSpace();
    item->range.begin = pos_;
    if (pos_ < text_.size() && text_[pos_] == '[') {
      if (level >= 2) return fail({pos_, pos_ + 1}, "a value nests at most two levels (a matrix)");
      const uint32_t open = pos_++;
      item->is_list = true;
      while (true) {
        item->items.emplace_back();
        if (!value(level + 1, &item->items.back())) return false;
        skipSpace();
        if (pos_ < text_.size() && text_[pos_] == ',') {
          ++pos_;
          continue;
        }
        if (pos_ < text_.size() && text_[pos_] == ']') {
          ++pos_;
          break;
        }
        return fail(
            {pos_, pos_ + (pos_ < text_.size() ? 1u : 0u)},
            "expected ',' or ']' (to close '[' at column " + std::to_string(open + 1) + ")");
      }
    } else if (!number()) {
      return false;
    }
    item->range.end = pos_;
    return true;
  }

  bool number() {
    const uint32_t begin = pos_;
    const char* start = text_.c_str() + pos_;
    char* end = nullptr;
    const double v = std::strtod(start, &end);
    const uint32_t stop = begin + static_cast<uint32_t>(end - start);
    // strtod also takes "inf", "nan" and hex: accept only the language's digits.
    const bool digits =
        end != start && (std::isdigit(static_cast<unsigned char>(*start)) ||
                         ((*start == '-' || *start == '+' || *start == '.') && end - start > 1));
    bool plain = digits;
    for (uint32_t i = begin; plain && i < stop; ++i) {
      const char c = text_[i];
      plain = std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
              c == '-' || c == '+';
    }
    if (!plain) {
      uint32_t e = begin;
      while (e < text_.size() && text_[e] != ',' && text_[e] != ']' && text_[e] != ' ') ++e;
      return fail({begin, std::max(e, begin + 1)}, "expected a number");
    }
    pos_ = stop;
    uint32_t suffix_end = pos_;
    while (suffix_end < text_.size() &&
           std::isalpha(static_cast<unsigned char>(text_[suffix_end]))) {
      ++suffix_end;
    }
    const std::string suffix = text_.substr(pos_, suffix_end - pos_);
    if (suffix == "e" || suffix == "E") {
      return fail({begin, suffix_end}, "malformed number: the exponent has no digits");
    }
    Unit unit = Unit::kNone;
    if (suffix == "deg")
      unit = Unit::kDeg;
    else if (suffix == "rad")
      unit = Unit::kRad;
    else if (!suffix.empty()) {
      return fail({pos_, suffix_end}, "unknown unit '" + suffix + "' (only deg and rad)");
    }
    pos_ = suffix_end;
    out_->numbers.push_back(v);
    out_->units.push_back(unit);
    return true;
  }

  bool shape(const Item& root) {
    const auto n = static_cast<uint32_t>(out_->numbers.size());
    if (!root.is_list) {
      out_->kind = Value::Kind::kScalar;
      return true;
    }
    const bool rows = root.items[0].is_list;
    for (const Item& it : root.items) {
      if (it.is_list != rows) {
        return fail(out_->value_range, "mixes numbers and vectors (a matrix is a vector of rows)");
      }
      if (rows && it.items.size() != root.items[0].items.size()) {
        return fail(it.range, "matrix rows differ in length (" + std::to_string(it.items.size()) +
                                  " here, " + std::to_string(root.items[0].items.size()) +
                                  " in row 1)");
      }
    }
    if (!rows) {
      out_->kind = Value::Kind::kVector;
      out_->rows = n;
      return true;
    }
    out_->kind = Value::Kind::kMatrix;
    out_->rows = static_cast<uint32_t>(root.items.size());
    out_->cols = static_cast<uint32_t>(root.items[0].items.size());
    return true;
  }

  const SourceFile& file_;
  const std::string& text_;
  DiagnosticEngine& diags_;
  ParsedOverride* out_;
  uint32_t pos_ = 0;
};

}  // namespace

bool parseOverride(const SourceFile& file, DiagnosticEngine& diags, ParsedOverride* out) {
  *out = ParsedOverride{};
  return OverrideParser(file, diags, out).run();
}

}  // namespace lc::lang
