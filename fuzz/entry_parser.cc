#include <string>

#include "fuzz/fuzz_bytes.h"
#include "fuzz/fuzz_entries.h"
#include "lang/parser.h"

namespace lc::fuzz {

int parserOneInput(const uint8_t* data, std::size_t size) {
  lang::SourceFile file("fuzz.lc", fuzzBytes(data, size));
  lang::DiagnosticEngine diags;
  const lang::SpecAst ast = lang::parseSpec(file, diags);
  (void)lang::dumpAst(ast, true);
  (void)lang::renderAll(diags);
  lang::DiagnosticEngine expr_diags;
  (void)lang::parseExpression(file, expr_diags);
  return 0;
}

}  // namespace lc::fuzz
