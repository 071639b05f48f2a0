// Per-pixel depth-sorted lists of face intersections (the paper's pixel
// lists), nodes drawn from one pool with a free list. Only pending
// (not yet composited) intersections live in a list; the last composited one
// is kept in the pixel's state, which is what the next segment starts from.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "integrate/split.h"

namespace zsweep {

constexpr uint32_t kNil = 0xffffffffu;
// Intersection flags: the triangle is on the mesh boundary (flips
// inside/outside); the cell behind it along the ray is invisible; the cell in
// front of it is invisible. A segment is left out only when both its ends say
// so, which also holds when warped cells make crossings come out of order.
constexpr uint32_t kFlipsInside = 1, kSkipAfter = 2, kSkipBefore = 4;

struct ListNode {
  double z;        // view depth (orders the list)
  float s;         // scalar at the intersection
  uint32_t flags;  // kFlipsInside | kSkipAfter | kSkipBefore
  uint32_t prev, next;
};

// What insertion touches, kept apart from the compositing state.
struct ListHead {
  uint32_t head = kNil, tail = kNil, count = 0;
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
  void reset(int width, int height) {
    width_ = width;
    const size_t n = size_t(width) * size_t(height);
    heads_.assign(n, ListHead());
    pixels_.assign(n, PixelState());
    head_z_.assign(n, std::numeric_limits<double>::infinity());
    nodes_.clear();
    free_ = kNil;
    clearBox();
  }
  // Bounding box of the pixels holding pending intersections (paper 3.3):
  // compositing scans only this box, and only the dense head-depth array.
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  void clearBox() { x0 = y0 = 1 << 30; x1 = y1 = -1; }
  void expandBox(int ax0, int ay0, int ax1, int ay1) {
    x0 = std::min(x0, ax0); y0 = std::min(y0, ay0);
    x1 = std::max(x1, ax1); y1 = std::max(y1, ay1);
  }
  double headZ(size_t p) const { return head_z_[p]; }
  const ListHead& list(size_t p) const { return heads_[p]; }
  PixelState& pixel(size_t p) { return pixels_[p]; }
  const PixelState& pixel(size_t p) const { return pixels_[p]; }
  ListNode& node(uint32_t i) { return nodes_[i]; }
  size_t bytes() const {
    return heads_.capacity() * sizeof(ListHead) + pixels_.capacity() * sizeof(PixelState) +
           nodes_.capacity() * sizeof(ListNode) + head_z_.capacity() * sizeof(double);
  }

  // Inserts from the tail; returns how many places before the tail it landed.
  uint32_t insert(uint32_t p, double z, float s, uint32_t flags) {
    uint32_t n;
    if (free_ != kNil) {
      n = free_;
      free_ = nodes_[n].next;
    } else {
      n = uint32_t(nodes_.size());
      nodes_.push_back(ListNode());
    }
    ListHead& L = heads_[p];
    ListNode& nd = nodes_[n];
    nd.z = z;
    nd.s = s;
    nd.flags = flags;
    uint32_t after = L.tail, depth = 0;
    while (after != kNil && nodes_[after].z > z) {
      after = nodes_[after].prev;
      ++depth;
    }
    nd.prev = after;
    if (after == kNil) {
      nd.next = L.head;
      if (L.head != kNil) nodes_[L.head].prev = n;
      L.head = n;
      head_z_[p] = z;
    } else {
      nd.next = nodes_[after].next;
      if (nd.next != kNil) nodes_[nd.next].prev = n;
      nodes_[after].next = n;
    }
    if (nd.next == kNil) L.tail = n;
    ++L.count;
    return depth;
  }

  // Removes and frees the head node of pixel p.
  void popHead(uint32_t p) {
    ListHead& L = heads_[p];
    const uint32_t h = L.head;
    L.head = nodes_[h].next;
    if (L.head != kNil) {
      nodes_[L.head].prev = kNil;
      head_z_[p] = nodes_[L.head].z;
    } else {
      L.tail = kNil;
      head_z_[p] = std::numeric_limits<double>::infinity();
    }
    --L.count;
    nodes_[h].next = free_;
    free_ = h;
  }

 private:
  std::vector<ListHead> heads_;
  std::vector<PixelState> pixels_;
  std::vector<ListNode> nodes_;
  std::vector<double> head_z_;  // +inf for an empty list
  uint32_t free_ = kNil;
  int width_ = 0;
};

}  // namespace zsweep
