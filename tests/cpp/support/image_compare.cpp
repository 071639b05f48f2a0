#include "support/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace zstest {

int ChannelStats::maxAll() const { return std::max({max_diff[0], max_diff[1], max_diff[2], max_diff[3]}); }

double ChannelStats::meanMax() const { return std::max({mean_diff[0], mean_diff[1], mean_diff[2], mean_diff[3]}); }

std::string ChannelStats::str() const {
  std::ostringstream o;
  const char* names = "RGBA";
  for (int c = 0; c < 4; ++c) {
    o << names[c] << ": max " << max_diff[c] << "/255 (pixel " << worst_pixel[c] << "), mean ";
    o.precision(4);
    o << mean_diff[c] << "/255";
    if (c < 3) o << "; ";
  }
  return o.str();
}

ChannelStats compareRGBA8(const uint8_t* a, const uint8_t* b, int width, int height) {
  ChannelStats s;
  size_t n = static_cast<size_t>(width) * height;
  double sum[4] = {0, 0, 0, 0};
  for (size_t p = 0; p < n; ++p)
    for (int c = 0; c < 4; ++c) {
      int d = std::abs(static_cast<int>(a[4 * p + c]) - static_cast<int>(b[4 * p + c]));
      sum[c] += d;
      if (d > s.max_diff[c]) {
        s.max_diff[c] = d;
        s.worst_pixel[c] = static_cast<int>(p);
      }
    }
  for (int c = 0; c < 4; ++c) s.mean_diff[c] = n ? sum[c] / n : 0;
  return s;
}

double maxAbsDiff(const float* a, const float* b, int width, int height) {
  double m = 0;
  size_t n = static_cast<size_t>(width) * height * 4;
  for (size_t i = 0; i < n; ++i) m = std::max(m, std::fabs(static_cast<double>(a[i]) - b[i]));
  return m;
}

namespace {

uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0) {
  static uint32_t table[256];
  static bool init = false;
  if (!init) {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[i] = c;
    }
    init = true;
  }
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void put32(std::vector<uint8_t>& v, uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<uint8_t>(x >> s));
}

void chunk(std::vector<uint8_t>& out, const char* type, const std::vector<uint8_t>& data) {
  put32(out, static_cast<uint32_t>(data.size()));
  std::vector<uint8_t> body(type, type + 4);
  body.insert(body.end(), data.begin(), data.end());
  out.insert(out.end(), body.begin(), body.end());
  put32(out, crc32(body.data(), body.size()));
}

}  // namespace

bool writePNG(const std::string& path, const uint8_t* rgba, int width, int height) {
  std::vector<uint8_t> raw;
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);  // filter: none
    raw.insert(raw.end(), rgba + static_cast<size_t>(y) * width * 4, rgba + static_cast<size_t>(y + 1) * width * 4);
  }
  // zlib stream of stored deflate blocks.
  std::vector<uint8_t> z = {0x78, 0x01};
  size_t pos = 0;
  do {
    size_t len = std::min<size_t>(65535, raw.size() - pos);
    bool last = pos + len == raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(static_cast<uint8_t>(len & 0xFF));
    z.push_back(static_cast<uint8_t>(len >> 8));
    z.push_back(static_cast<uint8_t>(~len & 0xFF));
    z.push_back(static_cast<uint8_t>((~len >> 8) & 0xFF));
    z.insert(z.end(), raw.begin() + pos, raw.begin() + pos + len);
    pos += len;
  } while (pos < raw.size());
  uint32_t a = 1, b = 0;
  for (uint8_t c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  put32(z, (b << 16) | a);

  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  put32(ihdr, static_cast<uint32_t>(width));
  put32(ihdr, static_cast<uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});  // 8-bit RGBA
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", {});
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  bool ok = std::fwrite(out.data(), 1, out.size(), f) == out.size();
  return std::fclose(f) == 0 && ok;
}

void dumpPNG(const std::string& name, const uint8_t* rgba, int width, int height) {
  const char* dir = std::getenv("ZSWEEP_TEST_PNG_DIR");
  if (!dir || !*dir) return;
  // The alpha channel would hide dim pixels in a viewer: write it opaque.
  std::vector<uint8_t> opaque(rgba, rgba + static_cast<size_t>(width) * height * 4);
  for (size_t i = 3; i < opaque.size(); i += 4) opaque[i] = 255;
  writePNG(std::string(dir) + "/" + name + ".png", opaque.data(), width, height);
}

}  // namespace zstest
