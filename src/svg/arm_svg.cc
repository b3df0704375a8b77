#include "src/svg/arm_svg.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "runtime/eval/tape_eval.h"
#include "src/svg/svg_text.h"

namespace lc::cli {

namespace {

constexpr double kPanel = 340;  // the longer side of each view's plot, px
constexpr double kLeft = 70, kTop = 70, kGap = 90, kBottom = 60, kRight = 30;
constexpr std::size_t kMaxAlong = 8;  // FT path configurations drawn at most

/// At most kMaxAlong of `all` (evenly spread, the last always kept).
std::vector<std::vector<double>> spread(const std::vector<std::vector<double>>& all) {
  if (all.size() <= kMaxAlong) return all;
  std::vector<std::vector<double>> out;
  for (std::size_t i = 1; i <= kMaxAlong; ++i) out.push_back(all[i * (all.size() - 1) / kMaxAlong]);
  return out;
}

}  // namespace

ArmPicture armPicture(const runtime::CompiledSpec& spec, const runtime::Lattice& lattice,
                      const runtime::RecoveryResult& recovery, const runtime::PathsResult& paths,
                      const runtime::Trajectory* trajectory) {
  ArmPicture pic;
  pic.start = paths.motion_start;
  pic.start_snapped = paths.start_snap.ok && !paths.start_snap.contained;
  if (pic.start.empty() && !spec.paths.empty()) {
    pic.start = spec.paths.front().start;
    pic.start_snapped = false;
  }
  if (paths.has_ft && trajectory != nullptr && trajectory->waypoints.size() > 1) {
    pic.along = spread({trajectory->waypoints.begin() + 1, trajectory->waypoints.end()});
  } else if (paths.has_ft && paths.ft.size() > 1) {
    std::vector<std::vector<double>> qs;
    for (std::size_t i = 1; i < paths.ft.size(); ++i) qs.push_back(paths.ft[i].q);
    pic.along = spread(qs);
  } else {
    pic.notes.push_back(paths.has_ft ? "the FT path stays in the start cell: no motion along it"
                                     : "no FT path drawn: " + paths.ft_message);
  }
  const runtime::CellId start_cell =
      !paths.ft.empty() ? paths.ft.front().cell : paths.start_snap.cell;
  if (start_cell == runtime::kNoCell || recovery.worst_fault.empty()) {
    pic.notes.push_back("no recovery motion drawn: the start lies in no inside cell");
    return pic;
  }
  const int w = recovery.worst_fault[start_cell];
  if (w < 0) {
    pic.notes.push_back("no recovery motion drawn: no fault applies at the start cell");
    return pic;
  }
  const runtime::FaultSpec& fault = spec.faults[static_cast<std::size_t>(w)];
  const runtime::FaultMotions& motions = recovery.faults[static_cast<std::size_t>(w)];
  if (motions.code[start_cell] == runtime::kCodeViolated) {
    pic.notes.push_back("no recovery motion drawn: the worst fault at the start, " + fault.name +
                        ", violates the task at once there (L = 0)");
    return pic;
  }
  // docs/semantics.md 5: the next hops lead to a target; the motion ends at its centre with
  // the frozen joints held where they froze (the start).
  int hops = 0;
  const runtime::CellId c = motions.target(lattice, start_cell, &hops);
  const auto steps = static_cast<uint64_t>(hops);
  pic.recovery_end.resize(static_cast<std::size_t>(lattice.dims()));
  lattice.centre(c, pic.recovery_end);
  for (int j : fault.frozen) {
    pic.recovery_end[static_cast<std::size_t>(j)] = pic.start[static_cast<std::size_t>(j)];
  }
  pic.recovery_label = "worst fault at the start, " + fault.name +
                       ": end of its recovery motion (" + std::to_string(steps) +
                       (steps == 1 ? " cell step)" : " cell steps)");
  return pic;
}

ArmPicture armPictureTime(const runtime::TimePathsResult& paths,
                          const runtime::Trajectory* trajectory) {
  ArmPicture pic;
  pic.start = paths.motion_start;
  pic.start_snapped = paths.start_snap.ok && !paths.start_snap.contained;
  if (paths.has_ft && trajectory != nullptr && trajectory->waypoints.size() > 1) {
    // The waypoints at slice boundaries, evenly spread, each with its time.
    std::vector<std::vector<double>> qs;
    for (std::size_t i = 1; i < trajectory->waypoints.size(); ++i) {
      std::vector<double> q = trajectory->waypoints[i];
      q.push_back(trajectory->waypoint_task_t[i]);  // carried through spread, split below
      qs.push_back(std::move(q));
    }
    for (std::vector<double>& q : spread(qs)) {
      pic.along_times.push_back(q.back());
      q.pop_back();
      pic.along.push_back(std::move(q));
    }
  } else if (!paths.has_ft) {
    pic.notes.push_back("no FT path drawn: " + paths.ft_message);
  }
  pic.notes.push_back("time-extended: the FT path at the times shown; obstacles and windows");
  pic.notes.push_back("are constraints of the task, not shapes: not drawn");
  pic.notes.push_back("recovery motions: lcrun query OUT --at .. --t .. --fault .. --trajectory");
  return pic;
}

bool frameOrigins(const runtime::Tape& tape, std::span<const double> q,
                  std::vector<std::array<double, 3>>* origins) {
  if (tape.outputs.empty() || q.size() != tape.n_vars) return false;
  std::vector<double> out(tape.outputs.size());
  runtime::ValueEvaluator eval(tape);
  if (!eval.eval(q, out).ok) return false;
  origins->clear();
  for (std::size_t k = 0; k + 2 < out.size(); k += 3)
    origins->push_back({out[k], out[k + 1], out[k + 2]});
  return true;
}

namespace {

struct Pose {
  std::vector<std::array<double, 3>> p;
  const char* cls;  // CSS class of the figure
};

/// One view: axes `u` (0 = x) and `v` (1 = y or 2 = z) at one scale, in a box of `side` px.
void drawView(std::ostringstream& o, const std::vector<Pose>& poses, int v, double x0, double y0,
              double side, const char* title) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  const int ax[2] = {0, v};
  for (const Pose& pose : poses) {
    for (const auto& p : pose.p) {
      for (int i = 0; i < 2; ++i) {
        lo[i] = std::min(lo[i], p[static_cast<std::size_t>(ax[i])]);
        hi[i] = std::max(hi[i], p[static_cast<std::size_t>(ax[i])]);
      }
    }
  }
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1.0}) * 1.1;
  const double mid[2] = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2};
  const double scale = side / span;  // px per mm, both axes
  auto px = [&](double u) { return x0 + side / 2 + (u - mid[0]) * scale; };
  auto py = [&](double w) { return y0 + side / 2 - (w - mid[1]) * scale; };
  o << svgf("<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" class=\"frame\"/>\n", x0,
            y0, side, side);
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" class=\"view\">", x0, y0 - 8) << escapeXml(title)
    << "</text>\n";
  const double u_lo = mid[0] - span / 2, w_lo = mid[1] - span / 2;
  for (double u : axisTicks(u_lo, u_lo + span, 9)) {
    o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", px(u),
              y0 + side + 16, u);
  }
  for (double w : axisTicks(w_lo, w_lo + span, 9)) {
    o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n", x0 - 6, py(w) + 4, w);
  }
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">x (mm)</text>\n", x0 + side / 2,
            y0 + side + 36);
  o << svgf("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" ", x0 - 48, y0 + side / 2)
    << svgf("transform=\"rotate(-90 %.1f %.1f)\">", x0 - 48, y0 + side / 2)
    << (v == 1 ? "y (mm)" : "z (mm)") << "</text>\n";
  for (const Pose& pose : poses) {
    o << "<polyline class=\"" << pose.cls << "\" points=\"";
    for (const auto& p : pose.p) {
      o << svgf("%.2f,%.2f ", px(p[0]), py(p[static_cast<std::size_t>(v)]));
    }
    o << "\"/>\n";
    const auto& tool = pose.p.back();
    o << svgf("<circle cx=\"%.2f\" cy=\"%.2f\" r=\"3\" ", px(tool[0]),
              py(tool[static_cast<std::size_t>(v)]))
      << "class=\"" << pose.cls << "-tool\"/>\n";
  }
}

}  // namespace

std::string armSvg(const runtime::CompiledSpec& spec, const runtime::Tape& frames,
                   const ArmPicture& picture) {
  std::vector<Pose> poses;
  std::vector<std::string> notes = picture.notes;
  auto add = [&](const std::vector<double>& q, const char* cls, const std::string& what) {
    Pose pose{{}, cls};
    if (frameOrigins(frames, q, &pose.p)) {
      poses.push_back(std::move(pose));
    } else {
      notes.push_back(what + " not drawn: its forward kinematics is not finite");
    }
  };
  for (const std::vector<double>& q : picture.along) add(q, "along", "an FT path configuration");
  if (!picture.recovery_end.empty()) add(picture.recovery_end, "recovery", "the recovery end");
  add(picture.start, "start", "the start");
  // The key, one line per pose kind, then what is missing: each on a line of its own (one long
  // legend line ran past the picture's right edge).
  std::vector<std::string> key = {
      "black: the start (" +
      std::string(picture.start_snapped ? "snapped into its inside cell" : "as the path gives it") +
      ")"};
  if (!picture.along.empty()) {
    std::string times;
    for (double t : picture.along_times)
      times += (times.empty() ? " at t = " : ", ") + svgf("%g", t);
    key.push_back("faint blue: along the FT path (" + std::to_string(picture.along.size()) +
                  " configurations" + times + ", the end last)");
  }
  if (!picture.recovery_end.empty()) key.push_back("red dashed: " + picture.recovery_label);
  const double lines = static_cast<double>(key.size() + notes.size());
  const double width = kLeft + 2 * kPanel + kGap + kRight;
  const double top = kTop + 16.0 * lines;
  const double height = top + kPanel + kBottom + 20;
  std::ostringstream o;
  o << svgStart(
      width, height,
      ".frame { fill: none; stroke: #bbb; }\n"
      ".view { font-weight: bold; }\n"
      ".missing { font-size: 11px; fill: #666; }\n"
      ".start { fill: none; stroke: #222; stroke-width: 3; }\n"
      ".start-tool { fill: #222; }\n"
      ".along { fill: none; stroke: #1f5fbf; stroke-width: 1.5; stroke-opacity: 0.35; }\n"
      ".along-tool { fill: #1f5fbf; fill-opacity: 0.35; }\n"
      ".recovery { fill: none; stroke: #c0392b; stroke-width: 2.5; stroke-dasharray: 6 3; }\n"
      ".recovery-tool { fill: #c0392b; }\n");
  const std::size_t links = poses.empty() ? 0 : poses.front().p.size() - 1;
  o << "<text x=\"12\" y=\"20\" class=\"title\">"
    << escapeXml(spec.name + ": the arm" +
                 (spec.robot_name.empty() ? std::string() : " (" + spec.robot_name + ")") +
                 ", the origins of frame(q, 0.." + std::to_string(links) + ") joined")
    << "</text>\n";
  double y = 40;
  for (const std::string& line : key) {
    o << svgf("<text x=\"12\" y=\"%.1f\">", y) << escapeXml(line) << "</text>\n";
    y += 16;
  }
  for (const std::string& note : notes) {
    o << svgf("<text x=\"12\" y=\"%.1f\" class=\"missing\">", y) << escapeXml(note) << "</text>\n";
    y += 16;
  }
  if (!poses.empty()) {
    drawView(o, poses, 1, kLeft, top, kPanel, "top view (x-y)");
    drawView(o, poses, 2, kLeft + kPanel + kGap, top, kPanel, "side view (x-z)");
    const auto& tool = poses.back().p.back();  // the start is drawn last
    o << svgf("<text x=\"12\" y=\"%.1f\" class=\"start-point\">", top + kPanel + kBottom + 8)
      << svgf("start tool point: (%.3f, %.3f, %.3f) mm", tool[0], tool[1], tool[2]) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace lc::cli
