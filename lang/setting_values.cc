// What every block's lowering shares: the items of one kind, the keys of a settings block,
// and setting values as constants, angles and booleans.

#include <algorithm>
#include <cmath>

#include "lang/spec_builder.h"

namespace lc::lang {

bool SpecBuilder::admitItem(const Item& item, const char* keyword, bool at_most_one,
                            const Item** first) {
  if (at_most_one && *first) {
    error(item.keyword, std::string("a spec has at most one '") + keyword + "'");
    note((*first)->keyword, std::string("first '") + keyword + "' here");
    return false;
  }
  if (!*first) *first = &item;
  return true;
}

bool SpecBuilder::checkKey(const Setting& s, const std::vector<std::string>& keys,
                           const char* block, std::vector<const Setting*>* seen) {
  if (std::find(keys.begin(), keys.end(), s.key.text) == keys.end()) {
    const std::string guess = closestName(s.key.text, keys);
    std::string list;
    for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
    error(s.key.range, std::string("unknown ") + block + " setting '" + s.key.text + "'" +
                           (guess.empty() ? " (the settings are " + list + ")"
                                          : "; did you mean '" + guess + "'?"));
    return false;
  }
  // Only `range` names a joint (docs/language.md "Lattice ranges").
  if (s.key.text == "range" && s.joint.text.empty()) {
    error(s.key.range, "'range' needs the joint it is for, as in 'range q1 = [-90deg, 90deg]'");
    return false;
  }
  if (s.key.text != "range" && !s.joint.text.empty()) {
    error(s.joint.range, "'" + s.key.text + "' is not set per joint: write '" + s.key.text +
                             " = ..' (only 'range' names a joint)");
    return false;
  }
  const std::string name = s.key.text + (s.joint.text.empty() ? "" : " " + s.joint.text);
  for (const Setting* other : *seen) {
    if (other->key.text == s.key.text && other->joint.text == s.joint.text) {
      error(s.key.range, "'" + name + "' is set twice");
      note(other->key.range, "first set here");
      return false;
    }
  }
  seen->push_back(&s);
  return true;
}

Value SpecBuilder::lowerSettingValue(const Setting& s, const char* construct) {
  LowerContext ctx;
  ctx.allow_q = ctx.allow_t = false;
  ctx.construct = construct;
  return lowerer_->lower(*s.value, nullptr, ctx);
}

std::optional<double> SpecBuilder::constantSetting(const Setting& s, const char* construct) {
  return constantValue(s, lowerSettingValue(s, construct));
}

std::optional<double> SpecBuilder::constantValue(const Setting& s, const Value& v) {
  if (!v.ok()) return std::nullopt;
  double x = 0;
  if (!v.isScalar() || !dag_.isConstant(v.elem().node, &x)) {
    settingError(s,
                 "'" + s.key.text + "' must be a constant number, got " +
                     (v.isScalar() ? "an expression that depends on the joints" : v.shapePhrase()));
    return std::nullopt;
  }
  if (v.elem().dim == Dim::kAngle || v.elem().dim == Dim::kLength) {
    settingError(s, "'" + s.key.text + "' is a plain number, not " + dimPhrase(v.elem().dim));
    return std::nullopt;
  }
  return x;
}

std::optional<double> SpecBuilder::constantAngleSetting(const Setting& s, const char* construct,
                                                        const char* kind) {
  const Value v = lowerSettingValue(s, construct);
  if (!v.ok()) return std::nullopt;
  double x = 0;
  if (!v.isScalar() || !dag_.isConstant(v.elem().node) ||
      (v.elem().dim != Dim::kAngle && v.elem().dim != Dim::kFree)) {
    settingError(s, "'" + s.key.text + "' must be a constant " + kind + ", got " +
                        (v.isScalar() ? std::string(dimPhrase(v.elem().dim)) : v.shapePhrase()));
    return std::nullopt;
  }
  dag_.isConstant(lowerer_->ops().withDim(v.elem(), Dim::kAngle).node, &x);
  if (!std::isfinite(x)) {
    settingError(s, "'" + s.key.text + "' must be a finite angle, got " + formatNumber(x));
    return std::nullopt;
  }
  return x;
}

std::optional<bool> SpecBuilder::boolSetting(const Setting& s) {
  if (s.value->kind == ExprKind::kBool) return s.value->boolean;
  settingError(s, "'" + s.key.text + "' must be true or false");
  return std::nullopt;
}

}  // namespace lc::lang
