#pragma once
// Utility bounds of a cell (docs/semantics.md 3): util_lo = min and util_hi = max of util over the
// cell, from bound-constrained NLopt runs (the reported values: real points' values), with
// a sound interval enclosure (natural and mean-value forms) as their certificate. One object
// per thread; the tape is shared read-only.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ir/tape.h"
#include "runtime/eval/affine_eval.h"
#include "runtime/eval/interval.h"
#include "runtime/eval/tape_eval.h"
#include "runtime/optim/box_optimizer.h"
#include "runtime/optim/point_cache.h"
#include "runtime/optim/sample_pattern.h"

namespace lc::runtime {

struct UtilBoundsOptions {
  /// Local runs per direction: from the best distinct points of the sample set (centre,
  /// corners, interior points) and the corner the centre gradient points to.
  int starts = 4;
  int corners = 32;       ///< fixed corners sampled (all 2^n when fewer)
  int interior = 64;      ///< fixed interior (Halton) points sampled
  bool certify = true;    ///< compute the interval enclosure
  int certify_depth = 3;  ///< bisection depth of the certificate's branch and bound
  int max_evals = 60;     ///< evaluations per local run

  /// False with *error naming the field: starts >= 1, corners >= 0, interior >= 0,
  /// certify_depth 0..30, max_evals >= 1.
  bool IsValid(std::string* error) const;
};

struct UtilBounds {
  double lo = 0;  ///< smallest util found at a point of the box (>= the true minimum)
  double hi = 0;  ///< largest util found at a point of the box (<= the true maximum)
  /// Certificate: the true minimum is >= lo_bound and the true maximum <= hi_bound
  /// (-inf / +inf when not computed or when the interval evaluation hit a domain error).
  double lo_bound = 0;
  double hi_bound = 0;
  int failed_runs = 0;
};

/// The optimiser's util values are double evaluations of the tape (rounded at every
/// operation) while the certificate encloses the exact real values, so a value may sit past a
/// tight certified bound by its accumulated rounding error: up to kCertificateUlps ulps of
/// max(1, |value|) (2.3e-13 for |value| <= 1; a tape of a few hundred operations).
inline constexpr double kCertificateUlps = 1024;

/// Checks u's certificate against its attained values. True with *gap_lo = lo - lo_bound and
/// *gap_hi = hi_bound - hi (0 where negative within the tolerance above, +inf without a
/// certificate); false with *why (both numbers) where a bound excludes a value attained in the
/// box beyond that tolerance: an unsound enclosure, which a caller reports as an error.
bool checkUtilCertificate(const UtilBounds& u, double* gap_lo, double* gap_hi, std::string* why);

class UtilBounder {
 public:
  UtilBounder(const Tape& spec_tape, uint32_t util_output, UtilBoundsOptions options);
  ~UtilBounder();
  UtilBounds bound(std::span<const Interval> box);
  /// The maximum side of bound() alone: hi and hi_bound exactly as bound() gives them (the
  /// minimum's runs and certificate pieces never feed the maximum's), lo = NaN and lo_bound =
  /// -inf. For a caller that needs an upper bound only: about half the work.
  ///
  /// With `offsets`, the caller asks only whether hi_bound + a <= 0 for each a given (a
  /// progress literal a*t + h(q, 0) at each slice's end, runtime/time/), and nothing is
  /// computed that those answers do not need: no certificate when hi + a > 0 for every a
  /// (every answer is no; hi_bound = +inf), and a piece of the certificate's bisection whose
  /// enclosure is at most -a for the largest a with hi + a <= 0 is not bisected further (it
  /// already answers yes for all of them). hi_bound is then a sound upper bound that answers
  /// as bound()'s does, or yes where bound()'s bisection of such a piece came out looser than
  /// the piece's own enclosure.
  UtilBounds boundMax(std::span<const Interval> box, std::span<const double> offsets = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lc::runtime
