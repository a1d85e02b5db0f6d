// The command line end to end: exit codes, error text, the phantom's files read back by plain ITK
// and by Gravida's own readers. Covers pipeline/InfoCommand, PhantomCommand, ConvertCommand,
// ReconstructCommand, SnapshotCommand and MeshRender through the `gravida` program.
#include <itkImage.h>
#include <itkImageFileReader.h>

#include "ImageIO.h"
#include "LabelTableIO.h"
#include "LandmarkIO.h"
#include "MeshIO.h"

#include "CliRun.h"
#include "TestSupport.h"
#include "TwoBlocks.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace gravida;
using gravida::testing::CliRun;
using gravida::testing::gravidaRun;

namespace
{
fs::path scratch(const std::string& name)
{
  return gravida::testing::scratchPath("cli", name);
}

// An image of whole numbers 1-200 independent from voxel to voxel: a T1's grey values, not labels.
LabelMap greyLevels(const ImageGeometry& g, unsigned seed)
{
  LabelMap grey(g, 0);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(1, 200);
  for (auto& v : grey.data)
  {
    v = static_cast<LabelValue>(level(rng));
  }
  return grey;
}
} // namespace

TEST(Cli, InfoOnEveryBadFileFailsWithTheFileNamed)
{
  const fs::path bad = fs::path(GRAVIDA_TEST_DATA) / "bad";
  for (const auto& e : fs::directory_iterator(bad))
  {
    const std::string name = e.path().filename().string();
    if (name == "README.md" || name == "make-corpus.sh" || name == "fractional_labels.nrrd")
    {
      continue; // fractional values are a valid intensity image for `info`
    }
    const CliRun r = gravidaRun("info " + e.path().string());
    EXPECT_EQ(r.code, 1) << name;
    EXPECT_EQ(r.err.rfind("gravida: error: " + e.path().string() + ": ", 0), 0u) << name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << name << " printed a partial report";
  }
}

TEST(Cli, InfoTellsAnImageFromALabelMapAndNamesLabelsAsReconstructDoes)
{
  // Whole numbers that change from voxel to voxel: an image (its intensities, and why), as the
  // workstation reads it and reconstruct refuses it; a map beside its FILE.nii.txt (MRIcron's
  // atlases): the names from there, as reconstruct names its meshes.
  ImageGeometry g;
  g.size = { 24, 20, 10 };
  const LabelMap grey = greyLevels(g, 3);
  const fs::path greyFile = scratch("info-grey.nii.gz");
  writeLabelMap(greyFile, grey);
  const CliRun image = gravidaRun("info " + greyFile.string());
  ASSERT_EQ(image.code, 0) << image.err;
  EXPECT_NE(image.out.find("intensities"), std::string::npos) << image.out;
  EXPECT_NE(image.out.find("looks like an intensity image"), std::string::npos) << image.out;
  EXPECT_EQ(image.out.find("present"), std::string::npos) << image.out;
  // A CT in signed Hounsfield units (whole numbers below 0): its intensities too, not "not a label".
  const fs::path ct = scratch("info-ct.nrrd");
  {
    std::ofstream f(ct, std::ios::binary);
    f << "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nspacings: 1 1 2\nencoding: raw\nendian: little\n\n";
    for (int i = 0; i < 24; ++i)
    {
      const std::int16_t hu = static_cast<std::int16_t>(i < 12 ? -1000 : 40);
      f.write(reinterpret_cast<const char*>(&hu), sizeof hu);
    }
  }
  const CliRun hounsfield = gravidaRun("info " + ct.string());
  ASSERT_EQ(hounsfield.code, 0) << hounsfield.err;
  EXPECT_NE(hounsfield.out.find("-1000 .. 40, mean -480"), std::string::npos) << hounsfield.out;
  // A segmentation written as float (whole numbers 0, 2, 7): a label map, as reconstruct reads
  // it; the same with a fraction among them: an image.
  for (const float other : { 7.0f, 7.5f })
  {
    const fs::path floats = scratch(other == 7.0f ? "info-float-labels.nrrd" : "info-float-image.nrrd");
    {
      std::ofstream f(floats, std::ios::binary);
      f << "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nspacings: 1 1 2\nencoding: raw\nendian: little\n\n";
      for (int i = 0; i < 24; ++i)
      {
        const float v = i < 8 ? 0.0f : i < 16 ? 2.0f : other;
        f.write(reinterpret_cast<const char*>(&v), sizeof v);
      }
    }
    const CliRun r = gravidaRun("info " + floats.string());
    ASSERT_EQ(r.code, 0) << r.err;
    if (other == 7.0f)
    {
      EXPECT_NE(r.out.find("2 present"), std::string::npos) << r.out;
      EXPECT_EQ(r.out.find("intensities"), std::string::npos) << r.out;
    }
    else
    {
      EXPECT_NE(r.out.find("intensities     0 .. 7.5"), std::string::npos) << r.out;
      EXPECT_EQ(r.out.find("present"), std::string::npos) << r.out;
    }
  }
  const fs::path dir = scratch("info-atlas");
  fs::remove_all(dir);
  fs::create_directories(dir);
  LabelMap atlas(g, 0);
  for (int i = 2; i < 10; ++i)
    atlas.at(i, 5, 5) = 3;
  writeLabelMap(dir / "atlas.nii.gz", atlas);
  const CliRun bare = gravidaRun("info " + (dir / "atlas.nii.gz").string());
  ASSERT_EQ(bare.code, 0) << bare.err;
  EXPECT_NE(bare.out.find("names from Gravida's tissue table"), std::string::npos) << bare.out;
  EXPECT_NE(bare.out.find("warning         no label table for atlas.nii.gz"), std::string::npos) << bare.out;
  std::ofstream(dir / "atlas.nii.txt") << "3 Genu_of_corpus_callosum\n";
  const CliRun named = gravidaRun("info " + (dir / "atlas.nii.gz").string());
  ASSERT_EQ(named.code, 0) << named.err;
  EXPECT_NE(named.out.find("names from " + (dir / "atlas.nii.txt").string()), std::string::npos) << named.out;
  EXPECT_NE(named.out.find("Genu of corpus callosum"), std::string::npos) << named.out;
  EXPECT_EQ(named.out.find("no label table"), std::string::npos) << named.out;
}

TEST(Cli, InfoOnAFolderSaysWhatItHolds)
{
  // A reconstruct folder: its kind, its files by kind and its tissues from report.json (it was
  // "holds no DICOM series" after ITK's warning); an empty folder: that sentence alone.
  const LabelMap map = gravida::testing::twoBlocks(6, 9);
  const fs::path mapFile = scratch("info-folder-map.nrrd"), out = scratch("info-folder");
  writeLabelMap(mapFile, map);
  fs::remove_all(out);
  ASSERT_EQ(gravidaRun("reconstruct " + mapFile.string() + " --method slicer -o " + out.string()).code, 0);
  const CliRun r = gravidaRun("info " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("folder: gravida reconstruct output (report.json)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("meshes          2: fetal_body.vtp spine.vtp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("other files     1: report.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("method          slicer"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fetal body"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 0.24  spine"), std::string::npos) << r.out; // its labels: 5 x 8 x 6 voxels of 1 mm
  EXPECT_EQ(r.err.find("No Series"), std::string::npos) << r.err;
  const fs::path empty = scratch("info-empty-folder");
  fs::remove_all(empty);
  fs::create_directories(empty);
  const CliRun e = gravidaRun("info " + empty.string());
  EXPECT_EQ(e.code, 1);
  EXPECT_NE(e.err.find("holds no DICOM series"), std::string::npos) << e.err;
  EXPECT_EQ(e.err.find("No Series were found"), std::string::npos) << e.err;
}

TEST(Cli, UsageErrorsExitNonZero)
{
  EXPECT_NE(gravidaRun("").code, 0);
  EXPECT_NE(gravidaRun("phantom --ga 50 -o " + scratch("never").string()).code, 0);
  EXPECT_FALSE(fs::exists(scratch("never")));
  EXPECT_NE(gravidaRun("phantom --ga 20 --modality ct -o " + scratch("never").string()).code, 0);
  EXPECT_EQ(gravidaRun("--version").code, 0);
}

TEST(Cli, UltrasoundPhantomIsReadableByItkAndGravida)
{
  const fs::path out = scratch("us12");
  const CliRun r = gravidaRun("phantom --ga 12 --modality us -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : { "labels.nii.gz", "image.nii.gz", "labels.txt", "landmarks.mrk.json", "phantom.json" })
  {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // Plain ITK reads the label map with 0.6 mm spacing.
  using Image = itk::Image<unsigned char, 3>;
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetFileName((out / "labels.nii.gz").string());
  reader->Update();
  for (int d = 0; d < 3; ++d)
  {
    EXPECT_NEAR(reader->GetOutput()->GetSpacing()[d], 0.6, 1e-6);
  }
  const LabelMap labels = readLabelMap(out / "labels.nii.gz");
  const LabelTable table = readLabelTable(out / "labels.txt");
  for (const auto& [value, count] : labelHistogram(labels))
  {
    EXPECT_NE(table.find(value), nullptr) << "label " << value << " has no name";
    (void)count;
  }
  for (const char* t : { "amniotic fluid", "fetal body", "placenta", "endometrium", "uterine wall" })
  {
    EXPECT_NE(table.findByName(t), nullptr) << t;
    const fs::path mesh = out / "truth" / (std::string(t) + ".vtp");
    fs::path file = mesh;
    std::string s = file.filename().string();
    std::replace(s.begin(), s.end(), ' ', '_');
    file.replace_filename(s);
    ASSERT_TRUE(fs::exists(file)) << file;
    const MeshProperties p = computeMeshProperties(readMesh(file));
    EXPECT_TRUE(p.closed) << t;
    EXPECT_GT(p.signedVolume, 0) << t;
  }
  EXPECT_EQ(readLandmarks(out / "landmarks.mrk.json").size(), 3u);
  const IntensityImage image = readIntensityImage(out / "image.nii.gz");
  EXPECT_TRUE(image.geometry.sameGrid(labels.geometry));
  // `info` names the labels from the labels.txt beside the map.
  const CliRun info = gravidaRun("info " + (out / "labels.nii.gz").string());
  EXPECT_EQ(info.code, 0);
  EXPECT_NE(info.out.find("amniotic fluid"), std::string::npos) << info.out;
}

TEST(Cli, MriPhantomHasTheSeedTissuesAndResolution)
{
  const fs::path out = scratch("mri32");
  const CliRun r = gravidaRun("phantom --ga 32 --modality mri --no-truth -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const ImageInfo info = readImageInfo(out / "labels.nii.gz");
  EXPECT_NEAR(info.geometry.spacing[0], 1.0, 1e-6);
  EXPECT_NEAR(info.geometry.spacing[1], 1.0, 1e-6);
  EXPECT_NEAR(info.geometry.spacing[2], 4.0, 1e-6);
  const LabelTable table = readLabelTable(out / "labels.txt");
  for (const char* t : { "maternal tissue", "uterine wall", "placenta", "amniotic fluid", "umbilical cord",
         "fetal body", "fetal brain", "cerebrospinal fluid", "spine", "eyes", "lungs", "heart", "stomach",
         "urinary bladder" })
  {
    EXPECT_NE(table.findByName(t), nullptr) << t;
  }
}

TEST(Cli, ConvertKeepsSegmentNames)
{
  const fs::path out = scratch("us8");
  ASSERT_EQ(gravidaRun("phantom --ga 8 --modality us --no-truth -o " + out.string()).code, 0);
  const fs::path seg = scratch("labels.seg.nrrd");
  ASSERT_EQ(gravidaRun("convert " + (out / "labels.nii.gz").string() + " " + seg.string() + " --labels " +
              (out / "labels.txt").string())
              .code,
    0);
  LabelTable segments;
  const LabelMap a = readLabelMap(out / "labels.nii.gz");
  const LabelMap b = readLabelMap(seg, &segments);
  EXPECT_EQ(a.data, b.data);
  EXPECT_TRUE(a.geometry.sameGrid(b.geometry));
  EXPECT_EQ(segments.find(4)->name, "amniotic fluid");
  // An atlas with MRIcron's FILE.nii.txt beside it: the segments take those names (they took
  // Gravida's fetal tissues'), and a value the table does not name its distinct colour (black).
  const fs::path dir = scratch("convert-atlas");
  fs::remove_all(dir);
  fs::create_directories(dir);
  ImageGeometry g;
  g.size = { 8, 8, 8 };
  LabelMap atlas(g, 0);
  for (int i = 0; i < 8; ++i)
  {
    atlas.at(i, 2, 2) = 3;
    atlas.at(i, 5, 5) = 40;
  }
  writeLabelMap(dir / "atlas.nii.gz", atlas);
  std::ofstream(dir / "atlas.nii.txt") << "3\tGenu_of_corpus_callosum\n";
  const fs::path atlasSeg = scratch("atlas.seg.nrrd");
  const CliRun c = gravidaRun("convert " + (dir / "atlas.nii.gz").string() + " " + atlasSeg.string());
  ASSERT_EQ(c.code, 0) << c.err;
  LabelTable atlasSegments;
  EXPECT_EQ(readLabelMap(atlasSeg, &atlasSegments).data, atlas.data);
  ASSERT_NE(atlasSegments.find(3), nullptr);
  EXPECT_EQ(atlasSegments.find(3)->name, "Genu of corpus callosum");
  ASSERT_NE(atlasSegments.find(40), nullptr);
  EXPECT_EQ(atlasSegments.find(40)->name, "label 40");
  EXPECT_EQ(atlasSegments.find(40)->rgb, distinctColour(40));
  EXPECT_TRUE(c.err.empty()) << c.err;
  // Without the table: every label "label N" (40 is none of Gravida's tissues), and a warning.
  fs::remove(dir / "atlas.nii.txt");
  const CliRun bare = gravidaRun("convert " + (dir / "atlas.nii.gz").string() + " " + atlasSeg.string());
  ASSERT_EQ(bare.code, 0) << bare.err;
  EXPECT_NE(bare.err.find("warning: no label table for atlas.nii.gz"), std::string::npos) << bare.err;
  LabelTable bareSegments;
  readLabelMap(atlasSeg, &bareSegments);
  EXPECT_EQ(bareSegments.find(3)->name, "label 3");
  // Converting a bad file writes nothing.
  const fs::path never = scratch("never.nii.gz");
  EXPECT_EQ(gravidaRun("convert " + (fs::path(GRAVIDA_TEST_DATA) / "bad" / "truncated.nii.gz").string() + " " + never.string()).code, 1);
  EXPECT_FALSE(fs::exists(never));
}

TEST(Cli, ReconstructWritesClosedMeshesAndAReport)
{
  const fs::path ph = scratch("us8r");
  ASSERT_EQ(gravidaRun("phantom --ga 8 --modality us --no-truth -o " + ph.string()).code, 0);
  for (const std::string method : { "mls", "poisson" })
  {
    // Closed meshes, and a report that says which method made each one and why.
    const fs::path out = scratch("recon8" + method);
    const CliRun r = gravidaRun("reconstruct " + (ph / "labels.nii.gz").string() +
                                " --only 6 placenta --method " + method + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : { "fetal_body.vtp", "placenta.vtp" })
    {
      const MeshProperties p = computeMeshProperties(readMesh(out / f));
      EXPECT_TRUE(p.closed) << method << " " << f;
      EXPECT_GT(p.signedVolume, 0) << method << " " << f;
    }
    const auto report = nlohmann::json::parse(std::ifstream(out / "report.json"));
    EXPECT_EQ(report["method"], method);
    EXPECT_EQ(report["fit"], "sphere");
    // The phantom's labels.txt beside its map names the labels: nothing to warn of.
    EXPECT_TRUE(report["warnings"].empty()) << report["warnings"];
    ASSERT_EQ(report["tissues"].size(), 2u);
    for (const auto& t : report["tissues"])
    {
      EXPECT_EQ(t["method"], method);
      EXPECT_EQ(t["method_reason"], "requested");
      EXPECT_TRUE(t["closed"].get<bool>());
    }
  }
  // The paper's planar fit, on request.
  const fs::path planar = scratch("recon8plane");
  const CliRun rp = gravidaRun("reconstruct " + (ph / "labels.nii.gz").string() + " --only 6 --fit plane -o " + planar.string());
  ASSERT_EQ(rp.code, 0) << rp.err;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(planar / "report.json"))["fit"], "plane");
  EXPECT_TRUE(computeMeshProperties(readMesh(planar / "fetal_body.vtp")).closed);
  // The faster filtering (docs/reconstruction.md): one Plane Fit pass, the raw normals kept; said
  // in the report.
  const fs::path lean = scratch("recon8lean");
  const CliRun rl = gravidaRun("reconstruct " + (ph / "labels.nii.gz").string() +
                               " --only 6 --outlier-iterations 1 --no-normals-after-outliers "
                               "--no-normals-after-smoothing -o " + lean.string());
  ASSERT_EQ(rl.code, 0) << rl.err;
  const auto leanReport = nlohmann::json::parse(std::ifstream(lean / "report.json"));
  EXPECT_EQ(leanReport["outlier_iterations"], 1);
  EXPECT_FALSE(leanReport["normals_after_outliers"].get<bool>());
  EXPECT_FALSE(leanReport["normals_after_smoothing"].get<bool>());
  EXPECT_TRUE(computeMeshProperties(readMesh(lean / "fetal_body.vtp")).closed);
  const CliRun negative = gravidaRun("reconstruct " + (ph / "labels.nii.gz").string() +
                                     " --outlier-iterations -1 -o " + scratch("never").string());
  EXPECT_EQ(negative.code, 1);
  EXPECT_NE(negative.err.find("must not be negative"), std::string::npos) << negative.err;
  EXPECT_FALSE(fs::exists(scratch("never")));
  // Bad parameters: an error naming the problem and nothing written.
  const CliRun bad = gravidaRun("reconstruct " + (ph / "labels.nii.gz").string() + " --support 0.1 -o " + scratch("never").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("smaller than the voxel size"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(scratch("never")));
  const CliRun unknown = gravidaRun("reconstruct " + (ph / "labels.nii.gz").string() + " --only nosuchtissue -o " + scratch("never").string());
  EXPECT_EQ(unknown.code, 1);
  EXPECT_NE(unknown.err.find("no label is named 'nosuchtissue'"), std::string::npos) << unknown.err;
}

// Label maps a user may bring that say less than a surface needs: a clear error or a reported
// warning, never a crash, and no partial output folder.
TEST(Cli, ReconstructReportsHardLabelMaps)
{
  ImageGeometry g;
  g.spacing = Eigen::Vector3d(1, 1, 4);
  g.size = { 20 * 8 + 2, 15 * 8 + 2, 7 };
  // Empty: an error naming the file, nothing written.
  const fs::path emptyMap = scratch("empty-labels.nrrd");
  writeLabelMap(emptyMap, LabelMap(g, 0));
  const fs::path never = scratch("recon-empty");
  fs::remove_all(never);
  const CliRun empty = gravidaRun("reconstruct " + emptyMap.string() + " -o " + never.string());
  EXPECT_EQ(empty.code, 1);
  EXPECT_NE(empty.err.find("holds no label but the background"), std::string::npos) << empty.err;
  EXPECT_FALSE(fs::exists(never));
  // An intensity image of whole numbers given for the labels (a T1's grey values, independent
  // from voxel to voxel here): an error that says so, not 200 tissues meshed one by one.
  const LabelMap grey = greyLevels(g, 7);
  const fs::path greyMap = scratch("t1-grey.nrrd");
  writeLabelMap(greyMap, grey);
  const CliRun image = gravidaRun("reconstruct " + greyMap.string() + " -o " + never.string());
  EXPECT_EQ(image.code, 1);
  EXPECT_NE(image.err.find("t1-grey.nrrd: looks like an intensity image, not a label map"), std::string::npos)
    << image.err;
  EXPECT_FALSE(fs::exists(never));
  // The same with the real ch2 T1 of mricron-data (249 values, unsigned char).
  const fs::path ch2 = "/usr/share/mricron/templates/ch2.nii.gz";
  if (fs::exists(ch2))
  {
    const CliRun t1 = gravidaRun("reconstruct " + ch2.string() + " -o " + never.string());
    EXPECT_EQ(t1.code, 1);
    EXPECT_NE(t1.err.find("looks like an intensity image"), std::string::npos) << t1.err;
    EXPECT_FALSE(fs::exists(never));
  }
  // 300 labels (blocks of 6 x 6 x 3 voxels), the first one on the image border, none of them
  // above 20 in the default table: every one reconstructed, with the warnings in the report.
  LabelMap many(g, 0);
  for (int b = 0; b < 300; ++b)
    for (int k = 2; k < 5; ++k)
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i)
          many.at((b ? 2 : 0) + 8 * (b % 20) + i, 2 + 8 * (b / 20) + j, k) = static_cast<LabelValue>(b + 1);
  const fs::path manyMap = scratch("many-labels.nrrd");
  writeLabelMap(manyMap, many);
  const fs::path out = scratch("recon-many");
  fs::remove_all(out);
  const CliRun r = gravidaRun("reconstruct " + manyMap.string() + " --method slicer -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(std::ifstream(out / "report.json"));
  ASSERT_EQ(report["tissues"].size(), 300u);
  // Two warnings of the whole map: more labels than a voxel model holds, and no label table of
  // its own; its values go beyond Gravida's tissues (label 16 is none), so every label is named
  // "label N", and said once for the map, not once per label.
  ASSERT_EQ(report["warnings"].size(), 2u);
  EXPECT_NE(report["warnings"][0].get<std::string>().find("more than the 255"), std::string::npos);
  EXPECT_NE(report["warnings"][1].get<std::string>().find("no label table for many-labels.nrrd"), std::string::npos)
    << report["warnings"][1];
  EXPECT_NE(report["warnings"][1].get<std::string>().find("its label 16 is none of Gravida's tissues"),
    std::string::npos)
    << report["warnings"][1];
  EXPECT_EQ(report["tissues"][5]["name"], "label 6"); // not "fetal body"
  EXPECT_EQ(report["tissues"][5]["file"], "label_6.vtp");
  EXPECT_TRUE(report["label_table"].is_null());
  EXPECT_FALSE(fs::exists(out / "labels.txt"));
  EXPECT_NE(r.out.find("warning: no label table for many-labels.nrrd"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("is not in the label table"), std::string::npos) << r.out; // said once
  auto warned = [](const nlohmann::json& t, const std::string& what)
  {
    for (const auto& w : t["warnings"])
      if (w.get<std::string>().find(what) != std::string::npos)
        return true;
    return false;
  };
  const auto& first = report["tissues"][0];
  EXPECT_EQ(first["label"], 1);
  EXPECT_TRUE(warned(first, "touches the image border"));
  const auto& last = report["tissues"][299];
  EXPECT_EQ(last["label"], 300);
  EXPECT_FALSE(warned(last, "is not in the label table"));
  EXPECT_FALSE(warned(last, "touches the image border"));
  EXPECT_TRUE(fs::exists(out / last["file"].get<std::string>()));
  // A name spelt in part: the error offers the labels whose names hold its words; no folder.
  const fs::path neverOut = scratch("recon-never");
  fs::remove_all(neverOut);
  std::ofstream(scratch("many-labels-named.txt")) << "1 Anterior_corona_radiata_R\n2 Anterior_corona_radiata_L\n3 Genu\n";
  const CliRun partly = gravidaRun("reconstruct " + manyMap.string() + " --labels " +
    scratch("many-labels-named.txt").string() + " --only 'corona R' --method slicer -o " + neverOut.string());
  EXPECT_EQ(partly.code, 1);
  EXPECT_NE(partly.err.find("no label is named 'corona R' in the label table many-labels-named.txt; labels whose "
                            "names hold those words: 1 'Anterior corona radiata R'"),
    std::string::npos)
    << partly.err;
  EXPECT_FALSE(fs::exists(neverOut));
  // A table given that misses a label: that label's own warning.
  const fs::path partial = scratch("many-labels-partial.txt");
  std::ofstream(partial) << "1 first\n";
  const fs::path outPartial = scratch("recon-many-partial");
  fs::remove_all(outPartial);
  const CliRun rp = gravidaRun("reconstruct " + manyMap.string() + " --labels " + partial.string() +
    " --only 1 300 --method slicer -o " + outPartial.string());
  ASSERT_EQ(rp.code, 0) << rp.err;
  EXPECT_NE(rp.out.find("warning: label 300 is not in the label table"), std::string::npos) << rp.out;
  const auto reportPartial = nlohmann::json::parse(std::ifstream(outPartial / "report.json"));
  ASSERT_EQ(reportPartial["tissues"].size(), 2u);
  EXPECT_EQ(reportPartial["tissues"][0]["name"], "first");
  EXPECT_FALSE(warned(reportPartial["tissues"][0], "is not in the label table"));
  EXPECT_TRUE(warned(reportPartial["tissues"][1], "label 300 is not in the label table: named 'label 300'"))
    << reportPartial["tissues"][1]["warnings"];
  // No staging folder is left beside the output.
  for (const auto& e : fs::directory_iterator(out.parent_path()))
  {
    EXPECT_EQ(e.path().filename().string().find(".recon-many.partial"), std::string::npos);
  }
}

TEST(Cli, SnapshotWritesAPictureAtTrueAspect)
{
  // SnapshotCommand: a coronal slice of 1 x 1 x 4 mm voxels is as tall in pixels as in mm.
  const fs::path ph = scratch("snap");
  ASSERT_EQ(gravidaRun("phantom --ga 30 --modality mri --no-truth -o " + ph.string()).code, 0);
  const fs::path png = scratch("coronal.png");
  const CliRun r = gravidaRun("snapshot --image " + (ph / "image.nii.gz").string() + " --labels " +
    (ph / "labels.nii.gz").string() + " --plane coronal -o " + png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.string().c_str());
  reader->Update();
  const ImageInfo info = readImageInfo(ph / "labels.nii.gz");
  int dims[3];
  reader->GetOutput()->GetDimensions(dims);
  EXPECT_EQ(dims[0], info.geometry.size[0]);
  EXPECT_EQ(dims[1], 4 * info.geometry.size[2]);
  EXPECT_NE(gravidaRun("snapshot --labels " + (ph / "labels.nii.gz").string() + " --index 100000 -o " + png.string()).code, 0);
  // Labels on another grid of the same space (half as many voxels, twice as large): taken onto
  // the image's, the picture is the image's size.
  const LabelMap fine = readLabelMap(ph / "labels.nii.gz");
  ImageGeometry coarse = fine.geometry;
  for (int d = 0; d < 3; ++d)
  {
    coarse.size[d] = (fine.geometry.size[d] + 1) / 2;
    coarse.spacing[d] *= 2;
  }
  LabelMap half(coarse, 0);
  for (int k = 0; k < coarse.size[2]; ++k)
    for (int j = 0; j < coarse.size[1]; ++j)
      for (int i = 0; i < coarse.size[0]; ++i)
        half.at(i, j, k) = fine.at(std::min(2 * i, fine.geometry.size[0] - 1),
          std::min(2 * j, fine.geometry.size[1] - 1), std::min(2 * k, fine.geometry.size[2] - 1));
  const fs::path halfMap = scratch("half-labels.nii.gz");
  writeLabelMap(halfMap, half);
  const fs::path png2 = scratch("coronal-half.png");
  const CliRun r2 = gravidaRun("snapshot --image " + (ph / "image.nii.gz").string() + " --labels " +
    halfMap.string() + " --plane coronal -o " + png2.string());
  ASSERT_EQ(r2.code, 0) << r2.err;
  reader->SetFileName(png2.string().c_str());
  reader->Update();
  reader->GetOutput()->GetDimensions(dims);
  EXPECT_EQ(dims[0], info.geometry.size[0]);
  EXPECT_EQ(dims[1], 4 * info.geometry.size[2]);
  // An image of whole numbers given as the labels (the T1 twice): refused, no picture.
  const fs::path grey = scratch("snap-grey.nrrd"), never = scratch("never.png");
  ImageGeometry small;
  small.size = { 20, 20, 10 };
  writeLabelMap(grey, greyLevels(small, 9));
  fs::remove(never);
  const CliRun swapped = gravidaRun("snapshot --labels " + grey.string() + " -o " + never.string());
  EXPECT_EQ(swapped.code, 1);
  EXPECT_NE(swapped.err.find("looks like an intensity image"), std::string::npos) << swapped.err;
  EXPECT_FALSE(fs::exists(never));
  // A map without a table, numbered beyond Gravida's tissues: each label in its own distinct
  // colour (they were all magenta), the colour the workstation gives it.
  LabelMap atlas(small, 0);
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i)
      atlas.at(i, j, 5) = static_cast<LabelValue>(i < 10 ? 30 : 31);
  const fs::path atlasFile = scratch("snap-atlas.nrrd"), atlasPng = scratch("snap-atlas.png");
  writeLabelMap(atlasFile, atlas);
  const CliRun a = gravidaRun("snapshot --labels " + atlasFile.string() + " --index 5 -o " + atlasPng.string());
  ASSERT_EQ(a.code, 0) << a.err;
  reader->SetFileName(atlasPng.string().c_str());
  reader->Update();
  vtkImageData* pic = reader->GetOutput();
  for (const auto& [x, value] : { std::pair<int, LabelValue>{ 4, 30 }, { 15, 31 } })
  {
    const std::array<int, 3> want = distinctColour(value);
    for (int c = 0; c < 3; ++c)
    {
      // The middle row of the picture, inside the label (not on its outline).
      EXPECT_NEAR(pic->GetScalarComponentAsDouble(x, 10, 0, c), want[c], 1.0) << "label " << value << " channel " << c;
    }
  }
}

TEST(Cli, RenderDrawsTheMeshInTheMiddleOfTheView)
{
  // MeshRender under Xvfb (scripts/test.sh runs ctest in xvfb-run; skipped without a display).
  if (!std::getenv("DISPLAY"))
  {
    GTEST_SKIP() << "no X display";
  }
  const fs::path ph = scratch("render");
  ASSERT_EQ(gravidaRun("phantom --ga 9 --modality us -o " + ph.string()).code, 0);
  const fs::path png = scratch("render.png");
  const CliRun r = gravidaRun("render " + (ph / "truth" / "fetal_body.vtp").string() + " --views anterior --size 200 -o " +
    png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.string().c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  ASSERT_EQ(dims[0], 200);
  // The camera is fitted to the mesh: the centre is the fetus's colour, a corner is the white
  // background.
  auto at = [&](int x, int y, int c) { return static_cast<int>(img->GetScalarComponentAsDouble(x, y, 0, c)); };
  EXPECT_EQ(at(2, 2, 0), 255);
  EXPECT_EQ(at(2, 2, 2), 255);
  EXPECT_LT(at(100, 100, 2), 200); // the fetal body colour (241, 214, 145) lit and shaded
}
