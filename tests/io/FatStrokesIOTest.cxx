// The fat brush's strokes and no-fat marks files: what is written reads back to the same doubles
// and replays the same sculpture bit for bit; malformed files are refused naming the file and the
// key, and the writer leaves nothing when it fails.
#include "FatStrokesIO.h"
#include "AnalyticMeshes.h"
#include "IOError.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

namespace fs = std::filesystem;
using namespace gravida;
using Vec = Eigen::Vector3d;

namespace
{
fs::path writeText(const std::string& name, const std::string& text)
{
  const fs::path p = gravida::testing::scratchPath("fatio", name);
  std::ofstream(p) << text;
  return p;
}

std::string strokesError(const std::string& name, const std::string& text)
{
  const fs::path p = writeText(name, text);
  try
  {
    readFatStrokes(p);
  }
  catch (const IOError& e)
  {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << name << " was read";
  return "";
}
} // namespace

TEST(FatStrokesIO, WrittenStrokesReadBackAndReplayBitForBit)
{
  std::vector<FatStroke> strokes;
  for (int s = 0; s < 3; ++s)
  {
    FatStroke st;
    for (int k = 0; k < 7; ++k)
    {
      // Coordinates with no short decimal form.
      st.points.push_back(
        Vec(std::cos(0.3 * k + s), std::sin(0.3 * k + s), 0.1 * k / 3.0).normalized() * 80.0 / 3.0 *
        3);
    }
    st.radius = 20.0 + s / 7.0;
    st.depth = s == 1 ? -1.0 / 3.0 : 2.0 + s / 9.0;
    strokes.push_back(st);
  }
  const fs::path file = gravida::testing::scratchPath("fatio", "strokes.json");
  writeFatStrokes(file, strokes);
  const auto back = readFatStrokes(file);
  ASSERT_EQ(back.size(), strokes.size());
  for (std::size_t s = 0; s < strokes.size(); ++s)
  {
    EXPECT_EQ(back[s].points, strokes[s].points);
    EXPECT_EQ(back[s].radius, strokes[s].radius);
    EXPECT_EQ(back[s].depth, strokes[s].depth);
  }
  const TriangleMesh ball = gravida::testing::icosphere(80, 4);
  FatSculpture a(ball), b(ball);
  for (const auto& s : strokes)
  {
    a.apply(s);
  }
  for (const auto& s : back)
  {
    b.apply(s);
  }
  EXPECT_EQ(0,
    std::memcmp(
      a.sculpted().points.data(), b.sculpted().points.data(), sizeof(Vec) * ball.points.size()));
}

TEST(FatStrokesIO, MarksReadBack)
{
  NoFatMarks marks;
  marks.points = { Vec(1.0 / 3, 2, 3), Vec(-4, 5.5, 1e-9) };
  marks.lines = { { Vec(0, 0, 0), Vec(10, 0, 0), Vec(10, 10.0 / 7, 0) }, { Vec(5, 5, 5) } };
  const fs::path file = gravida::testing::scratchPath("fatio", "marks.json");
  writeNoFatMarks(file, marks);
  const NoFatMarks back = readNoFatMarks(file);
  EXPECT_EQ(back.points, marks.points);
  EXPECT_EQ(back.lines, marks.lines);
  // Points alone, or lines alone, are enough.
  EXPECT_EQ(
    readNoFatMarks(writeText("only-lines.json", R"({"version": 1, "lines": [[[0,0,0],[1,0,0]]]})"))
      .lines.size(),
    1u);
}

TEST(FatStrokesIO, MalformedFilesAreRefusedNamingTheKey)
{
  const std::string ok = R"("points": [[0, 0, 0]], "radius_mm": 20, "depth_mm": 2)";
  EXPECT_NE(
    strokesError("truncated.json", R"({"version": 1, "strokes": [{)" + ok).find("not valid JSON"),
    std::string::npos);
  EXPECT_NE(
    strokesError("noversion.json", R"({"strokes": []})").find("\"version\""), std::string::npos);
  EXPECT_NE(strokesError("v2.json", R"({"version": 2, "strokes": []})").find("version 2"),
    std::string::npos);
  EXPECT_NE(
    strokesError("nostrokes.json", R"({"version": 1})").find("\"strokes\""), std::string::npos);
  EXPECT_NE(strokesError("radius.json",
              R"({"version": 1, "strokes": [{)" + ok +
                R"(}, {"points": [[0,0,0]], "radius_mm": -3, "depth_mm": 1}]})")
              .find("strokes[1].radius_mm"),
    std::string::npos);
  EXPECT_NE(
    strokesError("depth.json",
      R"({"version": 1, "strokes": [{"points": [[0,0,0]], "radius_mm": 3, "depth_mm": "deep"}]})")
      .find("strokes[0].depth_mm"),
    std::string::npos);
  EXPECT_NE(strokesError("nodepth.json",
              R"({"version": 1, "strokes": [{"points": [[0,0,0]], "radius_mm": 3}]})")
              .find("strokes[0] has no \"depth_mm\""),
    std::string::npos);
  EXPECT_NE(
    strokesError("point.json",
      R"({"version": 1, "strokes": [{"points": [[0,0,0], [1, 2]], "radius_mm": 3, "depth_mm": 1}]})")
      .find("strokes[0].points[1]"),
    std::string::npos);
  EXPECT_NE(strokesError("nopoints.json",
              R"({"version": 1, "strokes": [{"points": [], "radius_mm": 3, "depth_mm": 1}]})")
              .find("strokes[0].points is empty"),
    std::string::npos);
  EXPECT_THROW(readFatStrokes(gravida::testing::scratchPath("fatio", "missing.json")), IOError);
  EXPECT_THROW(readNoFatMarks(writeText("nomarks.json", R"({"version": 1})")), IOError);
  EXPECT_THROW(
    readNoFatMarks(writeText("badline.json", R"({"version": 1, "lines": [[[0, 0, "x"]]]})")),
    IOError);
}

TEST(FatStrokesIO, AFailedWriteLeavesNothing)
{
  const fs::path dir = gravida::testing::scratchPath("fatio", "not-a-folder");
  std::ofstream(dir) << "a file";
  EXPECT_THROW(writeFatStrokes(dir / "strokes.json", {}), std::exception);
  EXPECT_FALSE(fs::exists(dir / "strokes.json"));
}
