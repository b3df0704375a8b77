#include "lang/parser.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace lc::lang {
namespace {

struct Parsed {
  std::string dump;
  std::vector<std::string> errors;  ///< "line:col: message"
};

Parsed parse(const std::string& text) {
  SourceFile f("t.lc", text);
  DiagnosticEngine diags;
  const SpecAst ast = parseSpec(f, diags);
  Parsed p{dumpAst(ast), {}};
  for (const Diagnostic& d : diags.all()) {
    const LineCol lc = f.lineCol(d.range.begin);
    p.errors.push_back(std::to_string(lc.line) + ":" + std::to_string(lc.col) + ": " + d.message);
  }
  return p;
}

// The dump of a well-formed spec (fails the test on any error).
std::string ok(const std::string& text) {
  Parsed p = parse(text);
  EXPECT_TRUE(p.errors.empty()) << text << "\n" << (p.errors.empty() ? "" : p.errors[0]);
  return p.dump;
}

std::string expr(const std::string& text) {
  std::string d = ok("let x = " + text + "\n");
  const std::string head = "(let x ";
  EXPECT_EQ(d.substr(0, head.size()), head);
  return d.substr(head.size(), d.size() - head.size() - 2);
}

std::string firstError(const std::string& text) {
  Parsed p = parse(text);
  return p.errors.empty() ? "<no error>" : p.errors[0];
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- every item

TEST(Parser, ParsesThePumaSpecsAsWritten) {
  for (const char* name : {"specs/puma560.lc", "specs/puma560_reachable.lc"}) {
    const std::string text = readFile(std::string(LC_SOURCE_DIR) + "/" + name);
    ASSERT_FALSE(text.empty()) << name;
    const std::string d = ok(text);
    EXPECT_NE(d.find("(robot puma \"robots/puma560.yaml\")\n(joints (range 1 5))\n"),
              std::string::npos)
        << d;
    EXPECT_NE(d.find("(let prox (/ (- d_max (call norm (- p goal))) d_max))\n"
                     "(task (>= prox t))\n(grid (n_d n_d))\n"
                     "(fault frozen (args j) (for j (range 1 5)))\n"
                     "(path ft (vector (- 171) (- 171) 27 153 (- 27)))\n"
                     "(baseline joint_interpolated)\n"),
              std::string::npos)
        << d;
  }
}

TEST(Parser, RobotJointsParamLetDef) {
  EXPECT_EQ(ok("robot arm = \"r.yaml\"\n"), "(robot arm \"r.yaml\")\n");
  EXPECT_EQ(ok("joints 1, 2, 4..6\n"), "(joints 1 2 (range 4 6))\n");
  EXPECT_EQ(ok("param g = [1, 2]\nlet y = g[1]"), "(param g (vector 1 2))\n(let y (index g 1))\n");
  EXPECT_EQ(ok("def f(x, y) = x * y\ndef k() = 1"), "(def f (x y) (* x y))\n(def k () 1)\n");
}

TEST(Parser, TaskLinesAreSeparateConstraints) {
  EXPECT_EQ(
      ok("task {\n  prox >= t\n\n  z_of(position(q)) >= 100 or q[1] <= 0deg\n}\n"),
      "(task (>= prox t) (or (>= (call z_of (call position q)) 100) (<= (index q 1) 0deg)))\n");
  EXPECT_EQ(ok("task { a < 1 }"), "(task (< a 1))\n");
  EXPECT_EQ(ok("task { a < 1; b > 2 }"), "(task (< a 1) (> b 2))\n");
  EXPECT_EQ(ok("task\n{\n a < 1\n}"), "(task (< a 1))\n");
  EXPECT_EQ(ok("task {\n a < 1\n   and b < 2\n}"), "(task (and (< a 1) (< b 2)))\n");
}

TEST(Parser, FaultForms) {
  EXPECT_EQ(ok("fault box {\n  norm(position(q) - [400, -200, 900]) >= 150\n}\n"),
            "(fault box (block (>= (call norm (- (call position q) (vector 400 (- 200) 900))) "
            "150)))\n");
  EXPECT_EQ(ok("fault frozen(2, 3)"), "(fault frozen (args 2 3))\n");
  EXPECT_EQ(ok("fault frozen(j) for j in 1..5"), "(fault frozen (args j) (for j (range 1 5)))\n");
  EXPECT_EQ(ok("fault frozen(j, k) for j in 1..5, k in j+1..5"),
            "(fault frozen (args j k) (for j (range 1 5)) (for k (range (+ j 1) 5)))\n");
  EXPECT_EQ(ok("fault stuck { q[1] == 10deg }"), "(fault stuck (block (== (index q 1) 10deg)))\n");
}

TEST(Parser, SettingBlocks) {
  EXPECT_EQ(ok("grid {\n  n_d = 20\n  origin = -180deg\n  containment = certified\n"
               "  split_depth = 4\n}"),
            "(grid (n_d 20) (origin (- 180deg)) (containment certified) (split_depth 4))\n");
  EXPECT_EQ(ok("grid { n_d = 20  containment = fast, split_depth = 2 }"),
            "(grid (n_d 20) (containment fast) (split_depth 2))\n");
  EXPECT_EQ(ok("settings { horizon = 1  goal_tol = 1e-6  joint_limits = true }"),
            "(settings (horizon 1) (goal_tol 1e-06) (joint_limits true))\n");
  EXPECT_EQ(ok("output {\n directory = \"out/x\"\n export_cells = false\n}"),
            "(output (directory \"out/x\") (export_cells false))\n");
  EXPECT_EQ(ok("grid {}"), "(grid)\n");
}

TEST(Parser, PerfPathBaseline) {
  EXPECT_EQ(ok("perf = if Lw < 1 then Lw else 1 + util"), "(perf (if (< Lw 1) Lw (+ 1 util)))\n");
  EXPECT_EQ(ok("perf {\n  Lw\n}"), "(perf Lw)\n");
  EXPECT_EQ(ok("path ft from [1, 2rad]"), "(path ft (vector 1 2rad))\n");
  EXPECT_EQ(ok("path ft from [1, 2] snap_max = 3"), "(path ft (vector 1 2) (snap_max 3))\n");
  EXPECT_EQ(ok("baseline joint_interpolated"), "(baseline joint_interpolated)\n");
}

// ---- expressions

TEST(Parser, ArithmeticPrecedenceAndAssociativity) {
  EXPECT_EQ(expr("1 + 2 * 3"), "(+ 1 (* 2 3))");
  EXPECT_EQ(expr("1 - 2 - 3"), "(- (- 1 2) 3)");
  EXPECT_EQ(expr("8 / 4 / 2"), "(/ (/ 8 4) 2)");
  EXPECT_EQ(expr("2 ^ 3 ^ 2"), "(^ 2 (^ 3 2))");
  EXPECT_EQ(expr("-x ^ 2"), "(- (^ x 2))");
  EXPECT_EQ(expr("2 ^ -1"), "(^ 2 (- 1))");
  EXPECT_EQ(expr("-a * b"), "(* (- a) b)");
  EXPECT_EQ(expr("(1 + 2) * 3"), "(* (+ 1 2) 3)");
}

TEST(Parser, LogicPrecedence) {
  EXPECT_EQ(expr("a < 1 or b < 2 and c < 3"), "(or (< a 1) (and (< b 2) (< c 3)))");
  EXPECT_EQ(expr("not a < b and c > d"), "(and (not (< a b)) (> c d))");
  EXPECT_EQ(expr("a + 1 <= b * 2"), "(<= (+ a 1) (* b 2))");
  EXPECT_EQ(expr("not not a"), "(not (not a))");
}

TEST(Parser, CallsIndexingVectorsMatrices) {
  EXPECT_EQ(expr("atan2(y, x)"), "(call atan2 y x)");
  EXPECT_EQ(expr("f()"), "(call f)");
  EXPECT_EQ(expr("frame(q, 3)[1, 4]"), "(index (call frame q 3) 1 4)");
  EXPECT_EQ(expr("v[i][j]"), "(index (index v i) j)");
  EXPECT_EQ(expr("[[1, 2], [3, 4]]"), "(vector (vector 1 2) (vector 3 4))");
  EXPECT_EQ(expr("[a,\n b]"), "(vector a b)");
  EXPECT_EQ(expr("if a < 0 then -a else a"), "(if (< a 0) (- a) a)");
  EXPECT_EQ(expr("if c\n  then 1\n  else 2"), "(if c 1 2)");
  EXPECT_EQ(expr("\"s\""), "\"s\"");
}

TEST(Parser, NumberLiterals) {
  SourceFile f("t.lc", "let a = 30deg\nlet b = 0.5rad\nlet c = 7\nlet d = 7.0\nlet e = 1e3");
  DiagnosticEngine diags;
  const SpecAst ast = parseSpec(f, diags);
  ASSERT_EQ(ast.items.size(), 5u);
  auto value = [&](int i) -> const Expr& { return *std::get<LetItem>(ast.items[i].node).value; };
  EXPECT_EQ(value(0).number, 30);
  EXPECT_EQ(value(0).unit, Unit::kDeg);
  EXPECT_EQ(value(1).unit, Unit::kRad);
  EXPECT_TRUE(value(2).is_integer);
  EXPECT_FALSE(value(3).is_integer);
  EXPECT_EQ(value(4).number, 1000);
  EXPECT_FALSE(value(4).is_integer);
}

TEST(Parser, RangesCoverTheirText) {
  SourceFile f("t.lc", "param goal = [55, -430]\ntask {\n  norm(p - goal) >= 1\n}\n");
  DiagnosticEngine diags;
  const SpecAst ast = parseSpec(f, diags);
  ASSERT_EQ(ast.items.size(), 2u);
  const Item& param = ast.items[0];
  EXPECT_EQ(f.slice(param.range), "param goal = [55, -430]");
  EXPECT_EQ(f.slice(param.keyword), "param");
  const auto& p = std::get<ParamItem>(param.node);
  EXPECT_EQ(f.slice(p.name.range), "goal");
  EXPECT_EQ(f.slice(p.value->range), "[55, -430]");
  EXPECT_EQ(f.slice(p.value->arg(1).range), "-430");
  const Item& task = ast.items[1];
  EXPECT_EQ(f.slice(task.range), "task {\n  norm(p - goal) >= 1\n}");
  const Expr& c = *std::get<TaskItem>(task.node).constraints.at(0);
  EXPECT_EQ(f.slice(c.range), "norm(p - goal) >= 1");
  EXPECT_EQ(f.slice(c.op_range), ">=");
  EXPECT_EQ(f.slice(c.arg(0).range), "norm(p - goal)");
  EXPECT_EQ(f.slice(c.arg(0).op_range), "norm");
  EXPECT_EQ(f.slice(c.arg(0).arg(0).range), "p - goal");
}

TEST(Parser, ParenthesesBelongToTheirOperand) {
  SourceFile f("t.lc", "let x = (a + b) * 2");
  DiagnosticEngine diags;
  const SpecAst ast = parseSpec(f, diags);
  const Expr& e = *std::get<LetItem>(ast.items.at(0).node).value;
  EXPECT_EQ(f.slice(e.arg(0).range), "(a + b)");
  EXPECT_EQ(f.slice(e.range), "(a + b) * 2");
}

TEST(Parser, ParseExpressionForOverrides) {
  SourceFile f("<--set>", "[1, 2, -3deg]");
  DiagnosticEngine diags;
  ExprPtr e = parseExpression(f, diags);
  ASSERT_TRUE(e);
  EXPECT_EQ(dumpExpr(*e), "(vector 1 2 (- 3deg))");
  SourceFile g("<--set>", "1 2");
  EXPECT_EQ(parseExpression(g, diags), nullptr);
  EXPECT_EQ(diags.errorCount(), 1);
}

// ---- errors, locations and recovery

TEST(Parser, ReportsLexicalErrorsWhereTheyStand) {
  EXPECT_EQ(firstError("param x = 1.2.3"), "1:11: too many decimal points in number '1.2.3'");
  EXPECT_EQ(firstError("robot r = \"abc\n"), "1:11: unterminated string");
  EXPECT_EQ(firstError("param x = 30mm"),
            "1:11: invalid suffix on number '30mm'; the only units are 'deg' and 'rad'");
  EXPECT_EQ(firstError("param x = 1e999"), "1:11: number '1e999' is out of range");
}

TEST(Parser, MissingPiecesPointJustAfterThePreviousToken) {
  EXPECT_EQ(firstError("param x =\n"), "1:10: expected expression");
  EXPECT_EQ(firstError("param goal = [1, 2\nlet y = 1"),
            "1:19: expected ']' to close '[' at line 1");
  EXPECT_EQ(firstError("task {\n  a >= 1\n"), "2:9: expected '}' to close 'task' block at line 1");
  EXPECT_EQ(firstError("param y 3"), "1:9: expected '=' after 'param y', found number '3'");
}

TEST(Parser, MessagesForCommonSlips) {
  EXPECT_EQ(firstError("task { a != b }"),
            "1:10: '!=' is not supported: a constraint 'a != b' has no interior; write 'a < b or a "
            "> b'");
  EXPECT_EQ(firstError("task { a < b < c }"),
            "1:14: comparisons cannot be chained; write 'a < b and b < c'");
  EXPECT_EQ(firstError("task { a = b }"),
            "1:10: unexpected '='; a constraint compares with '<=', '>=', '<', '>' or '=='");
  EXPECT_EQ(firstError("param x = 1..5"),
            "1:12: unexpected '..'; ranges 'a..b' are allowed only in 'joints' and in 'for' "
            "clauses");
  EXPECT_EQ(firstError("let a = 30 deg"),
            "1:9: a unit is written right after its number, without a space: '30deg'");
  EXPECT_EQ(firstError("goal = 3"),
            "1:1: unexpected name 'goal' at the start of an item; did you mean 'param goal = ...' "
            "or 'let goal = ...'?");
  EXPECT_EQ(firstError("param task = 1"),
            "1:7: expected a name after 'param'; 'task' is a reserved word");
  EXPECT_EQ(firstError("fault frozen(j) for j 1..5"),
            "1:23: expected 'in' after 'for j' (as in 'for j in 1..5')");
  EXPECT_EQ(firstError("fault frozen(j) for j in 5"),
            "1:27: expected '..' in the range of 'for j' (as in 'for j in 1..5')");
  EXPECT_EQ(firstError("let v = [1, 2; 3, 4]"),
            "1:14: unexpected ';' in a vector; write a matrix as rows: [[1, 2], [3, 4]]");
  EXPECT_EQ(firstError("let v = m[1, 2, 3]"),
            "1:17: too many indices: a vector takes v[i] and a matrix m[i, j]");
  EXPECT_EQ(firstError("let v = []"), "1:9: empty vector '[]'");
  EXPECT_EQ(firstError("let v = if a then b"),
            "1:20: expected 'else' to complete 'if' at line 1 (an 'if' expression needs both "
            "branches)");
  EXPECT_EQ(firstError("let v = [1](2)"), "1:12: only a named function can be called");
  EXPECT_EQ(firstError("perf 3"), "1:6: expected '=' or '{' after 'perf'");
  EXPECT_EQ(firstError("path ft [1, 2]"),
            "1:9: expected 'from' after 'path ft' (as in 'path ft from [0, 0, 0]')");
  EXPECT_EQ(firstError("grid { 20 }"),
            "1:8: expected a setting name, as in 'n_d = 20', found number '20'");
  EXPECT_EQ(firstError("task a >= 1"), "1:6: expected '{' after 'task', found name 'a'");
  EXPECT_EQ(firstError("param x = 1 )"), "1:13: unexpected ')'; expected end of line");
  EXPECT_EQ(firstError("}"),
            "1:1: unexpected '}'; expected an item: robot, joints, param, let, def, task, fault, "
            "grid, settings, perf, path, baseline or output");
}

TEST(Parser, RecoversToReportSeveralErrors) {
  const Parsed p = parse(
      "param a = \n"   // 1: expected expression
      "param b = 2\n"  // fine
      "task {\n"
      "  x >= )\n"      // 4: expected expression
      "  y <= 1\n"      // fine
      "  z <= 1.2.3\n"  // 6: bad number
      "}\n"
      "let c = (1 + \n"  // 8: unclosed '(' (the next item still parses)
      "let d = 4\n"
      "fault f {\n"
      "  q[1] >= 0\n");  // 12: unclosed block
  ASSERT_EQ(p.errors.size(), 5u) << p.dump;
  EXPECT_EQ(p.errors[0], "1:10: expected expression");
  EXPECT_EQ(p.errors[1], "4:8: expected expression, found ')'");
  EXPECT_EQ(p.errors[2], "6:8: too many decimal points in number '1.2.3'");
  EXPECT_EQ(p.errors[3], "8:13: expected expression");
  EXPECT_EQ(p.errors[4], "11:12: expected '}' to close 'fault' block at line 10");
  // Items with errors are left out; the others are all there.
  EXPECT_EQ(p.dump, "(param b 2)\n(let d 4)\n");
}

TEST(Parser, UnclosedBlockBeforeTheNextItemReportsOnceAndParsesTheItem) {
  const Parsed p = parse("task {\n  a >= 1\n\ngrid { n_d = 4 }\n");
  ASSERT_EQ(p.errors.size(), 1u);
  EXPECT_EQ(p.errors[0], "2:9: expected '}' to close 'task' block at line 1");
  EXPECT_EQ(p.dump, "(grid (n_d 4))\n");
}

TEST(Parser, DeepNestingIsAnErrorNotACrash) {
  const std::string deep = "let x = " + std::string(5000, '(') + "1" + std::string(5000, ')');
  EXPECT_EQ(firstError(deep).substr(0, 50), "1:109: expression nested too deeply (more than 100");
  const std::string neg = "let x = " + std::string(5000, '-') + "1";
  EXPECT_NE(firstError(neg).find("nested too deeply"), std::string::npos);
  const std::string vec = "let x = " + std::string(5000, '[') + "1";
  EXPECT_NE(firstError(vec).find("nested too deeply"), std::string::npos);
}

TEST(Parser, OverlongChainsAreAnErrorNotADeepTree) {
  std::string chain = "let x = 1";
  for (int i = 0; i < 1000; ++i) chain += " + 1";
  EXPECT_NE(firstError(chain).find("expression is too complex"), std::string::npos);
  std::string fine = "let x = 1";
  for (int i = 0; i < 200; ++i) fine += " + 1";
  ok(fine);
}

TEST(Parser, NeverCrashesOnGarbage) {
  // A cheap deterministic fuzz: random mixes of the language's own tokens and bytes.
  const std::vector<std::string> pieces = {
      "task", "{",    "}",    "(",  ")",   "[",  "]",   "fault", "for", "in",  "..",
      "1",    "2.5",  "deg",  "=",  "==",  "<=", "and", "or",    "not", "if",  "then",
      "else", "x",    ",",    "\n", "\"s", "\"", "#",   "param", "let", "def", "grid",
      "path", "from", "perf", "-",  "^",   "@",  ";",   "1e",    "\xff"};
  std::mt19937 rng(12345);
  for (int round = 0; round < 3000; ++round) {
    std::string text;
    const int n = static_cast<int>(rng() % 40);
    for (int i = 0; i < n; ++i) text += pieces[rng() % pieces.size()] + (rng() % 2 ? " " : "");
    SourceFile f("fuzz.lc", text);
    DiagnosticEngine diags;
    const SpecAst ast = parseSpec(f, diags);
    (void)dumpAst(ast, true);
  }
}

}  // namespace
}  // namespace lc::lang
