// libFuzzer target: lc::fuzz::robotUrdfOneInput (fuzz/fuzz_entries.h) on every input.
//   scripts/fuzz.sh 60 robot_urdf_fuzzer
#include "fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return lc::fuzz::robotUrdfOneInput(data, size);
}
