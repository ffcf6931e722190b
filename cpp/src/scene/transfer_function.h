// Piecewise-linear transfer function over the normalised scalar t in [0, 1]: colour (r, g, b) and
// extinction tau (per length unit, see Scene::length_unit). Two control points at the same t make
// a step, so piecewise-constant bands (as in the authors' 256-entry tables) are exact too.
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace tetcast {

struct TfSample {
  double r, g, b, tau;
};

struct TfPoint {
  double t;
  TfSample v;
};

class TransferFunction {
 public:
  TransferFunction() = default;
  // Points must be sorted by t (ties allowed for steps), with t in [0, 1], colours in [0, 1] and
  // tau >= 0; throws InputError naming `context` otherwise.
  TransferFunction(std::vector<TfPoint> points, const std::string& context);

  // Value at t (clamped to [0, 1]; a NaN reads as 0). At a step, the value from the right (the
  // later point). It is on every renderer's hottest path (once or twice per segment).
  //
  // A grid cell lying inside one flat piece (or before the first point, or after the last) holds
  // that piece's value, computed once with this same formula: a piece whose ends are equal gives
  // the same bits for every t in it (w (b - a) is a zero of fixed sign), so looking it up is exact.
  // That lookup is inline (forced: a call would cost more than it); the interpolation is not.
  [[gnu::always_inline]] TfSample Eval(double t) const {
    t = ClampUnit(t);
    const GridCell& cell = grid_[static_cast<int>(t * kGrid)];
    if (cell.value >= 0) return values_[cell.value];
    return Interpolate(cell, t);
  }
  // Value at t of the linear piece that contains t_inside (used to evaluate a piece's own ends
  // when t sits exactly on a step).
  TfSample EvalOnPiece(double t, double t_inside) const;
  // Distinct t of the control points strictly inside (0, 1): where the function's slope changes,
  // so an exact integrator must split segments there.
  const std::vector<double>& Breakpoints() const { return breakpoints_; }
  const std::vector<TfPoint>& Points() const { return points_; }
  double MaxTau() const { return max_tau_; }
  // t clamped to [0, 1], a NaN to 0 (std::clamp keeps a NaN, which would then index the grid).
  static double ClampUnit(double t) { return std::min(1.0, std::max(0.0, t)); }

  // Built-in functions by name: "rainbow" (default), "peer-vfray" (four flat bands, tau 0.2),
  // "constant" (white, tau 1), "grey-ramp" (grey and tau rising with t).
  static TransferFunction Preset(const std::string& name, const std::string& context);
  static std::vector<std::string> PresetNames();

 private:
  struct GridCell;
  // Eval for a cell without one value: the interval of t (from the cell, scanning on when a point
  // lies inside it), then the linear piece's formula.
  [[gnu::noinline]] TfSample Interpolate(const GridCell& cell, double t) const {
    const int k = cell.exact ? cell.k : ScanFrom(cell.k, t);  // the interval is [k, k + 1]; at a step, the later point
    if (k < 0) return points_.front().v;
    if (k + 1 >= static_cast<int>(points_.size())) return points_.back().v;
    const TfPoint& a = points_[k];
    const TfPoint& b = points_[k + 1];
    const double w = (t - a.t) / (b.t - a.t);  // b.t > t >= a.t, so no division by zero
    return {a.v.r + w * (b.v.r - a.v.r), a.v.g + w * (b.v.g - a.v.g), a.v.b + w * (b.v.b - a.v.b),
            a.v.tau + w * (b.v.tau - a.v.tau)};
  }
  // The index in values_ of v (bit for bit), appended if new.
  int ConstantValue(const TfSample& v);
  // Index of the last control point with p.t <= t, or -1: found from a uniform grid over [0, 1]
  // (kGrid cells, each storing that index at its left end) and a short forward scan, so a lookup
  // is O(1) yet gives exactly what a binary search gives. Integrators evaluate the function twice
  // per segment, which makes this the hottest lookup of every renderer.
  int LastAtOrBelow(double t) const { return ScanFrom(grid_[static_cast<int>(t * kGrid)].k, t); }
  // From a cell's stored index (right at its left end), the later points up to t.
  int ScanFrom(int k, double t) const {
    const int n = static_cast<int>(points_.size());
    while (k + 1 < n && points_[k + 1].t <= t) ++k;
    return k;
  }
  // t * kGrid is exact (a power of two), so cell c holds exactly the t in [c, c + 1) / kGrid (the
  // last cell t = 1 only).
  static constexpr int kGrid = 1024;
  struct GridCell {
    int k;       // last point with p.t <= the cell's left end, or -1
    int value;   // index into values_ when every t of the cell evaluates to one value, else -1
    bool exact;  // no point strictly inside the cell: k is every t's interval, no scan needed
  };
  std::vector<GridCell> grid_;
  std::vector<TfSample> values_;  // the constant values of cells inside flat pieces
  std::vector<TfPoint> points_;
  std::vector<double> breakpoints_;
  double max_tau_ = 0;
};

}  // namespace tetcast
