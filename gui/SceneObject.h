// One object the workstation shows: an image, a label map, a mesh or a landmark set, with how it
// is drawn. Plain data (no Qt), filled by the loader and the tools, owned by the Scene.
#pragma once

#include "ImageVolume.h"
#include "LabelTable.h"
#include "Landmarks.h"
#include "MeshPlaneCut.h"
#include "TriangleMesh.h"

#include <Eigen/Geometry>
#include <vtkSmartPointer.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

class vtkPolyData;

namespace gravida
{

enum class ObjectKind
{
  Image,
  Labels,
  Mesh,
  Landmarks
};

/// What a mesh stands for: drawn and defaulted accordingly.
enum class MeshRole
{
  Tissue,    ///< a UFU or phantom tissue (ufu/, truth/, reconstruct output)
  Body,      ///< the skin (translucent in 3-D)
  Skeleton,  ///< a bone
  Collision, ///< a collision representation (hidden at first)
  Other
};

std::string toString(ObjectKind kind);
std::string toString(MeshRole role);

struct SceneObject
{
  int id = 0; ///< given by the Scene, stable while the object lives
  ObjectKind kind = ObjectKind::Mesh;
  std::string name;           ///< "fetal body", "image", "landmarks"
  std::string group;          ///< where it came from: a folder's name, "embedding", "phantom"
  std::filesystem::path file; ///< the file it was read from; empty when computed
  /// What reading it found worth saying (the status bar's notes on opening): a NIfTI header's
  /// two transforms disagreeing, a label map named by Gravida's table for want of its own.
  std::vector<std::string> notes;
  bool visible = true;
  std::array<double, 3> color{ { 0.8, 0.8, 0.8 } }; ///< 0..1
  double opacity = 1.0;

  // Image: window and level of the grey scale (auto: 1st to 99.5th percentile).
  std::shared_ptr<const IntensityImage> image;
  double window = 1, level = 0.5;
  double autoWindow = 1, autoLevel = 0.5, minimum = 0, maximum = 1;

  // Labels: the map and its table (names, colours; the table's visibility per label).
  std::shared_ptr<const LabelMap> labels;
  LabelTable table;
  /// Per label, what the status bar adds after the tissue's name: a voxel model's tissue
  /// properties (conductivity, permittivity, density at its frequency).
  std::map<LabelValue, std::string> labelDetails;

  // Mesh: kernel and VTK forms of the same triangles, and a lighter copy for the 3-D view.
  MeshRole role = MeshRole::Other;
  std::shared_ptr<const TriangleMesh> mesh;
  vtkSmartPointer<vtkPolyData> polyData;
  /// What the 3-D view draws: the mesh itself up to DisplayTriangles triangles, else a vertex
  /// clustering of it to about that many (VertexClustering.h), with smooth normals. The slices
  /// cut the full mesh.
  vtkSmartPointer<vtkPolyData> display;
  bool outline = true; ///< its outline is drawn on the slices
  bool wireframe = false; ///< drawn as its edges in 3-D (the fat layer's tetrahedra)
  /// A rigid motion the 3-D view applies to the mesh while a simulation moves it live; the slices
  /// show the mesh without it until the motion is baked into the points (Identity otherwise).
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  /// Per-point regions of a body mesh (BodyRegion values; empty when unknown).
  std::vector<std::uint8_t> regions;
  /// Signed distance of each vertex of `display` to the segmentation boundary of its tissue
  /// (mm); empty until computed.
  std::vector<double> boundaryDistance;
  bool showBoundaryDistance = false;

  // Landmarks (LPS mm).
  LandmarkSet landmarks;

  /// The slab index of the mesh for a world axis (0 x, 1 y, 2 z), built on first use.
  const MeshSlabIndex& slabIndex(int axis) const;
  /// Forgets the slab indices (the mesh's points changed).
  void resetSlabIndices();

private:
  mutable std::array<std::shared_ptr<MeshSlabIndex>, 3> Slabs;
  mutable std::shared_ptr<std::mutex> SlabMutex = std::make_shared<std::mutex>();
};

using SceneObjectPtr = std::shared_ptr<SceneObject>;

/// Triangles a mesh keeps in the 3-D view (llvmpipe draws about 4 million a second).
constexpr std::size_t DisplayTriangles = 25000;

/// Fills `display` from `polyData` (see there). Thread-safe for different objects.
void buildDisplayMesh(SceneObject& mesh, std::size_t maxTriangles = DisplayTriangles);

/// Display defaults by tissue name: colour from the table (the project's when absent there), the
/// skin and the outer shells translucent.
void applyMeshDefaults(SceneObject& mesh, const LabelTable* table = nullptr);

/// Body for the skin and the maternal envelope ("body", "maternal tissue", ...), else Tissue.
MeshRole meshRoleForName(const std::string& name);

/// 1st and 99.5th percentiles of an image, as the window and level of its grey scale.
void computeAutoWindow(SceneObject& image);

} // namespace gravida
