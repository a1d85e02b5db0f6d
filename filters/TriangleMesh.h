// The surface data model for kernels: an indexed triangle mesh in LPS millimetres.
#pragma once

#include <Eigen/Core>

#include <array>
#include <functional>
#include <vector>

namespace gravida
{

struct TriangleMesh
{
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 3>> triangles;

  bool empty() const { return triangles.empty(); }
};

/// Topology and geometry of a triangle mesh, as `gravida info` reports it.
struct MeshProperties
{
  std::size_t points = 0;
  std::size_t triangles = 0;
  std::size_t edges = 0;
  std::size_t boundaryEdges = 0;       ///< edges used by one triangle only
  std::size_t nonManifoldEdges = 0;    ///< edges used by three or more triangles
  std::size_t nonManifoldVertices = 0; ///< vertices whose triangle fan is not one disc
  std::size_t inconsistentEdges = 0; ///< manifold edges whose two triangles disagree in orientation
  std::size_t degenerateTriangles = 0;
  std::size_t components = 0; ///< connected components (through shared vertices)
  bool closed = false;        ///< no boundary edges and manifold
  bool manifold = false;      ///< every edge has at most two triangles and every vertex one fan
  bool consistentlyOriented = false;
  double area = 0.0;         ///< mm^2
  double signedVolume = 0.0; ///< mm^3, positive when the normals point outward (closed meshes)
  Eigen::Vector3d boundsMin{ 0, 0, 0 };
  Eigen::Vector3d boundsMax{ 0, 0, 0 };
  int eulerCharacteristic = 0;
};

/// Computes MeshProperties. Linear in the mesh size apart from an edge sort.
MeshProperties computeMeshProperties(const TriangleMesh& mesh);

/// Whether every edge is used as often from a to b as from b to a (and at least once each way):
/// the boundary of a volume, manifold or not (two pockets of the fat layer touching along a
/// no-fat line), whose winding number is defined everywhere off it.
bool isWatertight(const TriangleMesh& mesh);

/// Removes connected components (through shared vertices) whose enclosed volume is below
/// `minVolume` in magnitude; returns how many were removed. Unused points are dropped.
std::size_t removeSmallComponents(TriangleMesh& mesh, double minVolume);

/// Removes the connected components (through shared vertices) for which drop(piece, signed
/// volume) holds, the piece being the component as a mesh of its own (positive volume: an outer
/// surface, negative: a cavity's, for an outward mesh). Components enclosing `largestAsked` mm^3
/// or more are kept without asking. Returns how many were removed; unused points are dropped.
std::size_t removeComponentsIf(TriangleMesh& mesh,
  double largestAsked,
  const std::function<bool(const TriangleMesh& piece, double signedVolume)>& drop);

/// Keeps only the component that encloses the largest volume (the outer surface of a shell such as
/// the uterine wall, whose mesh also holds its inner surface); returns how many were removed.
std::size_t keepLargestComponent(TriangleMesh& mesh);

/// The signed volume of computeMeshProperties alone (mm^3, positive for outward normals).
double signedVolume(const TriangleMesh& mesh);

/// Reverses every triangle's orientation in place.
void flipOrientation(TriangleMesh& mesh);

/// Appends another mesh's points and triangles (as further components; nothing is merged).
void appendMesh(TriangleMesh& mesh, const TriangleMesh& other);

/// The boundary of a tetrahedral mesh: the faces that belong to one tetrahedron only, each turned
/// to face away from its tetrahedron (outward, whatever the tetrahedra's own orientation), on the
/// points the faces use. A shell's tetrahedra (the fat layer) give its outer and inner surfaces.
TriangleMesh tetrahedralBoundary(
  const std::vector<Eigen::Vector3d>& points, const std::vector<std::array<int, 4>>& tetrahedra);

} // namespace gravida
