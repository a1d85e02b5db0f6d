// Every file of tests/data/bad gets a clear error that names the file and the problem.
#include "IOError.h"
#include "ImageIO.h"
#include "LabelTableIO.h"
#include "LandmarkIO.h"
#include "MeshIO.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

#include <sys/wait.h>
#include <unistd.h>

using namespace gravida;
namespace fs = std::filesystem;

namespace
{
struct BadFile
{
  const char* file;
  const char* reader; // labels, image, mesh, landmarks, table
  const char* message;
};

const BadFile corpus[] = {
  { "empty.nii", "labels", "is empty (0 bytes)" },
  { "not_an_image.nii.gz", "labels", "is not a valid NIfTI file" },
  { "truncated.nii.gz", "labels", "truncated" },
  { "truncated.nii", "labels", "is truncated: it holds 2224 bytes, the header (352) and the voxels need 4448" },
  { "truncated.mha", "image", "is truncated: it holds 1893 bytes, the compressed voxels its header announces need 4107" },
  { "truncated_raw.mha", "labels", "is truncated: it holds 100 bytes, the voxels need 512" },
  { "missing_data.mhd", "labels", "names its voxel data file missing_data.raw, which is missing" },
  { "truncated.nrrd", "labels", "fread got only 100" },
  { "rgb.nrrd", "labels", "3 values per voxel" },
  { "four_d.nrrd", "image", "3 values per voxel" },
  { "two_d.nrrd", "labels", "is 2-D; a 3-D image is needed" },
  { "sheared.nrrd", "labels", "non-orthonormal direction matrix" },
  { "fractional_labels.nrrd", "labels", "voxel value 0.5 that is not a label" },
  { "nan.nrrd", "image", "non-finite voxel values" },
  { "negative_spacing.mha", "labels", "invalid voxel spacing 0 along axis 2" },
  { "truncated.stl", "mesh", "announces 12 triangles" },
  { "nan_point.obj", "mesh", "line 3: vertex coordinate 2 is not a finite number" },
  { "no_faces.ply", "mesh", "holds no triangles" },
  { "garbage.vtp", "mesh", "cannot be read" },
  { "no_label.mrk.json", "landmarks", "landmark 2 has no label" },
  { "duplicate_label.mrk.json", "landmarks", "the label 'A' is used by more than one landmark" },
  { "undefined_point.mrk.json", "landmarks", "has no position" },
  { "bad_syntax.mrk.json", "landmarks", "is not valid JSON" },
  { "unknown_system.mrk.json", "landmarks", "unknown coordinateSystem 'XYZ'" },
  { "nonfinite.fcsv", "landmarks", "line 4: non-finite coordinate" },
  { "bad_colour.txt", "table", "line 3: the colour component '300' is not in 0..255" },
  { "unclosed_quote.txt", "table", "line 2: the label name's closing quote is missing" },
  { "duplicate_value.ctbl", "table", "line 4: label value 4 is defined twice" },
};

void readWith(const std::string& reader, const fs::path& file)
{
  if (reader == "labels")
    readLabelMap(file);
  else if (reader == "image")
    readIntensityImage(file);
  else if (reader == "mesh")
    readMesh(file);
  else if (reader == "landmarks")
    readLandmarks(file);
  else
    readLabelTable(file);
}

class BadInput : public ::testing::TestWithParam<BadFile>
{
};
} // namespace

TEST_P(BadInput, ClearErrorNamingTheFile)
{
  const fs::path file = fs::path(GRAVIDA_TEST_DATA) / "bad" / GetParam().file;
  ASSERT_TRUE(fs::exists(file)) << file;
  try
  {
    readWith(GetParam().reader, file);
    FAIL() << "no error for " << file;
  }
  catch (const IOError& e)
  {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(GetParam().message), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(corpus), [](const auto& param) {
  std::string s = param.param.file;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)))
      c = '_';
  return s;
});

TEST(BadInput, EveryCorpusFileIsCovered)
{
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(GRAVIDA_TEST_DATA) / "bad"))
  {
    const std::string n = e.path().filename().string();
    if (n == "README.md" || n == "make-corpus.sh")
      continue;
    ++files;
    EXPECT_TRUE(std::any_of(std::begin(corpus), std::end(corpus), [&](const BadFile& b) { return n == b.file; })) << n;
  }
  EXPECT_EQ(files, std::size(corpus));
}

TEST(BadInput, MissingFileAndFolder)
{
  EXPECT_THROW(readLabelMap("/no/such/file.nii.gz"), IOError);
  EXPECT_THROW(readMesh("/no/such/file.stl"), IOError);
  try
  {
    readLandmarks("/no/such/l.mrk.json");
  }
  catch (const IOError& e)
  {
    EXPECT_EQ(std::string(e.what()), "/no/such/l.mrk.json: no such file or folder");
  }
  // An empty folder is not a DICOM series.
  const fs::path dir = gravida::testing::scratchFolder("gravida-empty");
  EXPECT_THROW(readIntensityImage(dir), IOError);
}

// The tests' scratch folders go when their process ends: a full test run wrote some 4 GB of models
// into the temporary folder and left them there, and the CI machine's disk filled up. The folder a
// process made goes with it; the folder its parent made stays.
TEST(TestScratch, FoldersAreRemovedWhenTheirProcessEnds)
{
  const fs::path parents = gravida::testing::scratchPath("scratch-check", "parent.txt");
  std::ofstream(parents) << "kept";
  std::fflush(nullptr);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0)
  {
    const fs::path mine = gravida::testing::scratchPath("scratch-check", "child.txt");
    std::ofstream(mine) << "removed";
    ::unsetenv("GRAVIDA_KEEP_SCRATCH"); // the README's way to keep them must not fail this test
    std::exit(fs::exists(mine) ? 0 : 3);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / ("gravida-scratch-check-" + std::to_string(child))));
  EXPECT_TRUE(fs::exists(parents));
}
