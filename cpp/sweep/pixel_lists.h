// Per-pixel depth-sorted lists of face intersections (the paper's pixel
// lists), nodes drawn from one pool with a free list. Only pending
// (not yet composited) intersections live in a list; the last composited one
// is kept in the pixel's state, which is what the next segment starts from.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace zsweep {

constexpr uint32_t kNil = 0xffffffffu;
// Intersection flags: the triangle is on the mesh boundary (flips
// inside/outside); the cell behind it along the ray is invisible; the cell in
// front of it is invisible. A segment is left out only when both its ends say
// so, which also holds when warped cells make crossings come out of order.
constexpr uint32_t kFlipsInside = 1, kSkipAfter = 2, kSkipBefore = 4;

struct ListNode {
  double z;    // view depth (orders the list)
  float s;     // scalar at the intersection
  uint32_t flags;  // kFlipsInside | kSkipAfter | kSkipBefore
  uint32_t prev, next;
};

struct PixelState {
  uint32_t head = kNil, tail = kNil, count = 0;
  uint8_t has_last = 0, inside = 0, last_flags = 0, pad = 0;
  float last_s = 0;
  double last_z = 0;
  // Kept in double between compositing passes so where the passes fall
  // (which depends on K and on skipped work) never changes the result.
  double r = 0, g = 0, b = 0, T = 1;
};

class PixelLists {
 public:
  void reset(int width, int height) {
    width_ = width;
    pixels_.assign(size_t(width) * size_t(height), PixelState());
    head_z_.assign(pixels_.size(), std::numeric_limits<double>::infinity());
    nodes_.clear();
    free_ = kNil;
    clearBox();
  }
  // Bounding box of the pixels holding pending intersections (paper 3.3):
  // compositing scans only this box, and only the dense head-depth array.
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  void clearBox() { x0 = y0 = 1 << 30; x1 = y1 = -1; }
  double headZ(size_t p) const { return head_z_[p]; }
  PixelState& pixel(size_t p) { return pixels_[p]; }
  const PixelState& pixel(size_t p) const { return pixels_[p]; }
  ListNode& node(uint32_t i) { return nodes_[i]; }
  size_t nodeCapacity() const { return nodes_.capacity(); }
  size_t bytes() const {
    return pixels_.capacity() * sizeof(PixelState) + nodes_.capacity() * sizeof(ListNode) +
           head_z_.capacity() * sizeof(double);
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
    PixelState& px = pixels_[p];
    ListNode& nd = nodes_[n];
    nd.z = z;
    nd.s = s;
    nd.flags = flags;
    uint32_t after = px.tail, depth = 0;
    while (after != kNil && nodes_[after].z > z) {
      after = nodes_[after].prev;
      ++depth;
    }
    nd.prev = after;
    if (after == kNil) {
      nd.next = px.head;
      if (px.head != kNil) nodes_[px.head].prev = n;
      px.head = n;
      head_z_[p] = z;
    } else {
      nd.next = nodes_[after].next;
      if (nd.next != kNil) nodes_[nd.next].prev = n;
      nodes_[after].next = n;
    }
    if (nd.next == kNil) px.tail = n;
    ++px.count;
    const int ix = int(p % uint32_t(width_)), iy = int(p / uint32_t(width_));
    x0 = std::min(x0, ix); x1 = std::max(x1, ix);
    y0 = std::min(y0, iy); y1 = std::max(y1, iy);
    return depth;
  }

  // Removes and frees the head node of pixel p.
  void popHead(uint32_t p) {
    PixelState& px = pixels_[p];
    uint32_t h = px.head;
    px.head = nodes_[h].next;
    if (px.head != kNil) {
      nodes_[px.head].prev = kNil;
      head_z_[p] = nodes_[px.head].z;
    } else {
      px.tail = kNil;
      head_z_[p] = std::numeric_limits<double>::infinity();
    }
    --px.count;
    nodes_[h].next = free_;
    free_ = h;
  }

 private:
  std::vector<PixelState> pixels_;
  std::vector<ListNode> nodes_;
  std::vector<double> head_z_;  // +inf for an empty list
  uint32_t free_ = kNil;
  int width_ = 0;
};

}  // namespace zsweep
