#pragma once
// The files report.html is made of (src/report/html/ and Debian's libjs-three), built into the
// program by cmake/embed_files.cmake: lcrun reads no file at run time to write the page.

#include <string_view>

namespace lc::cli {

enum class ReportAsset {
  kThreeJs,       ///< three.min.js, r111 (Debian libjs-three)
  kThreeLicence,  ///< three.js's MIT licence, kept beside it in the page
  kPage,          ///< the page around the data (html/page.html)
  kPlotsJs,       ///< the heat map, fig4 and the tables (html/plots.js)
  kViewerJs,      ///< the 3-D views and the animation (html/viewer.js)
  kViewerCss,     ///< its style (html/viewer.css)
};

/// The bytes of `asset`.
std::string_view reportAsset(ReportAsset asset);

}  // namespace lc::cli
