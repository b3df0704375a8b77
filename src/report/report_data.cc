#include "src/report/report_data.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ir/units.h"
#include "src/report/query_answer.h"
#include "src/report/trajectory_report.h"

namespace lc::cli {

namespace {

using nlohmann::json;

/// Frame origins to 0.01 mm: a hundredth of a millimetre is far below a pixel, and the page
/// holds thousands of them.
double hundredth(double x) { return std::round(x * 100) / 100; }

/// The numbers of `j` if it is an array of them (else empty).
std::vector<double> numbers(const json& j) {
  std::vector<double> v;
  if (!j.is_array()) return v;
  for (const json& x : j) {
    if (!x.is_number()) return {};
    v.push_back(x.get<double>());
  }
  return v;
}

const json& member(const json& j, const char* key) {
  static const json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

double numberOr(const json& j, const char* key, double fallback) {
  const json& x = member(j, key);
  return x.is_number() ? x.get<double>() : fallback;
}

/// Each configuration's frame origins (null where not finite), or null without a robot.
json framesOf(const ReportSources& s, const std::vector<std::vector<double>>& qs) {
  if (!s.frames) return nullptr;
  json all = json::array();
  std::vector<std::array<double, 3>> origins;
  for (const std::vector<double>& q : qs) {
    if (!s.frames(q, &origins)) {
      all.push_back(nullptr);
      continue;
    }
    json pose = json::array();
    for (const auto& p : origins)
      pose.push_back({hundredth(p[0]), hundredth(p[1]), hundredth(p[2])});
    all.push_back(std::move(pose));
  }
  return all;
}

/// A timed motion: "t" (s), "q" (radians), "frames".
json motionJson(const ReportSources& s, const std::vector<std::vector<double>>& q,
                const std::vector<double>& t) {
  return {{"t", t}, {"q", q}, {"frames", framesOf(s, q)}};
}

/// A trajectory's points (waypoints and rate samples) with "waypoint_indices".
json pointsJson(const ReportSources& s, const runtime::Trajectory& traj) {
  std::vector<std::vector<double>> q;
  std::vector<double> t;
  std::vector<std::size_t> waypoints;
  for (const runtime::TrajectoryPoint& p : traj.points) {
    if (p.waypoint >= 0) waypoints.push_back(q.size());
    q.push_back(p.q);
    t.push_back(p.t);
  }
  json m = motionJson(s, q, t);
  m["waypoint_indices"] = waypoints;
  return m;
}

/// The FT motion as ft_trajectory.json has it: every point (waypoints and rate samples).
json ftMotion(const ReportSources& s, std::size_t dims) {
  if (s.ft_trajectory == nullptr) return nullptr;
  std::vector<std::vector<double>> q;
  std::vector<double> t;
  for (const json& p : member(*s.ft_trajectory, "points")) {
    std::vector<double> x = numbers(member(p, "positions"));
    const json& at = member(p, "time_from_start");
    if (x.size() != dims) return nullptr;
    q.push_back(std::move(x));
    t.push_back(numberOr(at, "sec", 0) + numberOr(at, "nanosec", 0) * 1e-9);
  }
  json m = motionJson(s, q, t);
  m["waypoint_indices"] = member(*s.ft_trajectory, "waypoint_indices");
  // A time-extended run's trajectory: each point's slice and task time (docs/trajectories.md).
  for (const char* key : {"slices", "task_t"}) {
    if (member(*s.ft_trajectory, key).is_array()) m[key] = member(*s.ft_trajectory, key);
  }
  return m;
}

/// The JI baseline's configurations (its samples on the joint-space line), timed at the FT
/// trajectory's speed bound and sampled at its rate in between (straight in joint space): no
/// trajectory file holds the JI motion.
json jiMotion(const ReportSources& s, const json& steps, std::size_t dims) {
  const json& tr = member(*s.results, "trajectory");
  const double speed = numberOr(tr, "max_speed_deg_per_s", runtime::kDefaultMaxSpeedDegPerS);
  const double rate = numberOr(tr, "sample_rate_hz", runtime::kDefaultSampleRateHz);
  std::vector<std::vector<double>> q;
  std::vector<double> t;
  std::vector<std::size_t> waypoints;
  for (const json& row : steps) {
    std::vector<double> to = numbers(member(row, "sample_q_deg"));
    if (to.size() != dims) to = numbers(member(row, "q_deg"));
    if (to.size() != dims || !(speed > 0) || !(rate > 0)) return nullptr;
    for (double& x : to) x /= kRadToDeg;
    if (!q.empty()) {
      const std::vector<double> from = q.back();
      double far = 0;
      for (std::size_t j = 0; j < dims; ++j) far = std::max(far, std::abs(to[j] - from[j]));
      const double t0 = t.back(), span = far * kRadToDeg / speed;
      const auto samples = static_cast<int>(std::min(std::ceil(span * rate), 10000.0));
      for (int k = 1; k < samples; ++k) {
        const double f = static_cast<double>(k) / samples;
        std::vector<double> x(dims);
        for (std::size_t j = 0; j < dims; ++j) x[j] = from[j] + f * (to[j] - from[j]);
        q.push_back(std::move(x));
        t.push_back(t0 + f * span);
      }
      t.push_back(t0 + span);
    } else {
      t.push_back(0);
    }
    waypoints.push_back(q.size());
    q.push_back(std::move(to));
  }
  json m = motionJson(s, q, t);
  m["waypoint_indices"] = waypoints;
  return m;
}

/// One FT step's recovery under fault w, from the step's configuration q_deg (the cell's
/// centre): what `lcrun query OUT --at q_deg --fault NAME --trajectory` answers.
json stepRecovery(const ReportSources& s, int w, runtime::CellId cell,
                  const std::vector<double>& at_deg, const runtime::TrajectoryOptions& options) {
  const runtime::RecoveryStore& store = *s.store;
  json answer;
  runtime::StoredPath p;
  std::string error;
  json r = {{"fault", store.faults[w].name}};
  if (!timeFreeQueryAnswer(store, w, cell, at_deg, &answer, &p, &error)) {
    r["applicable"] = false;
    r["why"] = error;
    return r;
  }
  r["applicable"] = true;
  r["L"] = p.L;
  r["L_lo"] = p.L_lo;
  r["violated"] = p.violated;
  r["cells"] = p.cells;
  r["motion"] = nullptr;
  if (!p.violated) {
    runtime::Trajectory traj;
    if (recoveryTrajectory(store, w, p, at_deg, options, &traj).ok())
      r["motion"] = pointsJson(s, traj);
  }
  return r;
}

/// Per FT step, per fault: the stored recovery motion from the step's cell.
json recoverySection(const ReportSources& s, const json& ft_steps, std::size_t dims) {
  if (s.store == nullptr || s.store->lattice.dims() != static_cast<int>(dims)) return nullptr;
  TrajectorySettings settings;
  const json& tr = member(*s.results, "trajectory");
  settings.max_speed_deg = numberOr(tr, "max_speed_deg_per_s", settings.max_speed_deg);
  settings.sample_rate_hz = numberOr(tr, "sample_rate_hz", settings.sample_rate_hz);
  json steps = json::array();
  for (const json& row : ft_steps) {
    const std::vector<double> at_deg = numbers(member(row, "q_deg"));
    const json& cell = member(row, "cell");
    if (at_deg.size() != dims || !cell.is_number_unsigned() ||
        cell.get<uint64_t>() >= s.store->lattice.cellCount64()) {
      return nullptr;
    }
    const auto c = cell.get<runtime::CellId>();
    json faults = json::array();
    for (int w = 0; w < static_cast<int>(s.store->faults.size()); ++w)
      faults.push_back(stepRecovery(s, w, c, at_deg, settings.options()));
    steps.push_back({{"cell", c}, {"at_deg", at_deg}, {"faults", std::move(faults)}});
  }
  return steps;
}

/// L_w at `c` (eq. 8: the least L over the faults applicable there) and its fault's index;
/// NaN and -1 where none applies.
std::pair<double, int> worstAt(const runtime::RecoveryStore& store, runtime::CellId c) {
  double lw = std::numeric_limits<double>::quiet_NaN();
  int worst = -1;
  for (int w = 0; w < static_cast<int>(store.faults.size()); ++w) {
    const runtime::StoredPath p = store.path(w, c);
    if (p.cells.empty()) continue;
    if (worst < 0 || p.L < lw) {
      lw = p.L;
      worst = w;
    }
  }
  return {lw, worst};
}

json finiteOrNull(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

/// The lattice axis named `name` (results.json "lattice"), else -1.
int axisNamed(const json& lattice, const json& name) {
  for (std::size_t j = 0; j < lattice.size(); ++j) {
    if (member(lattice[j], "joint") == name) return static_cast<int>(j);
  }
  return -1;
}

/// The slice slice.svg draws (the joints results.json "slice" names, through the FT path's
/// start cell): one row per cell [i, j, verdict, util_lo, util_hi, L_w, worst fault], and the
/// FT path's steps projected onto it [i, j, on the slice].
json heatSection(const ReportSources& s, const json& ft_steps) {
  if (s.store == nullptr || ft_steps.empty()) return nullptr;
  const runtime::Lattice& lattice = s.store->lattice;
  const json& names = member(member(*s.results, "slice"), "joints");
  const json& axes_json = member(*s.results, "lattice");
  if (!names.is_array() || names.size() != 2) return nullptr;
  const int a = axisNamed(axes_json, names[0]), b = axisNamed(axes_json, names[1]);
  const json& start = member(ft_steps[0], "cell");
  if (a < 0 || b < 0 || a == b || lattice.dims() != static_cast<int>(axes_json.size()) ||
      !start.is_number_unsigned() || start.get<uint64_t>() >= lattice.cellCount64() ||
      static_cast<uint64_t>(lattice.axis(a).count) * lattice.axis(b).count > 250000) {
    return nullptr;
  }
  std::vector<int32_t> x(static_cast<std::size_t>(lattice.dims()));
  lattice.coords(start.get<runtime::CellId>(), x);
  const std::vector<int32_t> through = x;
  json rows = json::array();
  for (int32_t i = 0; i < lattice.axis(a).count; ++i) {
    for (int32_t k = 0; k < lattice.axis(b).count; ++k) {
      x[a] = i;
      x[b] = k;
      const runtime::CellId c = lattice.id(x);
      const auto [lw, worst] = worstAt(*s.store, c);
      CellFacts f{worst >= 0 ? "inside" : "not inside", std::nan(""), std::nan("")};
      if (s.cells) f = s.cells(c);
      rows.push_back({i, k, f.verdict, finiteOrNull(f.util_lo), finiteOrNull(f.util_hi),
                      finiteOrNull(lw), worst});
    }
  }
  json path = json::array();
  for (const json& row : ft_steps) {
    const json& cell = member(row, "cell");
    if (!cell.is_number_unsigned() || cell.get<uint64_t>() >= lattice.cellCount64()) return nullptr;
    lattice.coords(cell.get<runtime::CellId>(), x);
    bool on = true;
    for (int j = 0; j < lattice.dims(); ++j) on = on && (j == a || j == b || x[j] == through[j]);
    path.push_back({x[a], x[b], on});
  }
  json axes = json::array();
  for (int j : {a, b}) axes.push_back(axes_json[static_cast<std::size_t>(j)]);
  return {{"axes", axes},
          {"through_cell", start},
          {"cells", rows},
          {"path", path},
          {"util_from", s.cells ? "the run's cell table" : s.cells_missing}};
}

/// The two joints a time-extended run's slices span: those along which the FT path moves over
/// the most cells (the lower joint first on a tie).
std::pair<int, int> timeAxes(const runtime::Lattice& lattice, const json& steps) {
  std::vector<std::vector<int32_t>> seen(static_cast<std::size_t>(lattice.dims()));
  std::vector<int32_t> x(static_cast<std::size_t>(lattice.dims()));
  for (const json& row : steps) {
    lattice.coords(member(row, "cell").get<runtime::CellId>(), x);
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (std::find(seen[j].begin(), seen[j].end(), x[j]) == seen[j].end()) seen[j].push_back(x[j]);
    }
  }
  std::vector<int> order(seen.size());
  for (std::size_t j = 0; j < order.size(); ++j) order[j] = static_cast<int>(j);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return seen[a].size() > seen[b].size(); });
  return {std::min(order[0], order[1]), std::max(order[0], order[1])};
}

/// One slice's cells through `through`: [i, j, verdict, null, U, L_w, worst fault].
json timeSliceCells(const runtime::TimeRecoveryStore& st, int k, runtime::CellId through,
                    std::pair<int, int> axes) {
  const runtime::Lattice& lattice = st.lattice;
  std::vector<int32_t> x(static_cast<std::size_t>(lattice.dims()));
  lattice.coords(through, x);
  json rows = json::array();
  for (int32_t i = 0; i < lattice.axis(axes.first).count; ++i) {
    for (int32_t j = 0; j < lattice.axis(axes.second).count; ++j) {
      x[axes.first] = i;
      x[axes.second] = j;
      const runtime::CellId c = lattice.id(x);
      const runtime::CellStatus status = st.status[st.id(c, k)];
      json row = {i, j, runtime::statusName(status), nullptr, nullptr, nullptr, -1};
      if (status == runtime::CellStatus::kInside) {
        row[4] = st.endTime(st.U.last[st.id(c, k)]);
        if (!st.faults.empty()) {
          const auto [last, worst] = st.worst(c, k);
          row[5] = st.endTime(last);
          row[6] = worst;
        }
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

/// The steps' configurations (q_deg) with their frame origins, and each step's slice.
json timeSteps(const ReportSources& s, const json& steps, std::size_t dims) {
  std::vector<std::vector<double>> q;
  std::vector<double> k;
  for (const json& row : steps) {
    std::vector<double> deg = numbers(member(row, "q_deg"));
    if (deg.size() != dims) return nullptr;
    for (double& v : deg) v /= kRadToDeg;
    q.push_back(std::move(deg));
    k.push_back(numberOr(row, "k", 0));
  }
  json m = motionJson(s, q, k);
  m["rows"] = steps;
  return m;
}

/// A time-extended run's slices (docs/semantics.md 9): per slice k the heat map through the FT
/// path's cell at k (its last cell after it ends), the FT path's cells on the two joints.
json timeSection(const ReportSources& s, std::size_t dims) {
  if (s.time_store == nullptr || dims < 2) return nullptr;
  const runtime::TimeRecoveryStore& st = *s.time_store;
  const json& paths = member(*s.results, "paths");
  const json& ft = member(member(paths, "ft"), "steps");
  if (!ft.is_array() || ft.empty() || st.lattice.dims() != static_cast<int>(dims)) return nullptr;
  for (const json& row : ft) {
    const json& c = member(row, "cell");
    if (!c.is_number_unsigned() || c.get<uint64_t>() >= st.qCells()) return nullptr;
  }
  const auto axes = timeAxes(st.lattice, ft);
  const uint64_t per_slice = static_cast<uint64_t>(st.lattice.axis(axes.first).count) *
                             static_cast<uint64_t>(st.lattice.axis(axes.second).count);
  if (per_slice * static_cast<uint64_t>(st.n_t) > 400000) return nullptr;
  json slices = json::array();
  std::size_t at = 0;
  for (int k = 0; k < st.n_t; ++k) {
    while (at + 1 < ft.size() && numberOr(ft[at + 1], "k", 0) <= k) ++at;
    const auto through = ft[at]["cell"].get<runtime::CellId>();
    slices.push_back({{"k", k},
                      {"t_lo", st.tLo(k)},
                      {"t_hi", st.tHi(k)},
                      {"step", at},
                      {"cells", timeSliceCells(st, k, through, axes)}});
  }
  json path = json::array();
  std::vector<int32_t> x(dims);
  for (const json& row : ft) {
    st.lattice.coords(row["cell"].get<runtime::CellId>(), x);
    path.push_back({x[axes.first], x[axes.second], true});
  }
  const json& lattice = member(*s.results, "lattice");
  return {{"n_t", st.n_t},
          {"horizon", st.horizon},
          {"axes", {lattice[axes.first], lattice[axes.second]}},
          {"slices", slices},
          {"path", path},
          {"ft", timeSteps(s, ft, dims)},
          {"ji", timeSteps(s, member(member(paths, "ji"), "steps"), dims)}};
}

/// results.json without its process facts ("run") and the rows the page holds elsewhere.
json factsOf(const json& results) {
  json facts = results;
  for (const char* key : {"run", "ft_path", "ji_path"}) facts.erase(key);
  return facts;
}

/// What the page leaves out, said on it.
json limitsOf(const ReportSources& s, bool time_extended, const json& ft, const json& rec) {
  json limits = json::array();
  if (time_extended) {
    limits.push_back(
        "a time-extended run: the FT arm plays ft_trajectory.json (slice-timed), the JI arm "
        "stands at the cell centre of the JI step of the FT point's slice (no JI trajectory is "
        "written), the heat map shows that slice; the recovery motions over (cell, slice) hops "
        "(lcrun query OUT --at Q --t T --fault F --trajectory) and the obstacle or window "
        "themselves are not drawn");
  }
  if (!s.frames) limits.push_back("no 3-D view: " + s.no_robot);
  if (ft.is_null()) limits.push_back("no FT motion: the run wrote no ft_trajectory.json");
  if (!time_extended && rec.is_null())
    limits.push_back("no recovery motions: the run stored none (recovery.lcrec)");
  if (!s.cells && !time_extended) limits.push_back("heat map without util: " + s.cells_missing);
  return limits;
}

}  // namespace

json reportData(const ReportSources& s) {
  const json& r = *s.results;
  const bool time_extended = member(member(r, "time"), "mode") == "time-extended";
  json joints = json::array();
  for (const json& axis : member(r, "lattice")) joints.push_back(member(axis, "joint"));
  const std::size_t dims = joints.size();
  json ft_steps = member(r, "ft_path").is_array() ? member(r, "ft_path") : json::array();
  json ji_steps = member(r, "ji_path").is_array() ? member(r, "ji_path") : json::array();
  for (json* rows : {&ft_steps, &ji_steps}) {
    for (json& row : *rows) {
      if (row.is_object()) row.erase("x");
    }
  }
  const json ft = ftMotion(s, dims);
  const json rec = time_extended ? json(nullptr) : recoverySection(s, ft_steps, dims);
  json robot = {{"has_frames", static_cast<bool>(s.frames)}, {"why_not", s.no_robot}};
  if (s.has_goal) robot["goal_mm"] = s.goal_mm;
  return {{"format", "lcrun report data"},
          {"version", 1},
          {"spec", member(r, "spec")},
          {"time_extended", time_extended},
          {"joints", joints},
          {"robot", robot},
          {"ft", {{"steps", ft_steps}, {"motion", ft}}},
          {"ji",
           {{"steps", ji_steps},
            {"motion", time_extended ? json(nullptr) : jiMotion(s, ji_steps, dims)}}},
          {"recovery", rec},
          {"heat", time_extended ? json(nullptr) : heatSection(s, ft_steps)},
          {"time", time_extended ? timeSection(s, dims) : json(nullptr)},
          {"faults", member(r, "faults")},
          {"facts", factsOf(r)},
          {"limits", limitsOf(s, time_extended, ft, rec)}};
}

}  // namespace lc::cli
