#include "lang/compiler.h"

#include <filesystem>

#include "lang/parser.h"
#include "lang/spec_builder.h"

namespace lc::lang {
namespace {

/// One compile of the loaded spec (files.front()) with the extremum answers known so far.
void compileRound(CompileResult& result, const CompileOptions& options) {
  const SourceFile& file = *result.files.front();
  const std::filesystem::path path(file.path());
  result.spec.source_path = file.path();
  result.spec.name = path.stem().string();
  const SpecAst ast = parseSpec(file, result.diags, &options.guard);
  // A tree with syntax errors holds kError nodes: resolving it would only add noise.
  if (result.diags.hasErrors()) return;
  SpecBuilder builder(result, file, ast, options, path.parent_path().string());
  builder.run();
}

/// Compiles; while params defined by max_over_q / min_over_q are pending (and nothing else is
/// wrong), has them answered by options.extremum and compiles again with the answers. Each
/// round answers at least one request, so the loop ends (a request can wait only for another
/// computed param it uses).
CompileResult compileLoaded(CompileResult first, const CompileOptions& options) {
  CompileResult result = std::move(first);
  while (true) {
    compileRound(result, options);
    if (result.diags.hasErrors() || result.pending.empty()) return result;
    const SourceFile* file = result.files.front().get();
    std::map<std::string, ExtremumAnswer> computed = result.computed;
    for (const ExtremumRequest& r : result.pending) {
      if (!options.extremum) {
        result.diags.error(file, r.range,
                           r.text.substr(0, r.text.find('(')) +
                               " needs the optimiser, which this tool does not "
                               "provide; set the param with --set");
        continue;
      }
      ExtremumAnswer a = options.extremum(r);
      if (!a.ok) {
        result.diags.error(file, r.range, "cannot compute '" + r.param + "': " + a.error);
        continue;
      }
      computed[r.param] = std::move(a);
    }
    if (result.diags.hasErrors()) {
      result.pending.clear();
      return result;
    }
    CompileResult next;
    next.files.push_back(std::make_unique<SourceFile>(file->path(), file->text()));
    next.computed = std::move(computed);
    result = std::move(next);
  }
}

}  // namespace

CompileResult compileSpecFile(const std::string& path, const CompileOptions& options) {
  CompileResult result;
  auto file = std::make_unique<SourceFile>(path, "");
  std::string error;
  if (options.guard) {  // before the file is read: it is held whole, and lexed
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec) {
      if (const std::optional<std::string> why = options.guard(size)) {
        result.diags.error(
            nullptr, {},
            "cannot read spec '" + path + "' (" + std::to_string(size) + " bytes): " + *why);
        return result;
      }
    }
  }
  if (!SourceFile::load(path, file.get(), &error)) {
    result.diags.error(nullptr, {}, "cannot read spec '" + path + "': " + error);
    return result;
  }
  result.files.push_back(std::move(file));
  return compileLoaded(std::move(result), options);
}

CompileResult compileSpecText(const std::string& path, const std::string& text,
                              const CompileOptions& options) {
  CompileResult result;
  result.files.push_back(std::make_unique<SourceFile>(path, text));
  return compileLoaded(std::move(result), options);
}

}  // namespace lc::lang
