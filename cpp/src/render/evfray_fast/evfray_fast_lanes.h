// `evfray-fast`'s walk on AVX2 lanes: 16 rays in flight per worker, two vectors of 8 lanes walked
// in turn, each lane walking its own ray with the scalar walk's arithmetic (evfray_fast.cpp, Walk),
// so that images, tet steps and every counter are the scalar walk's bit for bit.
//
// Why lanes: the scalar walk's exit decision is two data-dependent branches a step that no
// predictor learns on an unstructured mesh, and every branch-free scalar form made the step wait
// for its whole dependency chain (docs/performance.md, section 7). Eight independent rays in one
// vector give the processor eight chains at once, and the decision becomes compares and blends;
// a second vector, walked in turn, overlaps its chain of loads with the first's.
//
// How:
//   - a step gathers the tet's vertex XOR for all lanes, loads the fourth vertices' screen
//     records (and transposes them), computes all three edge functions, applies the exact-zero
//     rules (tie break, point edge) by blends, decides the exit face by masks and gathers the
//     next tet;
//   - lanes walk in rounds of kSegmentBatch steps. A round is each of its rays' next batch of the
//     scalar walk: a ray starts only at a round's start, so its batches end where the scalar
//     walk's do, and the batch's segments are coloured and composited by the policy's Colors as
//     there (same partial batches, same early termination, same counters of the steps walked past
//     an opaque point). A lane whose ray ends mid-round idles to the round's end, and is refilled
//     at the next from the rays still waiting (Push);
//   - the rays still waiting are entries computed by the rasterizer (RayStart), queued per worker.
//     Run() walks while there are enough to fill every free lane; Drain() finishes everything.
#pragma once

#if defined(__AVX2__) && defined(__FMA__)
#define TETCAST_EVFFAST_LANES 1
#include <immintrin.h>
#endif

#include <cstdint>
#include <limits>
#include <vector>

#include "render/evfray_fast/evfray_fast_model.h"
#include "render/evfray_fast/evfray_fast_segment.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/screen_vertex.h"
#include "render/vf/evfray_kernel.h"

namespace tetcast::evffast {

// A ray's entry into the mesh as the rasterizer computes it: the tet, the entry face (a, b, c),
// positive around the pixel, with the pixel's weights in it, its depth and scalar.
template <typename Real>
struct RayStart {
  uint32_t tet, a, b, c;
  Real wa, wb, wc, px, py, z, t;
  uint32_t pixel;
};

// Whether a mesh fits the lanes' 32-bit gather offsets: tet records are addressed as 5 words,
// screen vertices as 4 floats.
inline bool FitsLanes(std::size_t vertices, std::size_t tets) {
  return vertices < (std::size_t(1) << 29) && tets < (std::size_t(1) << 28);
}

#ifdef TETCAST_EVFFAST_LANES

inline constexpr int kLanes = 8;   // floats in an AVX2 vector
inline constexpr int kGroups = 2;  // vectors walked in turn
inline constexpr int kRays = kLanes * kGroups;

// Policy: a segment policy (evfray_fast_segment.h). Counters: the worker's counters (ties,
// zero_length, no_weight, step_bound, crossings, lane_rounds). Finish: finish(pixel, RunResult,
// RayAccumulator) takes each ended ray.
template <typename Policy, typename Counters, typename Finish>
class LaneWalk {
 public:
  LaneWalk(const CompactTet* tets, const ScreenVertex<float>* verts, double length_scale, double term, long limit,
           const Policy& policy, Counters& n, Finish finish)
      : tets_(reinterpret_cast<const int*>(tets)),
        verts_(reinterpret_cast<const float*>(verts)),
        length_scale_(length_scale),
        term_(term),
        limit_(limit < std::numeric_limits<int32_t>::max() ? int32_t(limit) : std::numeric_limits<int32_t>::max()),
        policy_(policy),
        n_(n),
        finish_(finish) {
    static_assert(sizeof(CompactTet) == 5 * sizeof(int) && sizeof(ScreenVertex<float>) == 4 * sizeof(float));
  }

  // Queues a ray; a full queue is walked at once, so that it holds at most kQueue + kRays rays
  // whatever the size of a face.
  void Push(const RayStart<float>& s) {
    waiting_.push_back(s);
    if (waiting_.size() - next_ >= kQueue) Run();
  }

  // Walks rounds while the waiting rays fill every free lane (so that lanes are not left idle
  // while the rasterizer could still give them rays).
  void Run() {
    while (waiting_.size() - next_ >= std::size_t(kRays - Busy())) Round();
    waiting_.erase(waiting_.begin(), waiting_.begin() + long(next_));
    next_ = 0;
  }
  // Walks until every ray pushed has ended.
  void Drain() {
    while (next_ < waiting_.size() || Busy()) Round();
    waiting_.clear();
    next_ = 0;
  }

 private:
  static constexpr std::size_t kQueue = 256;

  int Busy() const {
    int k = 0;
    for (int i = 0; i < kRays; ++i) k += busy_[i];
    return k;
  }

  // A lane's ray from its entry: what the scalar walk sets up before its first step.
  void Start(int i, const RayStart<float>& s) {
    const float* va = verts_ + 4 * std::size_t(s.a);
    const float* vb = verts_ + 4 * std::size_t(s.b);
    const float* vc = verts_ + 4 * std::size_t(s.c);
    cur_[i] = int(s.tet), a_[i] = int(s.a), b_[i] = int(s.b), c_[i] = int(s.c);
    ax_[i] = va[0] - s.px, ay_[i] = va[1] - s.py, az_[i] = va[2], at_[i] = va[3];
    bx_[i] = vb[0] - s.px, by_[i] = vb[1] - s.py, bz_[i] = vb[2], bt_[i] = vb[3];
    cx_[i] = vc[0] - s.px, cy_[i] = vc[1] - s.py, cz_[i] = vc[2], ct_[i] = vc[3];
    wa_[i] = s.wa, wb_[i] = s.wb, wc_[i] = s.wc;
    px_[i] = s.px, py_[i] = s.py, zin_[i] = s.z, tin_[i] = s.t;
    steps_[i] = 0;
    busy_[i] = 1;
    ray_[i].pixel = s.pixel;
    ray_[i].r = {};
    ray_[i].r.z0 = ray_[i].r.z1 = s.z;
    ray_[i].acc = {};
    ray_[i].s_in = policy_.At(double(s.t));
  }

  // The scalar Edge's exact-zero rules for the lanes where e == 0: a point edge (the ends at the
  // same screen position) stays 0, else the perturbation's sign: of -dy, else of dx. `counted`:
  // the lanes whose edge the scalar walk evaluates, whose ties and point edges are counted.
  static __m256 ZeroRule(__m256 e, __m256 ux, __m256 uy, __m256 mx, __m256 my, __m256& is_zero, __m256& is_point) {
    const __m256 zero = _mm256_setzero_ps();
    is_zero = _mm256_cmp_ps(e, zero, _CMP_EQ_OQ);
    const __m256 dx = _mm256_sub_ps(mx, ux), dy = _mm256_sub_ps(my, uy);
    is_point = _mm256_and_ps(is_zero, _mm256_and_ps(_mm256_cmp_ps(dx, zero, _CMP_EQ_OQ), _mm256_cmp_ps(dy, zero, _CMP_EQ_OQ)));
    const __m256 tiny = _mm256_set1_ps(std::numeric_limits<float>::min());
    const __m256 minus_tiny = _mm256_set1_ps(-std::numeric_limits<float>::min());
    const __m256 by_dy = _mm256_blendv_ps(tiny, minus_tiny, _mm256_cmp_ps(dy, zero, _CMP_GT_OQ));
    const __m256 by_dx = _mm256_blendv_ps(minus_tiny, tiny, _mm256_cmp_ps(dx, zero, _CMP_GT_OQ));
    const __m256 tie = _mm256_blendv_ps(by_dx, by_dy, _mm256_cmp_ps(dy, zero, _CMP_NEQ_UQ));
    return _mm256_blendv_ps(e, _mm256_andnot_ps(is_point, tie), is_zero);
  }

  // A group's walk state in registers during a round.
  struct Group {
    __m256i cur, a, b, c;
    __m256 ax, ay, az, at, bx, by, bz, bt, cx, cy, cz, ct;
    __m256 wa, wb, wc, px, py, zin, tin;
    __m256i steps0, steps, live, ended, bound, ties, points, no_weight;
  };

  Group Load(int g) const {
    const int o = g * kLanes;
    auto load = [&](const float* p) { return _mm256_load_ps(p + o); };
    auto loadi = [&](const int* p) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(p + o)); };
    Group s;
    s.cur = loadi(cur_), s.a = loadi(a_), s.b = loadi(b_), s.c = loadi(c_);
    s.ax = load(ax_), s.ay = load(ay_), s.az = load(az_), s.at = load(at_);
    s.bx = load(bx_), s.by = load(by_), s.bz = load(bz_), s.bt = load(bt_);
    s.cx = load(cx_), s.cy = load(cy_), s.cz = load(cz_), s.ct = load(ct_);
    s.wa = load(wa_), s.wb = load(wb_), s.wc = load(wc_);
    s.px = load(px_), s.py = load(py_), s.zin = load(zin_), s.tin = load(tin_);
    s.steps0 = s.steps = loadi(steps_);
    s.live = _mm256_cmpeq_epi32(loadi(busy_), _mm256_set1_epi32(1));
    s.ended = s.bound = s.ties = s.points = s.no_weight = _mm256_setzero_si256();
    return s;
  }

  void Store(int g, const Group& s) {
    const int o = g * kLanes;
    auto store = [&](float* p, __m256 v) { _mm256_store_ps(p + o, v); };
    auto storei = [&](int* p, __m256i v) { _mm256_store_si256(reinterpret_cast<__m256i*>(p + o), v); };
    storei(cur_, s.cur), storei(a_, s.a), storei(b_, s.b), storei(c_, s.c);
    store(ax_, s.ax), store(ay_, s.ay), store(az_, s.az), store(at_, s.at);
    store(bx_, s.bx), store(by_, s.by), store(bz_, s.bz), store(bt_, s.bt);
    store(cx_, s.cx), store(cy_, s.cy), store(cz_, s.cz), store(ct_, s.ct);
    store(wa_, s.wa), store(wb_, s.wb), store(wc_, s.wc), store(zin_, s.zin), store(tin_, s.tin);
    storei(steps_, s.steps);
    storei(steps0_, s.steps0), storei(ended_, s.ended), storei(bound_, s.bound);
    alignas(32) int counts[3][kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(counts[0]), s.ties);
    _mm256_store_si256(reinterpret_cast<__m256i*>(counts[1]), s.points);
    _mm256_store_si256(reinterpret_cast<__m256i*>(counts[2]), s.no_weight);
    for (int i = 0; i < kLanes; ++i) {
      n_.ties += uint64_t(counts[0][i]);
      n_.zero_length += uint64_t(counts[1][i]);
      n_.no_weight += uint64_t(counts[2][i]);
    }
  }

  // Step j of a round for one group; false when none of its lanes walks any more this round.
  [[gnu::always_inline]] bool Step(Group& s, int g, int j) {
    const __m256i ones = _mm256_set1_epi32(-1);
    const __m256 zero = _mm256_setzero_ps();
    const __m256 sign = _mm256_set1_ps(-0.0f);
    const __m256i at_bound = _mm256_and_si256(s.live, _mm256_cmpgt_epi32(s.steps, _mm256_set1_epi32(limit_ - 1)));
    s.bound = _mm256_or_si256(s.bound, at_bound);
    s.live = _mm256_andnot_si256(at_bound, s.live);
    if (_mm256_testz_si256(s.live, s.live)) return false;
    const __m256i live = s.live;
    const __m256 livef = _mm256_castsi256_ps(live);

    const __m256i rec = _mm256_mullo_epi32(s.cur, _mm256_set1_epi32(5));
    const __m256i xr = _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), tets_, rec, live, 4);
    const __m256i d = _mm256_xor_si256(_mm256_xor_si256(xr, s.a), _mm256_xor_si256(s.b, s.c));
    // The fourth vertices' 16-byte records by eight loads and a 4 x 4 transpose in each half (a
    // dead lane reads vertex 0): shorter than four gathers in the step's chain.
    alignas(32) int idx[kLanes];
    _mm256_store_si256(reinterpret_cast<__m256i*>(idx), _mm256_and_si256(d, live));
    auto rec2 = [&](int lo, int hi) {
      return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(verts_ + 4 * std::size_t(unsigned(idx[lo])))),
                                  _mm_loadu_ps(verts_ + 4 * std::size_t(unsigned(idx[hi]))), 1);
    };
    const __m256 r0 = rec2(0, 4), r1 = rec2(1, 5), r2 = rec2(2, 6), r3 = rec2(3, 7);
    const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
    const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
    const __m256 pxv = _mm256_sub_ps(_mm256_shuffle_ps(t0, t2, 0x44), s.px);
    const __m256 pyv = _mm256_sub_ps(_mm256_shuffle_ps(t0, t2, 0xEE), s.py);
    const __m256 pz = _mm256_shuffle_ps(t1, t3, 0x44);
    const __m256 pt = _mm256_shuffle_ps(t1, t3, 0xEE);

    // Edge(P, K) = P.x K.y - P.y K.x, two products and a difference, not fused.
    __m256 sa = _mm256_sub_ps(_mm256_mul_ps(pxv, s.ay), _mm256_mul_ps(pyv, s.ax));
    __m256 sb = _mm256_sub_ps(_mm256_mul_ps(pxv, s.by), _mm256_mul_ps(pyv, s.bx));
    __m256 sc = _mm256_sub_ps(_mm256_mul_ps(pxv, s.cy), _mm256_mul_ps(pyv, s.cx));
    const __m256 any_zero = _mm256_or_ps(_mm256_cmp_ps(sa, zero, _CMP_EQ_OQ),
                                         _mm256_or_ps(_mm256_cmp_ps(sb, zero, _CMP_EQ_OQ), _mm256_cmp_ps(sc, zero, _CMP_EQ_OQ)));
    const bool zeros = !_mm256_testz_ps(any_zero, livef);
    __m256 za = zero, pa0 = zero, zb = zero, pb0 = zero, zc = zero, pc0 = zero;
    if (zeros) {
      sa = ZeroRule(sa, pxv, pyv, s.ax, s.ay, za, pa0);
      sb = ZeroRule(sb, pxv, pyv, s.bx, s.by, zb, pb0);
      sc = ZeroRule(sc, pxv, pyv, s.cx, s.cy, zc, pc0);
    }

    const __m256 pa = _mm256_cmp_ps(sa, zero, _CMP_GT_OQ), na = _mm256_cmp_ps(sa, zero, _CMP_LT_OQ);
    const __m256 pb = _mm256_cmp_ps(sb, zero, _CMP_GT_OQ), nb = _mm256_cmp_ps(sb, zero, _CMP_LT_OQ);
    const __m256 pc = _mm256_cmp_ps(sc, zero, _CMP_GT_OQ), nc = _mm256_cmp_ps(sc, zero, _CMP_LT_OQ);
    const __m256 b_nonzero = _mm256_cmp_ps(sb, zero, _CMP_NEQ_UQ), c_nonzero = _mm256_cmp_ps(sc, zero, _CMP_NEQ_UQ);
    // The scalar decision tree's leaves (evfray_fast.cpp, Walk), as masks.
    const __m256 pa_pb = _mm256_and_ps(pa, pb), na_nc = _mm256_and_ps(na, nc);
    const __m256 c_weighted = _mm256_and_ps(pa, nb);  // leaves by (a, b, d)
    const __m256 b_weighted = _mm256_and_ps(na, pc);  // leaves by (a, d, c)
    const __m256 a_weighted =                          // leaves by (d, b, c)
        _mm256_or_ps(_mm256_and_ps(pa_pb, c_nonzero), _mm256_and_ps(na_nc, b_nonzero));
    const __m256 sb_undecided = _mm256_andnot_ps(_mm256_or_ps(pb, nb), pa);  // d straight behind b
    const __m256 sc_undecided = _mm256_andnot_ps(_mm256_or_ps(pc, nc), na);  // d straight behind c
    const __m256 rep_c = _mm256_or_ps(_mm256_or_ps(c_weighted, sc_undecided), _mm256_andnot_ps(c_nonzero, pa_pb));
    const __m256 rep_b = _mm256_or_ps(_mm256_or_ps(b_weighted, sb_undecided), _mm256_andnot_ps(b_nonzero, na_nc));
    const __m256 rep_a = _mm256_andnot_ps(_mm256_or_ps(rep_b, rep_c), _mm256_castsi256_ps(ones));

    if (zeros) {
      // Counted where the scalar walk evaluates the edge: sa always, sb when sa > 0 or both
      // sa and sc < 0, sc when sa < 0 or both sa and sb > 0.
      const __m256 eval_b = _mm256_or_ps(pa, na_nc), eval_c = _mm256_or_ps(na, pa_pb);
      auto count = [&](__m256 zmask, __m256 pmask, __m256 eval) {
        const __m256 e = _mm256_and_ps(eval, livef);
        s.ties = _mm256_sub_epi32(s.ties, _mm256_castps_si256(_mm256_and_ps(e, _mm256_andnot_ps(pmask, zmask))));
        s.points = _mm256_sub_epi32(s.points, _mm256_castps_si256(_mm256_and_ps(e, pmask)));
      };
      count(za, pa0, _mm256_castsi256_ps(ones));
      count(zb, pb0, eval_b);
      count(zc, pc0, eval_c);
    }

    // New weights: the scalar leaves' assignments.
    const __m256 nwa = _mm256_blendv_ps(_mm256_blendv_ps(s.wa, sc, b_weighted), _mm256_xor_ps(sb, sign), c_weighted);
    const __m256 nwb = _mm256_blendv_ps(_mm256_blendv_ps(s.wb, _mm256_max_ps(_mm256_xor_ps(sc, sign), zero), a_weighted),
                                        sa, c_weighted);
    const __m256 nwc = _mm256_blendv_ps(_mm256_blendv_ps(s.wc, _mm256_max_ps(sb, zero), a_weighted),
                                        _mm256_xor_ps(sa, sign), b_weighted);
    s.wa = nwa, s.wb = nwb, s.wc = nwc;
    const __m256i ra = _mm256_castps_si256(rep_a), rb = _mm256_castps_si256(rep_b), rc = _mm256_castps_si256(rep_c);
    const __m256i drop = _mm256_blendv_epi8(_mm256_blendv_epi8(s.c, s.b, rb), s.a, ra);
    s.a = _mm256_blendv_epi8(s.a, d, ra), s.b = _mm256_blendv_epi8(s.b, d, rb), s.c = _mm256_blendv_epi8(s.c, d, rc);
    s.ax = _mm256_blendv_ps(s.ax, pxv, rep_a), s.ay = _mm256_blendv_ps(s.ay, pyv, rep_a);
    s.az = _mm256_blendv_ps(s.az, pz, rep_a), s.at = _mm256_blendv_ps(s.at, pt, rep_a);
    s.bx = _mm256_blendv_ps(s.bx, pxv, rep_b), s.by = _mm256_blendv_ps(s.by, pyv, rep_b);
    s.bz = _mm256_blendv_ps(s.bz, pz, rep_b), s.bt = _mm256_blendv_ps(s.bt, pt, rep_b);
    s.cx = _mm256_blendv_ps(s.cx, pxv, rep_c), s.cy = _mm256_blendv_ps(s.cy, pyv, rep_c);
    s.cz = _mm256_blendv_ps(s.cz, pz, rep_c), s.ct = _mm256_blendv_ps(s.ct, pt, rep_c);

    // The exit face's slot among the tet's neighbours: the dropped id's rank (ids < 2^31, so a
    // signed compare is the unsigned one).
    const __m256i rank = _mm256_sub_epi32(
        _mm256_setzero_si256(),
        _mm256_add_epi32(_mm256_add_epi32(_mm256_cmpgt_epi32(drop, s.a), _mm256_cmpgt_epi32(drop, s.b)),
                         _mm256_cmpgt_epi32(drop, s.c)));
    const __m256i next =
        _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), tets_ + 1, _mm256_add_epi32(rec, rank), live, 4);

    const __m256 sum = _mm256_add_ps(_mm256_add_ps(s.wa, s.wb), s.wc);
    const __m256 weighted = _mm256_cmp_ps(sum, zero, _CMP_GT_OQ);
    const __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f), sum);
    const __m256 zw = _mm256_mul_ps(_mm256_fmadd_ps(s.wa, s.az, _mm256_fmadd_ps(s.wb, s.bz, _mm256_mul_ps(s.wc, s.cz))), inv);
    const __m256 tw = _mm256_mul_ps(_mm256_fmadd_ps(s.wa, s.at, _mm256_fmadd_ps(s.wb, s.bt, _mm256_mul_ps(s.wc, s.ct))), inv);
    const __m256 zout = _mm256_blendv_ps(s.zin, zw, weighted), tout = _mm256_blendv_ps(s.tin, tw, weighted);
    s.no_weight = _mm256_sub_epi32(s.no_weight, _mm256_castps_si256(_mm256_andnot_ps(weighted, livef)));
    s.steps = _mm256_sub_epi32(s.steps, live);

    // Rounding at a sliver can put the exit a hair before the entry: no segment.
    const __m256 seg = _mm256_and_ps(livef, _mm256_cmp_ps(zout, s.zin, _CMP_GT_OQ));
    _mm256_store_ps(&seg_t_[j][g * kLanes], tout);
    _mm256_store_ps(&seg_z_[j][g * kLanes], zout);
    _mm256_store_ps(&seg_dz_[j][g * kLanes], _mm256_sub_ps(zout, s.zin));
    seg_bits_[j] |= _mm256_movemask_ps(seg) << (g * kLanes);
    s.zin = _mm256_blendv_ps(s.zin, zout, seg), s.tin = _mm256_blendv_ps(s.tin, tout, seg);

    const __m256i leaves = _mm256_and_si256(live, _mm256_cmpeq_epi32(next, _mm256_set1_epi32(int(kBoundary))));
    s.ended = _mm256_or_si256(s.ended, leaves);
    s.live = _mm256_andnot_si256(leaves, live);
    s.cur = _mm256_blendv_epi8(s.cur, next, s.live);
    return true;
  }

  // One round: up to kSegmentBatch steps of every busy lane, the groups' steps interleaved (two
  // independent dependency chains), then each lane's batch coloured.
  void Round() {
    for (int i = 0; i < kRays && next_ < waiting_.size(); ++i)
      if (!busy_[i]) Start(i, waiting_[next_++]);
    ++n_.lane_rounds;
    for (int j = 0; j < kSegmentBatch; ++j) seg_bits_[j] = 0;
    Group g0 = Load(0), g1 = Load(1);
    for (int j = 0; j < kSegmentBatch; ++j) {
      const bool w0 = Step(g0, 0, j);
      const bool w1 = Step(g1, 1, j);
      if (!w0 && !w1) break;
    }
    Store(0, g0);
    Store(1, g1);
    const int* lane_steps0 = steps0_;
    const int* lane_end = ended_;
    const int* lane_bound = bound_;

    // Each busy lane's batch: coloured and composited in order, as the scalar walk does after its
    // batch of steps.
    for (int i = 0; i < kRays; ++i) {
      if (!busy_[i]) continue;
      Ray& ray = ray_[i];
      const int walked = steps_[i] - lane_steps0[i];
      float seg_t[kSegmentBatch], seg_z[kSegmentBatch];
      double seg_len[kSegmentBatch];
      int seg_step[kSegmentBatch];
      int segs = 0;
      for (int j = 0; j < walked; ++j) {
        if (!(seg_bits_[j] >> i & 1)) continue;
        seg_t[segs] = seg_t_[j][i];
        seg_z[segs] = seg_z_[j][i];
        seg_len[segs] = double(seg_dz_[j][i]) * length_scale_;
        seg_step[segs] = lane_steps0[i] + j + 1;
        ++segs;
      }
      ColorBatch color;
      policy_.Colors(ray.s_in, seg_t, seg_len, segs, color.c);
      bool done = lane_end[i] || lane_bound[i];
      bool at_bound = lane_bound[i] != 0;
      long steps = steps_[i];
      for (int k = 0; k < segs; ++k) {
        Composite(ray.acc, color.c[k]);
        ray.r.z1 = seg_z[k];
        if (ray.acc.Done(term_)) {
          ray.r.terminated = true;
          steps = seg_step[k];
          done = true;
          at_bound = false;
          break;
        }
      }
      if (!done) continue;
      if (at_bound) {
        ++n_.step_bound;
        ray.r.lost = true;
      }
      ray.r.crossings = static_cast<uint32_t>(steps);
      n_.crossings += static_cast<uint64_t>(steps);
      busy_[i] = 0;
      finish_(ray.pixel, ray.r, ray.acc);
    }
  }

  struct Ray {
    uint32_t pixel = 0;
    evf::RunResult r;
    RayAccumulator acc;
    typename Policy::Sample s_in{};
  };

  const int* tets_;
  const float* verts_;
  double length_scale_, term_;
  int32_t limit_;
  const Policy& policy_;
  Counters& n_;
  Finish finish_;
  std::vector<RayStart<float>> waiting_;
  std::size_t next_ = 0;  // waiting_[next_] is the next ray to start

  // The lanes' walk state between rounds.
  alignas(32) int cur_[kRays] = {}, a_[kRays] = {}, b_[kRays] = {}, c_[kRays] = {}, steps_[kRays] = {},
                  busy_[kRays] = {};
  alignas(32) int steps0_[kRays] = {}, ended_[kRays] = {}, bound_[kRays] = {};  // of the last round
  alignas(32) float ax_[kRays] = {}, ay_[kRays] = {}, az_[kRays] = {}, at_[kRays] = {};
  alignas(32) float bx_[kRays] = {}, by_[kRays] = {}, bz_[kRays] = {}, bt_[kRays] = {};
  alignas(32) float cx_[kRays] = {}, cy_[kRays] = {}, cz_[kRays] = {}, ct_[kRays] = {};
  alignas(32) float wa_[kRays] = {}, wb_[kRays] = {}, wc_[kRays] = {};
  alignas(32) float px_[kRays] = {}, py_[kRays] = {}, zin_[kRays] = {}, tin_[kRays] = {};
  Ray ray_[kRays];
  // A round's segments, step by step: exit scalar, depth, depth gained, and which lanes made one.
  alignas(32) float seg_t_[kSegmentBatch][kRays];
  alignas(32) float seg_z_[kSegmentBatch][kRays];
  alignas(32) float seg_dz_[kSegmentBatch][kRays];
  int seg_bits_[kSegmentBatch];
};

#endif  // TETCAST_EVFFAST_LANES

}  // namespace tetcast::evffast
