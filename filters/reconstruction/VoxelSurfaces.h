// The baselines of the reconstruction: surfaces of a label's voxels, without MLS.
//   marchingCubes  flying edges of the label's binary mask (the staircase);
//   discreteFlyingEdges  discrete flying edges of the label, unsmoothed;
//   slicerChain    3D Slicer's closed-surface rule
//   (vtkBinaryLabelmapToClosedSurfaceConversionRule):
//                  discrete flying edges in index space, windowed-sinc smoothing, then to world.
// All pad the map by one voxel (closed surfaces at the image border) and return closed,
// outward-oriented meshes in LPS millimetres.
//
// The discrete two contour the label map itself, as Slicer does with a shared labelmap (discrete
// flying edges with the segment's value on the whole map, no binary mask per segment): build a
// PaddedLabelImage once and mesh every label from it, so that the baseline's time is Slicer's
// (a full binary mask per label was a third of the chain's time on a 48-label atlas).
#pragma once

#include "ImageVolume.h"
#include "TriangleMesh.h"

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

namespace gravida
{

/// The label map in voxel index space, padded by one voxel of background all round, for the
/// discrete baselines. Label 0 is the background (and the padding): its surface is not closed.
class PaddedLabelImage
{
public:
  explicit PaddedLabelImage(const LabelMap& labels);
  const ImageGeometry& geometry() const { return Geometry; }
  vtkImageData* image() const { return Image; }

private:
  ImageGeometry Geometry;
  vtkSmartPointer<vtkImageData> Image;
};

TriangleMesh marchingCubes(const LabelMap& labels, LabelValue label);
/// The raw discrete flying-edges surface (the first step of Slicer's chain, unsmoothed): a
/// reference surface of the voxels themselves, between the label's voxel faces' corners.
TriangleMesh discreteFlyingEdges(const LabelMap& labels, LabelValue label);
TriangleMesh discreteFlyingEdges(const PaddedLabelImage& labels, LabelValue label);
TriangleMesh slicerChain(const LabelMap& labels, LabelValue label);
TriangleMesh slicerChain(const PaddedLabelImage& labels, LabelValue label);

} // namespace gravida
