#include "CheckCommand.h"

#include "IOError.h"
#include "JsonReport.h"
#include "LabelTableIO.h"
#include "MeshChecks.h"
#include "MeshIO.h"
#include "MeshRender.h"
#include "ModelFolder.h"
#include "ModelVoxelization.h"
#include "VertexClustering.h"
#include "VtkMeshConversion.h"

#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <ostream>
#include <sstream>

namespace gravida
{

namespace
{
enum class Part
{
  Body,
  Unit,
  Bone,
  Fat
};

struct CheckedMesh
{
  std::string name; ///< as the report names it ("the body", "amniotic fluid", "bone L4", ...)
  std::string file; ///< in the model folder
  Part part;
  const TriangleMesh* mesh;
};

nlohmann::json point(const Eigen::Vector3d& p)
{
  return { p.x(), p.y(), p.z() };
}

std::string where(const Eigen::Vector3d& p)
{
  std::ostringstream s;
  s.precision(4);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// A picture needs no more than some 60 000 triangles a mesh (the reconstruction's have up to a
// million): vertex clustering, as the workstation's 3-D view (not for the translucent skin).
vtkSmartPointer<vtkPolyData> forDisplay(const TriangleMesh& mesh)
{
  constexpr std::size_t most = 60000;
  return toPolyData(mesh.triangles.size() <= most
      ? mesh
      : clusterVertices(mesh, clusterCellForTriangles(computeMeshProperties(mesh).area, most)));
}

// The unit close up: the tissues around the fetus (wall, endometrium, fluid) and the bones
// translucent, the placenta half, the fetus and its organs opaque; framed on the unit.
// `files`, when given, the unit's mesh files (a folder of meshes: each in the colour of the table
// beside it, else its tissue's).
void renderUnit(const WomanModel& model, int size, const std::filesystem::path& png,
  const std::vector<std::filesystem::path>& files = {})
{
  std::vector<vtkSmartPointer<vtkPolyData>> keep;
  std::vector<RenderItem> items;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (std::size_t i = 0; i < model.ufu.size(); ++i)
  {
    const auto& m = model.ufu[i];
    keep.push_back(forDisplay(m.mesh));
    const bool around = m.name == "uterine wall" || m.name == "amniotic fluid" || m.name == "endometrium";
    std::array<double, 3> colour = tissueColour(m.name);
    if (const auto rgb = i < files.size() ? meshColour(files[i]) : std::nullopt)
    {
      colour = { (*rgb)[0] / 255.0, (*rgb)[1] / 255.0, (*rgb)[2] / 255.0 };
    }
    items.push_back({ keep.back(), colour, around ? 0.2 : m.name == "placenta" ? 0.6 : 1.0 });
    for (const auto& p : m.mesh.points)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  for (const auto& b : model.skeleton)
  {
    keep.push_back(forDisplay(b.mesh));
    items.push_back({ keep.back(), { 0.93, 0.86, 0.70 }, 0.3 });
  }
  if (!model.body.empty())
  {
    keep.push_back(toPolyData(model.body)); // clustered, the translucent skin showed its flipped cells
    items.push_back({ keep.back(), { 0.95, 0.76, 0.65 }, 0.15 });
  }
  RenderOptions o;
  o.width = o.height = size;
  o.views = { "anterior", "left" };
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  const double r = 0.6 * (hi - lo).maxCoeff() + 20;
  o.focus = std::array<double, 6>{ c.x() - r, c.x() + r, c.y() - r, c.y() + r, c.z() - r, c.z() + r };
  renderMeshesToPng(items, o, png);
}
} // namespace

nlohmann::json runCheckJob(const CheckJob& job, std::ostream& log, const ProgressCallback& progress)
{
  const auto t0 = std::chrono::steady_clock::now();
  requireOutputFolder(job.outputFolder);
  reportProgress(progress, 0.0, "reading the model");
  // A model folder, or a folder of meshes and no body (gravida reconstruct's, a segmentation's
  // meshes from elsewhere): its meshes are checked as a unit's tissues, each apart from the others.
  std::error_code ec;
  const std::vector<std::filesystem::path> meshFiles =
    std::filesystem::exists(job.modelFolder / "body.vtp", ec) ? std::vector<std::filesystem::path>{}
                                                              : meshFilesIn(job.modelFolder);
  WomanModel model;
  if (meshFiles.empty())
  {
    ModelFolderReadOptions read;
    read.requireUfu = false;
    read.readCollision = false;
    model = readModelFolder(job.modelFolder, read);
  }
  else
  {
    for (const auto& f : meshFiles)
    {
      model.ufu.push_back({ tissueNameForFileStem(f.stem().string()), readMesh(f) });
    }
  }
  const TriangleMesh fat = fatLayerSurface(model);

  std::vector<CheckedMesh> meshes;
  if (meshFiles.empty())
  {
    meshes.push_back({ "the body", "body.vtp", Part::Body, &model.body });
  }
  for (std::size_t i = 0; i < model.ufu.size(); ++i)
  {
    const auto& m = model.ufu[i];
    meshes.push_back({ m.name,
      meshFiles.empty() ? "ufu/" + fileStemForTissue(m.name) + ".vtp" : meshFiles[i].filename().string(),
      Part::Unit,
      &m.mesh });
  }
  for (const auto& b : model.skeleton)
  {
    meshes.push_back({ "bone " + b.name, "skeleton/" + fileStemForTissue(b.name) + ".vtp", Part::Bone, &b.mesh });
  }
  if (!fat.empty())
  {
    meshes.push_back({ "the fat layer", model.fatTetrahedra.empty() ? "fat/outer.vtp + fat/inner.vtp" : "fat/fat.vtu",
      Part::Fat, &fat });
  }

  // Each mesh on its own.
  nlohmann::json meshJson = nlohmann::json::array();
  std::vector<MeshCheckFigures> figures(meshes.size());
  std::size_t meshesFailed = 0;
  reportProgress(progress, 0.05, "self-intersections");
  vtkSMPTools::For(0, vtkIdType(meshes.size()), 1,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        figures[std::size_t(i)] = checkMesh(*meshes[std::size_t(i)].mesh);
      }
    });
  for (std::size_t i = 0; i < meshes.size(); ++i)
  {
    const MeshCheckFigures& f = figures[i];
    meshesFailed += !f.passed();
    nlohmann::json m = { { "name", meshes[i].name },
      { "file", meshes[i].file },
      { "triangles", f.properties.triangles },
      { "components", f.properties.components },
      { "closed", f.properties.closed },
      { "manifold", f.properties.manifold },
      { "oriented_outward", f.properties.inconsistentEdges == 0 && f.properties.signedVolume > 0 },
      { "boundary_edges", f.properties.boundaryEdges },
      { "non_manifold_edges", f.properties.nonManifoldEdges },
      { "non_manifold_vertices", f.properties.nonManifoldVertices },
      { "self_intersection_checked", f.self.checked },
      { "self_intersecting_pairs", f.self.pairs },
      { "touching_pairs", f.self.touching },
      { "volume_ml", f.properties.signedVolume / 1000 },
      { "passed", f.passed() } };
    if (f.self.pairs > f.self.touching)
    {
      m["first_crossing_lps_mm"] = point(f.self.firstCrossing);
      nlohmann::json where = nlohmann::json::array();
      for (const auto& c : f.self.crossings)
      {
        where.push_back(point(c));
      }
      m["crossings_lps_mm"] = where; // the first 100 pairs' centres
    }
    meshJson.push_back(m);
  }

  const double selfSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Meshes against each other: the unit's tissues are a partition (none inside another); bones,
  // fat and unit apart; everything inside the body.
  std::vector<std::unique_ptr<MeshSideTest>> side(meshes.size());
  std::vector<std::vector<std::array<double, 3>>> keys(meshes.size());
  auto bounds = [&](std::size_t i) -> const MeshProperties& { return figures[i].properties; };
  // The side test needs a closed mesh of one orientation: an inward one is turned (the figures
  // above report it); one with boundary edges or edges whose triangles disagree is not tested
  // against (its pairs are listed as such). A mesh pinched to an edge (four triangles there, a
  // fat layer's rim) still has an inside.
  auto testable = [&](std::size_t i)
  { return figures[i].properties.boundaryEdges == 0 && figures[i].properties.inconsistentEdges == 0; };
  auto sideOf = [&](std::size_t i) -> const MeshSideTest&
  {
    if (!side[i])
    {
      if (figures[i].properties.signedVolume < 0) // inward: turned
      {
        TriangleMesh outward = *meshes[i].mesh;
        flipOrientation(outward);
        side[i] = std::make_unique<MeshSideTest>(outward, job.tolerance);
      }
      else
      {
        side[i] = std::make_unique<MeshSideTest>(*meshes[i].mesh, job.tolerance);
      }
    }
    return *side[i];
  };
  nlohmann::json untested = nlohmann::json::array();
  auto boxesMeet = [&](std::size_t a, std::size_t b)
  {
    return (bounds(a).boundsMin.array() <= bounds(b).boundsMax.array() + job.tolerance).all() &&
      (bounds(b).boundsMin.array() <= bounds(a).boundsMax.array() + job.tolerance).all();
  };
  nlohmann::json overlaps = nlohmann::json::array();
  std::size_t pairsChecked = 0;
  for (std::size_t b = 0; b < meshes.size(); ++b)
  {
    reportProgress(progress, 0.5 + 0.45 * double(b) / double(meshes.size()), "overlaps with " + meshes[b].name);
    for (std::size_t a = 0; a < meshes.size(); ++a)
    {
      if (a == b)
      {
        continue;
      }
      const Part pa = meshes[a].part, pb = meshes[b].part;
      const bool inside = pb == Part::Body;
      const bool apart = pa != Part::Body && pb != Part::Body && !(pa == Part::Bone && pb == Part::Bone) &&
        !(pa == Part::Fat && pb == Part::Fat);
      if (!inside && !apart)
      {
        continue; // the body in nothing; bones may touch or interlock
      }
      if (!testable(b))
      {
        untested.push_back({ { "mesh", meshes[a].name }, { "other", meshes[b].name },
          { "why", "the other mesh is not closed or not consistently oriented" } });
        continue;
      }
      if (apart && !boxesMeet(a, b))
      {
        ++pairsChecked;
        continue;
      }
      // Where tissues meet they share vertices, which lie on the other mesh: no query for those.
      if (apart && keys[b].empty())
      {
        keys[b] = sortedVertexKeys(*meshes[b].mesh);
      }
      const WrongSide w = apart
        ? sideOf(b).wrongSide(pointsToQuery(meshes[a].mesh->points, bounds(b), job.tolerance, keys[b]), false)
        : sideOf(b).wrongSide(meshes[a].mesh->points, true);
      ++pairsChecked;
      if (w.vertices > 0)
      {
        overlaps.push_back({ { "mesh", meshes[a].name },
          { "other", meshes[b].name },
          { "rule", inside ? "inside" : "apart" },
          { "vertices", w.vertices },
          { "deepest_mm", w.deepest },
          { "where_lps_mm", point(w.where) } });
      }
    }
  }

  const double overlapSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - selfSeconds;
  bool rendered = false;
  std::vector<std::string> warnings;
  std::filesystem::create_directories(job.outputFolder); // everything computed: now write
  if (job.render)
  {
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display)
    {
      warnings.push_back("no X display: unit.png not rendered (run under xvfb-run)");
    }
    else if (!model.ufu.empty())
    {
      reportProgress(progress, 0.95, "picture");
      try
      {
        renderUnit(model, job.renderSize, job.outputFolder / "unit.png", meshFiles);
        rendered = true;
      }
      catch (const std::exception& e)
      {
        warnings.push_back(std::string("unit.png not rendered: ") + e.what()); // the checks stand
      }
    }
  }
  nlohmann::json doc;
  doc["generator"] = "gravida check";
  doc["model"] = std::filesystem::absolute(job.modelFolder).lexically_normal().string();
  doc["tolerance_mm"] = job.tolerance;
  doc["self_intersection_test"] = "CGAL Polygon_mesh_processing::self_intersections (pairs that only "
                                  "touch where two vertices share a position are counted apart)";
  doc["overlap_test"] = "signed distance of every vertex of one mesh to the other (unit tissues, bones "
                        "and fat apart from each other; everything inside the body; bones among "
                        "themselves not tested)";
  doc["meshes"] = meshJson;
  doc["meshes_failed"] = meshesFailed;
  doc["overlaps"] = overlaps;
  doc["pairs_checked"] = pairsChecked;
  doc["pairs_not_tested"] = untested;
  doc["passed"] = meshesFailed == 0 && overlaps.empty() && untested.empty();
  doc["picture"] = rendered ? "unit.png" : "";
  doc["warnings"] = warnings;
  doc["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  doc["seconds_parts"] = { { "reading_and_self_intersections", selfSeconds }, { "overlaps", overlapSeconds } };
  writeJsonReport(job.outputFolder / "checks.json", doc);

  log << "checked " << meshes.size() << " meshes of " << job.modelFolder.string() << ": " << meshesFailed
      << " failed (open, not manifold or crossing itself); " << pairsChecked << " pairs of meshes, "
      << overlaps.size() << " overlapping\n";
  for (std::size_t i = 0; i < meshes.size(); ++i)
  {
    const MeshCheckFigures& f = figures[i];
    if (!f.passed())
    {
      log << "  " << meshes[i].name << " (" << meshes[i].file << "): "
          << (f.properties.boundaryEdges > 0 ? std::to_string(f.properties.boundaryEdges) + " boundary edges, " : "")
          << (!f.properties.manifold ? "not manifold (" + std::to_string(f.properties.nonManifoldEdges) +
                 " edges in more than two triangles, " + std::to_string(f.properties.nonManifoldVertices) +
                 " pinched vertices), " : "")
          << (f.properties.inconsistentEdges > 0 || f.properties.signedVolume <= 0 ? "not oriented outward, " : "")
          << (f.self.pairs > f.self.touching
                 ? std::to_string(f.self.pairs - f.self.touching) + " pairs of triangles crossing, the first at " +
                   where(f.self.firstCrossing)
                 : std::string())
          << "\n";
    }
  }
  for (const auto& o : overlaps)
  {
    log << "  " << o["vertices"].get<std::size_t>() << " vertices of " << o["mesh"].get<std::string>()
        << (o["rule"] == "inside" ? " outside " : " inside ") << o["other"].get<std::string>() << ", by up to "
        << o["deepest_mm"].get<double>() << " mm at "
        << where(Eigen::Vector3d(o["where_lps_mm"][0].get<double>(), o["where_lps_mm"][1].get<double>(),
             o["where_lps_mm"][2].get<double>())) << "\n";
  }
  for (const auto& w : warnings)
  {
    log << "warning: " << w << "\n";
  }
  return doc;
}

} // namespace gravida
