// Label tables in both formats, and the project's own table against the tissue list of the seeds.
#include "IOError.h"
#include "LabelTableIO.h"
#include "Tissue.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace gravida;
namespace fs = std::filesystem;

namespace
{
fs::path scratch(const std::string& name)
{
  return gravida::testing::scratchPath("lt", name);
}
} // namespace

TEST(LabelTableIO, RoundTripsBothFormats)
{
  LabelTable t;
  t.set({ 0, "Clear Label", { { 0, 0, 0 } }, 0.0, false, false });
  t.set({ 4, "amniotic fluid", { { 68, 172, 230 } }, 1.0, true, true });
  t.set({ 300, "another tissue", { { 1, 2, 3 } }, 1.0, true, false });
  for (const std::string name : { "t.txt", "t.ctbl" })
  {
    const fs::path f = scratch(name);
    writeLabelTable(f, t);
    const LabelTable back = readLabelTable(f);
    ASSERT_EQ(back.entries().size(), 3u) << name;
    EXPECT_EQ(back.find(4)->name, "amniotic fluid");
    EXPECT_EQ(back.find(300)->rgb, (std::array<int, 3>{ { 1, 2, 3 } }));
  }
  EXPECT_FALSE(readLabelTable(scratch("t.txt")).find(300)->meshVisible);
}

TEST(LabelTableIO, DefaultTableNamesTheSeedTissues)
{
  const LabelTable& t = defaultLabelTable();
  const std::pair<Tissue, const char*> expected[] = { { Tissue::MaternalTissue, "maternal tissue" },
    { Tissue::UterineWall, "uterine wall" }, { Tissue::Placenta, "placenta" }, { Tissue::AmnioticFluid, "amniotic fluid" },
    { Tissue::UmbilicalCord, "umbilical cord" }, { Tissue::FetalBody, "fetal body" }, { Tissue::FetalBrain, "fetal brain" },
    { Tissue::CerebrospinalFluid, "cerebrospinal fluid" }, { Tissue::Spine, "spine" }, { Tissue::Eyes, "eyes" },
    { Tissue::Lungs, "lungs" }, { Tissue::Heart, "heart" }, { Tissue::Stomach, "stomach" },
    { Tissue::UrinaryBladder, "urinary bladder" }, { Tissue::Endometrium, "endometrium" },
    { Tissue::MaternalBody, "maternal body" }, { Tissue::SubcutaneousFat, "subcutaneous fat" },
    { Tissue::MaternalBone, "maternal bone" } };
  for (const auto& [tissue, name] : expected)
  {
    const LabelEntry* e = t.find(labelOf(tissue));
    ASSERT_NE(e, nullptr) << name;
    EXPECT_EQ(e->name, name);
  }
  EXPECT_EQ(t.entries().size(), std::size(expected) + 1); // + "Clear Label"
  EXPECT_EQ(t.findByName("Amniotic_Fluid")->value, 4);
}

TEST(LabelTableIO, MricronAtlasNamesBesideTheAtlasAreItsTable)
{
  // The real JHU white-matter atlas of Debian's mricron-data: JHU-WhiteMatter-labels-1mm.nii.gz
  // with its names in JHU-WhiteMatter-labels-1mm.nii.txt ("value<TAB>name", CR LF).
  const std::filesystem::path atlas = "/usr/share/mricron/templates/JHU-WhiteMatter-labels-1mm.nii.gz";
  if (!std::filesystem::exists(atlas))
  {
    GTEST_SKIP() << atlas << " is missing (Debian's mricron-data)";
  }
  const auto beside = labelTableBeside(atlas);
  ASSERT_TRUE(beside.has_value());
  EXPECT_EQ(beside->filename(), "JHU-WhiteMatter-labels-1mm.nii.txt");
  const LabelTable t = readLabelTable(*beside);
  EXPECT_EQ(t.nameOf(3), "Genu of corpus callosum");
  EXPECT_EQ(t.nameOf(48), "Tapetum L");
  EXPECT_EQ(t.entries().size(), 49u); // 0 (unclassified) and the 48 tracts
  EXPECT_NE(t.find(3)->rgb, t.find(4)->rgb);
  // A name spelt in part: the labels whose names hold its words (each the start of a word, a
  // single letter a whole word), as reconstruct's --only offers them.
  auto values = [&t](const std::string& words)
  {
    std::vector<int> v;
    for (const LabelEntry* e : t.findByWords(words))
      v.push_back(e->value);
    return v;
  };
  EXPECT_EQ(values("genu"), std::vector<int>{ 3 });
  EXPECT_EQ(values("Fornix R"), std::vector<int>{ 39 }); // not 40 (L), nor 6 (no word R)
  EXPECT_EQ(values("cres"), (std::vector<int>{ 39, 40 })); // "(cres)"
  EXPECT_EQ(values("corona rad"), (std::vector<int>{ 23, 24, 25, 26, 27, 28 }));
  EXPECT_TRUE(values("banana").empty());
  EXPECT_TRUE(values(" _ ").empty());
  // A table written beside a map as labels.txt comes first; none beside: none.
  const std::filesystem::path dir = gravida::testing::scratchPath("labeltable", "beside");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "map.nii.gz") << "x";
  EXPECT_FALSE(labelTableBeside(dir / "map.nii.gz").has_value());
  std::ofstream(dir / "map.nii.txt") << "1\tone\n";
  EXPECT_EQ(labelTableBeside(dir / "map.nii.gz")->filename(), "map.nii.txt");
  writeLabelTable(dir / "labels.txt", defaultLabelTable());
  EXPECT_EQ(labelTableBeside(dir / "map.nii.gz")->filename(), "labels.txt");
}

// The colour of a label no table names (the workstation's overlay, gravida render's label_N
// meshes): bright, and far from the colours of the values next to it.
TEST(LabelTableIO, UnnamedLabelsGetDistinctBrightColours)
{
  for (LabelValue v = 1; v < 300; ++v)
  {
    const auto a = distinctColour(v), b = distinctColour(static_cast<LabelValue>(v + 1));
    int distance = 0;
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_GE(a[c], 55) << v;
      EXPECT_LE(a[c], 255) << v;
      distance += std::abs(a[c] - b[c]);
    }
    EXPECT_EQ(*std::max_element(a.begin(), a.end()), 255) << "a full hue: " << v;
    EXPECT_GT(distance, 150) << v << " and " << v + 1;
  }
  EXPECT_EQ(distinctColour(7), distinctColour(7));
  // By name: a tissue's entry; "label N" (a file stem label_N) the colour of N; nothing else.
  const LabelTable& t = defaultLabelTable();
  EXPECT_EQ(t.colourForName("fetal_body"), t.findByName("fetal body")->rgb);
  EXPECT_EQ(t.colourForName("label_16"), distinctColour(16));
  EXPECT_EQ(t.colourForName("label 16"), distinctColour(16));
  EXPECT_FALSE(t.colourForName("label_99999").has_value());
  EXPECT_FALSE(t.colourForName("label_").has_value());
  EXPECT_FALSE(t.colourForName("frontal pole").has_value());
}

// A mesh's colour by its file name: the labels.txt of its folder (reconstruct keeps the table it
// named the meshes by), else Gravida's table. A name with '/' (JHU's "Fornix (cres) / Stria
// terminalis") is written with '_' for it and still found.
TEST(LabelTableIO, AMeshTakesTheColourOfTheTableBesideIt)
{
  const auto dir = gravida::testing::scratchPath("labeltable", "mesh-colour");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "named");
  LabelEntry fornix;
  fornix.value = 39;
  fornix.name = "Fornix (cres) / Stria terminalis";
  fornix.rgb = { 10, 20, 30 };
  writeLabelTable(dir / "named" / "labels.txt", LabelTable({ fornix }), LabelTableFormat::ItkSnap);
  EXPECT_EQ(meshColour(dir / "named" / "Fornix_(cres)___Stria_terminalis.vtp"), fornix.rgb);
  const LabelTable& own = defaultLabelTable();
  EXPECT_EQ(meshColour(dir / "named" / "fetal_body.vtp"), own.findByName("fetal body")->rgb);
  EXPECT_EQ(meshColour(dir / "placenta.vtp"), own.findByName("placenta")->rgb);
  EXPECT_FALSE(meshColour(dir / "Fornix_(cres)___Stria_terminalis.vtp").has_value());
  EXPECT_EQ(LabelTable({ fornix }).findByName("Fornix_(cres)___Stria_terminalis")->value, 39);
}

// The table of a label map: the one given, its own segments, the one beside it, else Gravida's
// when the map holds only Gravida's tissue values, else none ("label N"); the last two said.
TEST(LabelTableIO, ALabelMapsTableIsGivenItsOwnBesideItOrGravidasSaid)
{
  const auto dir = gravida::testing::scratchPath("labeltable", "for-map");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto map = dir / "atlas.nii.gz";
  // Values 0, 1 and 6: all of them Gravida's tissues (maternal tissue, fetal body).
  const std::vector<std::pair<LabelValue, std::size_t>> ours{ { 0, 100 }, { 1, 10 }, { 6, 5 } };
  const LabelMapTable none = labelTableForMap(map, LabelTable{}, ours);
  EXPECT_EQ(none.table.nameOf(6), "fetal body");
  EXPECT_NE(none.missing.find("no label table for atlas.nii.gz"), std::string::npos) << none.missing;
  EXPECT_NE(none.missing.find("Gravida's tissue table (1 "), std::string::npos) << none.missing;
  EXPECT_TRUE(none.source.empty());
  // Harvard-Oxford's values 1..48 (no table beside it in mricron-data): value 16 is none of
  // Gravida's tissues, so its label 6 is no fetal body either.
  std::vector<std::pair<LabelValue, std::size_t>> atlas{ { 0, 1000 } };
  for (LabelValue v = 1; v <= 48; ++v)
  {
    atlas.push_back({ v, 10 });
  }
  const LabelMapTable foreign = labelTableForMap(map, LabelTable{}, atlas);
  EXPECT_TRUE(foreign.table.empty());
  EXPECT_EQ(foreign.table.nameOf(6), "label 6");
  EXPECT_NE(foreign.missing.find("no label table for atlas.nii.gz"), std::string::npos) << foreign.missing;
  EXPECT_NE(foreign.missing.find("its label 16 is none of Gravida's tissues"), std::string::npos)
    << foreign.missing;
  EXPECT_NE(foreign.missing.find("'label N'"), std::string::npos) << foreign.missing;
  EXPECT_TRUE(foreign.source.empty());
  // A value counted with no voxel is not present.
  atlas.resize(16);
  atlas.push_back({ 16, 0 });
  EXPECT_EQ(labelTableForMap(map, LabelTable{}, atlas).table.nameOf(6), "fetal body");
  std::ofstream(dir / "atlas.nii.txt") << "6 Frontal_Pole\n";
  const LabelMapTable beside = labelTableForMap(map, LabelTable{}, atlas);
  EXPECT_EQ(beside.table.nameOf(6), "Frontal Pole");
  EXPECT_TRUE(beside.missing.empty());
  EXPECT_EQ(beside.source, dir / "atlas.nii.txt");
  LabelEntry e;
  e.value = 6;
  e.name = "own segment";
  const LabelMapTable own = labelTableForMap(map, LabelTable({ e }), atlas);
  EXPECT_EQ(own.table.nameOf(6), "own segment");
  EXPECT_EQ(own.source, map);
  std::ofstream(dir / "given.txt") << "6 Given\n";
  const LabelMapTable given = labelTableForMap(map, LabelTable({ e }), atlas, dir / "given.txt");
  EXPECT_EQ(given.table.nameOf(6), "Given");
  EXPECT_TRUE(given.missing.empty());
  EXPECT_EQ(given.source, dir / "given.txt");
}
