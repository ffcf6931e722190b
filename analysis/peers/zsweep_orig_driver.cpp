// tetcast's batch driver for the original ZSweep code (Farias, Mitchell and Silva), compiled
// together with that code's renderer sources (analysis/peers/zsweep_orig.py builds it; the
// demo's own sources are never part of tetcast). It replaces the demo's GLUT main: one frame of
// a TOFF mesh at N x N, orthographic along +z, written as a binary PPM, with the frame's CPU time
// printed on one line that analysis/peers/zsweep_orig.py parses.
//
//   zsweep-orig-driver MESH.toff MESH.TF N OUT.ppm
//
// What it sets, and why:
// - The demo's Scene constructor centres the mesh and scales it so that its z extent is 1, and
//   maps the scalar to [0, 255] taking the smallest non-zero value as the minimum. tetcast's
//   peer-vfray scene instead centres the bounding box and divides by the largest half-extent, and
//   maps the full scalar range; both maps are affine, so the driver re-applies them on the
//   constructed scene (coordinates and values only; the topology it built does not depend on them).
// - The view plane is scaled to [-1, 1]: the demo's ScaleTo puts its first and last pixel centres
//   exactly on the box it is given, as peer-vfray does. Row y of the raster is the ray at
//   y = 2y/(N-1) - 1, written first for y = 0, which is peer-vfray's row order.
// - The rotation is the identity: the sweep goes from low to high z, so the composite is what an
//   eye at z = -infinity looking towards +z sees, peer-vfray's view.
// - The demo draws its progress with OpenGL while it sweeps. The renderer's translation units call
//   a few GL entry points; they are defined here as no-ops, so that nothing links OpenGL or needs
//   a display. The drawing of all vertices after every swept vertex (a loop over all vertices,
//   quadratic in their number) is switched off with the demo's own toggle; the face drawing
//   cannot be, since the same branches insert the faces into the sweep's hash table.
// - The edits of zsweep_orig.py (EDITS) give the compositing an opacity per pixel instead of one
//   accumulator shared by all; the driver provides that store, zeroed (one frame per process).
//
// Timing: CLOCK_PROCESS_CPUTIME_ID and CLOCK_MONOTONIC around Scene::render (the per-view set-up
// of the sweep, the sweep, the compositing), after reading and the scene's preprocessing.

#include <GL/gl.h>

#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

// In the order the demo's zs_render.cpp includes them (zs_light.hh needs ViewPlane declared first).
#include "zs_debug.hh"
#include "zs_basic.hh"
#include "zs_scene.hh"
#include "zs_light.hh"
#include "zs_viewpoint.hh"

// The GL calls of zs_render.cpp's progress drawing, as no-ops.
extern "C" {
void glBegin(GLenum) {}
void glEnd(void) {}
void glVertex3f(GLfloat, GLfloat, GLfloat) {}
void glColor3f(GLfloat, GLfloat, GLfloat) {}
void glColor4f(GLfloat, GLfloat, GLfloat, GLfloat) {}
void glPointSize(GLfloat) {}
void glPolygonMode(GLenum, GLenum) {}
}

// Defined in the demo's zs_OpenGL.cpp (wireframe drawing), which is not compiled; never called
// with the edge display off, which is the scene's default.
void Scene::oglDisplayScene(unsigned) {}

namespace {

double seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// peer-vfray's normalisation of the coordinates and the scalar, in double, on the constructed scene.
void renormalise(Scene& scene) {
  std::vector<Point>& pts = scene.getPoint_VEC();
  if (pts.empty()) return;
  double lo[4], hi[4];
  for (int k = 0; k < 4; ++k) lo[k] = hi[k] = pts[0][k];
  for (Point& p : pts) {
    for (int k = 0; k < 4; ++k) {
      double v = p[k];
      if (v < lo[k]) lo[k] = v;
      if (v > hi[k]) hi[k] = v;
    }
  }
  double centre[3], half = 0;
  for (int k = 0; k < 3; ++k) {
    centre[k] = 0.5 * (lo[k] + hi[k]);
    if (hi[k] - centre[k] > half) half = hi[k] - centre[k];
  }
  double range = hi[3] - lo[3];
  for (Point& p : pts) {
    p.set(float((p[0] - centre[0]) / half), float((p[1] - centre[1]) / half), float((p[2] - centre[2]) / half),
          range > 0 ? float(255.0 * (p[3] - lo[3]) / range) : 0.0f);
  }
  scene.MakeBBox();
}

bool write_ppm(const char* path, ViewPlane& vp) {
  FILE* f = std::fopen(path, "wb");
  if (!f) return false;
  unsigned w = vp.getDimX(), h = vp.getDimY();
  std::fprintf(f, "P6\n%u %u\n255\n", w, h);
  bool ok = std::fwrite(vp.returnImageArray(), 3, size_t(w) * h, f) == size_t(w) * h;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s MESH.toff MESH.TF N OUT.ppm\n", argv[0]);
    return 2;
  }
  int n = std::atoi(argv[3]);
  if (n < 2) {
    std::fprintf(stderr, "zsweep-orig: image size %s must be at least 2\n", argv[3]);
    return 2;
  }
  try {
    Scene scene(argv[1]);
    renormalise(scene);
    scene.int_switchVertexDisp();  // on after construction; off: no per-vertex redraw of all vertices

    ViewPlane vp(static_cast<unsigned>(n), static_cast<unsigned>(n));
    vp.ScaleTo(1.0f);
    vp.UpdateViewRotMatrix(0.0f, 0.0f, 0.0f);
    Lighting light(argv[2], 1.0f);
    std::vector<float> opacity(size_t(n) * size_t(n), 0.0f);
    light.tetcastOpacity = opacity.data();
    light.tetcastRaster = vp.returnImageArray();

    double cpu0 = seconds(CLOCK_PROCESS_CPUTIME_ID), wall0 = seconds(CLOCK_MONOTONIC);
    scene.render(&vp, &light);
    double cpu = seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0, wall = seconds(CLOCK_MONOTONIC) - wall0;

    std::fflush(stdout);
    std::printf("zsweep-orig frame cpu_s=%.6f wall_s=%.6f size=%d lit=%u\n", cpu, wall, n, vp.numPixels());
    if (!write_ppm(argv[4], vp)) {
      std::fprintf(stderr, "zsweep-orig: cannot write %s\n", argv[4]);
      return 1;
    }
  } catch (const char* what) {
    std::fprintf(stderr, "zsweep-orig: %s\n", what);
    return 1;
  }
  return 0;
}
