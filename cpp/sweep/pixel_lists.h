// Per-pixel depth-sorted lists of face intersections (the paper's pixel
// lists) for one tile. Only pending (not yet composited) intersections live in
// a list; the last composited one is kept in the pixel's state, which is what
// the next segment starts from.
//
// Each list is a contiguous window [start, start + count) of a block that the
// pixel owns in one arena: inserting from the tail is a short shift inside the
// block and compositing consumes from the front by moving `start`, so neither
// touches a pointer. A full block is compacted or, if more than half full,
// replaced by one twice its size at the end of the arena (the old one is
// wasted until the tile ends). Blocks are given out at a pixel's first
// insertion, so only covered pixels take list memory.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "integrate/split.h"

namespace zsweep {

// Intersection flags: the triangle is on the mesh boundary (flips
// inside/outside); the cell behind it along the ray is invisible; the cell in
// front of it is invisible. A segment is left out only when both its ends say
// so, which also holds when warped cells make crossings come out of order.
constexpr uint32_t kFlipsInside = 1, kSkipAfter = 2, kSkipBefore = 4;
// Bits from here up: the transfer-function interval holding the entry's
// scalar when its face lies in one (TFLookup::interval), else 0.
constexpr uint32_t kTFIntervalShift = 8;

struct ListEntry {
  double z;        // view depth (orders the list)
  float s;         // scalar at the intersection
  uint32_t flags;  // kFlipsInside | kSkipAfter | kSkipBefore | interval << kTFIntervalShift
};

// The ray so far: accumulated colour and transmittance (in double between
// compositing passes, so where the passes fall never changes the result) and
// the last composited intersection with its transfer-function value.
struct PixelState {
  double r = 0, g = 0, b = 0, T = 1;
  double last_z = 0;
  float last_s = 0;
  uint8_t has_last = 0, inside = 0, last_flags = 0;
  detail::Cursor last_tf;
};

class PixelLists {
 public:
  static constexpr uint32_t kFirstBlock = 8;

  void reset(int width, int height) {
    const size_t n = size_t(width) * size_t(height);
    slots_.assign(n, Slot());
    pixels_.assign(n, PixelState());
    head_z_.assign(n, std::numeric_limits<double>::infinity());
    used_ = 0;
    clearBox();
  }
  // Bounding box of the pixels holding pending intersections (paper 3.3):
  // compositing scans only this box, and only the dense head-depth array.
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  void clearBox() {
    x0 = y0 = 1 << 30;
    x1 = y1 = -1;
  }
  void expandBox(int ax0, int ay0, int ax1, int ay1) {
    x0 = std::min(x0, ax0);
    y0 = std::min(y0, ay0);
    x1 = std::max(x1, ax1);
    y1 = std::max(y1, ay1);
  }
  double headZ(size_t p) const { return head_z_[p]; }
  uint32_t count(size_t p) const { return slots_[p].count; }
  // The pending entries of pixel p, nearest first (count(p) of them).
  const ListEntry* entries(size_t p) const {
    const Slot& sl = slots_[p];
    return arena_.data() + sl.off + sl.start;
  }
  // Drops the n nearest entries of pixel p.
  void consume(size_t p, uint32_t n) {
    Slot& sl = slots_[p];
    sl.count -= n;
    if (sl.count == 0) {
      sl.start = 0;
      head_z_[p] = std::numeric_limits<double>::infinity();
    } else {
      sl.start += n;
      head_z_[p] = arena_[sl.off + sl.start].z;
    }
  }
  PixelState& pixel(size_t p) { return pixels_[p]; }
  const PixelState& pixel(size_t p) const { return pixels_[p]; }
  size_t bytes() const {
    return slots_.capacity() * sizeof(Slot) + pixels_.capacity() * sizeof(PixelState) +
           arena_.capacity() * sizeof(ListEntry) + head_z_.capacity() * sizeof(double);
  }

  // Inserts from the tail; returns how many places before the tail it landed
  // (*count: the list's length after).
  uint32_t insert(uint32_t p, double z, float s, uint32_t flags, uint32_t* count) {
    Slot& sl = slots_[p];
    if (sl.start + sl.count == sl.cap) makeRoom(sl);
    ListEntry* e = arena_.data() + sl.off + sl.start;
    uint32_t i = sl.count;
    while (i > 0 && e[i - 1].z > z) {
      e[i] = e[i - 1];
      --i;
    }
    e[i] = {z, s, flags};
    const uint32_t depth = sl.count - i;
    *count = ++sl.count;
    if (i == 0) head_z_[p] = z;
    return depth;
  }

 private:
  struct Slot {
    uint32_t off = 0, cap = 0, start = 0, count = 0;
  };

  // Out of line: once per block, and inlined it crowds the insertion loop.
  __attribute__((noinline)) void makeRoom(Slot& sl) {
    if (sl.start > 0 && sl.count <= sl.cap / 2) {
      // Mostly consumed: slide the window back to the block's front.
      std::memmove(arena_.data() + sl.off, arena_.data() + sl.off + sl.start, sl.count * sizeof(ListEntry));
      sl.start = 0;
      return;
    }
    const uint32_t cap = sl.cap ? 2 * sl.cap : kFirstBlock;
    const uint32_t off = grow(cap);
    if (sl.count) std::memcpy(arena_.data() + off, arena_.data() + sl.off + sl.start, sl.count * sizeof(ListEntry));
    sl.off = off;
    sl.cap = cap;
    sl.start = 0;
  }
  uint32_t grow(uint32_t n) {
    const size_t off = used_;
    used_ += n;
    if (used_ > arena_.size()) arena_.resize(std::max(used_, 2 * arena_.size()));
    return uint32_t(off);
  }

  std::vector<Slot> slots_;
  std::vector<PixelState> pixels_;
  std::vector<ListEntry> arena_;  // kept between tiles: its size is reached once
  std::vector<double> head_z_;    // +inf for an empty list
  size_t used_ = 0;
};

}  // namespace zsweep
