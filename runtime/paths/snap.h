#pragma once
// Snapping a configuration to an inside cell (docs/semantics.md 6): the start of the FT path and
// every sample of the joint-interpolated motion are evaluated in an inside cell.

#include <span>
#include <string>
#include <vector>

#include "runtime/cells/cell_table.h"

namespace lc::runtime {

struct SnapResult {
  bool ok = false;                ///< false: no inside cell within snap_max (message says why)
  CellId cell = kNoCell;          ///< the inside cell the configuration is evaluated in
  bool contained = false;         ///< q lies in `cell` (no snapping happened)
  double centre_distance = 0;     ///< Euclidean joint-space distance from q to cell's centre, rad
  double box_distance_cells = 0;  ///< to the cell's box: max over joints of the distance along
                                  ///< that joint, in cell widths (0 when contained)
  std::string message;            ///< the warning (snapped) or the error (!ok); empty otherwise
};

/// q in radians (one per lattice axis). Among the inside cells whose closed box holds q (a q
/// on a lattice plane, e.g. a start of round angles, lies in several; a plane within 1e-9 cell
/// widths counts), the one of best perf, ties by smaller id (perf empty: the smaller id);
/// otherwise the inside cell whose centre is nearest to q (Euclidean, radians; ties: smaller
/// id). It is an error if every inside cell's box is farther than snap_max_cells cell widths
/// from q along some joint (the per-joint distance is measured to the box; docs/semantics.md 6).
/// `what` names the configuration in messages ("start", "JI sample 3"). O(cells * joints).
SnapResult snapToInside(const CellTable& cells, std::span<const double> q, double snap_max_cells,
                        const std::string& what, std::span<const double> perf = {});

/// Max over joints of the distance from q (radians) to cell c's closed box along that joint, in
/// cell widths (0: the box holds q), the shorter way round on a continuous joint. `box` is
/// scratch (resized by the caller to the lattice's dims).
double boxDistanceCells(const Lattice& lat, CellId c, std::span<const double> q,
                        std::vector<Interval>& box);

/// The point of cell c's box nearest to q (radians): q clamped to the box on every joint.
std::vector<double> nearestPointInCell(const Lattice& lattice, CellId c, std::span<const double> q);

}  // namespace lc::runtime
