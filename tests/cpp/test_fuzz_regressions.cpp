// Replays the fuzzers' saved inputs without libFuzzer: every file in
// fuzz/regressions/<target>/ (inputs that once broke an invariant) and in
// fuzz/corpus/<target>/ (the seeds) must run through fuzz/cpp/fuzz_scene.h
// with no invariant violated (and, in the ASan build, no sanitizer report).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../../fuzz/cpp/fuzz_scene.h"

namespace {

namespace fs = std::filesystem;

fs::path fuzzDir() {
  if (const char* d = std::getenv("ZSWEEP_FUZZ_DIR")) return d;
  return fs::path(__FILE__).parent_path().parent_path().parent_path() / "fuzz";
}

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Runs every file of dir; returns how many ran.
size_t replay(zsfuzz::Target target, const fs::path& dir) {
  size_t n = 0;
  for (const fs::path& p : filesIn(dir)) {
    std::ifstream f(p, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const zsfuzz::Run run = zsfuzz::runInput(target, bytes.data(), bytes.size());
    EXPECT_EQ(run.failure, "") << p << "\n" << run.log;
    ++n;
  }
  return n;
}

class FuzzReplay : public ::testing::TestWithParam<zsfuzz::Target> {};

TEST_P(FuzzReplay, SeedsHoldTheInvariants) {
  const fs::path dir = fuzzDir() / "corpus" / zsfuzz::targetName(GetParam());
  // The seeds are committed: none found means the path is wrong, not that all passed.
  EXPECT_GT(replay(GetParam(), dir), 0u) << "no seed inputs in " << dir;
}

TEST_P(FuzzReplay, RegressionsHoldTheInvariants) {
  replay(GetParam(), fuzzDir() / "regressions" / zsfuzz::targetName(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay,
                         ::testing::Values(zsfuzz::Target::Mesh, zsfuzz::Target::TransferFunction,
                                           zsfuzz::Target::Camera),
                         [](const ::testing::TestParamInfo<zsfuzz::Target>& i) {
                           return std::string(zsfuzz::targetName(i.param));
                         });

// The decoder itself: fixed bytes give the documented values, so a change of
// the layout that would silently void the saved inputs shows up here.
TEST(FuzzDecoder, ValueTags) {
  const uint8_t bytes[] = {0, 16, 6, 4, 7, 1, 255};
  zsfuzz::Input in(bytes, sizeof bytes);
  EXPECT_EQ(zsfuzz::value(in, zsfuzz::Kind::Coord), 2.0);           // small grid: int8 16 / 8
  EXPECT_TRUE(std::isnan(zsfuzz::value(in, zsfuzz::Kind::Coord)));  // kSpecials[4]
  EXPECT_TRUE(std::isnan(zsfuzz::value(in, zsfuzz::Kind::Coord)));  // tag 7: the previous value
  EXPECT_EQ(zsfuzz::value(in, zsfuzz::Kind::Unit01), 1.0);          // 255 / 255
  EXPECT_TRUE(in.empty());
  EXPECT_EQ(zsfuzz::value(in, zsfuzz::Kind::Coord), 0.0);  // past the end: zeros
}

TEST(FuzzDecoder, MeshCountsFollowTheBytes) {
  // 2 points (the second a copy), 1 tet, connectivity one short, ids 0 and 1 then repeats.
  const uint8_t bytes[] = {0, 2, 0, 0, 0, 8, 0, 0, 0, 0, 0, 0, 0xFF, 0, 0, 1, 0, 0, 0xFF, 0, 0, 0, 0, 1, 0, 3};
  zsfuzz::Input in(bytes, sizeof bytes);
  const zsfuzz::MeshBuf m = zsfuzz::decodeMesh(in);
  ASSERT_EQ(m.numPoints(), 2u);
  EXPECT_EQ(m.points[0], 1.0);
  EXPECT_EQ(m.points[3], 1.0);
  ASSERT_EQ(m.types.size(), 1u);
  EXPECT_EQ(m.types[0], 10);
  ASSERT_EQ(m.conn.size(), 3u);
  EXPECT_EQ(m.conn[0], 0u);
  EXPECT_EQ(m.conn[1], 1u);
  EXPECT_EQ(m.conn[2], 1u);
  EXPECT_FALSE(zsfuzz::validMesh(m));
}

}  // namespace
