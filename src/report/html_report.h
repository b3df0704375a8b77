#pragma once
// report.html (docs/outputs.md): one self-contained page, the data of src/report/report_data.h
// in a JSON script element, the viewer (src/report/html/) and three.js (with its licence)
// inlined. It loads nothing: no network, no other file.

#include <nlohmann/json.hpp>
#include <string>

namespace lc::cli {

/// The page for `data` (reportData's object).
std::string reportHtml(const nlohmann::json& data);

}  // namespace lc::cli
