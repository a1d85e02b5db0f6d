#include "ImplicitSurfaceMesher.h"

#include "MeshSelfIntersection.h"
#include "VtkMeshConversion.h"

#include <Eigen/Geometry>

#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace gravida
{

namespace
{
/// Projection moves every vertex on its own: where the surface passes close to grid nodes, the
/// corners of slivers can cross over and fold them onto their neighbours (the surface then
/// overlaps itself and signed distances to it lose their sign). Wherever a triangle turned against
/// its interpolated self, or two neighbours fold onto each other (normals more than 120 degrees
/// apart) more than they did before the projection, their corners go back to their interpolated
/// positions, until nothing is left to restore (at worst the interpolated mesh).
void restoreFoldedTriangles(TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& linear)
{
  auto unitNormal = [](const std::vector<Eigen::Vector3d>& x, const std::array<int, 3>& t)
  {
    const Eigen::Vector3d n = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
    const double l = n.norm();
    return l > 0 ? Eigen::Vector3d(n / l) : Eigen::Vector3d::Zero();
  };
  std::vector<std::pair<std::pair<int, int>, int>> halfEdges; // ((lo, hi), triangle)
  halfEdges.reserve(3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    for (int e = 0; e < 3; ++e)
    {
      const int a = mesh.triangles[t][e], b = mesh.triangles[t][(e + 1) % 3];
      halfEdges.push_back({ { std::min(a, b), std::max(a, b) }, static_cast<int>(t) });
    }
  }
  std::sort(halfEdges.begin(), halfEdges.end());
  std::vector<std::pair<int, int>> neighbours; // triangles sharing an edge
  for (std::size_t i = 0; i + 1 < halfEdges.size(); ++i)
  {
    if (halfEdges[i].first == halfEdges[i + 1].first)
    {
      neighbours.emplace_back(halfEdges[i].second, halfEdges[i + 1].second);
    }
  }
  std::vector<Eigen::Vector3d> before(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    before[t] = unitNormal(linear, mesh.triangles[t]);
  }
  std::vector<Eigen::Vector3d> after(mesh.triangles.size());
  for (int pass = 0; pass < 100; ++pass)
  {
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
      after[t] = unitNormal(mesh.points, mesh.triangles[t]);
    }
    std::size_t restored = 0;
    auto restore = [&](int t)
    {
      for (int k : mesh.triangles[t])
      {
        restored += mesh.points[k] != linear[k] ? 1 : 0;
        mesh.points[k] = linear[k];
      }
    };
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    {
      if (after[t].dot(before[t]) < 0)
      {
        restore(static_cast<int>(t));
      }
    }
    for (const auto& [s, t] : neighbours)
    {
      const double folded = after[s].dot(after[t]);
      if (folded < -0.5 && folded < before[s].dot(before[t]))
      {
        restore(s);
        restore(t);
      }
    }
    if (restored == 0)
    {
      return;
    }
  }
}

/// Two sheets of the surface a little more than a grid step apart (a thin part: the placenta's
/// rim, the brain's folds) can be projected through each other by triangles that are not
/// neighbours, which the fold test above does not see: CGAL's self-intersection check finds
/// them, and their corners go back to their interpolated positions (the flying-edges mesh does
/// not cross itself), then the fold test runs again, until nothing crosses. Every pass restores
/// some vertices for good, so it ends (at worst with the interpolated mesh).
void restoreCrossingTriangles(TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& linear)
{
  for (;;)
  {
    const SelfIntersectionReport r = selfIntersections(mesh);
    std::size_t restored = 0;
    for (const auto& pair : r.crossingTriangles)
    {
      for (std::size_t t : pair)
      {
        for (int k : mesh.triangles[t])
        {
          restored += mesh.points[k] != linear[k] ? 1 : 0;
          mesh.points[k] = linear[k];
        }
      }
    }
    if (restored == 0)
    {
      return;
    }
    restoreFoldedTriangles(mesh, linear);
  }
}
} // namespace

TriangleMesh meshImplicitFunction(const std::function<double(const Eigen::Vector3d&)>& f,
  const Box3& box, const ImplicitMeshOptions& options, const ProgressCallback& progress)
{
  TriangleMesh mesh;
  if (!box.valid())
  {
    return mesh;
  }
  const double h = options.spacing;
  const Box3 b = box.padded(2 * h);
  int n[3];
  for (int d = 0; d < 3; ++d)
  {
    n[d] = static_cast<int>(std::ceil((b.hi[d] - b.lo[d]) / h)) + 1;
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(n);
  image->SetSpacing(h, h, h);
  image->SetOrigin(b.lo.data());
  vtkNew<vtkFloatArray> values;
  values->SetNumberOfValues(static_cast<vtkIdType>(n[0]) * n[1] * n[2]);
  float* v = values->GetPointer(0);
  reportProgress(progress, 0.0, "sampling");
  // Narrow band: a block of B^3 samples whose centre value exceeds the block's half-diagonal
  // (times the Lipschitz bound of f) holds no surface; its samples take the clamped centre value.
  const int B = std::max(2, options.blockSize);
  const double halfDiagonal = 0.5 * std::sqrt(3.0) * B * h;
  const double clampValue = 10.0 * h;
  const int bx = (n[0] + B - 1) / B, by = (n[1] + B - 1) / B, bz = (n[2] + B - 1) / B;
  auto at = [&](int i, int j, int k) -> float& {
    return v[i + static_cast<std::size_t>(n[0]) * (j + static_cast<std::size_t>(n[1]) * k)];
  };
  vtkSMPTools::For(0,
    bz,
    [&](int kb0, int kb1)
    {
      std::vector<Eigen::Vector3d> points;
      std::vector<double> blockValues;
      for (int kb = kb0; kb < kb1; ++kb)
        for (int jb = 0; jb < by; ++jb)
          for (int ib = 0; ib < bx; ++ib)
          {
            const int i0 = ib * B, j0 = jb * B, k0 = kb * B;
            const int i1 = std::min(n[0], i0 + B), j1 = std::min(n[1], j0 + B),
                      k1 = std::min(n[2], k0 + B);
            const Eigen::Vector3d c =
              b.lo +
              h * Eigen::Vector3d(0.5 * (i0 + i1 - 1), 0.5 * (j0 + j1 - 1), 0.5 * (k0 + k1 - 1));
            // With a band test of its own, f at the centre is needed for skipped blocks only.
            const bool banded = static_cast<bool>(options.blockMayHoldSurface);
            const bool maySkip = !banded || !options.blockMayHoldSurface(c, halfDiagonal + h);
            const double fc = maySkip ? f(c) : 0.0;
            const bool empty =
              banded ? maySkip : std::abs(fc) > options.lipschitz * halfDiagonal + h;
            points.clear();
            for (int k = k0; k < k1; ++k)
              for (int j = j0; j < j1; ++j)
                for (int i = i0; i < i1; ++i)
                {
                  points.push_back(b.lo + h * Eigen::Vector3d(i, j, k));
                }
            blockValues.assign(points.size(), fc);
            if (!empty)
            {
              for (std::size_t p = 0; p < points.size(); ++p)
              {
                blockValues[p] = f(points[p]);
              }
            }
            std::size_t p = 0;
            for (int k = k0; k < k1; ++k)
              for (int j = j0; j < j1; ++j)
                for (int i = i0; i < i1; ++i)
                {
                  // Bounded values: flying edges interpolates, and far values may be huge.
                  at(i, j, k) =
                    static_cast<float>(std::clamp(blockValues[p++], -clampValue, clampValue));
                }
          }
    });
  // The border is outside by construction, so that every surface closes.
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
    {
      // Whole rows on the faces k and j = 0, n - 1; elsewhere only the two ends of the row.
      const bool face = j == 0 || k == 0 || j == n[1] - 1 || k == n[2] - 1;
      const int step = face ? 1 : std::max(1, n[0] - 1);
      for (int i = 0; i < n[0]; i += step)
      {
        float& x = at(i, j, k);
        x = std::max(x, static_cast<float>(h));
      }
    }
  image->GetPointData()->SetScalars(values);
  reportProgress(progress, 0.6, "contouring");
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 0.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  mesh = toTriangleMesh(contour->GetOutput());
  if (mesh.empty())
  {
    return mesh;
  }
  reportProgress(progress, 0.8, "projecting");
  if (options.projectionSteps > 0)
  {
    const std::vector<Eigen::Vector3d> linear = mesh.points;
    const double eps = 1e-4 * h + 1e-7;
    vtkSMPTools::For(0, static_cast<vtkIdType>(mesh.points.size()), [&](vtkIdType i0, vtkIdType i1) {
      for (vtkIdType i = i0; i < i1; ++i)
      {
        Eigen::Vector3d p = mesh.points[i];
        for (int s = 0; s < options.projectionSteps; ++s)
        {
          const double fp = f(p);
          if (std::abs(fp) < options.tolerance)
          {
            break;
          }
          Eigen::Vector3d g;
          for (int d = 0; d < 3; ++d)
          {
            Eigen::Vector3d e = Eigen::Vector3d::Zero();
            e[d] = eps;
            g[d] = (f(p + e) - f(p - e)) / (2 * eps);
          }
          const double g2 = g.squaredNorm();
          if (g2 < 1e-12)
          {
            break;
          }
          Eigen::Vector3d step = fp * g / g2;
          if (step.norm() > 0.5 * h)
          {
            break; // near a crease: keep the interpolated position
          }
          p -= step;
        }
        mesh.points[i] = p;
      }
    });
    restoreFoldedTriangles(mesh, linear);
    if (options.restoreCrossings)
    {
      reportProgress(progress, 0.9, "self-intersections");
      restoreCrossingTriangles(mesh, linear);
    }
  }
  if (signedVolume(mesh) < 0)
  {
    flipOrientation(mesh);
  }
  reportProgress(progress, 1.0, "done");
  return mesh;
}

} // namespace gravida
