// Small geometric facts about triangle meshes that several stages ask for: the bounding box, the
// area-weighted vertex normals, and the surface of the uterus among a unit's tissues.
#pragma once

#include "Box3.h"
#include "TriangleMesh.h"
#include "WomanModel.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace gravida
{

/// The box of the mesh's points (empty box for no points).
Box3 meshBounds(const TriangleMesh& mesh);

/// Unit vertex normals, each the sum of its triangles' area-weighted normals (zero at unused
/// vertices).
std::vector<Eigen::Vector3d> areaWeightedVertexNormals(const TriangleMesh& mesh);

/// The outer surface of the uterus among a unit's tissues: the largest piece of the tissue whose
/// largest piece encloses the most (a shell such as the uterine wall has little volume of its own
/// but encloses the whole unit). `name` gets the tissue's name. Empty when there is no tissue.
TriangleMesh outerUterineSurface(const std::vector<NamedMesh>& ufu, std::string* name = nullptr);

} // namespace gravida
