// gravida-workstation refuses what it cannot open before any window opens: one sentence naming the
// path or the argument, exit code 1, and no screenshot written. No display needed.
#include "ProgramRun.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using gravida::testing::workstation;

namespace
{
fs::path scratch(const std::string& name)
{
  return gravida::testing::scratchPath("workstation-bad", name);
}
} // namespace

TEST(WorkstationBadInput, AMissingPathIsNamedAndNothingIsWritten)
{
  const fs::path png = scratch("shot.png");
  const auto r = workstation("/no/such/phantom --screenshot " + png.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/no/such/phantom"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such file or folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
  // Interactive too: the arguments are checked before Qt starts.
  EXPECT_EQ(workstation("/no/such/phantom").code, 1);
}

TEST(WorkstationBadInput, AnUnreadableFileIsNamedAndNothingIsWritten)
{
  const fs::path png = scratch("shot2.png");
  const fs::path bad = fs::path(GRAVIDA_TEST_DATA) / "bad" / "truncated.nii.gz";
  const auto r = workstation(bad.string() + " --screenshot " + png.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("truncated.nii.gz"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));
  const auto g = workstation(
    (fs::path(GRAVIDA_TEST_DATA) / "bad" / "garbage.vtp").string() + " --benchmark-slices 3");
  EXPECT_EQ(g.code, 1);
  EXPECT_NE(g.err.find("garbage.vtp"), std::string::npos) << g.err;
}

TEST(WorkstationBadInput, BadScenesOtherJsonAndBadArgumentsAreRefused)
{
  // JSON that is no scene (no "gravida_scene"), and a scene with a key it does not know: the file
  // and the key named, exit 1, no picture, before anything is built.
  std::ofstream(scratch("model.json")) << "{ \"unit\": {} }";
  auto r =
    workstation(scratch("model.json").string() + " --screenshot " + scratch("s.png").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("model.json: is neither a scene file"), std::string::npos) << r.err;
  std::ofstream(scratch("scene.json"))
    << R"({"gravida_scene": 1, "unit": {"phantom": {"ga_weeks": 13}}, "voxels": {"size": 2}})";
  r = workstation(scratch("scene.json").string() + " --screenshot " + scratch("s.png").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("scene.json: voxels.size: is not a key of voxels"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch("s.png")));
  r = workstation("--size 1600");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
  r = workstation("--layout five");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("layout"), std::string::npos) << r.err;
  r = workstation("--screenshot " + scratch("s.jpeg").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(".png"), std::string::npos) << r.err;
  r = workstation("--screenshot /no/such/folder/s.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/no/such/folder/s.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch("s.png")));
  r = workstation("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--benchmark-slices"), std::string::npos);
}
