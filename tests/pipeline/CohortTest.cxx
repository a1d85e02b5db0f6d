// `gravida cohort`: the example spec (examples/cohort) expanded into its eight variants, each a
// valid scene with the grid's values; Snakemake reads the Snakefile and plans one build per
// variant; a variant that is not a valid scene is refused with its name and key, and nothing is
// written; and a small cohort run by Snakemake for real, its builds sharing their early stages.
#include "CliRun.h"
#include "SceneFile.h"
#include "TestSupport.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

using namespace gravida;
using gravida::testing::gravidaRun;
using gravida::testing::runCommand;
namespace fs = std::filesystem;

namespace
{
const fs::path Source = GRAVIDA_SOURCE_DIR;

std::string slurp(const fs::path& f)
{
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
} // namespace

TEST(Cohort, TheExampleExpandsIntoItsVariantsAndSnakemakePlansThem)
{
  const fs::path dir = gravida::testing::scratchPath("cohort", "example");
  fs::remove_all(dir);
  auto r = gravidaRun("cohort " + (Source / "examples/cohort/first-trimester.cohort.json").string() +
                 " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "scenes"))
  {
    names.push_back(e.path().stem().string());
    const SceneDescription d = readScene(e.path());
    // The grid's values, and the fixed settings.
    const std::string n = names.back();
    EXPECT_EQ(d.phantom->gestationalAgeWeeks, n.find("-10wa-") != std::string::npos ? 10 : 13) << n;
    EXPECT_EQ(d.posture.posture == Posture::Standing, n.find("-standing-") != std::string::npos) << n;
    EXPECT_EQ(bool(d.fat), n.find("-no-fat") == std::string::npos) << n;
    if (d.fat)
    {
      EXPECT_TRUE(fs::equivalent(d.fat->strokes, Source / "examples/fat/belly.strokes.json"));
    }
    EXPECT_FALSE(d.pictures);
    EXPECT_EQ(d.frequencies.size(), 3u);
  }
  EXPECT_EQ(names.size(), 8u);
  const std::string config = slurp(dir / "config.yaml");
  for (const auto& n : names)
  {
    EXPECT_NE(config.find("\"" + n + "\""), std::string::npos) << n;
  }
  // Snakemake's own reading of the Snakefile: eight builds to run.
  r = runCommand("cd " + dir.string() + " && snakemake -n --cores 2");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(std::regex_search(r.out + r.err, std::regex("build\\s+8\\s"))) << r.out << r.err;
}

TEST(Cohort, AVariantThatIsNotASceneIsRefusedAndNothingIsWritten)
{
  const fs::path dir = gravida::testing::scratchPath("cohort", "bad");
  fs::remove_all(dir);
  const fs::path spec = gravida::testing::scratchPath("cohort", "bad.cohort.json");
  std::ofstream(spec) << R"({"gravida_cohort": 1, "base": ")" +
                           (Source / "examples/models/13wa-us.json").string() +
                           R"(", "grid": {"posture.name": ["supine", "sitting"]}})";
  const auto r = gravidaRun("cohort " + spec.string() + " -o " + dir.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("the variant 13wa-us-sitting is not a valid scene"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("posture.name: 'sitting' is not one of supine, standing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Cohort, SnakemakeBuildsASmallCohortSharingItsStages)
{
  const fs::path dir = gravida::testing::scratchPath("cohort", "run");
  fs::remove_all(dir);
  const fs::path spec = gravida::testing::scratchPath("cohort", "run.cohort.json");
  std::ofstream(spec) << R"({"gravida_cohort": 1, "name": "eight", "base": ")" +
                           (Source / "examples/models/08wa-us.json").string() +
                           R"(", "set": {"outputs.pictures": false, "reconstruction.method": "truth"},
                              "grid": {"voxels.spacing_mm": [4, 6]}})";
  auto r = gravidaRun("cohort " + spec.string() + " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = runCommand("cd " + dir.string() + " && snakemake --cores 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::map<std::string, std::string> statuses;
  for (const char* m : { "eight-4", "eight-6" })
  {
    const fs::path build = dir / "models" / m / "build.json";
    ASSERT_TRUE(fs::exists(build)) << build;
    const auto doc = nlohmann::json::parse(slurp(build));
    for (const auto& s : doc["stages"])
    {
      statuses[m] += s["name"].get<std::string>() + ":" + s["status"].get<std::string>() + " ";
    }
    EXPECT_EQ(doc["options"]["voxels"]["spacing_mm"], m == std::string("eight-4") ? 4 : 6);
  }
  // One cache: whichever ran second found the phantom and the embedding done.
  const bool firstFour = statuses["eight-4"] == "phantom:ran embed:ran check:ran voxelize:ran ";
  EXPECT_EQ(statuses[firstFour ? "eight-6" : "eight-4"], "phantom:cached embed:cached check:cached voxelize:ran ")
    << statuses["eight-4"] << " | " << statuses["eight-6"];

  // The cohort written again leaves its unchanged scenes alone (Snakemake has nothing to do), and
  // a model whose build.json went (a failed or removed job) is rebuilt from the cache.
  const auto time = fs::last_write_time(dir / "scenes" / "eight-4.json");
  r = gravidaRun("cohort " + spec.string() + " -o " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(fs::last_write_time(dir / "scenes" / "eight-4.json"), time);
  fs::remove(dir / "models" / "eight-6" / "build.json");
  r = runCommand("cd " + dir.string() + " && snakemake --cores 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(dir / "models" / "eight-6" / "build.json"));
}
