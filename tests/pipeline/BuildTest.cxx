// `gravida build` end to end on the seeds' 13-week model (examples/models/13wa-us.json): every
// stage runs once; changing the voxel size reruns the voxelisation only; a stage that fails and a
// build killed in the middle of a stage leave the previous OUT exactly as it was, and the next
// build resumes from the cache; an OUT that is not a build's folder is refused.
#include "CliRun.h"
#include "ImageIO.h"
#include "ModelFolder.h"
#include "TestSupport.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

using namespace gravida;
using gravida::testing::gravidaRun;
using gravida::testing::runCommand;
namespace fs = std::filesystem;

namespace
{
const std::string Scene = std::string(GRAVIDA_SOURCE_DIR) + "/examples/models/13wa-us.json";

std::string slurp(const fs::path& f)
{
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string statuses(const fs::path& out)
{
  const auto doc = nlohmann::json::parse(slurp(out / "build.json"));
  std::string s;
  for (const auto& st : doc["stages"])
  {
    s += st["name"].get<std::string>() + ":" + st["status"].get<std::string>() + " ";
  }
  return s;
}

std::string build(const fs::path& out, const std::string& extra = "")
{
  return "build " + Scene + " " + extra + " -o " + out.string();
}

std::size_t count(const std::string& text, const std::string& what)
{
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
  {
    ++n;
  }
  return n;
}
} // namespace

TEST(Build, TheThirteenWeekModelCachedAtomicAndResumed)
{
  const fs::path dir = gravida::testing::scratchPath("build", "models");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "m13";

  // From an empty cache: every stage runs (with the pictures: the tests run under Xvfb).
  auto r = gravidaRun(build(out));
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_EQ(statuses(out), "phantom:ran reconstruct:ran embed:ran check:ran voxelize:ran ");
  for (const char* f : { "phantom/labels.nii.gz", "reconstruct/report.json", "embed/embed.json",
         "check/checks.json", "check/unit.png", "voxelize/labels.nii.gz", "model/body.vtp", "log.txt" })
  {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_EQ(fs::read_symlink(out / "model"), "embed");
  const WomanModel model = readModelFolder(out / "model");
  EXPECT_EQ(model.ufu.size(), 5u);
  EXPECT_NE(slurp(out / "log.txt").find("5/5 voxelize"), std::string::npos);
  EXPECT_EQ(slurp(out / "log.txt").find(".partial-"), std::string::npos); // the final paths
  const auto doc = nlohmann::json::parse(slurp(out / "build.json"));
  EXPECT_EQ(doc["options"]["voxels"]["spacing_mm"], 2);
  // OUT stands on its own: its reports name OUT's folders, not the cache's.
  const std::string embedReport = slurp(out / "embed" / "embed.json");
  EXPECT_EQ(embedReport.find(".gravida-cache"), std::string::npos);
  EXPECT_NE(embedReport.find((out / "reconstruct").string()), std::string::npos);
  EXPECT_NE(slurp(out / "voxelize" / "report.json").find((out / "embed").string()), std::string::npos);

  // The validation report: one file, its pictures inline, its checks; headless Chromium draws it
  // with every picture (the page counts the pictures it could draw once loaded).
  const std::string report = slurp(out / "report.html");
  EXPECT_NE(report.find("checks passed"), std::string::npos);
  EXPECT_NE(report.find("the uterine wall mesh is closed"), std::string::npos);
  EXPECT_NE(report.find("the unit lies inside the body"), std::string::npos);
  EXPECT_NE(report.find("crown-rump length"), std::string::npos);
  // The check stage's CGAL and overlap checks of the model, with its table of meshes.
  EXPECT_NE(report.find("no mesh crosses itself (CGAL self_intersections)"), std::string::npos);
  EXPECT_NE(report.find("no tissue inside another (unit, bones, fat)"), std::string::npos);
  EXPECT_NE(report.find("Mesh checks of the model"), std::string::npos);
  const auto checks = nlohmann::json::parse(slurp(out / "check" / "checks.json"));
  EXPECT_TRUE(checks["passed"].get<bool>()) << checks.dump(1);
  EXPECT_EQ(checks["meshes"].size(), 1 + 5 + model.skeleton.size());
  const std::size_t pictures = count(report, "<img ");
  EXPECT_GE(pictures, 5u); // embed.png, unit.png, the voxel model's three slices
  const auto dom = runCommand("chromium --headless --no-sandbox --disable-gpu --virtual-time-budget=5000 "
                              "--dump-dom file://" + (out / "report.html").string());
  ASSERT_EQ(dom.code, 0) << dom.err;
  const std::string drawn = std::to_string(pictures) + "/" + std::to_string(pictures);
  EXPECT_NE(dom.out.find("data-pictures=\"" + drawn + "\""), std::string::npos)
    << dom.out.substr(0, 400);

  // Only the voxel size changed: only the voxelisation runs.
  r = gravidaRun(build(out, "--set voxels.spacing_mm=4"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(statuses(out), "phantom:cached reconstruct:cached embed:cached check:cached voxelize:ran ");
  EXPECT_DOUBLE_EQ(readLabelMap(out / "voxelize/labels.nii.gz").geometry.spacing[0], 4.0);
  const std::string before = slurp(out / "build.json");

  // A stage that fails: a strokes file that is not JSON. OUT is as it was.
  const fs::path strokes = dir / "bad.strokes.json";
  std::ofstream(strokes) << "{ \"strokes\": [";
  r = gravidaRun(build(out, "--set voxels.spacing_mm=4 --set fat.strokes=" + strokes.string()));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("the fat stage failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad.strokes.json"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out / "build.json"), before);

  // Killed in the middle of the voxelisation: OUT is as it was; the next build resumes.
  const fs::path cache = dir / ".gravida-cache";
  r = runCommand("sh -c '" + std::string(GRAVIDA_EXE) + " -q " +
                 build(out, "--set voxels.spacing_mm=3") + " >/dev/null 2>&1 & echo $!'");
  const pid_t pid = pid_t(std::stol(r.out));
  bool caught = false;
  for (int i = 0; i < 600 && !caught; ++i)
  {
    for (const auto& e : fs::directory_iterator(cache))
    {
      const std::string name = e.path().filename().string();
      caught = caught || (name.rfind("voxelize-", 0) == 0 && name.find(".partial-") != std::string::npos);
    }
    if (!caught)
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ASSERT_TRUE(caught) << "the voxelisation never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(300)); // into the stage's work
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  for (int i = 0; i < 100 && ::kill(pid, 0) == 0; ++i)
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(20)); // reaped by init
  }
  EXPECT_EQ(slurp(out / "build.json"), before);
  EXPECT_DOUBLE_EQ(readLabelMap(out / "voxelize/labels.nii.gz").geometry.spacing[0], 4.0);
  std::size_t voxelModels = 0;
  for (const auto& e : fs::directory_iterator(cache))
  {
    const std::string name = e.path().filename().string();
    voxelModels += name.rfind("voxelize-", 0) == 0 && name.find(".partial-") == std::string::npos;
  }
  EXPECT_EQ(voxelModels, 2u); // 2 and 4 mm: the 3 mm one was stopped
  r = gravidaRun(build(out, "--set voxels.spacing_mm=3"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(statuses(out), "phantom:cached reconstruct:cached embed:cached check:cached voxelize:ran ");
  for (const auto& e : fs::directory_iterator(cache))
  {
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  }
  for (const auto& e : fs::directory_iterator(dir))
  {
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  }

  // Snakemake removes a rule's output (build.json) before it reruns the rule: the folder is still
  // known for a build's, and the build replaces it.
  fs::remove(out / "build.json");
  r = gravidaRun(build(out, "--set voxels.spacing_mm=3"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(statuses(out), "phantom:cached reconstruct:cached embed:cached check:cached voxelize:cached ");

  // An OUT that is not a build's folder is refused, and left alone.
  const fs::path mine = dir / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "keep";
  r = gravidaRun(build(mine));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is not a gravida build folder"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(mine / "notes.txt"), "keep");
}
