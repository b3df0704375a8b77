#include "src/report/cells_csv.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "src/io/atomic_file.h"

namespace lc::cli {

using runtime::CellId;
using runtime::CellStatus;

void appendNumber(double v, std::string* out) {
  if (std::isnan(v)) return;
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

void appendCsvField(const std::string& field, std::string* out) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) {
    out->append(field);
    return;
  }
  out->push_back('"');
  for (char ch : field) {
    if (ch == '"') out->push_back('"');
    out->push_back(ch);
  }
  out->push_back('"');
}

std::string cellsCsvHeader(const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                           const runtime::RecoveryResult* rec) {
  std::string h = "id";
  for (int j = 0; j < table.lattice.dims(); ++j) h += ",x" + std::to_string(j + 1);
  h += ",status,util_lo,util_hi";
  if (rec) {
    h += ",Lw,worst_fault";
    for (const char* prefix : {"L_", "L_lo_"}) {
      for (const runtime::FaultSpec& f : spec.faults) {
        h.push_back(',');
        appendCsvField(prefix + f.name, &h);
      }
    }
  }
  h += ",deciding_literal";
  h.push_back('\n');
  return h;
}

void appendCellsCsvRow(CellId c, const runtime::CompiledSpec& spec, const runtime::CellTable& table,
                       const runtime::RecoveryResult* rec, std::vector<int32_t>* x,
                       std::string* line) {
  char buf[24];
  line->append(buf, std::to_chars(buf, buf + sizeof buf, c).ptr);
  table.lattice.coords(c, *x);
  for (int32_t xi : *x) {
    line->push_back(',');
    line->append(buf, std::to_chars(buf, buf + sizeof buf, xi).ptr);
  }
  line->push_back(',');
  line->append(runtime::statusName(table.status[c]));
  const bool inside = table.status[c] == CellStatus::kInside;
  line->push_back(',');
  if (inside) appendNumber(table.util_lo[c], line);
  line->push_back(',');
  if (inside) appendNumber(table.util_hi[c], line);
  if (rec) {
    line->push_back(',');
    if (!rec->Lw.empty()) appendNumber(rec->Lw[c], line);
    line->push_back(',');
    const int w = rec->worst_fault.empty() ? -1 : rec->worst_fault[c];
    if (w >= 0 && static_cast<std::size_t>(w) < spec.faults.size()) {
      appendCsvField(spec.faults[w].name, line);
    }
    // L(c, w) and L_lo(c, w) from the fault's codes and targets (eq. 11: those of the target
    // c's motion ends at), one cell at a time: no per-cell array per fault is kept.
    thread_local std::vector<double> L_lo;
    L_lo.assign(spec.faults.size(), std::nan(""));
    for (std::size_t f = 0; f < spec.faults.size(); ++f) {
      line->push_back(',');
      double L = std::nan("");
      if (f < rec->faults.size() && c < rec->faults[f].code.size()) {
        rec->faults[f].longevity(table.lattice, c, &L, &L_lo[f]);
      }
      appendNumber(L, line);
    }
    for (std::size_t f = 0; f < spec.faults.size(); ++f) {
      line->push_back(',');
      appendNumber(L_lo[f], line);
    }
  }
  line->push_back(',');
  // The literal that decided a cell that is not inside (docs/decomposition.md), as written.
  const uint16_t d = c < table.deciding.size() ? table.deciding[c] : runtime::kNoDeciding;
  if (d != runtime::kNoDeciding && d < spec.task.nodes.size()) {
    appendCsvField(spec.task.nodes[d].text, line);
  }
  line->push_back('\n');
}

bool writeCellsCsv(const std::string& path, const runtime::CompiledSpec& spec,
                   const runtime::CellTable& table, const runtime::RecoveryResult* rec,
                   const runtime::RunControl* control, std::string* error, FileDigest* digest) {
  AtomicFileWriter out(path);
  out.write(cellsCsvHeader(spec, table, rec));
  std::vector<int32_t> x(static_cast<std::size_t>(table.lattice.dims()));
  std::string line;
  const uint64_t n = table.status.size();
  for (uint64_t c = 0; c < n && out.ok(); ++c) {
    if ((c & 0xffff) == 0 && control && control->stopRequested()) {
      *error = "writing '" + path + "' interrupted; nothing was written";
      return false;  // the writer's destructor removes the temporary
    }
    line.clear();
    appendCellsCsvRow(static_cast<CellId>(c), spec, table, rec, &x, &line);
    out.write(line);
  }
  return out.commit(error, digest);
}

}  // namespace lc::cli
