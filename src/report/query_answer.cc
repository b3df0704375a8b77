#include "src/report/query_answer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lang/diagnostics.h"
#include "lang/value_ops.h"

namespace lc::cli {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

/// "frozen( 3, 2 )" -> "frozen(2,3)", the spelling the spec's fault list uses (joint numbers
/// ascending, no spaces); any other text is returned as it is.
std::string canonicalFaultName(const std::string& text) {
  std::string t;
  for (char c : text) {
    if (c != ' ' && c != '\t') t += c;
  }
  if (t.rfind("frozen(", 0) != 0 || t.back() != ')') return text;
  std::vector<long> joints;
  std::size_t pos = 7;
  while (pos < t.size() - 1) {
    std::size_t end = t.find(',', pos);
    if (end == std::string::npos || end > t.size() - 1) end = t.size() - 1;
    const std::string item = t.substr(pos, end - pos);
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos ||
        item.size() > 6) {
      return text;
    }
    joints.push_back(std::stol(item));
    pos = end + 1;
  }
  if (joints.empty()) return text;
  std::sort(joints.begin(), joints.end());
  std::string out = "frozen(";
  for (std::size_t k = 0; k < joints.size(); ++k) out += (k ? "," : "") + std::to_string(joints[k]);
  return out + ")";
}

std::string unknownFaultMessage(const std::vector<std::string>& names, const std::string& name) {
  std::string msg = "unknown fault '" + name + "'";
  const std::string close = lang::closestName(name, names);
  if (!close.empty()) msg += "; did you mean '" + close + "'?";
  msg += " (faults in this file:";
  for (const std::string& n : names) msg += " " + n;
  return msg + (names.empty() ? " none)" : ")");
}

/// "the point (...) deg lies in no cell: joint 2 at 50 deg is outside the cells' range [...]".
std::string noCellMessage(const runtime::Lattice& lat, const std::vector<double>& q_deg) {
  std::ostringstream msg;
  msg << "the point (";
  for (std::size_t j = 0; j < q_deg.size(); ++j) msg << (j ? ", " : "") << q_deg[j];
  msg << ") deg lies in no cell of the lattice";
  for (int j = 0; j < lat.dims(); ++j) {
    const runtime::LatticeAxis& ax = lat.axis(j);
    const double lo = ax.lo * kRadToDeg, hi = (ax.lo + ax.count * ax.width) * kRadToDeg;
    if (!(q_deg[j] >= lo - 1e-9 && q_deg[j] <= hi + 1e-9)) {
      msg << ": joint " << j + 1 << " at " << q_deg[j] << " deg is outside the cells' range [" << lo
          << ", " << hi << "] deg";
      break;
    }
  }
  return msg.str();
}

/// The distance in degrees between the centres of cells a and b (a wrapping axis the short
/// way round).
double centreDistanceDeg(const runtime::Lattice& lattice, runtime::CellId a, runtime::CellId b) {
  std::vector<double> ca(static_cast<std::size_t>(lattice.dims())), cb(ca.size());
  lattice.centreDeg(a, ca);
  lattice.centreDeg(b, cb);
  double sum = 0;
  for (std::size_t j = 0; j < ca.size(); ++j) {
    double d = std::abs(ca[j] - cb[j]);
    if (lattice.axis(static_cast<int>(j)).wraps) d = std::min(d, 360.0 - d);
    sum += d * d;
  }
  return std::sqrt(sum);
}

/// "; the nearest inside cell is 17 (centre (10, 20) deg, 7.5 deg away)", or "" when no cell
/// is inside. Lowest id on ties, so the answer is the same on every run.
template <class IsInside>
std::string nearestInsideText(const runtime::Lattice& lattice, runtime::CellId from,
                              IsInside is_inside) {
  runtime::CellId best = runtime::kNoCell;
  double best_d = 0;
  for (runtime::CellId c = 0; c < lattice.cellCount(); ++c) {
    if (!is_inside(c)) continue;
    const double d = centreDistanceDeg(lattice, from, c);
    if (best == runtime::kNoCell || d < best_d) {
      best = c;
      best_d = d;
    }
  }
  if (best == runtime::kNoCell) return "; no cell is inside";
  std::vector<double> centre(static_cast<std::size_t>(lattice.dims()));
  lattice.centreDeg(best, centre);
  std::string at;
  for (double v : centre) at += (at.empty() ? "" : ",") + lang::formatNumber(v);
  return "; the nearest inside cell is " + std::to_string(best) + " (--at " + at + ", " +
         lang::formatNumber(best_d) + " deg away)";
}

/// Whether the time-free file records cell c as inside the task: some fault has a code there
/// (0xFF: not inside). Without faults the file records no cell.
bool storedInside(const runtime::RecoveryStore& store, runtime::CellId c) {
  for (const runtime::StoredFault& f : store.faults) {
    if (f.code[c] != runtime::kCodeNotApplicable) return true;
  }
  return false;
}

/// Why fault w has no recovery at cell c: the cell is not inside the task (a static fault that
/// the task survives but the fault does not is "violated", answered by pathJson). The time-free
/// file does not keep whether such a cell is outside or undecided (results.json counts them,
/// cells.csv has each verdict).
std::string notApplicableMessage(const runtime::RecoveryStore& store, int w, runtime::CellId c) {
  return "fault '" + store.faults[w].name + "' is not applicable at cell " + std::to_string(c) +
         ": the cell is not inside the task's feasible set (it is outside or undecided: "
         "recovery.lcrec does not record which, cells.csv does)" +
         nearestInsideText(store.lattice, c,
                           [&](runtime::CellId x) { return storedInside(store, x); });
}

/// What the two longevities mean (docs/semantics.md 5), printed beside them.
constexpr const char* kLMeaning =
    "the paper's longevity: util_hi of the recovery target, the best utility reachable in it "
    "(optimistic by up to the target cell's utility spread)";
constexpr const char* kLloMeaning =
    "guaranteed longevity: util_lo of the recovery target, a utility the robot reaches for sure "
    "with this fault";

/// The waypoints of a recovery motion (degrees): cell centres, except that the joints the fault
/// freezes stay at the value they froze at, the query's --at value (docs/semantics.md 5 revised).
nlohmann::json waypoints(const runtime::Lattice& lattice, const std::vector<int>& frozen,
                         const std::vector<double>& at_deg,
                         const std::vector<runtime::CellId>& cells) {
  nlohmann::json q_deg = nlohmann::json::array();
  std::vector<double> centre(static_cast<std::size_t>(lattice.dims()));
  for (runtime::CellId c : cells) {
    lattice.centreDeg(c, centre);
    for (int j : frozen) centre[static_cast<std::size_t>(j)] = at_deg[static_cast<std::size_t>(j)];
    q_deg.push_back(centre);
  }
  return q_deg;
}

nlohmann::json pathJson(const runtime::RecoveryStore& store, int w, runtime::CellId start,
                        const std::vector<double>& at_deg, const runtime::StoredPath& path) {
  const runtime::StoredFault& f = store.faults[w];
  nlohmann::json frozen = nlohmann::json::array();
  for (int j : f.frozen) frozen.push_back(j + 1);
  nlohmann::json j = {
      {"fault", f.name},         {"at_deg", at_deg},          {"cell", start},
      {"frozen_joints", frozen}, {"violated", path.violated}, {"L", path.L},
      {"L_lo", path.L_lo},       {"L_meaning", kLMeaning},    {"L_lo_meaning", kLloMeaning}};
  if (path.violated) {
    j["message"] = "fault '" + f.name + "' violates the task at once in cell " +
                   std::to_string(start) +
                   " (the cell is inside the task but not inside it with the fault): no "
                   "recovery motion, L = L_lo = 0";
    j["cells"] = nlohmann::json::array();
    j["q_deg"] = nlohmann::json::array();
    j["steps"] = nullptr;
    j["target"] = nullptr;
    return j;
  }
  j["cells"] = path.cells;
  j["q_deg"] = waypoints(store.lattice, f.frozen, at_deg, path.cells);
  j["steps"] = path.cells.size() - 1;
  j["target"] = path.cells.back();
  return j;
}

/// What a time-extended L means (docs/semantics.md 9): one figure, guaranteed.
constexpr const char* kTimeLMeaning =
    "guaranteed longevity: the end of the last time slice the recovery motion reaches with this "
    "fault through inside space-time cells (every cell on it satisfies the task for all its "
    "(q, t))";
constexpr const char* kTimeLloMeaning =
    "the same as L: in a time-extended run L is itself guaranteed (no utility spread)";

/// The time-extended answer: the space-time cell (cell, k), its status, U and L_w, and the
/// fault's recovery motion as (cell, slice) hops with the frozen joints held at --at.
nlohmann::json timePathJson(const runtime::TimeRecoveryStore& store, int w, runtime::CellId cell,
                            int k, double t, const std::vector<double>& at_deg,
                            const runtime::TimeStoredPath& p) {
  const runtime::TimeStoredRecursion& f = store.faults[w];
  nlohmann::json frozen = nlohmann::json::array();
  for (int j : f.frozen) frozen.push_back(j + 1);
  const auto [lw_last, worst] = store.worst(cell, k);
  nlohmann::json j = {{"fault", f.name},
                      {"at_deg", at_deg},
                      {"t", t},
                      {"cell", cell},
                      {"k", k},
                      {"t_lo", store.tLo(k)},
                      {"t_hi", store.tHi(k)},
                      {"status", "inside"},
                      {"U", store.endTime(store.U.last[store.id(cell, k)])},
                      {"Lw", store.endTime(lw_last)},
                      {"worst_fault", store.faults[worst].name},
                      {"frozen_joints", frozen},
                      {"violated", p.violated},
                      {"L", p.L},
                      {"L_lo", p.L},
                      {"L_meaning", kTimeLMeaning},
                      {"L_lo_meaning", kTimeLloMeaning}};
  if (p.violated) {
    j["message"] = "fault '" + f.name + "' violates the task at once in cell " +
                   std::to_string(cell) + " at slice " + std::to_string(k) +
                   " (the space-time cell is inside the task but not inside it with the fault): "
                   "no recovery motion, L = 0";
    j["cells"] = j["slices"] = j["q_deg"] = nlohmann::json::array();
    j["steps"] = j["target"] = j["target_k"] = nullptr;
    return j;
  }
  j["cells"] = p.cells;
  j["slices"] = p.slices;
  j["q_deg"] = waypoints(store.lattice, f.frozen, at_deg, p.cells);
  j["steps"] = p.cells.size() - 1;
  j["target"] = p.cells.back();
  j["target_k"] = p.slices.back();
  return j;
}

/// The slice holding t, else -1 with *error ("--t: 1.5 is after the horizon of this run ...").
int sliceOf(const runtime::TimeRecoveryStore& store, double t, const std::string& t_text,
            std::string* error) {
  const int k = store.sliceAt(t);
  if (k < 0) {
    std::ostringstream msg;
    msg << t_text << " is after the horizon of this run: its " << store.n_t << " slices cover [0, "
        << store.horizon << "]";
    *error = msg.str();
  }
  return k;
}

/// nearestInsideText among the q-cells inside in slice k.
std::string nearestInsideInSlice(const runtime::TimeRecoveryStore& store, runtime::CellId cell,
                                 int k) {
  return nearestInsideText(store.lattice, cell,
                           [&](runtime::CellId x) {
                             return store.status[store.id(x, k)] == runtime::CellStatus::kInside;
                           }) +
         " in that slice";
}

}  // namespace

int findStoredFault(const std::vector<std::string>& fault_names, const std::string& name,
                    std::string* error) {
  const std::string canonical = canonicalFaultName(name);
  for (std::size_t f = 0; f < fault_names.size(); ++f) {
    if (runtime::store::sameFaultName(fault_names[f], canonical)) return static_cast<int>(f);
  }
  *error = unknownFaultMessage(fault_names, name);
  return -1;
}

runtime::CellId cellAtDeg(const runtime::Lattice& lattice, const std::vector<double>& at_deg,
                          std::string* error) {
  std::vector<double> q(at_deg.size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = at_deg[j] / kRadToDeg;
  const runtime::CellId cell = lattice.containing(q);
  if (cell == runtime::kNoCell) *error = noCellMessage(lattice, at_deg);
  return cell;
}

bool timeFreeQueryAnswer(const runtime::RecoveryStore& store, int w, runtime::CellId cell,
                         const std::vector<double>& at_deg, nlohmann::json* answer,
                         runtime::StoredPath* path, std::string* error) {
  *path = store.path(w, cell);
  if (path->cells.empty()) {
    *error = notApplicableMessage(store, w, cell);
    return false;
  }
  *answer = pathJson(store, w, cell, at_deg, *path);
  return true;
}

runtime::StageResult recoveryTrajectory(const runtime::RecoveryStore& store, int w,
                                        const runtime::StoredPath& p,
                                        const std::vector<double>& at_deg,
                                        const runtime::TrajectoryOptions& options,
                                        runtime::Trajectory* traj) {
  std::vector<double> start(at_deg.size()), end(at_deg.size());
  for (std::size_t j = 0; j < start.size(); ++j) start[j] = at_deg[j] / kRadToDeg;
  store.lattice.centre(p.cells.back(), end);
  return runtime::buildTrajectory(store.lattice, p.cells, start, end, store.faults[w].frozen,
                                  options, traj);
}

bool timeQueryAnswer(const runtime::TimeRecoveryStore& store, int w, runtime::CellId cell, double t,
                     const std::string& t_text, const std::vector<double>& at_deg,
                     nlohmann::json* answer, std::string* error) {
  const int k = sliceOf(store, t, t_text, error);
  if (k < 0) return false;
  const runtime::TimeStoredPath p = store.path(store.faults[w], cell, k);
  if (p.cells.empty()) {
    const runtime::CellStatus st = store.status[store.id(cell, k)];
    std::ostringstream msg;
    msg << "fault '" << store.faults[w].name << "' is not applicable at cell " << cell << ", slice "
        << k << " (t in [" << store.tLo(k) << ", " << store.tHi(k)
        << "]): the space-time cell is not inside the task's feasible set (it is "
        << runtime::statusName(st) << ")" << nearestInsideInSlice(store, cell, k);
    *error = msg.str();
    return false;
  }
  *answer = timePathJson(store, w, cell, k, t, at_deg, p);
  return true;
}

nlohmann::json timeFreeStatusAnswer(const runtime::RecoveryStore& store, runtime::CellId cell,
                                    const std::vector<double>& at_deg) {
  nlohmann::json j = {{"at_deg", at_deg}, {"cell", cell}};
  if (store.faults.empty() || !storedInside(store, cell)) {
    j["status"] = store.faults.empty() ? "not recorded" : "not inside";
    j["message"] = store.faults.empty()
                       ? std::string(
                             "the file holds no fault, so it records no cell's verdict (cells.csv "
                             "does)")
                       : "the cell is not inside the task's feasible set (outside or undecided: "
                         "recovery.lcrec does not record which, cells.csv does)" +
                             nearestInsideText(store.lattice, cell, [&](runtime::CellId x) {
                               return storedInside(store, x);
                             });
    return j;
  }
  // eq. 8: L_w is the least longevity over the faults, the first fault on ties.
  int worst = -1, worst_lo = -1;
  runtime::StoredPath wp, wp_lo;
  for (std::size_t w = 0; w < store.faults.size(); ++w) {
    const runtime::StoredPath p = store.path(static_cast<int>(w), cell);
    if (worst < 0 || p.L < wp.L) {
      worst = static_cast<int>(w);
      wp = p;
    }
    if (worst_lo < 0 || p.L_lo < wp_lo.L_lo) {
      worst_lo = static_cast<int>(w);
      wp_lo = p;
    }
  }
  j["status"] = "inside";
  j["Lw"] = wp.L;
  j["worst_fault"] = store.faults[worst].name;
  j["Lw_lo"] = wp_lo.L_lo;
  j["worst_fault_lo"] = store.faults[worst_lo].name;
  j["Lw_meaning"] = "the least L over the faults (eq. 8); Lw_lo the least guaranteed L_lo";
  j["perf"] = nullptr;  // a time-free file keeps no perf: results.json's "perf" has it
  return j;
}

bool timeStatusAnswer(const runtime::TimeRecoveryStore& store, runtime::CellId cell, double t,
                      const std::string& t_text, const std::vector<double>& at_deg,
                      nlohmann::json* answer, std::string* error) {
  const int k = sliceOf(store, t, t_text, error);
  if (k < 0) return false;
  const runtime::CellStatus st = store.status[store.id(cell, k)];
  nlohmann::json j = {{"at_deg", at_deg},
                      {"t", t},
                      {"cell", cell},
                      {"k", k},
                      {"t_lo", store.tLo(k)},
                      {"t_hi", store.tHi(k)},
                      {"status", runtime::statusName(st)}};
  if (st != runtime::CellStatus::kInside) {
    j["message"] = "the space-time cell is not inside the task's feasible set" +
                   nearestInsideInSlice(store, cell, k);
    *answer = std::move(j);
    return true;
  }
  j["U"] = store.endTime(store.U.last[store.id(cell, k)]);
  if (!store.faults.empty()) {
    const auto [lw_last, worst] = store.worst(cell, k);
    j["Lw"] = store.endTime(lw_last);
    j["worst_fault"] = store.faults[worst].name;
  }
  j["perf"] = nullptr;  // the recovery file keeps no perf: results.json's "perf" has it
  *answer = std::move(j);
  return true;
}

}  // namespace lc::cli
