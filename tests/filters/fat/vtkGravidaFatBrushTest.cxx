// The VTK face of the fat brush: a triangulated plane through the filter gets alpha w(r) at every
// point (the formula), the thickness array, the same points and cells; bad strokes are reported.
#include "vtkGravidaFatBrush.h"
#include "FatBrush.h"

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTriangleFilter.h>

#include <vtkSmartPointer.h>

#include <cmath>

namespace
{
/// A square of triangulated plane z = 0, side 2 * half, `resolution` cells a side.
vtkSmartPointer<vtkTriangleFilter> triangulatedPlane(double half, int resolution)
{
  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(-half, -half, 0);
  plane->SetPoint1(half, -half, 0);
  plane->SetPoint2(-half, half, 0);
  plane->SetResolution(resolution, resolution);
  auto triangles = vtkSmartPointer<vtkTriangleFilter>::New();
  triangles->SetInputConnection(plane->GetOutputPort());
  return triangles;
}

vtkSmartPointer<vtkPoints> onePoint(double x, double y, double z)
{
  auto p = vtkSmartPointer<vtkPoints>::New();
  p->InsertNextPoint(x, y, z);
  return p;
}
} // namespace

TEST(vtkGravidaFatBrush, APlaneGetsTheKernelsBump)
{
  const auto triangles = triangulatedPlane(50, 100);
  vtkNew<vtkGravidaFatBrush> brush;
  brush->SetInputConnection(triangles->GetOutputPort());
  brush->AddStroke(onePoint(0.2, 0.1, 5), 20, 3);
  brush->Update();
  ASSERT_TRUE(brush->GetLastError().empty()) << brush->GetLastError();
  vtkPolyData* in = triangles->GetOutput();
  vtkPolyData* out = brush->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), in->GetNumberOfPoints());
  ASSERT_EQ(out->GetNumberOfCells(), in->GetNumberOfCells());
  vtkDataArray* thickness = out->GetPointData()->GetArray("fat_thickness_mm");
  ASSERT_NE(thickness, nullptr);
  double worst = 0, top = 0;
  for (vtkIdType i = 0; i < in->GetNumberOfPoints(); ++i)
  {
    double p0[3], p[3];
    in->GetPoint(i, p0);
    out->GetPoint(i, p);
    const double r = std::hypot(p0[0], p0[1]);
    const double bump = 3 * gravida::wendlandKernel(r, 20);
    worst = std::max({ worst,
      std::abs(std::abs(p[2]) - bump),
      std::abs(p[0] - p0[0]),
      std::abs(p[1] - p0[1]),
      std::abs(thickness->GetTuple1(i) - bump) });
    top = std::max(top, thickness->GetTuple1(i));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_DOUBLE_EQ(top, 3.0);
  // No fat where asked, and the strokes replay from the input at every update.
  brush->SetNoFatPoints(onePoint(0, 0, 0));
  brush->Update();
  double centre[3];
  out = brush->GetOutput();
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double p0[3];
    in->GetPoint(i, p0);
    if (p0[0] == 0 && p0[1] == 0)
    {
      out->GetPoint(i, centre);
      EXPECT_EQ(centre[2], 0.0);
    }
  }
}

TEST(vtkGravidaFatBrush, ABadStrokeIsReported)
{
  vtkObject::GlobalWarningDisplayOff();
  vtkNew<vtkGravidaFatBrush> brush;
  brush->SetInputConnection(triangulatedPlane(0.5, 1)->GetOutputPort());
  brush->AddStroke(onePoint(0, 0, 0), -1, 3);
  brush->Update();
  EXPECT_NE(brush->GetLastError().find("radius"), std::string::npos) << brush->GetLastError();
  EXPECT_EQ(brush->GetOutput()->GetNumberOfPoints(), 0);
  vtkObject::GlobalWarningDisplayOn();
}
