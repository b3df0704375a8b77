#include "src/cli/cli_values.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace lc::cli {

bool parseNumberList(const std::string& text, std::vector<double>* out, std::string* error) {
  out->clear();
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = text.find(',', pos);
    std::string item =
        text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    if (item.empty()) {
      *error = "empty value in list '" + text + "'";
      return false;
    }
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0') {
      *error = "'" + item + "' is not a number (in '" + text + "')";
      return false;
    }
    if (!std::isfinite(v)) {
      *error = "'" + item + "' is not a finite number";
      return false;
    }
    out->push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return true;
}

bool parseByteSize(const std::string& text, uint64_t* bytes, std::string* error) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v) || v < 0) {
    *error = "'" + text + "' is not a memory size (expected e.g. 512M, 8G, 1.5GiB)";
    return false;
  }
  std::string suffix(end);
  for (char& ch : suffix) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (suffix.size() > 1 && suffix.back() == 'b') suffix.pop_back();  // "mb", "gib"
  if (suffix.size() > 1 && suffix.back() == 'i') suffix.pop_back();  // "gi"
  double scale = 1;
  if (suffix == "" || suffix == "b") {
    scale = 1;
  } else if (suffix == "k") {
    scale = 1024.0;
  } else if (suffix == "m") {
    scale = 1024.0 * 1024;
  } else if (suffix == "g") {
    scale = 1024.0 * 1024 * 1024;
  } else if (suffix == "t") {
    scale = 1024.0 * 1024 * 1024 * 1024;
  } else {
    *error = "unknown unit in memory size '" + text + "' (use K, M, G or T)";
    return false;
  }
  const double b = v * scale;
  if (b >= 1.8e19) {
    *error = "memory size '" + text + "' is too large";
    return false;
  }
  *bytes = static_cast<uint64_t>(b);
  return true;
}

bool parseTimeOption(const std::string& text, double* t, std::string* error) {
  std::vector<double> v;
  if (!parseNumberList(text, &v, error)) {
    *error = "--t: " + *error + " (a time in [0, T], T the spec's horizon)";
    return false;
  }
  if (v.size() != 1) {
    *error = "--t: '" + text + "' gives " + std::to_string(v.size()) +
             " values; give one time in [0, T]";
    return false;
  }
  if (v[0] < 0) {
    *error = "--t: " + text + " is before t = 0 (times are in [0, T])";
    return false;
  }
  *t = v[0];
  return true;
}

}  // namespace lc::cli
