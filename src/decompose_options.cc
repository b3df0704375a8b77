#include "src/decompose_options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "src/cli_common.h"

namespace lc::cli {

void addDecomposeOptions(CLI::App* sub, DecomposeCliOptions* opts) {
  sub->add_option("--containment", opts->containment,
                  "cell containment: certified (inside only when proved by interval arithmetic; "
                  "the default) or fast (NLopt local maxima as evidence)")
      ->check(CLI::IsMember({"fast", "certified"}));
  sub->add_option("--split-depth", opts->split_depth,
                  "certified mode: bisection depth for undecided cells (default: the spec's, 4)")
      ->check(wholeNumberValidator(0, 30, "a bisection depth"));
  sub->add_option("--max-memory", opts->max_memory,
                  "refuse to start when the decomposition would need more memory than this "
                  "(e.g. 512M, 8G; default min(RAM/2, 8G))");
}

CLI::Validator wholeNumberValidator(long lo, long hi, const std::string& meaning) {
  return CLI::Validator(
      [lo, hi, meaning](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long v = std::strtol(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || errno != 0 || v < lo || v > hi) {
          return "'" + text + "' is not " + meaning + ": give a whole number from " +
                 std::to_string(lo) + " to " + std::to_string(hi);
        }
        return "";
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

CLI::Validator secondsValidator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0) {
          return "'" + text + "' is not a number of seconds >= 0";
        }
        return "";
      },
      "SECONDS");
}

bool makeDecomposeOptions(const runtime::CompiledSpec& spec, const DecomposeCliOptions& cli,
                          runtime::DecomposeOptions* out, std::string* error) {
  runtime::DecomposeOptions o;
  o.mode = spec.grid.containment;
  if (cli.containment == "fast") o.mode = runtime::ContainmentMode::kFast;
  if (cli.containment == "certified") o.mode = runtime::ContainmentMode::kCertified;
  o.split_depth = cli.split_depth >= 0 ? cli.split_depth : spec.grid.split_depth;
  o.max_memory_bytes = defaultMaxMemory();
  if (!cli.max_memory.empty() && !parseByteSize(cli.max_memory, &o.max_memory_bytes, error)) {
    *error = "--max-memory: " + *error;
    return false;
  }
  // The util certificate costs interval evaluations; only certified runs pay for it.
  o.certify_util = o.mode == runtime::ContainmentMode::kCertified;
  *out = o;
  return true;
}

}  // namespace lc::cli
