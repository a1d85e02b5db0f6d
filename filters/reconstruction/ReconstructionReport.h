// What the report says of a tissue's mesh beyond its own figures: the largest hole of its
// sampling the mesh bridges (the automatic choice of Poisson), and the final figures and
// warnings of every surface.
#pragma once

#include "FieldOfView.h"
#include "PointCloudIndex.h"
#include "TissueReconstruction.h"

#include <map>
#include <vector>

namespace gravida
{

// The diameter of the largest disc of the mesh that holds no sample: twice the largest distance
// from a vertex to its nearest sample. An intact sampling of voxel faces gives about a slice
// thickness; a side of a tissue cut by the field of view gives the width of the cut.
// Vertices within `capReach` of the field of view's border are left out: the caps there have no
// samples by construction (border faces are not sampled), they are not holes.
double largestHole(const TriangleMesh& mesh,
  const PointCloudIndex& samples,
  const FieldOfView& view,
  double capReach);

/// Fills closed, components and meshVolume of every surface (from `known` where its properties
/// were computed already) and warns of empty or open meshes.
void describeMeshes(std::vector<TissueSurface>& out,
  const std::map<LabelValue, MeshProperties>& known);

} // namespace gravida
