// Round trips through every image format, with oblique geometry, against plain ITK as a second
// reader. NIfTI stores its geometry in 32-bit floats, so its cases use float-exact geometry.
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>
#include <itkVectorImage.h>

#include "IOError.h"
#include "ImageIO.h"
#include "ImplicitShapes.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

using namespace gravida;
namespace fs = std::filesystem;

namespace
{
fs::path scratch(const std::string& name)
{
  return gravida::testing::scratchPath("io", name);
}

ImageGeometry obliqueGeometry(bool floatExact)
{
  ImageGeometry g;
  g.size = { { 7, 5, 4 } };
  g.spacing = Eigen::Vector3d(0.75, 0.875, 3.5);
  g.origin = Eigen::Vector3d(-123.25, 45.5, 7.125);
  if (floatExact)
  {
    // A permutation with a flip: exact in float.
    g.direction << 0, 0, 1, -1, 0, 0, 0, 1, 0;
  }
  else
  {
    g.direction = rotationDegrees(Eigen::Vector3d(0.3, -0.5, 1.0), 23.0);
  }
  return g;
}

LabelMap labelPattern(const ImageGeometry& g, LabelValue maxLabel)
{
  LabelMap m(g);
  std::mt19937 rng(5);
  for (auto& v : m.data)
  {
    v = static_cast<LabelValue>(rng() % (maxLabel + 1));
  }
  return m;
}

// Compares geometry through world positions of the grid corners (what matters to a user).
void expectSameGeometry(const ImageGeometry& a, const ImageGeometry& b, double tol)
{
  ASSERT_EQ(a.size, b.size);
  for (int c = 0; c < 8; ++c)
  {
    const Eigen::Vector3d ijk((c & 1) ? a.size[0] - 1 : 0, (c & 2) ? a.size[1] - 1 : 0, (c & 4) ? a.size[2] - 1 : 0);
    EXPECT_LT((a.indexToWorld(ijk) - b.indexToWorld(ijk)).norm(), tol) << "corner " << c;
  }
  EXPECT_LT((a.spacing - b.spacing).cwiseAbs().maxCoeff(), tol);
}

class LabelRoundTrip : public ::testing::TestWithParam<std::string>
{
};
} // namespace

TEST_P(LabelRoundTrip, GeometryAndLabelsSurvive)
{
  const std::string ext = GetParam();
  const bool nifti = ext.find(".nii") == 0;
  const ImageGeometry g = obliqueGeometry(nifti);
  for (LabelValue maxLabel : { LabelValue(14), LabelValue(900) })
  {
    const LabelMap in = labelPattern(g, maxLabel);
    const fs::path file = scratch("labels" + std::to_string(maxLabel) + ext);
    writeLabelMap(file, in);
    const LabelMap out = readLabelMap(file);
    expectSameGeometry(in.geometry, out.geometry, 1e-6);
    EXPECT_EQ(in.data, out.data);
    // A second, independent reader: plain ITK.
    using Image = itk::Image<unsigned short, 3>;
    auto reader = itk::ImageFileReader<Image>::New();
    reader->SetFileName(file.string());
    reader->Update();
    Image* itkImage = reader->GetOutput();
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_NEAR(itkImage->GetOrigin()[d], g.origin[d], 1e-6);
      EXPECT_NEAR(itkImage->GetSpacing()[d], g.spacing[d], 1e-6);
      for (int r = 0; r < 3; ++r)
      {
        EXPECT_NEAR(itkImage->GetDirection()(r, d), g.direction(r, d), 1e-6);
      }
    }
    EXPECT_TRUE(std::equal(in.data.begin(), in.data.end(), itkImage->GetBufferPointer()));
    // No temporary folders are left behind.
    for (const auto& e : fs::directory_iterator(file.parent_path()))
    {
      EXPECT_EQ(e.path().filename().string().find(".gravida-tmp"), std::string::npos);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, LabelRoundTrip,
  ::testing::Values(".nii", ".nii.gz", ".nrrd", ".nhdr", ".seg.nrrd", ".mha", ".mhd"),
  [](const auto& param) {
    std::string s = param.param.substr(1);
    for (char& c : s)
      if (c == '.')
        c = '_';
    return s;
  });

TEST(ImageIO, IntensityRoundTripIncludingDicom)
{
  const ImageGeometry g = obliqueGeometry(false);
  IntensityImage in(g);
  for (std::size_t i = 0; i < in.data.size(); ++i)
  {
    in.data[i] = static_cast<float>(int(i * 37 % 2000) - 700);
  }
  for (const std::string name : { "img.nrrd", "img.mha", "dicom_series" })
  {
    const fs::path file = scratch(name);
    writeIntensityImage(file, in);
    const IntensityImage out = readIntensityImage(file);
    expectSameGeometry(g, out.geometry, 1e-6);
    EXPECT_EQ(in.data, out.data) << name;
    const ImageInfo info = readImageInfo(file);
    EXPECT_EQ(info.geometry.size, g.size);
  }
  EXPECT_EQ(readImageInfo(scratch("dicom_series")).format, "DICOM series");
  EXPECT_EQ(readImageInfo(scratch("dicom_series")).dicomFiles, 4u);
}

TEST(ImageIO, SegNrrdCarriesSegmentNamesColoursAndValues)
{
  const ImageGeometry g = obliqueGeometry(false);
  LabelMap m(g);
  m.data[3] = 4;
  m.data[10] = 6;
  m.data[20] = 301;
  LabelTable t;
  t.set({ 4, "amniotic fluid", { { 68, 172, 230 } } });
  t.set({ 6, "fetal body", { { 241, 214, 145 } } });
  t.set({ 301, "custom tissue", { { 1, 2, 3 } } });
  const fs::path file = scratch("seg.seg.nrrd");
  writeLabelMap(file, m, &t);
  LabelTable segments;
  const LabelMap back = readLabelMap(file, &segments);
  EXPECT_EQ(back.data, m.data);
  ASSERT_EQ(segments.entries().size(), 3u);
  EXPECT_EQ(segments.find(4)->name, "amniotic fluid");
  EXPECT_EQ(segments.find(6)->rgb, (std::array<int, 3>{ { 241, 214, 145 } }));
  EXPECT_EQ(segments.find(301)->name, "custom tissue");
}

TEST(ImageIO, OlderLayeredSegNrrdIsMerged)
{
  // Slicer before 4.11: one binary layer per segment along a list axis, no LabelValue.
  using Vec = itk::VectorImage<unsigned char, 3>;
  auto img = Vec::New();
  Vec::RegionType region;
  Vec::SizeType size = { { 3, 3, 3 } };
  region.SetSize(size);
  img->SetRegions(region);
  img->SetVectorLength(2);
  img->Allocate();
  itk::VariableLengthVector<unsigned char> zero(2);
  zero.Fill(0);
  img->FillBuffer(zero);
  img->GetBufferPointer()[0 * 2 + 0] = 1; // voxel 0, layer 0
  img->GetBufferPointer()[5 * 2 + 1] = 1; // voxel 5, layer 1
  auto& dict = img->GetMetaDataDictionary();
  itk::EncapsulateMetaData<std::string>(dict, "Segmentation_MasterRepresentation", "Binary labelmap");
  itk::EncapsulateMetaData<std::string>(dict, "Segment0_Name", "fetus");
  itk::EncapsulateMetaData<std::string>(dict, "Segment0_Layer", "0");
  itk::EncapsulateMetaData<std::string>(dict, "Segment0_Color", "1 0 0");
  itk::EncapsulateMetaData<std::string>(dict, "Segment1_Name", "placenta");
  itk::EncapsulateMetaData<std::string>(dict, "Segment1_Layer", "1");
  itk::EncapsulateMetaData<std::string>(dict, "Segment1_Color", "0 1 0");
  const fs::path file = scratch("layered.seg.nrrd");
  auto w = itk::ImageFileWriter<Vec>::New();
  w->SetInput(img);
  w->SetFileName(file.string());
  w->Update();
  LabelTable segments;
  const LabelMap m = readLabelMap(file, &segments);
  EXPECT_EQ(m.data[0], 1);
  EXPECT_EQ(m.data[5], 2);
  EXPECT_EQ(segments.find(1)->name, "fetus");
  EXPECT_EQ(segments.find(2)->name, "placenta");
  EXPECT_EQ(segments.find(2)->rgb, (std::array<int, 3>{ { 0, 255, 0 } }));
}

TEST(ImageIO, FailedWriteLeavesNothing)
{
  LabelMap bad(obliqueGeometry(false));
  bad.data.pop_back(); // geometry and data disagree
  const fs::path file = scratch("never.nii.gz");
  EXPECT_THROW(writeLabelMap(file, bad), IOError);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_THROW(writeLabelMap(scratch("no/such/folder/x.nii.gz"), labelPattern(obliqueGeometry(false), 3)), IOError);
  EXPECT_THROW(writeLabelMap(scratch("wrong.extension"), labelPattern(obliqueGeometry(false), 3)), IOError);
}

// A NIfTI header whose qform and sform place the voxels differently (the mricron atlases: the
// JHU white-matter atlas's qform turns it upside down below the neck, Harvard-Oxford's moves it
// 126 and 72 mm): the reader says so, and which one it used. Built from a file Gravida writes
// (both transforms alike), its qform then flipped along the slices by hand.
TEST(ImageIO, DisagreeingNiftiTransformsAreReported)
{
  ImageGeometry g;
  g.size = { { 4, 3, 2 } };
  g.spacing = Eigen::Vector3d(1, 1, 4);
  g.origin = Eigen::Vector3d(10, 20, 30);
  const fs::path agreeing = scratch("transforms-agree.nii");
  writeLabelMap(agreeing, LabelMap(g, 1));
  EXPECT_TRUE(niftiTransformDisagreement(agreeing).empty()) << niftiTransformDisagreement(agreeing);
  EXPECT_TRUE(readImageInfo(agreeing).warnings.empty());
  // Not a NIfTI file: nothing to say.
  const fs::path nrrd = scratch("transforms.nrrd");
  writeLabelMap(nrrd, LabelMap(g, 1));
  EXPECT_TRUE(niftiTransformDisagreement(nrrd).empty());

  std::vector<char> bytes;
  {
    std::ifstream in(agreeing, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 348u);
  auto patched = [&](const std::string& name, std::int16_t sformCode)
  {
    std::vector<char> b = bytes;
    float qfac;
    std::memcpy(&qfac, &b[76], 4);
    qfac = -qfac; // the third axis the other way: the qform's slices run downwards
    std::memcpy(&b[76], &qfac, 4);
    std::memcpy(&b[254], &sformCode, 2);
    const fs::path f = scratch(name);
    std::ofstream(f, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    return f;
  };
  // An sform of a standard space (code 2) that disagrees with the qform: ITK takes the qform.
  const fs::path aligned = patched("transforms-aligned.nii", 2);
  const std::string w = niftiTransformDisagreement(aligned);
  EXPECT_NE(w.find("transforms-aligned.nii: its qform and sform disagree"), std::string::npos) << w;
  EXPECT_NE(w.find("Gravida reads the qform"), std::string::npos) << w;
  EXPECT_NE(w.find("fslorient -copysform2qform"), std::string::npos) << w;
  EXPECT_NE(w.find("GRAVIDA_NIFTI_TRANSFORM=sform gravida convert transforms-aligned.nii COPY.nii.gz"), std::string::npos) << w;
  const ImageInfo info = readImageInfo(aligned);
  ASSERT_EQ(info.warnings.size(), 1u);
  EXPECT_EQ(info.warnings[0], w);
  // The sform says the slices run upwards, the qform the other way: the two codes differ in the
  // third letter only.
  const ImageGeometry read = info.geometry;
  EXPECT_NEAR(read.direction.col(2).dot(g.direction.col(2)), -1.0, 1e-6);
  // Asked for, the sform's placement: the slices upwards as written, for the label map too.
  ::setenv("GRAVIDA_NIFTI_TRANSFORM", "sform", 1);
  const ImageInfo bySform = readImageInfo(aligned);
  const LabelMap mapBySform = readLabelMap(aligned);
  const fs::path copy = scratch("transforms-copy.nii.gz");
  writeLabelMap(copy, mapBySform); // what gravida convert does with the variable set
  ::unsetenv("GRAVIDA_NIFTI_TRANSFORM");
  EXPECT_TRUE(niftiTransformDisagreement(copy).empty()) << niftiTransformDisagreement(copy);
  EXPECT_LT((readImageInfo(copy).geometry.direction - g.direction).cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_EQ(bySform.warnings.size(), 1u);
  EXPECT_NE(bySform.warnings[0].find("Gravida reads the sform (GRAVIDA_NIFTI_TRANSFORM=sform)"), std::string::npos)
    << bySform.warnings[0];
  for (const ImageGeometry& s : { bySform.geometry, mapBySform.geometry })
  {
    EXPECT_LT((s.direction - g.direction).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((s.origin - g.origin).cwiseAbs().maxCoeff(), 1e-4);
    EXPECT_LT((s.spacing - g.spacing).cwiseAbs().maxCoeff(), 1e-6);
  }
  // A scanner sform (code 1) wins in ITK: the reading followed it.
  const std::string scanner = niftiTransformDisagreement(patched("transforms-scanner.nii", 1));
  EXPECT_NE(scanner.find("Gravida reads the sform"), std::string::npos) << scanner;

  // The real atlas of Debian's mricron-data.
  const fs::path atlas = "/usr/share/mricron/templates/JHU-WhiteMatter-labels-1mm.nii.gz";
  if (fs::exists(atlas))
  {
    const std::string jhu = niftiTransformDisagreement(atlas);
    EXPECT_NE(jhu.find("the qform orients the voxels RAI"), std::string::npos) << jhu;
    EXPECT_NE(jhu.find("the sform RAS"), std::string::npos) << jhu;
    EXPECT_NE(jhu.find("Gravida reads the qform"), std::string::npos) << jhu;
  }
}

TEST(ImageIO, ANiftiGzBesideAnUncompressedNamesakeIsReadFromItself)
{
  // ITK's NIfTI library, asked for X.nii.gz, reads the voxels of X.nii when that lies beside it
  // (an atlas gunzipped next to a converted copy read as the other file's bytes). Each file is
  // read from itself; the uncompressed one as well, and a second read of the same file too.
  const fs::path dir = scratch("namesakes");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const ImageGeometry g = obliqueGeometry(true);
  const LabelMap a = labelPattern(g, 9);
  LabelMap b(g, 0);
  for (std::size_t i = 0; i < b.data.size(); ++i)
  {
    b.data[i] = static_cast<LabelValue>(20 + i % 7);
  }
  writeLabelMap(dir / "map.nii.gz", a);
  writeLabelMap(dir / "map.nii", b);
  EXPECT_EQ(readLabelMap(dir / "map.nii.gz").data, a.data);
  EXPECT_EQ(readLabelMap(dir / "map.nii").data, b.data);
  EXPECT_EQ(readLabelMap(dir / "map.nii.gz").data, a.data);
  IntensityImage ia(g), ib(g);
  for (std::size_t i = 0; i < ia.data.size(); ++i)
  {
    ia.data[i] = static_cast<float>(i % 50) - 10.0f;
    ib.data[i] = 1000.0f;
  }
  writeIntensityImage(dir / "t1.nii.gz", ia);
  writeIntensityImage(dir / "t1.nii", ib);
  EXPECT_EQ(readIntensityImage(dir / "t1.nii.gz").data, ia.data);
  EXPECT_EQ(readIntensityImage(dir / "t1.nii").data, ib.data);
}
