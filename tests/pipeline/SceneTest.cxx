// The scene format (pipeline/SceneFile.h) and the build's plan (BuildCommand.h, dry runs): every
// refusal names the file, the key and the problem; the defaults are filled in; --set reads JSON
// or strings; the stages a scene asks for; and the cache keys: a change reruns exactly the stages
// after it (the keys of the stages before it stay); the content hash against FNV-1a's published
// values; the report's checks from hand-written stage reports; the cohort's grid.
#include "BuildCommand.h"
#include "BuildReport.h"
#include "CheckCommand.h"
#include "CohortCommand.h"
#include "ContentHash.h"
#include "IOError.h"
#include "MeshIO.h"
#include "ModelFolder.h"
#include "SceneFile.h"
#include "AnalyticMeshes.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

using namespace gravida;
namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
fs::path writeScene(const std::string& name, const json& doc)
{
  const fs::path dir = gravida::testing::scratchPath("scene", "scenes");
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << doc.dump(2);
  return file;
}

json phantomScene()
{
  return { { "gravida_scene", 1 }, { "unit", { { "phantom", { { "ga_weeks", 13 }, { "modality", "us" } } } } } };
}

std::string refusal(const json& doc)
{
  try
  {
    parseScene(doc, "/tmp/s.json");
  }
  catch (const SceneError& e)
  {
    return e.what();
  }
  return "accepted";
}

/// The dry run's stages: name -> key.
std::map<std::string, std::string> plan(const fs::path& scene, const std::vector<std::string>& sets = {})
{
  BuildJob job;
  job.scene = scene;
  job.settings = sets;
  job.outputFolder = scene.parent_path() / "out";
  job.dryRun = true;
  std::ostringstream out;
  std::map<std::string, std::string> keys;
  for (const auto& s : runBuildJob(job, out).stages)
  {
    EXPECT_EQ(s.status, "run") << s.name;
    keys[s.name] = s.key;
  }
  return keys;
}
} // namespace

TEST(Scene, TheSmallestSceneGetsEveryDefault)
{
  const SceneDescription d = parseScene(phantomScene(), "/tmp/s.json");
  ASSERT_TRUE(d.phantom);
  EXPECT_EQ(d.phantom->gestationalAgeWeeks, 13);
  EXPECT_EQ(d.phantom->modality, Modality::Ultrasound);
  EXPECT_EQ(d.reconstructionMethod, "mls");
  EXPECT_EQ(d.body, "builtin");
  EXPECT_EQ(d.bodyParameters.stature, 1670);
  EXPECT_EQ(d.posture.posture, Posture::Supine);
  EXPECT_FALSE(d.fat);
  ASSERT_TRUE(d.voxels);
  EXPECT_EQ(d.voxels->spacing, 2);
  EXPECT_EQ(d.frequencies, std::vector<double>{ 64e6 });
  // The document as used says every value.
  EXPECT_EQ(d.document["voxels"]["spacing_mm"], 2);
  EXPECT_EQ(d.document["posture"]["angle_deg"], 35);
  EXPECT_EQ(d.document["unit"]["phantom"]["presentation"], "cephalic");
  EXPECT_EQ(d.document["materials"]["fat"]["young_kpa"], 3.25);
  EXPECT_TRUE(d.document["fat"].is_null());
  // Read again, the document as used gives the same document.
  EXPECT_EQ(parseScene(d.document, "/tmp/s.json").document, d.document);
}

TEST(Scene, RefusalsNameTheKeyAndTheProblem)
{
  json doc = phantomScene();
  doc["voxels"] = { { "spacin_mm", 1 } };
  std::string why = refusal(doc);
  EXPECT_NE(why.find("/tmp/s.json: voxels.spacin_mm: is not a key of voxels"), std::string::npos) << why;
  EXPECT_NE(why.find("spacing_mm"), std::string::npos) << why; // the known keys

  doc = phantomScene();
  doc["unit"]["phantom"]["ga_weeks"] = 41;
  why = refusal(doc);
  EXPECT_NE(why.find("unit.phantom.ga_weeks: 41 is outside [8, 40]"), std::string::npos) << why;

  doc = phantomScene();
  doc["posture"] = { { "name", "sitting" } };
  why = refusal(doc);
  EXPECT_NE(why.find("posture.name: 'sitting' is not one of supine, standing"), std::string::npos) << why;

  doc = phantomScene();
  doc["voxels"] = { { "spacing_mm", "2" } };
  why = refusal(doc);
  EXPECT_NE(why.find("voxels.spacing_mm: must be a number, not a string"), std::string::npos) << why;

  doc = phantomScene();
  doc["gravida_scene"] = 2;
  why = refusal(doc);
  EXPECT_NE(why.find("gravida_scene: version 2 is newer"), std::string::npos) << why;

  doc = phantomScene();
  doc.erase("gravida_scene");
  EXPECT_NE(refusal(doc).find("gravida_scene: is missing"), std::string::npos);

  doc = phantomScene();
  doc["unit"]["segmentation"] = { { "labels", "l.nii.gz" } };
  EXPECT_NE(refusal(doc).find("unit: has both a phantom and a segmentation"), std::string::npos);

  doc = { { "gravida_scene", 1 }, { "unit", { { "segmentation", { { "labels", "nowhere.nii.gz" }, { "landmarks", "l.mrk.json" } } } } } };
  why = refusal(doc);
  EXPECT_NE(why.find("unit.segmentation.labels: 'nowhere.nii.gz' does not exist"), std::string::npos) << why;

  doc = phantomScene();
  doc["fat"] = { { "settle", true } };
  EXPECT_NE(refusal(doc).find("fat.strokes: is required"), std::string::npos);

  doc = { { "gravida_scene", 1 }, { "unit", { { "phantom", { { "ga_weeks", 13 } } } } }, { "reconstruction", { { "method", "truth" } } } };
  EXPECT_EQ(refusal(doc), "accepted");

  // A file that is not JSON: the file and the problem.
  const fs::path bad = gravida::testing::scratchPath("scene", "bad.json");
  std::ofstream(bad) << "{ \"gravida_scene\": 1, ";
  try
  {
    readScene(bad);
    ADD_FAILURE() << "accepted";
  }
  catch (const SceneError& e)
  {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ": is not JSON"), std::string::npos) << e.what();
  }
}

TEST(Scene, SetReadsJsonOrStringsByDottedKeys)
{
  json doc = phantomScene();
  applySceneSetting(doc, "voxels.spacing_mm=1");
  applySceneSetting(doc, "posture.name=standing");
  applySceneSetting(doc, "frequencies_hz=[64e6,128e6]");
  applySceneSetting(doc, "voxels.formats=[\"nifti\"]");
  const SceneDescription d = parseScene(doc, "/tmp/s.json");
  EXPECT_EQ(d.voxels->spacing, 1);
  EXPECT_EQ(d.posture.posture, Posture::Standing);
  EXPECT_EQ(d.frequencies, (std::vector<double>{ 64e6, 128e6 }));
  EXPECT_EQ(d.voxels->formats, std::vector<std::string>{ "nifti" });
  applySceneSetting(doc, "voxels=null");
  EXPECT_FALSE(parseScene(doc, "/tmp/s.json").voxels);
  EXPECT_THROW(applySceneSetting(doc, "spacing"), SceneError);
  EXPECT_THROW(applySceneSetting(doc, "unit.phantom.ga_weeks.x=1"), SceneError); // 13 is no object
  EXPECT_THROW(applySceneSetting(doc, "a..b=1"), SceneError);
}

TEST(Scene, ThePlanHasTheStagesTheSceneAsksFor)
{
  const fs::path strokes = gravida::testing::scratchPath("scene", "scenes/s.strokes.json");
  fs::create_directories(strokes.parent_path());
  std::ofstream(strokes) << R"({"strokes": []})";
  const fs::path scene = writeScene("plan.json", phantomScene());
  auto names = [](const std::map<std::string, std::string>& p)
  {
    std::string s;
    for (const char* n : { "phantom", "reconstruct", "embed", "simulate", "fat", "voxelize" })
    {
      s += p.count(n) ? std::string(n) + " " : "";
    }
    return s;
  };
  EXPECT_EQ(names(plan(scene)), "phantom reconstruct embed voxelize ");
  EXPECT_EQ(names(plan(scene, { "posture.name=standing", "fat.strokes=s.strokes.json" })),
    "phantom reconstruct embed simulate fat voxelize ");
  EXPECT_EQ(names(plan(scene, { "reconstruction.method=truth", "voxels=null" })), "phantom embed ");
}

TEST(Scene, AChangeRerunsOnlyTheStagesAfterIt)
{
  const fs::path scene = writeScene("keys.json", phantomScene());
  const auto base = plan(scene, { "posture.name=standing" });
  const auto voxels = plan(scene, { "posture.name=standing", "voxels.spacing_mm=1" });
  const auto angle = plan(scene, { "posture.name=standing", "posture.angle_deg=20" });
  const auto body = plan(scene, { "posture.name=standing", "body.stature_mm=1600" });
  const auto unit = plan(scene, { "posture.name=standing", "unit.phantom.seed=2" });
  auto changed = [&](const std::map<std::string, std::string>& p)
  {
    std::string s;
    for (const char* n : { "phantom", "reconstruct", "embed", "simulate", "voxelize" })
    {
      s += p.at(n) != base.at(n) ? std::string(n) + " " : "";
    }
    return s;
  };
  EXPECT_EQ(changed(voxels), "voxelize ");
  EXPECT_EQ(changed(angle), "simulate voxelize ");
  EXPECT_EQ(changed(body), "embed simulate voxelize ");
  EXPECT_EQ(changed(unit), "phantom reconstruct embed simulate voxelize ");
  EXPECT_EQ(plan(scene, { "posture.name=standing" }), base); // the same scene, the same keys
}

TEST(Scene, TheFilesAStageReadsAreInItsKeyByTheirContents)
{
  // A segmentation: the label map and the table beside it, which the reconstruction reads.
  const fs::path dir = gravida::testing::scratchPath("scene", "segmentation");
  fs::create_directories(dir);
  std::ofstream(dir / "seg.nii.gz") << "label voxels";
  std::ofstream(dir / "labels.txt") << "1 0 0 255 1 1 1 \"uterine wall\"";
  std::ofstream(dir / "unit.mrk.json") << "{}";
  std::ofstream(dir / "image.nii.gz") << "grey values";
  const json doc = { { "gravida_scene", 1 },
    { "unit", { { "segmentation", { { "labels", "seg.nii.gz" }, { "landmarks", "unit.mrk.json" } } } } } };
  std::ofstream(dir / "seg.json") << doc.dump();
  const auto base = plan(dir / "seg.json");
  // The table beside the label map edited: the reconstruction and everything after it rerun.
  std::ofstream(dir / "labels.txt") << "1 0 0 255 1 1 1 \"placenta\"";
  const auto table = plan(dir / "seg.json");
  EXPECT_NE(table.at("reconstruct"), base.at("reconstruct"));
  EXPECT_NE(table.at("embed"), base.at("embed"));
  // The landmarks edited: the embedding onwards, not the reconstruction.
  std::ofstream(dir / "unit.mrk.json") << "{ }";
  const auto landmarks = plan(dir / "seg.json");
  EXPECT_EQ(landmarks.at("reconstruct"), table.at("reconstruct"));
  EXPECT_NE(landmarks.at("embed"), table.at("embed"));
  // The display image added and the label map's path spelled otherwise: no stage reruns.
  json other = doc;
  other["unit"]["segmentation"]["image"] = "image.nii.gz";
  other["unit"]["segmentation"]["labels"] = "./seg.nii.gz";
  std::ofstream(dir / "seg2.json") << other.dump();
  EXPECT_EQ(plan(dir / "seg2.json"), landmarks);
}

TEST(ContentHash, IsFnv1aOfTheBytesAndOfAFoldersFiles)
{
  // The published 64-bit FNV-1a test vectors (Fowler, Noll, Vo).
  EXPECT_EQ(ContentHash().hex(), "cbf29ce484222325");
  EXPECT_EQ(ContentHash().add("a").hex(), "af63dc4c8601ec8c");
  EXPECT_EQ(ContentHash().add("foobar").hex(), "85944171f73967e8");
  // A file hashes as its bytes; a folder by its files' names and bytes.
  const fs::path dir = gravida::testing::scratchPath("scene", "hashed");
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "f.txt") << "foobar";
  EXPECT_EQ(ContentHash().addFile(dir / "sub" / "f.txt").hex(), "85944171f73967e8");
  const std::string folder = ContentHash().addFile(dir).hex();
  std::ofstream(dir / "sub" / "f.txt") << "foobaz";
  EXPECT_NE(ContentHash().addFile(dir).hex(), folder);
  EXPECT_THROW(ContentHash().addFile(dir / "missing"), std::runtime_error);
}

TEST(BuildReport, ChecksComeFromTheStagesReportsAndFailuresAreNamed)
{
  // A build folder of hand-written stage reports: a closed mesh, a unit outside the body.
  const fs::path dir = gravida::testing::scratchPath("scene", "report");
  fs::create_directories(dir / "reconstruct");
  fs::create_directories(dir / "embed");
  std::ofstream(dir / "reconstruct" / "report.json") << R"({"tissues": [{"name": "placenta",
    "closed": true, "components": 1, "triangles": 100, "mesh_volume_mm3": 9000, "label_volume_mm3": 9100}]})";
  std::ofstream(dir / "embed" / "embed.json") << R"J({"checks": {"inside_body": false,
    "skin_clearance_mm": -12.5, "ufu_points_outside_body": 7, "clear_of_skeleton": true,
    "skeleton_clearance_mm": 3, "pelvic_region_fraction": 0.5,
    "abdominal_wall_mm": {"skin_to_uterus_min": -11, "skin_to_uterus_median": 20}},
    "registration": {"rms_mm": 0.5, "residuals": []}, "warnings": ["the deformed body crosses itself (2 pairs of triangles)"]})J";
  const SceneDescription scene = parseScene(phantomScene(), "/tmp/s.json");
  std::map<std::string, bool> checks;
  for (const auto& c : buildChecks(dir, scene))
  {
    checks[c.name] = c.passed;
  }
  EXPECT_TRUE(checks.at("the placenta mesh is closed"));
  EXPECT_FALSE(checks.at("the unit lies inside the body"));
  EXPECT_TRUE(checks.at("the unit is clear of the skeleton"));
  EXPECT_FALSE(checks.at("abdominal wall in front of the uterus (at least 5 mm)"));
  EXPECT_TRUE(checks.at("registration residual (RMS under 5 mm)"));
  EXPECT_FALSE(checks.at("the body does not cross itself"));
  // The page: the failures first, in red, and the summary says how many.
  writeBuildReport(dir, { { "stages", nlohmann::json::array() } }, scene);
  std::ifstream in(dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("3 of 6 checks failed"), std::string::npos);
  EXPECT_LT(html.find("FAILED"), html.find("passed</td>"));
}

TEST(CheckStage, OverlapsAndPartsOutsideTheBodyAreFoundAndTheReportSaysSo)
{
  // A model of balls whose overlaps are known: placenta (r 10 at 0) and fluid (r 10 at x = 15)
  // overlap by 5 mm; a bone inside the body (r 100) and one sticking out of it by 5 mm.
  using gravida::testing::sphereAt;
  WomanModel m;
  m.body = sphereAt({ 0, 0, 0 }, 100, 4);
  m.ufu = { { "placenta", sphereAt({ 0, 0, 0 }, 10, 3) }, { "amniotic fluid", sphereAt({ 15, 0, 0 }, 10, 3) } };
  m.skeleton = { { "sacrum", sphereAt({ 0, 60, 0 }, 20, 3) }, { "left femur", sphereAt({ 0, 0, 95 }, 10, 3) } };
  const fs::path dir = gravida::testing::scratchPath("scene", "checked");
  fs::remove_all(dir);
  writeModelFolder(dir / "model", m);
  std::ostringstream log;
  CheckJob job;
  job.modelFolder = dir / "model";
  job.outputFolder = dir / "check";
  job.render = false;
  const nlohmann::json doc = runCheckJob(job, log);
  EXPECT_FALSE(doc["passed"].get<bool>());
  EXPECT_EQ(doc["meshes_failed"].get<int>(), 0) << log.str();
  std::map<std::string, double> deepest;
  for (const auto& o : doc["overlaps"])
  {
    deepest[o["mesh"].get<std::string>() + (o["rule"] == "inside" ? " outside " : " in ") + o["other"].get<std::string>()] =
      o["deepest_mm"].get<double>();
  }
  ASSERT_EQ(deepest.size(), 3u) << doc["overlaps"].dump();
  EXPECT_NEAR(deepest.at("amniotic fluid in placenta"), 5.0, 0.3); // the fluid's point (5, 0, 0)
  EXPECT_NEAR(deepest.at("placenta in amniotic fluid"), 5.0, 0.3);
  EXPECT_NEAR(deepest.at("bone left femur outside the body"), 5.0, 0.3);
  EXPECT_TRUE(fs::exists(dir / "check" / "checks.json"));
  // The report: these as failed checks, the meshes' own as passed.
  const SceneDescription scene = parseScene(phantomScene(), "/tmp/s.json");
  std::map<std::string, ReportCheck> checks;
  for (const auto& c : buildChecks(dir, scene))
  {
    checks[c.name] = c;
  }
  EXPECT_TRUE(checks.at("every mesh of the model is closed, manifold and oriented outward").passed);
  EXPECT_TRUE(checks.at("no mesh crosses itself (CGAL self_intersections)").passed);
  EXPECT_FALSE(checks.at("no tissue inside another (unit, bones, fat)").passed);
  EXPECT_NE(checks.at("no tissue inside another (unit, bones, fat)").detail.find("amniotic fluid inside placenta"),
    std::string::npos);
  EXPECT_FALSE(checks.at("every part of the model inside the body").passed);
  EXPECT_NE(checks.at("every part of the model inside the body").detail.find("bone left femur outside the body"),
    std::string::npos);
  // Bad input: no model there, nothing written.
  job.modelFolder = dir / "missing";
  job.outputFolder = dir / "check-missing";
  EXPECT_THROW(runCheckJob(job, log), IOError);
  EXPECT_FALSE(fs::exists(dir / "check-missing"));
  // A bone turned inside out fails its own check and is still tested against, turned outward.
  flipOrientation(m.skeleton[0].mesh);
  writeModelFolder(dir / "inward", m);
  job.modelFolder = dir / "inward";
  job.outputFolder = dir / "check-inward";
  const nlohmann::json inward = runCheckJob(job, log);
  EXPECT_EQ(inward["meshes_failed"].get<int>(), 1);
  for (const auto& mesh : inward["meshes"])
  {
    EXPECT_EQ(mesh["oriented_outward"].get<bool>(), mesh["name"] != "bone sacrum") << mesh["name"];
  }
  EXPECT_EQ(inward["overlaps"].size(), 3u) << inward["overlaps"].dump();
  EXPECT_EQ(inward["meshes"][4]["file"], "skeleton/sacrum.vtp");
  // A folder of meshes and no body (a reconstruction): its meshes as the unit's tissues, each
  // apart from the others; the same overlap of 5 mm found, no body to be inside.
  fs::create_directories(dir / "meshes");
  writeMesh(dir / "meshes" / "placenta.vtp", m.ufu[0].mesh);
  writeMesh(dir / "meshes" / "Amniotic_fluid.vtp", m.ufu[1].mesh);
  job.modelFolder = dir / "meshes";
  job.outputFolder = dir / "check-meshes";
  const nlohmann::json folder = runCheckJob(job, log);
  ASSERT_EQ(folder["meshes"].size(), 2u);
  EXPECT_EQ(folder["meshes"][0]["file"], "Amniotic_fluid.vtp");
  EXPECT_EQ(folder["meshes"][0]["name"], "Amniotic fluid");
  EXPECT_EQ(folder["meshes_failed"].get<int>(), 0);
  EXPECT_EQ(folder["pairs_checked"].get<int>(), 2);
  ASSERT_EQ(folder["overlaps"].size(), 2u) << folder["overlaps"].dump();
  for (const auto& o : folder["overlaps"])
  {
    EXPECT_EQ(o["rule"], "apart");
    EXPECT_NEAR(o["deepest_mm"].get<double>(), 5.0, 0.3);
  }
  EXPECT_FALSE(folder["passed"].get<bool>());
  // Apart, they pass.
  writeMesh(dir / "meshes" / "Amniotic_fluid.vtp", sphereAt({ 25, 0, 0 }, 10, 3));
  job.outputFolder = dir / "check-meshes-apart";
  EXPECT_TRUE(runCheckJob(job, log)["passed"].get<bool>()) << log.str();
}

TEST(Cohort, TheGridExpandsFirstKeySlowestAndNothingIsWrittenForABadVariant)
{
  const fs::path base = writeScene("cohort-base.json", phantomScene());
  const fs::path spec = base.parent_path() / "grid.cohort.json";
  std::ofstream(spec) << R"({"gravida_cohort": 1, "name": "g", "base": "cohort-base.json",
    "grid": {"unit.phantom.ga_weeks": [10, 13], "posture.name": ["supine", "standing"]}})";
  const fs::path dir = base.parent_path() / "cohort-out";
  fs::remove_all(dir);
  std::ostringstream log;
  CohortJob job{ spec, dir, "/usr/bin/true" };
  const auto variants = runCohortJob(job, log);
  std::vector<std::string> names;
  for (const auto& v : variants)
  {
    names.push_back(v.name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{ "g-10wa-supine", "g-10wa-standing", "g-13wa-supine", "g-13wa-standing" }));
  EXPECT_EQ(readScene(dir / "scenes" / "g-13wa-standing.json").posture.posture, Posture::Standing);
  std::ofstream(spec) << R"({"gravida_cohort": 1, "base": "cohort-base.json", "grid": {"voxels.spacing_mm": [2, 50]}})";
  const fs::path bad = base.parent_path() / "cohort-bad";
  fs::remove_all(bad);
  EXPECT_THROW(runCohortJob({ spec, bad, "" }, log), SceneError);
  EXPECT_FALSE(fs::exists(bad));
}
