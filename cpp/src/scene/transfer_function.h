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
  // later point). Inline: it is on every renderer's hottest path (once or twice per segment).
  TfSample Eval(double t) const {
    t = ClampUnit(t);
    const int k = LastAtOrBelow(t);  // the interval is [k, k + 1]; at a step, the later point
    if (k < 0) return points_.front().v;
    if (k + 1 >= static_cast<int>(points_.size())) return points_.back().v;
    const TfPoint& a = points_[k];
    const TfPoint& b = points_[k + 1];
    const double w = (t - a.t) / (b.t - a.t);  // b.t > t >= a.t, so no division by zero
    return {a.v.r + w * (b.v.r - a.v.r), a.v.g + w * (b.v.g - a.v.g), a.v.b + w * (b.v.b - a.v.b),
            a.v.tau + w * (b.v.tau - a.v.tau)};
  }
  // Eval's value, looked up first in a table of grid cells that lie inside one flat piece (or
  // before the first point, or after the last): such a cell holds that piece's value, computed once
  // with Eval's own formula, and a flat piece gives the same bits for every t in it (w (b - a) is
  // a zero of fixed sign), so the lookup is exact. Other cells go to Eval. Inline (forced), for a
  // walk whose transfer function is mostly flat bands (the peer scene); Eval itself is unchanged
  // for the callers whose functions have none.
  [[gnu::always_inline]] TfSample EvalFlatCellsFirst(double t) const {
    const int v = cell_value_[static_cast<int>(ClampUnit(t) * kGrid)];
    return v >= 0 ? values_[v] : Eval(t);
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
  // Index of the last control point with p.t <= t, or -1: found from a uniform grid over [0, 1]
  // (kGrid cells, each storing that index at its left end) and a short forward scan, so a lookup
  // is O(1) yet gives exactly what a binary search gives. Integrators evaluate the function twice
  // per segment, which makes this the hottest lookup of every renderer.
  int LastAtOrBelow(double t) const {
    // t is in [0, 1]; a cell's stored index is right at its left end, later points may follow.
    int k = grid_[static_cast<int>(t * kGrid)];
    const int n = static_cast<int>(points_.size());
    while (k + 1 < n && points_[k + 1].t <= t) ++k;
    return k;
  }
  static constexpr int kGrid = 1024;
  std::vector<int> grid_;
  // EvalFlatCellsFirst: per cell, the index in values_ of the value every t of the cell has, or -1.
  std::vector<int> cell_value_;
  std::vector<TfSample> values_;
  int ConstantValue(const TfSample& v);  // the index of v in values_ (bit for bit), appended if new
  std::vector<TfPoint> points_;
  std::vector<double> breakpoints_;
  double max_tau_ = 0;
};

}  // namespace tetcast
