#include "src/report/html_report.h"

#include <string_view>

#include "src/report/report_assets.h"

namespace lc::cli {

namespace {

/// The JSON text safe inside a <script> element: '<' only occurs in JSON strings, where
/// \u003c means the same, so no "</script>" or "<!--" can end or confuse the element.
std::string scriptSafe(const std::string& json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (char ch : json_text) {
    if (ch == '<') {
      out += "\\u003c";
    } else {
      out += ch;
    }
  }
  return out;
}

/// `page` with the first `marker` replaced by `text`.
void fill(std::string* page, std::string_view marker, std::string_view text) {
  const std::size_t at = page->find(marker);
  if (at != std::string::npos) page->replace(at, marker.size(), text);
}

}  // namespace

std::string reportHtml(const nlohmann::json& data) {
  std::string page(reportAsset(ReportAsset::kPage));
  // The data last: its text is the run's and must not be searched for markers.
  fill(&page, "/*LC_STYLE*/", reportAsset(ReportAsset::kViewerCss));
  fill(&page, "/*LC_THREE_LICENCE*/", reportAsset(ReportAsset::kThreeLicence));
  fill(&page, "/*LC_THREE*/", reportAsset(ReportAsset::kThreeJs));
  fill(&page, "/*LC_PLOTS*/", reportAsset(ReportAsset::kPlotsJs));
  fill(&page, "/*LC_VIEWER*/", reportAsset(ReportAsset::kViewerJs));
  fill(&page, "/*LC_DATA*/", scriptSafe(data.dump()));
  return page;
}

}  // namespace lc::cli
