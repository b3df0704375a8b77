#pragma once
// The .lc parser: recursive descent over the lexer's tokens, one function per grammar rule
// (each opens with its rule, Lua style; docs/language.md gives the same grammar in EBNF).
// Syntax errors are reported into the DiagnosticEngine with panic-mode recovery (skip to the
// next line, item keyword or closing brace), so one run reports many; the parser never throws
// and never crashes, and limits nesting depth.

#include "lang/ast.h"
#include "lang/compile_guard.h"
#include "lang/diagnostics.h"
#include "lang/source_file.h"

namespace lc::lang {

/// Parses a whole spec. Every syntax error is reported into `diags`; an item (or a constraint
/// line of a block) with a syntax error is left out of the tree, so the tree holds only
/// well-formed items and no ExprKind::kError node. A compiler should still stop after a parse
/// with errors: names defined by a dropped item would be reported as unknown.
/// `file` must outlive the tree's use (diagnostics point into it). A guard (may be null) can
/// stop the parse (lang/compile_guard.h): one located error, and the rest of the file unread.
SpecAst parseSpec(const SourceFile& file, DiagnosticEngine& diags,
                  const CompileGuard* guard = nullptr);

/// Parses one expression (e.g. the value of `--set goal=[1,2,3]`): the whole text must be one
/// expression. Returns nullptr (with errors in `diags`) if it is not.
ExprPtr parseExpression(const SourceFile& file, DiagnosticEngine& diags);

}  // namespace lc::lang
