// Per-pixel depth-sorted lists of face intersections (the paper's pixel
// lists), nodes drawn from one pool with a free list. Only pending
// (not yet composited) intersections live in a list; the last composited one
// is kept in the pixel's state, which is what the next segment starts from.
#pragma once

#include <cstdint>
#include <vector>

namespace zsweep {

constexpr uint32_t kNil = 0xffffffffu;

struct ListNode {
  double z;    // view depth (orders the list)
  float s;     // scalar at the intersection
  uint32_t boundary;  // 1 if the triangle is on the mesh boundary (flips inside/outside)
  uint32_t prev, next;
};

struct PixelState {
  uint32_t head = kNil, tail = kNil, count = 0;
  uint8_t has_last = 0, inside = 0, dirty = 0, pad = 0;
  float last_s = 0;
  double last_z = 0;
  float r = 0, g = 0, b = 0, T = 1;
};

class PixelLists {
 public:
  void reset(size_t num_pixels) {
    pixels_.assign(num_pixels, PixelState());
    nodes_.clear();
    free_ = kNil;
    dirty_.clear();
  }
  PixelState& pixel(size_t p) { return pixels_[p]; }
  const PixelState& pixel(size_t p) const { return pixels_[p]; }
  ListNode& node(uint32_t i) { return nodes_[i]; }
  std::vector<uint32_t>& dirty() { return dirty_; }
  size_t nodeCapacity() const { return nodes_.capacity(); }
  size_t bytes() const {
    return pixels_.capacity() * sizeof(PixelState) + nodes_.capacity() * sizeof(ListNode) +
           dirty_.capacity() * sizeof(uint32_t);
  }

  // Inserts from the tail; returns how many places before the tail it landed.
  uint32_t insert(uint32_t p, double z, float s, uint32_t boundary) {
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
    nd.boundary = boundary;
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
    } else {
      nd.next = nodes_[after].next;
      if (nd.next != kNil) nodes_[nd.next].prev = n;
      nodes_[after].next = n;
    }
    if (nd.next == kNil) px.tail = n;
    ++px.count;
    if (!px.dirty) {
      px.dirty = 1;
      dirty_.push_back(p);
    }
    return depth;
  }

  // Removes and frees the head node of pixel p.
  void popHead(uint32_t p) {
    PixelState& px = pixels_[p];
    uint32_t h = px.head;
    px.head = nodes_[h].next;
    if (px.head != kNil) nodes_[px.head].prev = kNil; else px.tail = kNil;
    --px.count;
    nodes_[h].next = free_;
    free_ = h;
  }

 private:
  std::vector<PixelState> pixels_;
  std::vector<ListNode> nodes_;
  uint32_t free_ = kNil;
  std::vector<uint32_t> dirty_;
};

}  // namespace zsweep
