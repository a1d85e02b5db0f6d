#include "MeshSelfIntersection.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <iterator>
#include <utility>
#include <vector>

namespace gravida
{

SelfIntersectionReport selfIntersections(const TriangleMesh& mesh, bool asSoup)
{
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Point = Kernel::Point_3;
  using Mesh = CGAL::Surface_mesh<Point>;
  namespace PMP = CGAL::Polygon_mesh_processing;
  SelfIntersectionReport report;
  std::vector<Point> points;
  points.reserve(mesh.points.size());
  for (const auto& p : mesh.points)
  {
    points.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
  {
    faces.push_back({ { static_cast<std::size_t>(t[0]),
      static_cast<std::size_t>(t[1]),
      static_cast<std::size_t>(t[2]) } });
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces))
  {
    if (!asSoup)
    {
      return report;
    }
    // Where more than two triangles share an edge, or a vertex's triangles form several fans,
    // the points are duplicated (CGAL's orient_polygon_soup): the triangles that met there then
    // touch at equal points, counted in `touching`.
    PMP::orient_polygon_soup(points, faces);
    if (!PMP::is_polygon_soup_a_polygon_mesh(faces))
    {
      return report;
    }
  }
  Mesh m;
  PMP::polygon_soup_to_polygon_mesh(points, faces, m);
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections<CGAL::Parallel_if_available_tag>(m, std::back_inserter(pairs));
  report.checked = true;
  report.pairs = pairs.size();
  bool located = false;
  for (const auto& [f, g] : pairs)
  {
    std::vector<Point> a, b;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m))
      a.push_back(m.point(v));
    for (auto v : CGAL::vertices_around_face(m.halfedge(g), m))
      b.push_back(m.point(v));
    bool touch = false;
    for (const Point& p : a)
      for (const Point& q : b)
        touch = touch || p == q;
    report.touching += touch ? 1 : 0;
    if (!touch)
    {
      // The faces were added in the soup's order: face i is the mesh's triangle i.
      report.crossingTriangles.push_back({ { static_cast<std::size_t>(f), static_cast<std::size_t>(g) } });
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto* t : { &a, &b })
      {
        for (const Point& p : *t)
        {
          c += Eigen::Vector3d(p.x(), p.y(), p.z()) / double(a.size() + b.size());
        }
      }
      if (!located)
      {
        report.firstCrossing = c;
        located = true;
      }
      if (report.crossings.size() < SelfIntersectionReport::listed)
      {
        report.crossings.push_back(c);
      }
    }
  }
  return report;
}

} // namespace gravida
