// The VTK face of the reconstruction: an oblique, anisotropic label image of two nested spheres
// through the filter, against the spheres' closed forms (volumes, centre in the world frame), and
// its error reporting.
#include "TriangleMesh.h"
#include "VtkMeshConversion.h"
#include "vtkGravidaTissueReconstruction.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnsignedShortArray.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

namespace
{
const Eigen::Vector3d Centre(12.0, -30.0, 55.0);

/// Label 1 for a shell 14 < r < 22 mm around Centre, label 2 inside r < 14 mm, on 1 x 1 x 2 mm
/// voxels of a grid turned by 25 degrees.
vtkSmartPointer<vtkImageData> nestedSpheres(Eigen::Matrix3d& direction, Eigen::Vector3d& origin)
{
  direction = Eigen::AngleAxisd(25 * M_PI / 180, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d spacing(1, 1, 2);
  const int n[3] = { 60, 60, 30 };
  origin = Centre - direction * spacing.cwiseProduct(Eigen::Vector3d(29.6, 29.3, 14.7));
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n);
  image->SetSpacing(spacing.data());
  image->SetOrigin(origin.data());
  vtkNew<vtkMatrix3x3> d;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      d->SetElement(r, c, direction(r, c));
  image->SetDirectionMatrix(d);
  vtkNew<vtkUnsignedShortArray> labels;
  labels->SetNumberOfValues(static_cast<vtkIdType>(n[0]) * n[1] * n[2]);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        const Eigen::Vector3d x = origin + direction * spacing.cwiseProduct(Eigen::Vector3d(i, j, k));
        const double r = (x - Centre).norm();
        labels->SetValue(i + n[0] * (j + static_cast<vtkIdType>(n[1]) * k), r < 14 ? 2 : r < 22 ? 1 : 0);
      }
  image->GetPointData()->SetScalars(labels);
  return image;
}
} // namespace

TEST(vtkGravidaTissueReconstruction, NestedSpheresOnAnObliqueGridComeOutInTheWorldFrame)
{
  Eigen::Matrix3d direction;
  Eigen::Vector3d origin;
  vtkSmartPointer<vtkImageData> image = nestedSpheres(direction, origin);
  vtkNew<vtkGravidaTissueReconstruction> filter;
  filter->SetInputData(image);
  filter->SetLabelName(1, "shell");
  int progressEvents = 0;
  vtkNew<vtkCallbackCommand> progress;
  progress->SetClientData(&progressEvents);
  progress->SetCallback([](vtkObject*, unsigned long, void* data, void*) { ++*static_cast<int*>(data); });
  filter->AddObserver(vtkCommand::ProgressEvent, progress);
  filter->Update();
  ASSERT_STREQ(filter->GetLastError(), "");
  EXPECT_GT(progressEvents, 2);
  vtkMultiBlockDataSet* out = filter->GetOutput();
  ASSERT_EQ(out->GetNumberOfBlocks(), 2u);
  EXPECT_STREQ(out->GetMetaData(0u)->Get(vtkMultiBlockDataSet::NAME()), "shell");
  EXPECT_STREQ(out->GetMetaData(1u)->Get(vtkMultiBlockDataSet::NAME()), "label 2");
  const double outer = 4.0 / 3.0 * M_PI * 22 * 22 * 22, inner = 4.0 / 3.0 * M_PI * 14 * 14 * 14;
  for (unsigned int b = 0; b < 2; ++b)
  {
    auto* poly = vtkPolyData::SafeDownCast(out->GetBlock(b));
    ASSERT_NE(poly, nullptr);
    const gravida::TriangleMesh mesh = gravida::toTriangleMesh(poly);
    const gravida::MeshProperties p = gravida::computeMeshProperties(mesh);
    EXPECT_TRUE(p.closed);
    EXPECT_GT(p.signedVolume, 0);
    // The shell's mesh holds its outer and inner surfaces: the solid between them.
    const double expected = b == 0 ? outer - inner : inner;
    EXPECT_NEAR(p.signedVolume, expected, 0.03 * expected) << b;
    // Every vertex on its sphere, around the world centre: origin and direction were used.
    for (const auto& x : mesh.points)
    {
      const double r = (x - Centre).norm();
      const double sphere = b == 1 || r < 18 ? 14 : 22;
      ASSERT_NEAR(r, sphere, 1.0) << x.transpose();
    }
    EXPECT_EQ(poly->GetFieldData()->GetArray("label")->GetTuple1(0), b == 0 ? 1 : 2);
    EXPECT_EQ(vtkStringArray::SafeDownCast(poly->GetFieldData()->GetAbstractArray("method"))->GetValue(0), "mls");
  }
  // The faster filtering (one Plane Fit pass, the raw normals kept) through the filter: the same
  // volumes within 3 %.
  filter->SetOutlierIterations(1);
  filter->NormalsAfterOutliersOff();
  filter->NormalsAfterSmoothingOff();
  filter->Update();
  ASSERT_STREQ(filter->GetLastError(), "");
  ASSERT_EQ(filter->GetOutput()->GetNumberOfBlocks(), 2u);
  for (unsigned int b = 0; b < 2; ++b)
  {
    const gravida::MeshProperties p =
      gravida::computeMeshProperties(gravida::toTriangleMesh(vtkPolyData::SafeDownCast(filter->GetOutput()->GetBlock(b))));
    const double expected = b == 0 ? outer - inner : inner;
    EXPECT_TRUE(p.closed);
    EXPECT_NEAR(p.signedVolume, expected, 0.03 * expected) << "faster filtering, block " << b;
  }
  // Only label 2, by the staircase baseline.
  filter->AddLabel(2);
  filter->SetMethod(vtkGravidaTissueReconstruction::MarchingCubes);
  filter->Update();
  ASSERT_EQ(filter->GetOutput()->GetNumberOfBlocks(), 1u);
}

TEST(vtkGravidaTissueReconstruction, BadInputIsReportedWithAnEmptyOutput)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(4, 4, 4);
  vtkNew<vtkFloatArray> values;
  values->SetNumberOfValues(64);
  for (vtkIdType i = 0; i < 64; ++i)
  {
    values->SetValue(i, i == 21 ? 1.5f : 0.0f);
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkGravidaTissueReconstruction> filter;
  filter->SetInputData(image);
  filter->GlobalWarningDisplayOff();
  filter->Update();
  EXPECT_NE(std::string(filter->GetLastError()).find("voxel 21 holds 1.5"), std::string::npos)
    << filter->GetLastError();
  EXPECT_EQ(filter->GetOutput()->GetNumberOfBlocks(), 0u);
  // A label asked for that the image does not hold.
  values->SetValue(21, 1);
  values->Modified();
  filter->AddLabel(7);
  filter->Update();
  EXPECT_NE(std::string(filter->GetLastError()).find("label 7 is not in the image"), std::string::npos)
    << filter->GetLastError();
}
