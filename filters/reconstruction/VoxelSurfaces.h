// The baselines of the reconstruction: surfaces of a label's voxels, without MLS.
//   marchingCubes  flying edges of the label's binary mask (the staircase);
//   discreteFlyingEdges  discrete flying edges of the label, unsmoothed;
//   slicerChain    3D Slicer's closed-surface rule
//   (vtkBinaryLabelmapToClosedSurfaceConversionRule):
//                  discrete flying edges in index space, windowed-sinc smoothing, then to world.
// Both pad the mask by one voxel (closed surfaces at the image border) and return closed,
// outward-oriented meshes in LPS millimetres.
#pragma once

#include "ImageVolume.h"
#include "TriangleMesh.h"

namespace gravida
{

TriangleMesh marchingCubes(const LabelMap& labels, LabelValue label);
/// The raw discrete flying-edges surface (the first step of Slicer's chain, unsmoothed): a
/// reference surface of the voxels themselves, between the label's voxel faces' corners.
TriangleMesh discreteFlyingEdges(const LabelMap& labels, LabelValue label);
TriangleMesh slicerChain(const LabelMap& labels, LabelValue label);

} // namespace gravida
