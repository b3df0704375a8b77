// Items and blocks: robot, joints, param, let, def, task, fault, grid, settings, output, perf,
// path, baseline.

#include <algorithm>
#include <functional>
#include <iterator>
#include <utility>

#include "lang/lexer.h"
#include "lang/parser_impl.h"

namespace lc::lang {

// item -> robot | joints | param | let | def | task | fault | grid | settings | output | perf
//       | path | baseline
void Parser::parseItem(SpecAst* ast) {
  const int errors_before = errors_;
  const Token kw = advance();
  using ItemParser = ItemNode (Parser::*)(const Token& keyword);
  static constexpr std::pair<TokenKind, ItemParser> kItemParsers[] = {
      {TokenKind::kRobot, &Parser::parseRobot},
      {TokenKind::kJoints, &Parser::parseJoints},
      {TokenKind::kParam, &Parser::parseParam},
      {TokenKind::kLet, &Parser::parseLet},
      {TokenKind::kDef, &Parser::parseDef},
      {TokenKind::kTask, &Parser::parseTask},
      {TokenKind::kFault, &Parser::parseFault},
      {TokenKind::kGrid, &Parser::parseSettingsItem},
      {TokenKind::kSettings, &Parser::parseSettingsItem},
      {TokenKind::kOutput, &Parser::parseSettingsItem},
      {TokenKind::kPerf, &Parser::parsePerf},
      {TokenKind::kPath, &Parser::parsePath},
      {TokenKind::kBaseline, &Parser::parseBaseline},
  };
  const auto rule = std::find_if(std::begin(kItemParsers), std::end(kItemParsers),
                                 [&](const auto& r) { return r.first == kw.kind; });
  if (rule == std::end(kItemParsers)) return;  // not an item keyword (the caller checked)
  ItemNode node = (this->*rule->second)(kw);
  // An item with a syntax error is left out (see parser.h); its errors are reported.
  if (errors_ != errors_before) return;
  ast->items.push_back(Item{{kw.range.begin, prev().range.end}, kw.range, std::move(node)});
}

Ident Parser::parseName(std::string_view after) {
  const Token& t = cur();
  if (t.kind == TokenKind::kIdent) {
    advance();
    return Ident{std::string(text(t)), t.range};
  }
  std::string msg = "expected a name after " + std::string(after);
  const bool keyword = keywordKind(text(t)) != TokenKind::kIdent;
  if (keyword) {
    msg += "; '" + std::string(text(t)) + "' is a reserved word";
  } else if (!atLineEnd()) {
    msg += ", found " + describe(t);
  }
  errorAtCurrent(std::move(msg));
  // A reserved word used as a name on this line is part of the broken item, not the start of
  // the next one: consume it so that recovery does not parse it as an item.
  if (keyword && pos_ > 0 && lineOf(t) == file_.lineCol(prev().range.end).line) advance();
  return Ident{"", t.range};
}

// robot -> 'robot' NAME '=' STRING [ settingblock ]
ItemNode Parser::parseRobot(const Token& keyword) {
  RobotItem r;
  r.name = parseName("'robot'");
  if (panic_ || !expect(TokenKind::kAssign, "'robot " + r.name.text + "'")) return r;
  if (!check(TokenKind::kString)) {
    errorAtCurrent("expected the robot model's path as a string, as in robot " + r.name.text +
                   " = \"robots/puma560.yaml\"");
    return r;
  }
  const Token& s = advance();
  r.path = decodeString(text(s));
  r.path_range = s.range;
  if (check(TokenKind::kLBrace)) parseSettingBlock(keyword, &r.options);
  return r;
}

// joints -> 'joints' jointref { ',' jointref }
ItemNode Parser::parseJoints(const Token&) {
  JointsItem j;
  do {
    j.entries.push_back(parseJointRef());
    if (panic_) break;
  } while (match(TokenKind::kComma));
  return j;
}

// param -> 'param' NAME '=' expr
ItemNode Parser::parseParam(const Token&) {
  ParamItem p;
  parseBinding("param", &p.name, &p.value);
  return p;
}

// let -> 'let' NAME '=' expr
ItemNode Parser::parseLet(const Token&) {
  LetItem l;
  parseBinding("let", &l.name, &l.value);
  return l;
}

// binding -> NAME '=' expr   (after 'param' or 'let')
void Parser::parseBinding(std::string_view keyword, Ident* name, ExprPtr* value) {
  const std::string kw(keyword);
  *name = parseName("'" + kw + "'");
  if (panic_ || !expect(TokenKind::kAssign, "'" + kw + " " + name->text + "'")) return;
  *value = parseExpr();
}

// def -> 'def' NAME '(' [ NAME { ',' NAME } ] ')' '=' expr
ItemNode Parser::parseDef(const Token&) {
  DefItem d;
  d.name = parseName("'def'");
  if (panic_) return d;
  const Token open = cur();
  if (!match(TokenKind::kLParen)) {
    errorAtCurrent("expected '(' after 'def " + d.name.text +
                   "'; a function lists its parameters, as in 'def " + d.name.text +
                   "(x) = ...' (a value without parameters is a 'let')");
    return d;
  }
  if (!check(TokenKind::kRParen)) {
    do {
      d.params.push_back(parseName(d.params.empty() ? "'('" : "','"));
      if (panic_) return d;
    } while (match(TokenKind::kComma));
  }
  if (!expectClose(TokenKind::kRParen, open)) return d;
  if (!expect(TokenKind::kAssign, "'def " + d.name.text + "(...)'")) return d;
  d.body = parseExpr();
  return d;
}

// task -> 'task' block
ItemNode Parser::parseTask(const Token& keyword) {
  TaskItem t;
  parseConstraintBlock(keyword, &t.constraints);
  return t;
}

// fault -> 'fault' NAME [ '(' [ expr { ',' expr } ] ')' ] [ 'for' forclause { ',' forclause } ]
//          [ block ]
ItemNode Parser::parseFault(const Token& keyword) {
  FaultItem f;
  f.name = parseName("'fault'");
  if (panic_) return f;
  if (check(TokenKind::kLParen)) {
    f.has_args = true;
    const Token open = advance();
    if (!check(TokenKind::kRParen) && !parseArgs(TokenKind::kRParen, open, &f.args)) return f;
    if (!expectClose(TokenKind::kRParen, open)) return f;
  }
  if (match(TokenKind::kFor)) {
    do {
      parseForClause(&f.fors);
      if (panic_) return f;
    } while (match(TokenKind::kComma));
  }
  const bool brace_next = check(TokenKind::kLBrace) ||
                          (check(TokenKind::kNewline) && peekAt(1).kind == TokenKind::kLBrace);
  if (brace_next) {
    f.has_block = true;
    parseConstraintBlock(keyword, &f.constraints);
  }
  return f;
}

// forclause -> NAME 'in' expr '..' expr
void Parser::parseForClause(std::vector<ForClause>* out) {
  ForClause c;
  c.var = parseName("'for'");
  if (panic_) return;
  if (!match(TokenKind::kIn)) {
    errorAtCurrent("expected 'in' after 'for " + c.var.text + "' (as in 'for " + c.var.text +
                   " in 1..5')");
    return;
  }
  c.range = parseRange("'for " + c.var.text + "'");
  if (panic_) return;
  out->push_back(std::move(c));
}

// grid -> 'grid' settingblock;  settings -> 'settings' settingblock;
// output -> 'output' settingblock
ItemNode Parser::parseSettingsItem(const Token& keyword) {
  std::vector<Setting> settings;
  parseSettingBlock(keyword, &settings);
  if (keyword.kind == TokenKind::kGrid) return GridItem{std::move(settings)};
  if (keyword.kind == TokenKind::kSettings) return SettingsItem{std::move(settings)};
  return OutputItem{std::move(settings)};
}

// perf -> 'perf' '=' expr | 'perf' '{' expr '}'
ItemNode Parser::parsePerf(const Token& keyword) {
  PerfItem p;
  if (match(TokenKind::kAssign)) {
    p.value = parseExpr();
    return p;
  }
  if (!check(TokenKind::kLBrace) && !check(TokenKind::kNewline)) {
    errorAtCurrent("expected '=' or '{' after 'perf'");
    return p;
  }
  if (!openBrace(keyword)) return p;
  const Token open = prev();
  skipNewlines();
  p.value = parseExpr();
  if (panic_) return p;
  skipNewlines();
  expectClose(TokenKind::kRBrace, open, "'perf' block");
  return p;
}

// path -> 'path' NAME 'from' expr [ 'to' expr ] { setting }   ('to' is a contextual word)
ItemNode Parser::parsePath(const Token&) {
  PathItem p;
  p.name = parseName("'path'");
  if (panic_) return p;
  if (!match(TokenKind::kFrom)) {
    errorAtCurrent("expected 'from' after 'path " + p.name.text + "' (as in 'path " + p.name.text +
                   " from [0, 0, 0]')");
    return p;
  }
  p.start = parseExpr();
  if (!panic_ && check(TokenKind::kIdent) && text(cur()) == "to") {
    advance();
    p.end = parseExpr();
  }
  while (!panic_ && check(TokenKind::kIdent)) p.options.push_back(parseSetting());
  return p;
}

// baseline -> 'baseline' NAME [ 'to' expr ]      ('to' is a contextual word, not reserved)
ItemNode Parser::parseBaseline(const Token&) {
  BaselineItem b;
  b.method = parseName("'baseline' (as in 'baseline joint_interpolated')");
  if (!panic_ && check(TokenKind::kIdent) && text(cur()) == "to") {
    advance();
    b.target = parseExpr();
  }
  return b;
}

// The '{' of a block, which may stand alone on the next line.
bool Parser::openBrace(const Token& keyword) {
  if (check(TokenKind::kNewline) && peekAt(1).kind == TokenKind::kLBrace) advance();
  if (match(TokenKind::kLBrace)) return true;
  std::string msg = "expected '{' after '" + std::string(text(keyword)) + "'";
  if (!atLineEnd()) msg += ", found " + describe(cur());
  errorAtCurrent(std::move(msg));
  return false;
}

// block -> '{' { constraint ( NEWLINE | ';' ) } '}'   (constraint -> expr; lines joined by and)
bool Parser::parseConstraintBlock(const Token& keyword, std::vector<ExprPtr>* out) {
  return parseBlock(keyword, false, [&] {
    const int errors_before = errors_;
    ExprPtr c = parseExpr();
    endOfEntry(false, "expected end of line (one constraint per line)");
    if (errors_ == errors_before) out->push_back(std::move(c));
  });
}

// settingblock -> '{' { setting [ NEWLINE | ';' | ',' ] } '}'
bool Parser::parseSettingBlock(const Token& keyword, std::vector<Setting>* out) {
  return parseBlock(keyword, true, [&] {
    const int errors_before = errors_;
    Setting s = parseSetting();
    endOfEntry(true, "expected end of line");
    if (errors_ == errors_before) out->push_back(std::move(s));
  });
}

// The frame of both blocks: '{', entries separated by newlines (and commas in setting blocks),
// '}'; a missing '}' is reported at the next item keyword or the end of the file.
bool Parser::parseBlock(const Token& keyword, bool settings, const std::function<void()>& entry) {
  if (!openBrace(keyword)) return false;
  const Token open = prev();
  for (;;) {
    while (check(TokenKind::kNewline) || check(TokenKind::kSemicolon) ||
           (settings && check(TokenKind::kComma))) {
      advance();
    }
    if (match(TokenKind::kRBrace)) return true;
    if (check(TokenKind::kEof) || isItemKeyword(cur().kind)) {
      return expectClose(TokenKind::kRBrace, open, "'" + std::string(text(keyword)) + "' block");
    }
    entry();
    if (panic_) syncInBlock();
  }
}

// An entry ends at a newline, ';' or '}' (in setting blocks also at ',' or the next key).
void Parser::endOfEntry(bool settings, std::string_view what) {
  if (panic_ || atLineEnd() || check(TokenKind::kRBrace)) return;
  if (settings && (check(TokenKind::kComma) || check(TokenKind::kIdent))) return;
  unexpected(what);
}

// setting -> NAME [NAME] '=' expr   (the second name: the joint of a per-joint setting)
Setting Parser::parseSetting() {
  Setting s;
  if (!check(TokenKind::kIdent)) {
    std::string msg = "expected a setting name, as in 'n_d = 20'";
    if (!atLineEnd()) msg += ", found " + describe(cur());
    errorAtCurrent(std::move(msg));
    return s;
  }
  s.key = parseName("");
  if (check(TokenKind::kIdent)) s.joint = parseName("");
  if (!expect(TokenKind::kAssign,
              "'" + s.key.text + (s.joint.text.empty() ? "" : " " + s.joint.text) + "'")) {
    return s;
  }
  s.value = parseExpr();
  s.range = {s.key.range.begin, s.value->range.end};
  return s;
}

}  // namespace lc::lang
