#include "src/pipeline/pipeline_args.h"

namespace lc::cli {

runtime::DecomposeOptions decomposeOptions(const runtime::CompiledSpec& spec,
                                           const DecomposeRequest& request) {
  runtime::DecomposeOptions o;
  o.containment.mode = request.containment.value_or(spec.grid.containment);
  o.containment.split_depth = request.split_depth.value_or(spec.grid.split_depth);
  o.max_memory_bytes = request.max_memory_bytes;
  // The util certificate costs interval evaluations; only certified runs pay for it.
  o.certify_util = o.containment.mode == runtime::ContainmentMode::kCertified;
  return o;
}

}  // namespace lc::cli
