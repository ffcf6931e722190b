#include "scene/transfer_function.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"

namespace tetcast {

TransferFunction::TransferFunction(std::vector<TfPoint> points, const std::string& context)
    : points_(std::move(points)) {
  if (points_.empty()) throw InputError(context, "transfer function", "needs at least one point");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const TfPoint& p = points_[i];
    const std::string where = "transfer function point " + std::to_string(i);
    if (!(p.t >= 0 && p.t <= 1)) throw InputError(context, where, "t must be in [0, 1]");
    for (double c : {p.v.r, p.v.g, p.v.b})
      if (!(c >= 0 && c <= 1)) throw InputError(context, where, "colour components must be in [0, 1]");
    if (!(p.v.tau >= 0) || !std::isfinite(p.v.tau))
      throw InputError(context, where, "extinction tau must be finite and >= 0");
    if (i > 0 && p.t < points_[i - 1].t)
      throw InputError(context, where, "points must be sorted by t");
    max_tau_ = std::max(max_tau_, p.v.tau);
    if (p.t > 0 && p.t < 1 && (breakpoints_.empty() || breakpoints_.back() != p.t))
      breakpoints_.push_back(p.t);
  }
  grid_.resize(kGrid + 1);
  cell_value_.assign(kGrid + 1, -1);
  const int n = static_cast<int>(points_.size());
  int k = -1;
  for (int c = 0; c <= kGrid; ++c) {
    const double t = double(c) / kGrid, t_next = double(c + 1) / kGrid;
    while (k + 1 < n && points_[k + 1].t <= t) ++k;
    grid_[c] = k;
    // t * kGrid is exact (a power of two), so the cell's t are [t, t_next) (t = 1 alone for the
    // last): every one of them is in the interval [k, k + 1] when no point lies inside the cell.
    if (!(c == kGrid || k + 1 >= n || points_[k + 1].t >= t_next)) continue;
    if (k < 0) {
      cell_value_[c] = ConstantValue(points_.front().v);
    } else if (k + 1 >= n) {
      cell_value_[c] = ConstantValue(points_.back().v);
    } else {
      const TfSample &a = points_[k].v, &b = points_[k + 1].v;
      if (a.r == b.r && a.g == b.g && a.b == b.b && a.tau == b.tau) {
        // Eval's formula with any w in [0, 1): b - a is a zero, w times it the same zero for all w.
        const double w = 0.5;
        cell_value_[c] = ConstantValue(
            {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b), a.tau + w * (b.tau - a.tau)});
      }
    }
  }
}

int TransferFunction::ConstantValue(const TfSample& v) {
  for (std::size_t i = 0; i < values_.size(); ++i)
    if (std::memcmp(&values_[i], &v, sizeof v) == 0) return static_cast<int>(i);
  values_.push_back(v);
  return static_cast<int>(values_.size() - 1);
}

TfSample TransferFunction::EvalOnPiece(double t, double t_inside) const {
  const int k = LastAtOrBelow(ClampUnit(t_inside));
  if (k < 0) return points_.front().v;
  if (k + 1 >= static_cast<int>(points_.size())) return points_.back().v;
  const TfPoint& a = points_[k];
  const TfPoint& b = points_[k + 1];
  const double w = (ClampUnit(t) - a.t) / (b.t - a.t);
  return {a.v.r + w * (b.v.r - a.v.r), a.v.g + w * (b.v.g - a.v.g), a.v.b + w * (b.v.b - a.v.b),
          a.v.tau + w * (b.v.tau - a.v.tau)};
}

std::vector<std::string> TransferFunction::PresetNames() {
  return {"rainbow", "peer-vfray", "constant", "grey-ramp"};
}

TransferFunction TransferFunction::Preset(const std::string& name, const std::string& context) {
  if (name == "rainbow")
    // Blue to red through cyan, green and yellow; low values nearly transparent so inner
    // structure shows.
    return TransferFunction({{0.0, {0.0, 0.0, 1.0, 0.0}},
                             {0.25, {0.0, 1.0, 1.0, 1.0}},
                             {0.5, {0.0, 1.0, 0.0, 2.0}},
                             {0.75, {1.0, 1.0, 0.0, 4.0}},
                             {1.0, {1.0, 0.0, 0.0, 8.0}}},
                            context);
  if (name == "peer-vfray") {
    // The authors' 256-entry table: index floor(255 t), four flat bands of 64 entries each, so the
    // colour changes at t = 64/255, 128/255 and 192/255; extinction 0.2 everywhere.
    const double s1 = 64.0 / 255, s2 = 128.0 / 255, s3 = 192.0 / 255;
    const TfSample red{1, 0, 0, 0.2}, yellow{1, 1, 0, 0.2}, cyan{0, 1, 1, 0.2}, blue{0, 0, 1, 0.2};
    return TransferFunction({{0, red}, {s1, red}, {s1, yellow}, {s2, yellow}, {s2, cyan},
                             {s3, cyan}, {s3, blue}, {1, blue}},
                            context);
  }
  if (name == "constant") return TransferFunction({{0.0, {1, 1, 1, 1}}, {1.0, {1, 1, 1, 1}}}, context);
  if (name == "grey-ramp")
    return TransferFunction({{0.0, {0, 0, 0, 0}}, {1.0, {1, 1, 1, 4}}}, context);
  std::string known;
  for (const auto& n : PresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(context, "transfer function", "unknown preset '" + name + "'; known: " + known);
}

}  // namespace tetcast
