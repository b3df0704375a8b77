#include "src/pipeline/run_checkpoint.h"

#include <fmt/core.h>

#include "lang/compiler.h"
#include "lc_version.h"  // generated at build time (cmake/write_version.cmake)
#include "runtime/cells/decompose.h"
#include "runtime/exec/bytes.h"

namespace lc::cli {

std::string lcrunVersion() { return LC_VERSION_STRING; }

runtime::CheckpointIdentity checkpointIdentity(const PipelineArgs& args,
                                               const lang::CompileResult& compiled,
                                               const runtime::DecomposeOptions& options) {
  runtime::CheckpointIdentity id;
  id.version = "lcrun " + lcrunVersion();
  for (const auto& file : compiled.files) {
    if (file->path() == "--set") continue;  // the overrides' own source: in params below
    if (!id.spec.empty()) id.spec += "; ";
    id.spec += fmt::format("{} ({} bytes, fnv1a64 {:#018x})", file->path(), file->text().size(),
                           runtime::fnv1a64(file->text()));
  }
  std::string sets;
  for (const std::string& s : args.sets) sets += (sets.empty() ? "" : " ") + s;
  const runtime::ContainmentOptions& c = options.containment;
  id.params = fmt::format("--set [{}]; containment {}; split depth {}; utility certificate {}",
                          sets, c.mode == runtime::ContainmentMode::kFast ? "fast" : "certified",
                          c.split_depth, options.certify_util ? "on" : "off");
  return id;
}

}  // namespace lc::cli
