#pragma once
// The fuzz entry points, one per libFuzzer target, kept out of the LLVMFuzzerTestOneInput
// wrappers so the regression replay (fuzz/fuzz_replay.cc, a ctest under gcc too) runs exactly
// the code the fuzzers ran. Each takes any bytes and must never crash, hang or trip ASan/UBSan.

#include <cstddef>
#include <cstdint>

namespace lc::fuzz {

/// Lexer and parser: parse, dump the AST, render the diagnostics; also parse as an expression.
int parserOneInput(const uint8_t* data, std::size_t size);

/// The whole front end: lexer, parser, resolver, compiler (compileSpecText) and, when the spec
/// compiles, the tape evaluators at one point and over the joint-limit box. The spec is
/// compiled as if it were a file in the repository's specs/ folder, so `robot r =
/// "robots/planar2r.yaml"` (and every spec in specs/) finds a real robot. Bytes after the first
/// NUL are `--set` texts separated by NULs.
int frontendOneInput(const uint8_t* data, std::size_t size);

/// The robot YAML loader (loadRobotModelText) on any bytes.
int robotYamlOneInput(const uint8_t* data, std::size_t size);

/// The URDF reader (loadUrdfModelText, default chain) on any bytes.
int robotUrdfOneInput(const uint8_t* data, std::size_t size);

}  // namespace lc::fuzz
