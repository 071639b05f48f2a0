// Per-channel image comparison and a minimal PNG writer for debugging.
#pragma once

#include <cstdint>
#include <string>

namespace zstest {

struct ChannelStats {
  int max_diff[4] = {0, 0, 0, 0};      // in 1/255 steps
  double mean_diff[4] = {0, 0, 0, 0};  // in 1/255 steps, over all pixels
  int worst_pixel[4] = {-1, -1, -1, -1};
  int maxAll() const;
  double meanMax() const;  // largest per-channel mean
  std::string str() const;
};

// |a - b| per channel over width*height RGBA8 pixels.
ChannelStats compareRGBA8(const uint8_t* a, const uint8_t* b, int width, int height);

// Largest |a - b| over width*height*4 floats.
double maxAbsDiff(const float* a, const float* b, int width, int height);

// 8-bit RGBA PNG (stored, uncompressed deflate). Row 0 at the top.
bool writePNG(const std::string& path, const uint8_t* rgba, int width, int height);

// Writes <dir>/<name>.png when the environment variable ZSWEEP_TEST_PNG_DIR is set.
void dumpPNG(const std::string& name, const uint8_t* rgba, int width, int height);

}  // namespace zstest
