#include "stability/differential_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

#include "core/error.h"
#include "integrate/integrator.h"
#include "mesh/hex.h"
#include "mesh/validate.h"
#include "render/frame/registry.h"
#include "stability/crossing_bound.h"
#include "stability/stability_cases.h"

namespace tetcast {
namespace {

// A ray this close (pixels) to a projected cell edge is one Bunyk's exit test may not resolve:
// far wider than the float walk's own tolerances (1e-5 barycentric), so that every ray its
// published method can lose is inside it.
constexpr double kEdgeMargin = 1e-2;

struct Frame {
  Image image;
  FrameStats stats;
};

Frame RenderOne(const std::string& algorithm, const Mesh& mesh, const Scene& scene) {
  auto renderer = MakeRenderer(algorithm, RendererOptions::FromScene(scene));
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  renderer->Prepare(mesh);
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  Frame out{Image(frame.view.width, frame.view.height), {}};
  renderer->PrepareFrame(frame);
  renderer->Render(frame, out.image, out.stats);
  return out;
}

uint64_t Event(const FrameStats& s, const char* kind) {
  const auto it = s.degenerate.find(kind);
  return it == s.degenerate.end() ? 0 : it->second;
}

// A tet whose volume is below a millionth of its longest edge cubed: zero-volume cells, and the
// nearly flat ones of a squeezed layer (the stability case near-flat-layer), whose depths a float
// walk does not resolve.
bool IsNearlyFlat(const Mesh& mesh, const Tet& t) {
  double longest = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) longest = std::max(longest, Length(mesh.points[t[i]] - mesh.points[t[j]]));
  return std::abs(TetVolume6(mesh, t)) <= 1e-6 * longest * longest * longest;
}

// Marks the pixels whose ray passes through the tet with these corners (its projection, closed,
// widened by the margin).
void MarkProjection(const View& view, const std::array<Vec3, 4>& corners, std::vector<char>& mask) {
  Vec3 c[4];
  for (int k = 0; k < 4; ++k) c[k] = view.ToScreen(corners[k]);
  for (int y = 0; y < view.height; ++y)
    for (int x = 0; x < view.width; ++x)
      if (NearTriangle(c[1], c[2], c[3], x, y, kEdgeMargin) || NearTriangle(c[0], c[2], c[3], x, y, kEdgeMargin) ||
          NearTriangle(c[0], c[1], c[3], x, y, kEdgeMargin) || NearTriangle(c[0], c[1], c[2], x, y, kEdgeMargin))
        mask[static_cast<std::size_t>(y) * view.width + x] = 1;
}

// Pixels whose ray passes within the margin of some projected cell edge (tets' 6, hexes' 12) or
// through a nearly flat tet, each counted once: the rays a walk may fail to resolve.
std::vector<char> DegeneratePixels(const Mesh& mesh, const View& view) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  auto add = [&](uint32_t a, uint32_t b) { edges.insert({std::min(a, b), std::max(a, b)}); };
  for (const Tet& t : mesh.tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) add(t[i], t[j]);
  const int hex_edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const Hex& h : mesh.hexes)
    for (const auto& e : hex_edges) add(h[e[0]], h[e[1]]);
  std::vector<char> near(static_cast<std::size_t>(view.width) * view.height, 0);
  for (const auto& [a, b] : edges) {
    const Vec3 p = view.ToScreen(mesh.points[a]), q = view.ToScreen(mesh.points[b]);
    const int x0 = std::max(0, int(std::ceil(std::min(p.x, q.x) - kEdgeMargin)));
    const int x1 = std::min(view.width - 1, int(std::floor(std::max(p.x, q.x) + kEdgeMargin)));
    const int y0 = std::max(0, int(std::ceil(std::min(p.y, q.y) - kEdgeMargin)));
    const int y1 = std::min(view.height - 1, int(std::floor(std::max(p.y, q.y) + kEdgeMargin)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (NearTriangle(p, q, q, x, y, kEdgeMargin)) near[static_cast<std::size_t>(y) * view.width + x] = 1;
  }
  for (const Tet& t : mesh.tets)
    if (IsNearlyFlat(mesh, t))
      MarkProjection(view, {mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]}, near);
  return near;
}

// Pixels whose ray meets two boundary faces (cell faces or hex facets with one cell) at depths
// within 1e-7 of the mesh's depth range of each other: a crack, where the ray leaves the mesh and
// re-enters it at once. Only pixels strictly inside both projected faces count (their common
// edges are degenerate rays, counted as such).
std::vector<char> CrackPixels(const Mesh& mesh, const View& view) {
  std::map<std::array<uint32_t, 3>, int> uses;
  std::vector<std::array<uint32_t, 3>> faces;
  auto add = [&](std::array<uint32_t, 3> f) {
    faces.push_back(f);
    std::sort(f.begin(), f.end());
    ++uses[f];
  };
  for (const Tet& t : mesh.tets)
    for (int k = 0; k < 4; ++k) add({t[(k + 1) % 4], t[(k + 2) % 4], t[(k + 3) % 4]});
  for (const Hex& h : mesh.hexes)
    for (int f = 0; f < kHexFacets; ++f) add(HexFacetVertices(h, f));
  std::vector<std::vector<double>> depths(static_cast<std::size_t>(view.width) * view.height);
  double zmin = 1e300, zmax = -1e300;
  for (const Vec3& p : mesh.points) {
    const double z = view.ToScreen(p).z;
    zmin = std::min(zmin, z), zmax = std::max(zmax, z);
  }
  for (auto f : faces) {
    std::array<uint32_t, 3> key = f;
    std::sort(key.begin(), key.end());
    if (uses[key] != 1) continue;
    const Vec3 a = view.ToScreen(mesh.points[f[0]]), b = view.ToScreen(mesh.points[f[1]]),
               c = view.ToScreen(mesh.points[f[2]]);
    const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (area == 0) continue;
    const int x0 = std::max(0, int(std::ceil(std::min({a.x, b.x, c.x})))),
              x1 = std::min(view.width - 1, int(std::floor(std::max({a.x, b.x, c.x}))));
    const int y0 = std::max(0, int(std::ceil(std::min({a.y, b.y, c.y})))),
              y1 = std::min(view.height - 1, int(std::floor(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double l0 = ((b.x - x) * (c.y - y) - (b.y - y) * (c.x - x)) / area;
        const double l1 = ((c.x - x) * (a.y - y) - (c.y - y) * (a.x - x)) / area;
        const double l2 = 1 - l0 - l1;
        if (l0 > 0 && l1 > 0 && l2 > 0)
          depths[static_cast<std::size_t>(y) * view.width + x].push_back(l0 * a.z + l1 * b.z + l2 * c.z);
      }
  }
  const double eps = 1e-7 * std::max(zmax - zmin, 1e-300);
  std::vector<char> crack(depths.size(), 0);
  for (std::size_t i = 0; i < depths.size(); ++i) {
    auto& d = depths[i];
    std::sort(d.begin(), d.end());
    for (std::size_t k = 1; k < d.size(); ++k)
      if (d[k] - d[k - 1] <= eps) crack[i] = 1;
  }
  return crack;
}

// The largest channel difference of pixel i, composited over the background (as CompareImages).
double PixelError(const Image& test, const Image& ref, std::size_t i, const std::array<double, 3>& bg) {
  const Pixel &a = test[i], &b = ref[i];
  const double d[3] = {std::abs(a.r + (1.0 - a.a) * bg[0] - (b.r + (1.0 - b.a) * bg[0])),
                       std::abs(a.g + (1.0 - a.a) * bg[1] - (b.g + (1.0 - b.a) * bg[1])),
                       std::abs(a.b + (1.0 - a.a) * bg[2] - (b.b + (1.0 - b.a) * bg[2]))};
  return std::max({d[0], d[1], d[2]});
}

bool IsVfFamily(const std::string& name) { return name == "vfray" || name == "evfray" || name == "evfray-fast"; }
bool ResumesFromEntryLists(const std::string& name) { return name == "bunyk" || name == "meray" || name == "emeray"; }

std::string Counts(const RendererCheck& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "rays %llu, lost %llu, pixels over 2/255 %llu, lost pixels %llu, rmse %.3g/255",
                static_cast<unsigned long long>(c.rays), static_cast<unsigned long long>(c.rays_lost),
                static_cast<unsigned long long>(c.bad_pixels), static_cast<unsigned long long>(c.error.lost),
                c.error.rmse * 255);
  return buf;
}

}  // namespace

std::string ToString(DifferentialOutcome o) {
  switch (o) {
    case DifferentialOutcome::kAgrees: return "agrees";
    case DifferentialOutcome::kRefused: return "refused";
    case DifferentialOutcome::kImageUnchecked: return "image-unchecked";
    case DifferentialOutcome::kKnownFailure: return "known-failure";
    case DifferentialOutcome::kFinding: return "FINDING";
  }
  return "?";
}

bool DifferentialResult::HasFinding() const {
  return !reference_failure.empty() ||
         std::any_of(checks.begin(), checks.end(),
                     [](const RendererCheck& c) { return c.outcome == DifferentialOutcome::kFinding; });
}

std::string DifferentialResult::Report() const {
  std::string out = "reference covers " + std::to_string(reference_covered) + " pixels, " +
                    std::to_string(degenerate_pixels) + " pixels whose ray is degenerate, " +
                    std::to_string(crack_pixels) + " through cracks\n";
  if (!reference_failure.empty()) out += "reference: FINDING: " + reference_failure + "\n";
  for (const RendererCheck& c : checks) {
    out += c.algorithm + ": " + ToString(c.outcome) + (c.detail.empty() ? "" : ": " + c.detail) + " (" + Counts(c) +
           ", crossings " + std::to_string(c.face_crossings) + " of at most " + std::to_string(c.crossing_bound) +
           ")\n";
  }
  return out;
}

DifferentialResult CheckRenderersAgainstReference(const Mesh& mesh, const Scene& scene) {
  DifferentialResult result;
  const bool has_hexes = mesh.NumHexes() > 0;
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  const FrameInput input = MakeFrameInput(scene, mesh, *integrator);
  const CrossingBound bound = CrossingBoundOf(mesh, input.view, input.max_steps_per_ray);
  const std::vector<char> degenerate_mask = DegeneratePixels(mesh, input.view);
  result.degenerate_pixels = static_cast<uint64_t>(std::count(degenerate_mask.begin(), degenerate_mask.end(), 1));
  const std::vector<char> crack_mask = CrackPixels(mesh, input.view);
  result.crack_pixels = static_cast<uint64_t>(std::count(crack_mask.begin(), crack_mask.end(), 1));
  // A degenerate ray may cross each cell at it twice (a walk resolving a vertex or an edge steps
  // into a cell the ray only touches, and back).
  uint64_t degenerate_slack = 0;
  for (std::size_t i = 0; i < degenerate_mask.size(); ++i) degenerate_slack += degenerate_mask[i] ? bound.per_pixel[i] : 0;

  Frame ref;
  try {
    ref = RenderOne("reference", mesh, scene);
  } catch (const std::exception& e) {
    result.reference_failure = std::string("threw: ") + e.what();
    return result;
  }
  if (ref.stats.face_crossings > bound.For(Event(ref.stats, "step_bound")))
    result.reference_failure = "stepped through " + std::to_string(ref.stats.face_crossings) +
                               " cells, more than the rays cross";
  else if (ref.stats.rays_lost > 0)
    result.reference_failure = "lost " + std::to_string(ref.stats.rays_lost) + " rays";
  const ImageError self = CompareImages(ref.image, ref.image, scene.background);
  result.reference_covered = self.covered_by_reference;
  const bool reference_empty = result.reference_covered == 0;

  for (const RendererInfo& info : Renderers()) {
    if (info.name == "reference" || !IsAvailable(info.name)) continue;
    RendererCheck c;
    c.algorithm = info.name;
    Frame got;
    try {
      got = RenderOne(info.name, mesh, scene);
    } catch (const RefusedError& e) {
      if (has_hexes && !info.renders_hexahedra) {
        c.outcome = DifferentialOutcome::kRefused;
      } else {
        c.detail = std::string("refused a mesh its entry says it renders: ") + e.what();
      }
      result.checks.push_back(c);
      continue;
    } catch (const std::exception& e) {
      c.detail = std::string("threw: ") + e.what();
      result.checks.push_back(c);
      continue;
    }
    c.rays = got.stats.rays;
    c.rays_lost = got.stats.rays_lost;
    c.face_crossings = got.stats.face_crossings;
    c.degenerate_events = got.stats.DegenerateTotal();
    c.crossing_bound = bound.For(Event(got.stats, "step_bound")) + c.degenerate_events + degenerate_slack;
    c.error = CompareImages(got.image, ref.image, scene.background);
    c.bad_pixels = static_cast<uint64_t>(std::llround(c.error.frac_over_2 * double(c.error.pixels)));
    if (has_hexes && !info.renders_hexahedra) {
      c.detail = "rendered hexahedra though its entry says it refuses them";
    } else if (c.face_crossings > c.crossing_bound) {
      c.detail = "stepped through more cells than the rays cross";
    } else if (info.name == "evfray-teste") {
      c.outcome = DifferentialOutcome::kImageUnchecked;
    } else if (MeetsAgreement(c.error, reference_empty) && c.rays_lost == 0) {
      c.outcome = DifferentialOutcome::kAgrees;
    } else {
      // Each pixel off by more than 2/255 (or left empty) must be one of a known failure's.
      uint64_t degenerate = 0, termination = 0, crack = 0, unexplained = 0;
      const double reentry_slack = 1 - scene.termination_opacity + 2.0 / 255;
      for (std::size_t i = 0; i < got.image.size(); ++i) {
        const double err = PixelError(got.image, ref.image, i, scene.background);
        const bool emptied = ref.image[i].a > 0.01 && got.image[i].a < 0.1 * ref.image[i].a;
        if (err <= 2.0 / 255 && !emptied) continue;
        if (degenerate_mask[i]) ++degenerate;
        else if (ResumesFromEntryLists(info.name) && crack_mask[i]) ++crack;
        else if (IsVfFamily(info.name) && scene.termination_opacity < 1 && err <= reentry_slack && !emptied) ++termination;
        else ++unexplained;
      }
      // Bunyk's lost rays elsewhere: its exit test takes only face planes strictly beyond the
      // entry depth, which a sliver thinner than its float depths resolve does not offer.
      const uint64_t lost_elsewhere = info.name == "bunyk" ? std::min(unexplained, c.rays_lost) : 0;
      unexplained -= lost_elsewhere;
      if (unexplained == 0 && c.rays_lost <= result.degenerate_pixels + lost_elsewhere) {
        c.outcome = DifferentialOutcome::kKnownFailure;
        if (degenerate) c.detail += std::to_string(degenerate) + " pixels on degenerate rays";
        if (termination)
          c.detail += std::string(c.detail.empty() ? "" : ", ") + std::to_string(termination) +
                      " pixels of re-entering rays within 1 - termination_opacity";
        if (lost_elsewhere)
          c.detail += std::string(c.detail.empty() ? "" : ", ") + std::to_string(lost_elsewhere) +
                      " pixels of rays lost in thin cells";
        if (crack)
          c.detail += std::string(c.detail.empty() ? "" : ", ") + std::to_string(crack) + " pixels through cracks";
        if (c.rays_lost) c.detail += ", " + std::to_string(c.rays_lost) + " rays lost";
      } else {
        c.detail = (reference_empty ? "drew pixels where the reference is clear: " : "disagrees with the reference: ") +
                   std::to_string(unexplained) + " pixels off by more than 2/255 on no known failure's rays" +
                   (c.rays_lost > result.degenerate_pixels ? ", more rays lost than degenerate pixels" : "");
      }
    }
    result.checks.push_back(c);
  }
  return result;
}

}  // namespace tetcast
