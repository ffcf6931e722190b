#include "scene/camera.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tetcast {

View MakeView(const CameraSpec& cam, const Bounds& bounds, int width, int height,
              const std::string& context) {
  if (width < 1 || height < 1) throw InputError(context, "image", "width and height must be >= 1");
  Vec3 dir = cam.direction, up = cam.up;
  if (!cam.explicit_vectors) {
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    const double az = cam.azimuth * kDeg, el = cam.elevation * kDeg;
    const Vec3 eye_dir{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    dir = eye_dir * -1.0;
    up = {0, 1, 0};
    // Looking straight down or up: +y is parallel to the view, use -z as up instead.
    if (std::abs(Dot(Normalize(dir), up)) > 0.999999) up = {0, 0, -1};
  }
  if (Length(dir) == 0) throw InputError(context, "camera", "view direction is zero");
  View v;
  v.width = width;
  v.height = height;
  v.forward = Normalize(dir);
  const Vec3 right = Cross(v.forward, up);
  // A zero up makes `right` zero too, and the relative test alone (0 < 0) would let it through.
  if (Length(up) == 0 || Length(right) < 1e-12 * Length(up))
    throw InputError(context, "camera", "view-up vector is zero or parallel to the view direction");
  v.right = Normalize(right);
  v.down = Cross(v.forward, v.right);  // = -(true up): completes a right-handed screen frame
  const Vec3 c = cam.has_center ? cam.center : (bounds.Empty() ? Vec3{} : bounds.Center());

  // Extent of the mesh's bounding box along right/down/forward.
  double ur = 0, ud = 0, zmin = 0;
  bool first = true;
  for (int k = 0; k < 8 && !bounds.Empty(); ++k) {
    const Vec3 p{(k & 1) ? bounds.hi.x : bounds.lo.x, (k & 2) ? bounds.hi.y : bounds.lo.y,
                 (k & 4) ? bounds.hi.z : bounds.lo.z};
    const Vec3 d = p - c;
    ur = std::max(ur, std::abs(Dot(d, v.right)));
    ud = std::max(ud, std::abs(Dot(d, v.down)));
    const double z = Dot(d, v.forward);
    zmin = first ? z : std::min(zmin, z);
    first = false;
  }
  double half_w, half_h;  // half the span between the outermost pixel centres, in world units
  if (cam.framing == Framing::kPeer) {
    const Vec3 e = bounds.Empty() ? Vec3{1, 1, 1} : bounds.Extent() * 0.5;
    const double h = std::max({e.x, e.y, e.z, 1e-300}) / cam.zoom;
    half_w = half_h = h;
    v.pixel_size = width > 1 ? 2 * h / (width - 1) : 2 * h;
    // Pixel 0 at -h.
    v.origin = c - v.right * h - v.down * h;
  } else {
    const double m = 1 + 2 * cam.margin;
    half_w = std::max(ur, 1e-300) * m / cam.zoom;
    half_h = std::max(ud, 1e-300) * m / cam.zoom;
    v.pixel_size = std::max(2 * half_w / width, 2 * half_h / height);
    // Pixel centres at (i + 0.5) of the image rectangle, centred on the mesh.
    v.origin = c - v.right * (v.pixel_size * (width * 0.5 - 0.5)) - v.down * (v.pixel_size * (height * 0.5 - 0.5));
  }
  (void)half_h;
  // Depth 0 at the front of the bounding box, so depths are small positive numbers.
  v.origin = v.origin + v.forward * zmin;
  return v;
}

}  // namespace tetcast
