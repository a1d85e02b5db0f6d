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
// The label map in voxel index space with one voxel of background (0) all round, each label
// value v stored as value(v) in scalars of VTK type `type` (C++ type T).
template<typename T, typename F>
vtkSmartPointer<vtkImageData> paddedImage(const LabelMap& labels, int type, F value)
{
  const auto& n = labels.geometry.size;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n[0] + 2, n[1] + 2, n[2] + 2);
  image->SetOrigin(-1, -1, -1);
  image->SetSpacing(1, 1, 1);
  image->AllocateScalars(type, 1);
  auto* v = static_cast<T*>(image->GetScalarPointer());
  std::fill(v, v + static_cast<std::size_t>(n[0] + 2) * (n[1] + 2) * (n[2] + 2), T(0));
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
    {
      const LabelValue* row = labels.data.data() + labels.geometry.linearIndex(0, j, k);
      std::transform(row, row + n[0],
        v + 1 + static_cast<std::size_t>(n[0] + 2) * ((j + 1) + static_cast<std::size_t>(n[1] + 2) * (k + 1)),
        value);
    }
  return image;
}

// A padded binary mask of one label.
vtkSmartPointer<vtkImageData> paddedMask(const LabelMap& labels, LabelValue label)
{
  return paddedImage<unsigned char>(
    labels, VTK_UNSIGNED_CHAR, [label](LabelValue v) { return static_cast<unsigned char>(v == label); });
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
  , Image(paddedImage<LabelValue>(labels, VTK_UNSIGNED_SHORT, [](LabelValue v) { return v; }))
{
  static_assert(sizeof(LabelValue) == sizeof(unsigned short), "labels are VTK_UNSIGNED_SHORT");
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
