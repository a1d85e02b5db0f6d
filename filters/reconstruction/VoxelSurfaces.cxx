#include "VoxelSurfaces.h"

#include "VtkMeshConversion.h"

#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <algorithm>
#include <cmath>

namespace gravida
{
namespace
{
// A padded binary mask of one label in voxel index space (one voxel of background all round).
vtkSmartPointer<vtkImageData> paddedMask(const LabelMap& labels, LabelValue label)
{
  const auto& n = labels.geometry.size;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n[0] + 2, n[1] + 2, n[2] + 2);
  image->SetOrigin(-1, -1, -1);
  image->SetSpacing(1, 1, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* v = static_cast<unsigned char*>(image->GetScalarPointer());
  std::fill(v, v + static_cast<std::size_t>(n[0] + 2) * (n[1] + 2) * (n[2] + 2), 0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        v[(i + 1) + static_cast<std::size_t>(n[0] + 2) *
                      ((j + 1) + static_cast<std::size_t>(n[1] + 2) * (k + 1))] =
          labels.at(i, j, k) == label ? 1 : 0;
      }
  return image;
}

TriangleMesh indexToWorld(TriangleMesh mesh, const ImageGeometry& g)
{
  for (auto& p : mesh.points)
  {
    p = g.indexToWorld(p);
  }
  if (computeMeshProperties(mesh).signedVolume < 0)
  {
    flipOrientation(mesh);
  }
  return mesh;
}

// Flying edges (plain or discrete) of `value` in a padded image, geometry only.
template<typename TContour>
vtkSmartPointer<TContour> contour(vtkImageData* image, double value)
{
  auto fe = vtkSmartPointer<TContour>::New();
  fe->SetInputData(image);
  fe->SetValue(0, value);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  return fe;
}

} // namespace

PaddedLabelImage::PaddedLabelImage(const LabelMap& labels)
  : Geometry(labels.geometry)
  , Image(vtkSmartPointer<vtkImageData>::New())
{
  const auto& n = labels.geometry.size;
  Image->SetDimensions(n[0] + 2, n[1] + 2, n[2] + 2);
  Image->SetOrigin(-1, -1, -1);
  Image->SetSpacing(1, 1, 1);
  Image->AllocateScalars(VTK_UNSIGNED_SHORT, 1);
  static_assert(sizeof(LabelValue) == sizeof(unsigned short), "labels are VTK_UNSIGNED_SHORT");
  auto* v = static_cast<LabelValue*>(Image->GetScalarPointer());
  std::fill(v, v + static_cast<std::size_t>(n[0] + 2) * (n[1] + 2) * (n[2] + 2), LabelValue(0));
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
    {
      const LabelValue* row = labels.data.data() + labels.geometry.linearIndex(0, j, k);
      std::copy(row, row + n[0],
        v + 1 + static_cast<std::size_t>(n[0] + 2) * ((j + 1) + static_cast<std::size_t>(n[1] + 2) * (k + 1)));
    }
}

TriangleMesh marchingCubes(const LabelMap& labels, LabelValue label)
{
  auto fe = contour<vtkFlyingEdges3D>(paddedMask(labels, label), 0.5);
  fe->Update();
  return indexToWorld(toTriangleMesh(fe->GetOutput()), labels.geometry);
}

TriangleMesh discreteFlyingEdges(const PaddedLabelImage& labels, LabelValue label)
{
  auto fe = contour<vtkDiscreteFlyingEdges3D>(labels.image(), label);
  fe->Update();
  return indexToWorld(toTriangleMesh(fe->GetOutput()), labels.geometry());
}

TriangleMesh discreteFlyingEdges(const LabelMap& labels, LabelValue label)
{
  return discreteFlyingEdges(PaddedLabelImage(labels), label);
}

TriangleMesh slicerChain(const LabelMap& labels, LabelValue label)
{
  return slicerChain(PaddedLabelImage(labels), label);
}

TriangleMesh slicerChain(const PaddedLabelImage& labels, LabelValue label)
{
  // As vtkBinaryLabelmapToClosedSurfaceConversionRule: discrete flying edges of the segment's
  // value on the padded (shared) labelmap in index space, windowed sinc with pass band
  // 10^(-4 * 0.5) and 20 + 40 * 0.5 iterations, normalised coordinates, then the index-to-world
  // transform.
  auto fe = contour<vtkDiscreteFlyingEdges3D>(labels.image(), label);
  vtkNew<vtkWindowedSincPolyDataFilter> smooth;
  smooth->SetInputConnection(fe->GetOutputPort());
  const double factor = 0.5;
  smooth->SetNumberOfIterations(static_cast<int>(20 + factor * 40));
  smooth->SetPassBand(std::pow(10.0, -4.0 * factor));
  smooth->BoundarySmoothingOff();
  smooth->FeatureEdgeSmoothingOff();
  smooth->NonManifoldSmoothingOn();
  smooth->NormalizeCoordinatesOn();
  smooth->Update();
  return indexToWorld(toTriangleMesh(smooth->GetOutput()), labels.geometry());
}

} // namespace gravida
