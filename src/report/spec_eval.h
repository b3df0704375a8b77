#pragma once
// A compiled spec's values at one configuration (degrees, one value per task joint): what
// `lcrun eval` prints and the Python module's Spec.eval returns, built in one place.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ir/compiled_spec.h"

namespace lc::cli {

/// "" when q has one value per task joint, else "3 values, but the spec has 2 task joints
/// (q1, q2)" (the caller names what gave them: "--at gives ...").
std::string jointCountError(const runtime::CompiledSpec& spec, std::size_t values);

/// The time a spec is evaluated at: time-extended specs read t (default 0, said in the answer);
/// time-free specs have no t to give (their progress literals are reduced to util,
/// docs/semantics.md 2). "" when `t` fits the spec, else why not.
std::string timeError(const runtime::CompiledSpec& spec, std::optional<double> t);

/// The object `lcrun eval` prints: spec, q_deg, t and t_from (time-extended specs only),
/// position (mm, when the spec has one), util, phi (null where not finite), in_limits, in_fct,
/// grad_util (per degree), literals (the task's and the static faults' constraints: name,
/// where, text, h, holds). q_deg must have one value per task joint and `t` fit the spec
/// (timeError). False with *error when a value is not a finite number (naming the source of
/// the instruction that went non-finite).
bool evalSpecAt(const runtime::CompiledSpec& spec, const std::vector<double>& q_deg,
                std::optional<double> t, nlohmann::ordered_json* out, std::string* error);

}  // namespace lc::cli
