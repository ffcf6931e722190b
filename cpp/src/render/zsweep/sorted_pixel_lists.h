// ZSweep's per-pixel lists: for each pixel, the face intersections (depth, scalar) inserted so far
// and not yet composited, kept sorted by depth (Farias, Mitchell and Silva 2000).
//
// As in the paper each list is doubly linked, and an entry is inserted by walking back from the
// deepest one: the sweep projects faces roughly front to back, so a new entry usually belongs at
// or near the end, and the walk is short. Entries come from one pool with a free list instead of
// a container per pixel: the sweep inserts and frees hundreds of millions of entries per frame,
// and the free list recycles each freed entry for the next insertion, so the pool never holds
// more entries than were alive at once. That high-water mark is the memory the thesis measures
// for ZSweep (it grows with the image and with how far the z-target lets the lists grow), so the
// pool records it.
//
// Entries are linked by 31-bit indices, not pointers (16 bytes per entry in float instead of
// 24). The top bits of the two links say which kind of face made the entry: the compositing needs
// to know a boundary face's entries (to tell a stretch inside the mesh from a gap between an exit
// and a re-entry), and the order needs to know which boundary faces the ray enters by: where it
// leaves the mesh and re-enters at once through a coincident face (a seam of duplicated points,
// where the two sides may interpolate the scalar differently), the exit must come first, or the
// cells on either side would get each other's scalar. Depths of two coplanar faces evaluated at a
// pixel agree only to rounding, so that order is decided within a tolerance.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

namespace tetcast {

template <typename Real>
class SortedPixelLists {
 public:
  static constexpr uint32_t kNil = 0x7FFFFFFFu;

  enum class Kind { kInterior, kExit, kEntry };  // the face that made an entry; exit/entry: boundary

  struct Entry {
    Real z;         // depth of the face at the pixel
    Real t;         // normalised scalar of the face at the pixel
    uint32_t link;  // index of the next (deeper) entry, kNil at the end; top bit: boundary face
    uint32_t prev;  // index of the previous (nearer) entry, kNil at the front; top bit: entry face
    uint32_t Next() const { return link & kNil; }
    uint32_t Prev() const { return prev & kNil; }
    bool Boundary() const { return (link & kTopBit) != 0; }
    bool EntryFace() const { return (prev & kTopBit) != 0; }
  };

  // Empties every list and makes room for `pixels` lists. Pool chunks are kept for reuse; the
  // high-water mark restarts. `tie_z`: depths closer than this count as equal for putting a
  // boundary exit before a coincident re-entry.
  void Reset(std::size_t pixels, Real tie_z) {
    tie_z_ = tie_z;
    ends_.assign(pixels, Ends{});
    free_ = kNil;
    used_ = live_ = peak_ = 0;
    inserted_ = freed_ = 0;
  }

  uint32_t Head(std::size_t p) const { return ends_[p].head; }
  const Entry& At(uint32_t e) const { return chunks_[e >> kChunkBits][e & kChunkMask]; }

  // Inserts (z, t) into list p after every entry of depth <= z (ties keep insertion order, so the
  // result depends on nothing but the order faces are projected in), except that a boundary exit
  // goes before a boundary entry within tie_z of it. Returns true when the list now holds two or
  // more entries, i.e. at least one segment could be composited.
  bool Insert(std::size_t p, Real z, Real t, Kind kind) {
    const uint32_t e = Allocate();
    Entry& n = Mut(e);
    n.z = z;
    n.t = t;
    const bool boundary = kind != Kind::kInterior, entry = kind == Kind::kEntry;
    Ends& l = ends_[p];
    uint32_t before = l.tail;  // the entry the new one goes after
    while (before != kNil && GoesBefore(z, boundary, entry, At(before))) before = At(before).Prev();
    n.prev = before | (entry ? kTopBit : 0);
    const uint32_t after = before == kNil ? l.head : At(before).Next();
    n.link = after | (boundary ? kTopBit : 0);
    if (before == kNil) l.head = e;
    else Mut(before).link = e | (At(before).link & kTopBit);
    if (after == kNil) l.tail = e;
    else Mut(after).prev = e | (At(after).prev & kTopBit);
    return l.head != l.tail;
  }

  // Removes the front entry of list p (which must not be empty) and frees it.
  void PopFront(std::size_t p) {
    Ends& l = ends_[p];
    const uint32_t e = l.head;
    l.head = At(e).Next();
    if (l.head == kNil) l.tail = kNil;
    else Mut(l.head).prev = kNil | (At(l.head).prev & kTopBit);
    Free(e);
  }

  // Frees every entry of list p and empties it.
  void Clear(std::size_t p) {
    for (uint32_t e = ends_[p].head; e != kNil;) {
      const uint32_t next = At(e).Next();
      Free(e);
      e = next;
    }
    ends_[p] = Ends{};
  }

  std::size_t Live() const { return live_; }
  std::size_t PeakEntries() const { return peak_; }
  uint64_t Inserted() const { return inserted_; }
  uint64_t Freed() const { return freed_; }
  // Bytes at the high-water mark: the entries alive at once plus both ends of every list.
  std::size_t PeakBytes() const { return peak_ * sizeof(Entry) + ends_.size() * sizeof(Ends); }

 private:
  static constexpr uint32_t kTopBit = 0x80000000u;
  static constexpr int kChunkBits = 14;  // 16384 entries per chunk: grows without moving entries
  static constexpr uint32_t kChunkMask = (1u << kChunkBits) - 1;

  struct Ends {
    uint32_t head = kNil, tail = kNil;
  };

  // Whether a new entry (depth z, of the given kind) belongs before existing entry b.
  bool GoesBefore(Real z, bool boundary, bool entry, const Entry& b) const {
    if (boundary && b.Boundary() && entry != b.EntryFace() && b.z - z <= tie_z_ && z - b.z <= tie_z_)
      return b.EntryFace();
    return b.z > z;
  }

  // Returns entry e to the free list.
  void Free(uint32_t e) {
    Mut(e).link = free_;
    free_ = e;
    --live_;
    ++freed_;
  }

  Entry& Mut(uint32_t e) { return chunks_[e >> kChunkBits][e & kChunkMask]; }

  uint32_t Allocate() {
    ++inserted_;
    if (++live_ > peak_) peak_ = live_;
    if (free_ != kNil) {
      const uint32_t e = free_;
      free_ = At(e).link;
      return e;
    }
    // The free list is empty only when every entry handed out so far is alive: take a new one.
    if (used_ >= kNil) throw std::length_error("ZSweep pixel lists: more than 2^31 entries alive at once");
    const uint32_t e = static_cast<uint32_t>(used_++);
    if ((e >> kChunkBits) >= chunks_.size())
      chunks_.push_back(std::make_unique<Entry[]>(std::size_t{1} << kChunkBits));
    return e;
  }

  std::vector<Ends> ends_;
  std::vector<std::unique_ptr<Entry[]>> chunks_;
  uint32_t free_ = kNil;
  Real tie_z_ = 0;
  std::size_t used_ = 0, live_ = 0, peak_ = 0;
  uint64_t inserted_ = 0, freed_ = 0;
};

}  // namespace tetcast
