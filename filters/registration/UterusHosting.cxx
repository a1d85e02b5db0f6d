#include "UterusHosting.h"

#include "CollisionModel.h"
#include "MeshGeometry.h"
#include "PointCloudIndex.h"
#include "TriangleMeshDistance.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <vtkSMPTools.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

namespace gravida
{
namespace
{
using Vec = Eigen::Vector3d;

double percentile(std::vector<double> v, double q)
{
  if (v.empty())
  {
    return 0;
  }
  const std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + long(k), v.end());
  return v[k];
}

/// 0 below 0, 1 above 1, and 3x^2 - 2x^3 between (C1).
double smoothstep(double x)
{
  const double f = std::clamp(x, 0.0, 1.0);
  return f * f * (3 - 2 * f);
}

/// Where the ray from p along unit dir first meets the surface, within `length` (sphere tracing
/// on the unsigned distance: no step passes the surface). `hit.distance` is the ray's length to
/// it. False when it does not within length.
bool shootRay(const TriangleMeshDistance& surface,
  const Vec& p,
  const Vec& dir,
  double length,
  TriangleMeshDistance::Closest& hit)
{
  double t = 0;
  for (int step = 0; step < 300 && t <= length; ++step)
  {
    const auto c = surface.closest(p + t * dir);
    if (c.triangle < 0)
    {
      return false;
    }
    if (c.distance < 0.05)
    {
      hit = c;
      hit.distance = t;
      return true;
    }
    t += c.distance;
  }
  return false;
}

} // namespace

double BulkSkin::distanceToBorder(const Eigen::Vector3d& p) const
{
  double d = std::numeric_limits<double>::infinity();
  for (int f = 0; f < 6; ++f)
  {
    if (cut[std::size_t(f)])
    {
      const int a = f % 3;
      d = std::min(d, f < 3 ? p[a] - fieldOfView.lo[a] : fieldOfView.hi[a] - p[a]);
    }
  }
  return d;
}

BulkSkin extractBulkSkin(const std::vector<const TriangleMesh*>& maternal,
  const std::vector<const TriangleMesh*>& others,
  double probe,
  double capMargin)
{
  BulkSkin out;
  // Specks and slivers apart from the bulk (a segmentation's, or a phantom's) are not skin.
  std::vector<TriangleMesh> pieces;
  for (const auto* m : maternal)
  {
    out.fieldOfView.extend(meshBounds(*m));
    pieces.push_back(*m);
    removeSmallComponents(pieces.back(), 0.02 * std::abs(signedVolume(*m)));
  }
  std::vector<const TriangleMesh*> kept;
  for (const auto& m : pieces)
  {
    kept.push_back(&m);
  }
  // The faces of the box the bulk is cut by: flat caps on them (more than 1 cm^2 within 0.05 mm of
  // the plane; a smooth belly's front has about 2 pi R 0.05 = 30 mm^2 there).
  std::array<double, 6> capArea{};
  for (const auto* m : kept)
  {
    for (const auto& t : m->triangles)
    {
      const Vec a = m->points[std::size_t(t[0])], b = m->points[std::size_t(t[1])],
                c = m->points[std::size_t(t[2])];
      for (int f = 0; f < 6; ++f)
      {
        const int d = f % 3;
        const double plane = f < 3 ? out.fieldOfView.lo[d] : out.fieldOfView.hi[d];
        const double flat = 0.05;
        if (std::abs(a[d] - plane) < flat && std::abs(b[d] - plane) < flat &&
            std::abs(c[d] - plane) < flat)
        {
          capArea[std::size_t(f)] += 0.5 * (b - a).cross(c - a).norm();
        }
      }
    }
  }
  for (int f = 0; f < 6; ++f)
  {
    out.cut[std::size_t(f)] = capArea[std::size_t(f)] > 100;
  }
  if (!out.fieldOfView.valid())
  {
    return out;
  }
  std::vector<std::unique_ptr<TriangleMeshDistance>> all;
  std::vector<Box3> boxes;
  for (const auto* list : { &maternal, &others })
  {
    for (const auto* m : *list)
    {
      if (!m->triangles.empty())
      {
        all.push_back(std::make_unique<TriangleMeshDistance>(*m));
        boxes.push_back(meshBounds(*m).padded(probe + 1));
      }
    }
  }
  for (const auto* m : kept)
  {
    const std::vector<Vec> n = areaWeightedVertexNormals(*m);
    std::vector<std::uint8_t> air(m->points.size(), 0);
    vtkSMPTools::For(0,
      vtkIdType(m->points.size()),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType i = b; i < e; ++i)
        {
          const Vec& p = m->points[std::size_t(i)];
          if (out.distanceToBorder(p) < capMargin)
          {
            continue;
          }
          const Vec q = p + probe * n[std::size_t(i)];
          if (out.distanceToBorder(q) < 0)
          {
            continue;
          }
          bool outside = true;
          for (std::size_t k = 0; k < all.size() && outside; ++k)
          {
            outside = !boxes[k].contains(q) || all[k]->signedDistance(q) > 0;
          }
          air[std::size_t(i)] = outside;
        }
      });
    std::map<int, int> index;
    for (const auto& t : m->triangles)
    {
      if (!air[std::size_t(t[0])] || !air[std::size_t(t[1])] || !air[std::size_t(t[2])])
      {
        continue;
      }
      std::array<int, 3> nt{};
      for (int k = 0; k < 3; ++k)
      {
        auto it = index.find(t[k]);
        if (it == index.end())
        {
          it = index.emplace(t[k], int(out.skin.points.size())).first;
          out.skin.points.push_back(m->points[std::size_t(t[k])]);
        }
        nt[k] = it->second;
      }
      out.skin.triangles.push_back(nt);
    }
  }
  out.points = out.skin.points.size();
  return out;
}

void UterusHostingOptions::validate() const
{
  auto positive = [](double v, const char* what)
  {
    if (!(v > 0) || !std::isfinite(v))
    {
      throw std::invalid_argument(std::string(what) + " must be positive");
    }
  };
  positive(dataWeight, "the weight of the targets");
  positive(fixedBeyond, "the distance beyond which nothing moves");
  positive(maxMatchDistance, "the largest correspondence distance");
  positive(convergence, "the convergence threshold");
  if (maxRounds < 1)
  {
    throw std::invalid_argument("at least one correspondence round is needed");
  }
  if (!(boneCover >= 0) || !std::isfinite(boneCover))
  {
    throw std::invalid_argument("the bones' cover must be 0 or more mm");
  }
  if (!(chestBelowFundus >= 0) || !std::isfinite(chestBelowFundus))
  {
    throw std::invalid_argument("the chest's level below the fundus must be 0 or more mm");
  }
  if (!(wallMargin >= 0) || !std::isfinite(wallMargin))
  {
    throw std::invalid_argument("the wall's margin must be 0 or more mm");
  }
  if (!(wallSpread >= 0) || !std::isfinite(wallSpread))
  {
    throw std::invalid_argument("the wall's spread must be 0 or more mm");
  }
  if (relaxRounds < 0 || !(relaxFrom >= 0) || !std::isfinite(relaxFrom))
  {
    throw std::invalid_argument("the relaxation's rounds and start must be 0 or more");
  }
  positive(refitStayLength, "the second fit's screening length");
  if (!(untangleRadius >= 0) || !std::isfinite(untangleRadius) || untangleRounds < 0 ||
      untangleRounds > 12)
  {
    throw std::invalid_argument(
      "the untangling radius must be 0 or more mm and its rounds from 0 to 12 (the radius grows "
      "by half each round)");
  }
}

std::vector<Eigen::Vector3d> hostUterus(const TriangleMesh& body,
  const std::vector<std::uint8_t>& roles,
  const TriangleMesh& uterus,
  const BulkSkin* bulk,
  double wall,
  const UterusHostingOptions& o,
  UterusHostingReport* reportOut,
  const ProgressCallback& progress,
  const std::vector<const TriangleMesh*>& bones)
{
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  UterusHostingReport report;
  const bool haveBulk = bulk && !bulk->skin.triangles.empty();
  const std::size_t n = body.points.size();
  if (!roles.empty() && roles.size() != n)
  {
    throw std::invalid_argument("the body's roles are not one per point");
  }
  auto role = [&](std::size_t k)
  { return roles.empty() ? std::uint8_t(HostingTarget) : roles[k]; };

  // 1. What may move: the skin within fixedBeyond of the uterus, but not the head, neck and arms.
  reportProgress(progress, 0.0, "free skin");
  const TriangleMeshDistance uterusDistance(uterus);
  std::vector<int> freeIndex(n, -1);
  int freeCount = 0;
  {
    std::vector<std::uint8_t> isFree(n, 0);
    vtkSMPTools::For(0,
      vtkIdType(n),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType i = b; i < e; ++i)
        {
          const std::size_t k = std::size_t(i);
          isFree[k] = role(k) != HostingExcluded &&
                      uterusDistance.closest(body.points[k]).distance <= o.fixedBeyond;
        }
      });
    for (std::size_t k = 0; k < n; ++k)
    {
      if (isFree[k])
      {
        freeIndex[k] = freeCount++;
      }
    }
  }
  report.freePoints = std::size_t(freeCount);
  report.fixedPoints = n - std::size_t(freeCount);
  if (freeCount == 0)
  {
    throw std::invalid_argument("the body has no point near the uterus that may move");
  }
  std::vector<std::vector<int>> neighbours(n);
  for (const auto& t : body.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      neighbours[std::size_t(t[k])].push_back(t[(k + 1) % 3]);
    }
  }
  for (auto& nb : neighbours)
  {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  // The smoother: the skin's bending energy |L D|^2, L the graph Laplacian (the mesh is nearly
  // uniform), over every vertex that has a free vertex in its ring; fixed vertices hold D = 0.
  std::vector<Eigen::Triplet<double>> lTriplets;
  int rows = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    bool touches = freeIndex[i] >= 0;
    for (int j : neighbours[i])
    {
      touches = touches || freeIndex[std::size_t(j)] >= 0;
    }
    if (!touches || neighbours[i].empty())
    {
      continue;
    }
    if (freeIndex[i] >= 0)
    {
      lTriplets.emplace_back(rows, freeIndex[i], 1.0);
    }
    // Inverse edge lengths as weights: vertices close together move alike (uniform weights let
    // the short edges of a marching-cubes mesh's slivers take as much difference as long ones,
    // and the slivers flip).
    double sum = 0;
    for (int j : neighbours[i])
    {
      sum += 1.0 / std::max(0.05, (body.points[std::size_t(j)] - body.points[i]).norm());
    }
    for (int j : neighbours[i])
    {
      if (freeIndex[std::size_t(j)] >= 0)
      {
        const double w =
          1.0 / std::max(0.05, (body.points[std::size_t(j)] - body.points[i]).norm()) / sum;
        lTriplets.emplace_back(rows, freeIndex[std::size_t(j)], -w);
      }
    }
    ++rows;
  }
  Eigen::SparseMatrix<double> L(rows, freeCount);
  L.setFromTriplets(lTriplets.begin(), lTriplets.end());
  const Eigen::SparseMatrix<double> LtL = Eigen::SparseMatrix<double>(L.transpose()) * L;

  std::vector<Vec> current = body.points;
  const std::vector<Vec> restNormals = areaWeightedVertexNormals(body);

  // 2. Correspondences, once, along rays from the uterus's spine: every body vertex p is seen from
  // o(p), its projection onto the middle half of a vertical segment through the uterus (moved back
  // until it lies deep in the body), and its target lies where the ray from o(p) through p meets
  // the bulk's skin (two-sided) or the uterus grown by the wall (one-sided: only beyond p). Body and
  // bulk are both star-shaped from that spine over the abdomen, so the rays map one onto the
  // other without folds; a vertex that faces away from its ray, or hides behind other skin, gets
  // none.
  reportProgress(progress, 0.1, "correspondences");
  Vec centre = Vec::Zero();
  for (const auto& p : uterus.points)
  {
    centre += p;
  }
  centre /= double(uterus.points.size());
  const Vec axis(0, 0, 1);
  double alo = 1e300, ahi = -1e300;
  for (const auto& p : uterus.points)
  {
    alo = std::min(alo, (p - centre).dot(axis));
    ahi = std::max(ahi, (p - centre).dot(axis));
  }
  const double halfSpine = 0.25 * (ahi - alo);
  const TriangleMeshDistance restBody(body);
  {
    auto deep = [&](const Vec& q) { return restBody.signedDistance(q) < -o.spineDepth; };
    for (int step = 0; step < 100 && !(deep(centre) && deep(centre + halfSpine * axis) &&
                                         deep(centre - halfSpine * axis));
         ++step)
    {
      centre.y() += 5; // posterior (LPS)
    }
  }
  auto spinePoint = [&](const Vec& p)
  { return Vec(centre + std::clamp((p - centre).dot(axis), -halfSpine, halfSpine) * axis); };

  std::unique_ptr<TriangleMeshDistance> skinDistance;
  std::vector<Vec> skinNormals;
  if (haveBulk)
  {
    skinDistance = std::make_unique<TriangleMeshDistance>(bulk->skin);
    skinNormals = areaWeightedVertexNormals(bulk->skin);
  }
  // The body follows the bulk over the abdomen: inside the field of view, and no higher than the
  // fundus (plus aboveFundus): above it the image's trunk is the lower chest, whose breasts a
  // segmentation made for the uterus rarely holds (the phantom's has none).
  double uterusTop = -1e300;
  for (const auto& p : uterus.points)
  {
    uterusTop = std::max(uterusTop, p.z());
  }
  auto followDistance = [&](const Vec& q)
  { return std::min(bulk->distanceToBorder(q), uterusTop + o.aboveFundus - q.z()); };
  auto fade = [&](const Vec& q) { return smoothstep(followDistance(q) / o.fadeWidth); };
  // The bones the skin must cover (one surface: only the unsigned distance is used).
  std::unique_ptr<TriangleMeshDistance> boneDistance;
  if (o.boneCover > 0 && haveBulk)
  {
    TriangleMesh all;
    for (const TriangleMesh* b : bones)
    {
      appendMesh(all, *b);
    }
    if (!all.triangles.empty())
    {
      boneDistance = std::make_unique<TriangleMeshDistance>(all);
    }
  }
  std::vector<std::uint8_t> boneStopped(n, 0);
  std::vector<Vec> bulkTarget(n, Vec::Zero()), wallTarget(n, Vec::Zero());
  std::vector<double> bulkWeight(n, 0.0);
  // How squarely a vertex faces its ray: targets weigh less as the skin turns away (a breast's
  // front towards its underside), so that targeted and untargeted skin blend instead of folding.
  std::vector<double> facing(n, 1.0);
  auto facingWeight = [&](double c)
  { return smoothstep((c - o.minimumFacing) / (1.0 - o.minimumFacing)); };
  std::vector<std::uint8_t> hasWallTarget(n, 0);
  std::vector<std::uint8_t> chestDropped(n, 0);
  vtkSMPTools::For(0,
    vtkIdType(n),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        const std::size_t k = std::size_t(i);
        const Vec& p = body.points[k];
        if (freeIndex[k] < 0 || role(k) != HostingTarget)
        {
          continue;
        }
        const Vec origin = spinePoint(p);
        Vec dir = p - origin;
        const double r = dir.norm();
        if (!(r > 1e-6))
        {
          continue;
        }
        dir /= r;
        if (restNormals[k].dot(dir) < o.minimumFacing)
        {
          continue; // facing away from the spine, or seen at a grazing angle
        }
        // Hidden behind other skin (the underside of a breast, seen through the abdomen's skin)?
        TriangleMeshDistance::Closest first;
        if (shootRay(restBody, origin, dir, r, first) && first.distance < r - 1.0)
        {
          continue;
        }
        if (haveBulk && bulk->fieldOfView.contains(p))
        {
          TriangleMeshDistance::Closest hit;
          if (shootRay(*skinDistance, origin, dir, r + o.maxMatchDistance, hit))
          {
            const auto& t = bulk->skin.triangles[std::size_t(hit.triangle)];
            const Vec sn = (skinNormals[std::size_t(t[0])] + skinNormals[std::size_t(t[1])] +
                             skinNormals[std::size_t(t[2])])
                             .normalized();
            const bool matched =
              sn.dot(dir) > o.minimumFacing && std::abs(hit.distance - r) < o.maxMatchDistance;
            const bool chestInwards = o.chestBelowFundus > 0 && hit.distance < r &&
                                      p.z() > uterusTop - o.chestBelowFundus;
            if (matched && chestInwards)
            {
              chestDropped[k] = 1;
            }
            else if (matched)
            {
              bulkTarget[k] = hit.point;
              if (boneDistance && hit.distance < r)
              {
                // Inwards: the skin stops where its ray first comes within boneCover of a bone,
                // seen from the vertex (sphere tracing on the unsigned distance), and at the
                // vertex itself when it already lies that close.
                double s = 0;
                while (s < r - hit.distance) // steps of at least 0.25 mm
                {
                  const double d = boneDistance->closest(p - s * dir).distance - o.boneCover;
                  if (d <= 0)
                  {
                    bulkTarget[k] = p - s * dir;
                    boneStopped[k] = 1;
                    break;
                  }
                  s += std::max(0.25, d);
                }
              }
              bulkWeight[k] = fade(hit.point);
              facing[k] = std::min(facingWeight(restNormals[k].dot(dir)), facingWeight(sn.dot(dir)));
            }
          }
        }
        // The wall: where the ray leaves the uterus grown by `wall` + wallMargin (the spine may lie
        // behind the uterus: the ray first enters it, then leaves it).
        auto exitAlong = [&](const Vec& u)
        {
          double t = 0;
          bool entered = false;
          for (int step = 0; step < 800 && t < r + o.maxMatchDistance; ++step)
          {
            const double d = uterusDistance.signedDistance(origin + t * u) - (wall + o.wallMargin);
            if (!entered)
            {
              if (d < 0)
              {
                entered = true;
                continue;
              }
              t += std::max(0.25, d);
            }
            else
            {
              if (d >= 0)
              {
                return t;
              }
              t += std::max(0.25, -d);
            }
          }
          return -1.0;
        };
        double t = exitAlong(dir);
        if (t > r)
        {
          // The skin between this vertex and its neighbours must clear the uterus too (a bump of
          // it, the fetal feet under the fundus, may rise between two rays once the skin is
          // stretched over it): the farthest exit of six rays wallSpread mm around, along this
          // one, but no more than wallSpread beyond its own exit (a ray that grazes another part
          // of the uterus, a breech's lower pole beside the hip bones, leaves it much farther out,
          // and pushing the skin there folded it).
          if (o.wallSpread > 0)
          {
            const double own = t;
            const Vec e1 = dir.unitOrthogonal(), e2 = dir.cross(e1);
            for (int j = 0; j < 6; ++j)
            {
              const double angle = j * M_PI / 3;
              const Vec u = (dir + o.wallSpread / own * (std::cos(angle) * e1 + std::sin(angle) * e2)).normalized();
              const double tj = exitAlong(u);
              if (tj > 0)
              {
                t = std::max(t, std::min(own + o.wallSpread, tj * u.dot(dir)));
              }
            }
          }
          wallTarget[k] = origin + t * dir;
          hasWallTarget[k] = 1;
        }
      }
    });
  for (std::size_t k = 0; k < n; ++k)
  {
    report.bulkTargets += bulkWeight[k] > 0;
    report.boneStops += bulkWeight[k] > 0 && boneStopped[k];
    report.chestTargetsDropped += chestDropped[k];
  }
  report.boneCover = boneDistance ? o.boneCover : 0.0;

  // 3. Rounds: one solve of (L^T L + beta W) D = beta W d each; a wall target joins once its
  // vertex lies short of it (the bulk, or the smoothing, may already carry it there).
  std::vector<std::uint8_t> wallActive(n, 0);
  double meanEdge = 0;
  std::size_t edgeCount = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int j : neighbours[i])
    {
      meanEdge += (body.points[std::size_t(j)] - body.points[i]).norm();
      ++edgeCount;
    }
  }
  meanEdge /= double(std::max<std::size_t>(1, edgeCount));
  // The screened bending operator decays over (1 / stay)^(1/4) edges.
  const double stay = std::pow(meanEdge / o.stayLength, 4.0);
  for (int round = 0; round < o.maxRounds; ++round)
  {
    reportProgress(progress, 0.2 + 0.6 * round / o.maxRounds, "solving the skin's displacement");
    std::size_t added = 0;
    for (std::size_t k = 0; k < n; ++k)
    {
      if (hasWallTarget[k] && !wallActive[k] && bulkWeight[k] < 0.5)
      {
        const Vec dir = (wallTarget[k] - spinePoint(body.points[k])).normalized();
        if ((wallTarget[k] - current[k]).dot(dir) > 0.5)
        {
          wallActive[k] = 1;
          ++added;
        }
      }
    }
    report.wallTargets =
      std::size_t(std::count(wallActive.begin(), wallActive.end(), std::uint8_t(1)));
    if (round > 0 && added == 0)
    {
      report.converged = true;
      break;
    }
    std::vector<Eigen::Triplet<double>> wTriplets;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(freeCount, 3);
    std::size_t targets = 0;
    for (std::size_t k = 0; k < n; ++k)
    {
      const int f = freeIndex[k];
      double w = 0;
      Vec d = Vec::Zero();
      if (f >= 0 && bulkWeight[k] > 0)
      {
        // Where the bulk fades out (the field of view's border), the target fades to staying;
        // but never short of the uterus grown by the wall along the same ray, wherever the bulk
        // is followed (the wall is a minimum: the fundus's top, near the image's border, stuck
        // out of a body that followed a faded bulk).
        w = facing[k];
        d = bulkWeight[k] * (bulkTarget[k] - body.points[k]);
        if (hasWallTarget[k])
        {
          const Vec dir = (wallTarget[k] - spinePoint(body.points[k])).normalized();
          if ((wallTarget[k] - body.points[k] - d).dot(dir) > 0)
          {
            w = 1;
            d = wallTarget[k] - body.points[k];
          }
        }
      }
      else if (f >= 0 && wallActive[k])
      {
        w = 1;
        d = wallTarget[k] - body.points[k];
      }
      if (w > 0)
      {
        wTriplets.emplace_back(f, f, o.dataWeight * w);
        rhs.row(f) = o.dataWeight * w * d.transpose();
        ++targets;
      }
    }
    if (targets == 0)
    {
      report.converged = true;
      break;
    }
    Eigen::SparseMatrix<double> W(freeCount, freeCount);
    W.setFromTriplets(wTriplets.begin(), wTriplets.end());
    // A little of D itself everywhere: the bending energy alone leaves rigid motions free (the
    // back would follow the belly); this fades the displacement over about stayLength.
    Eigen::SparseMatrix<double> I(freeCount, freeCount);
    I.setIdentity();
    const Eigen::SparseMatrix<double> A = LtL + W + stay * I;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success)
    {
      throw std::runtime_error("the skin's displacement could not be solved (factorisation failed)");
    }
    const Eigen::MatrixXd D = solver.solve(rhs);
    double change = 0;
    for (std::size_t k = 0; k < n; ++k)
    {
      if (freeIndex[k] >= 0)
      {
        const Vec next = body.points[k] + D.row(freeIndex[k]).transpose();
        change = std::max(change, (next - current[k]).norm());
        current[k] = next;
      }
    }
    report.rounds = round + 1;
    report.lastRoundChange = change;
  }
  if (!report.converged)
  {
    report.converged = report.lastRoundChange < o.convergence;
  }

  // 3b. Skin that lies close in space but far along the surface (a breast's underside just above
  // the belly's top, the groin's two sides) must move alike, or one sheet passes through the
  // other: untargeted vertices take the mean displacement of the skin within sheetRadius around
  // them in space (Wendland weights), in proportion to how little of a target they have.
  if (o.sheetRadius > 0)
  {
    std::vector<Vec> freePoints;
    std::vector<std::size_t> freeVertex;
    for (std::size_t k = 0; k < n; ++k)
    {
      if (freeIndex[k] >= 0)
      {
        freePoints.push_back(body.points[k]);
        freeVertex.push_back(k);
      }
    }
    const PointCloudIndex index(freePoints);
    std::vector<Vec> D(n, Vec::Zero());
    for (std::size_t k = 0; k < n; ++k)
    {
      D[k] = current[k] - body.points[k];
    }
    std::vector<Vec> next = current;
    vtkSMPTools::For(0,
      vtkIdType(freeVertex.size()),
      [&](vtkIdType b, vtkIdType e)
      {
        std::vector<std::pair<std::size_t, double>> found;
        for (vtkIdType i = b; i < e; ++i)
        {
          const std::size_t k = freeVertex[std::size_t(i)];
          const double targeted = bulkWeight[k] > 0 ? facing[k] : wallActive[k] ? 1.0 : 0.0;
          if (targeted >= 1)
          {
            continue;
          }
          index.withinRadius(body.points[k], o.sheetRadius, found);
          Vec sum = Vec::Zero();
          double weights = 0;
          for (const auto& [j, d2] : found)
          {
            const double q = std::sqrt(d2) / o.sheetRadius;
            const double w = std::pow(1 - q, 4) * (4 * q + 1);
            sum += w * D[freeVertex[j]];
            weights += w;
          }
          if (weights > 0)
          {
            next[k] = body.points[k] + targeted * D[k] + (1 - targeted) * sum / weights;
          }
        }
      });
    current = std::move(next);
  }

  // 3c. Tangential relaxation, then the fit again: the targets and the smoother decide the shape,
  // not where along it the rest body's vertices lie, and stretched by the belly the rest mesh's
  // slivers become needles whose normals are noise (a fat layer's offset folds there; dihedral
  // angles of 167 degrees at 32 weeks). Each moved vertex steps halfway to its neighbours'
  // centroid within its tangent plane, then back onto the deformed surface (its closest point,
  // unless that lies farther than the step, another sheet, or is a corner). The relaxed skin, its
  // triangles even, is then fitted again from where it lies (steps 1 to 3b with it as the rest
  // body): the sliding moved the vertices off their rays, and the second fit starts close to its
  // targets, so it follows them more closely than the first could from the rest body
  // (docs/embedding.md has the figures).
  // Where a vertex slides: every free vertex the fit moved more than relaxFrom, fully from 10 mm
  // more on (a vertex that hardly moved keeps its place on the rest body).
  std::vector<double> share(n, 0.0);
  std::size_t relaxing = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    if (freeIndex[k] >= 0)
    {
      share[k] =
        std::clamp(((current[k] - body.points[k]).norm() - o.relaxFrom) / 10.0, 0.0, 1.0);
      relaxing += share[k] > 0;
    }
  }
  if (o.relaxRounds > 0 && relaxing > 0)
  {
    reportProgress(progress, 0.8, "relaxing the skin's triangles");
    TriangleMesh shape = body;
    shape.points = current;
    const TriangleMeshDistance surface(shape);
    const std::vector<Vec> start = current;
    for (int round = 0; round < o.relaxRounds; ++round)
    {
      shape.points = current;
      const std::vector<Vec> normals = areaWeightedVertexNormals(shape);
      std::vector<Vec> next = current;
      vtkSMPTools::For(0,
        vtkIdType(n),
        [&](vtkIdType b, vtkIdType e)
        {
          for (vtkIdType i = b; i < e; ++i)
          {
            const std::size_t k = std::size_t(i);
            if (share[k] <= 0 || neighbours[k].empty())
            {
              continue;
            }
            Vec c = Vec::Zero();
            for (int j : neighbours[k])
            {
              c += current[std::size_t(j)];
            }
            c /= double(neighbours[k].size());
            Vec t = c - current[k];
            t -= t.dot(normals[k]) * normals[k];
            const Vec p = current[k] + 0.5 * share[k] * t;
            // The closest point, unless it is a corner of the surface (points near a crease
            // would all land on it: two vertices at one place) or lies farther than the step.
            const auto onSkin = surface.closest(p);
            bool corner = false;
            for (const int v : shape.triangles[std::size_t(onSkin.triangle)])
            {
              corner = corner || (onSkin.point - start[std::size_t(v)]).squaredNorm() < 1e-12;
            }
            next[k] =
              !corner && onSkin.distance <= 0.5 * share[k] * t.norm() ? onSkin.point : p;
          }
        });
      current = std::move(next);
    }
    std::size_t slid = 0;
    double largestSlide = 0;
    for (std::size_t k = 0; k < n; ++k)
    {
      const double slide = (current[k] - start[k]).norm();
      largestSlide = std::max(largestSlide, slide);
      slid += slide > 0.1;
    }
    // The fit again, from the relaxed skin, screened over refitStayLength: it corrects the first
    // where that fell short of its targets, and a second fit screened as the first drags the skin
    // without targets (beyond the field of view) as far again.
    TriangleMesh relaxed = body;
    relaxed.points = std::move(current);
    UterusHostingOptions again = o;
    again.relaxRounds = 0;
    again.untangleRounds = 0; // below, against the rest body (the relaxed one may cross itself)
    again.stayLength = o.refitStayLength;
    UterusHostingReport second;
    current = hostUterus(relaxed,
      roles,
      uterus,
      bulk,
      wall,
      again,
      &second,
      [&](double f, const std::string& step) { reportProgress(progress, 0.82 + 0.12 * f, step); },
      bones);
    second.firstRounds = report.rounds;
    second.firstConverged = report.converged;
    second.secondWallTargets = second.wallTargets;
    second.wallTargets = report.wallTargets;
    second.pointsRelaxed = slid;
    second.largestSlide = largestSlide;
    second.refitLargestMove = second.maxDisplacement;
    second.freePoints = report.freePoints;
    second.fixedPoints = report.fixedPoints;
    report = second;
    report.refitted = true;
    report.maxDisplacement = 0;
    report.pointsMoved = 0;
    report.farPointsMoved = 0;
    report.fitMax = 0; // (below, of the final skin)
  }

  // 3d. Skin that still crosses itself: around the crossing triangles (rest positions), each free
  // vertex's displacement is blended with the mean displacement in space around it (Wendland
  // weights over the radius; every point counts, a fixed one with its displacement of zero, so the
  // blend holds to the skin that may not move), fully at the crossing and not at
  // all at the radius. A displacement that varies slowly in space maps the rest body, which does
  // not cross itself, to a body that does not either; the radius grows until none is left.
  if (o.untangleRadius > 0 && o.untangleRounds > 0)
  {
    reportProgress(progress, 0.95, "untangling");
    const PointCloudIndex restIndex(body.points);
    TriangleMesh deformed = body;
    std::vector<std::uint8_t> untangled(n, 0);
    for (int round = 0;; ++round)
    {
      deformed.points = current;
      const auto pairs = selfIntersectingTriangles(deformed);
      if (round == 0)
      {
        report.crossingPairsFound = pairs.size();
      }
      report.crossingPairsLeft = pairs.size();
      if (pairs.empty() || round == o.untangleRounds)
      {
        break;
      }
      const double radius = o.untangleRadius * std::pow(1.5, round);
      std::vector<Vec> seeds;
      for (const auto& [a, b] : pairs)
      {
        for (const int t : { a, b })
        {
          for (const int v : body.triangles[std::size_t(t)])
          {
            seeds.push_back(body.points[std::size_t(v)]);
          }
        }
      }
      const PointCloudIndex seedIndex(seeds);
      std::vector<Vec> D(n);
      for (std::size_t k = 0; k < n; ++k)
      {
        D[k] = current[k] - body.points[k];
      }
      std::vector<Vec> next = current;
      vtkSMPTools::For(0,
        vtkIdType(n),
        [&](vtkIdType b, vtkIdType e)
        {
          std::vector<std::pair<std::size_t, double>> found;
          for (vtkIdType i = b; i < e; ++i)
          {
            const std::size_t k = std::size_t(i);
            if (freeIndex[k] < 0)
            {
              continue;
            }
            const double s = seedIndex.nearestDistance(body.points[k]) / radius;
            if (s >= 1)
            {
              continue;
            }
            const double alpha = std::pow(1 - s, 4) * (4 * s + 1);
            restIndex.withinRadius(body.points[k], radius, found);
            Vec sum = Vec::Zero();
            double weights = 0;
            for (const auto& [j, d2] : found)
            {
              const double q = std::sqrt(d2) / radius;
              const double w = std::pow(1 - q, 4) * (4 * q + 1);
              sum += w * D[j];
              weights += w;
            }
            if (weights > 0)
            {
              next[k] = body.points[k] + (1 - alpha) * D[k] + alpha * sum / weights;
            }
            untangled[k] = 1;
          }
        });
      current = std::move(next);
      report.untangleRounds = round + 1;
      report.untangleRadiusUsed = radius;
    }
    report.pointsUntangled = std::size_t(std::count(untangled.begin(), untangled.end(), 1));
  }

  // 4. How closely the skin follows the bulk's over the trunk, away from the field of view's border (where the
  // bulk is cut and the body fades from following it to staying).
  if (haveBulk)
  {
    TriangleMesh deformed = body;
    deformed.points = current;
    const TriangleMeshDistance bd(deformed);
    std::vector<double> d(bulk->skin.points.size(), -1.0);
    vtkSMPTools::For(0,
      vtkIdType(d.size()),
      [&](vtkIdType b, vtkIdType e)
      {
        for (vtkIdType i = b; i < e; ++i)
        {
          const Vec& q = bulk->skin.points[std::size_t(i)];
          // The chest is not pulled onto the bulk (chestBelowFundus): its bulk skin inside the
          // body is not followed, by design.
          if (o.chestBelowFundus > 0 && q.z() > uterusTop - o.chestBelowFundus &&
              bd.signedDistance(q) < 0)
          {
            continue;
          }
          if (followDistance(q) >= o.fadeWidth)
          {
            // Over the trunk: the bulk beside the thighs (which have no targets) is not followed.
            const auto c = bd.closest(q);
            const auto& t = body.triangles[std::size_t(c.triangle)];
            if (role(std::size_t(t[0])) != HostingFollow)
            {
              d[std::size_t(i)] = c.distance;
            }
          }
        }
      });
    d.erase(std::remove(d.begin(), d.end(), -1.0), d.end());
    double s = 0;
    for (double v : d)
    {
      s += v;
      report.fitMax = std::max(report.fitMax, v);
    }
    report.fitMean = d.empty() ? 0 : s / double(d.size());
    report.fitP95 = percentile(d, 0.95);
    report.fitPoints = d.size();
    std::vector<double> back;
    for (std::size_t k = 0; k < n; ++k)
    {
      if (bulkWeight[k] >= 1)
      {
        back.push_back(skinDistance->closest(current[k]).distance);
      }
    }
    report.bodyToBulkP95 = percentile(back, 0.95);
  }

  // 5. Figures.
  for (std::size_t i = 0; i < current.size(); ++i)
  {
    const double d = (current[i] - body.points[i]).norm();
    report.maxDisplacement = std::max(report.maxDisplacement, d);
    report.pointsMoved += d > 0.1;
    if (d > 0 && uterusDistance.closest(body.points[i]).distance > o.fixedBeyond)
    {
      ++report.farPointsMoved;
    }
  }
  report.deformed = report.pointsMoved > 0;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  reportProgress(progress, 1.0, "deformed");
  if (reportOut)
  {
    *reportOut = report;
  }
  return current;
}

double lateralMisfit(const TriangleMesh& body,
  const TriangleMesh& uterus,
  double wall,
  double widening,
  double* levelOut,
  double* uterusWidthOut,
  double* trunkWidthOut)
{
  const TriangleMeshDistance bodyDistance(body);
  const Box3 ub = meshBounds(uterus);
  double worst = -1e300;
  for (double z = ub.lo.z() + 5; z < ub.hi.z(); z += 10)
  {
    double lo = 1e300, hi = -1e300, ylo = 1e300, yhi = -1e300;
    for (const auto& p : uterus.points)
    {
      if (std::abs(p.z() - z) <= 5)
      {
        lo = std::min(lo, p.x());
        hi = std::max(hi, p.x());
        ylo = std::min(ylo, p.y());
        yhi = std::max(yhi, p.y());
      }
    }
    if (lo > hi)
    {
      continue;
    }
    // March left and right to the skin from the trunk's middle at this level (front to back, near
    // the uterus's middle).
    const double mid = 0.5 * (lo + hi);
    double blo = 1e300, bhi = -1e300;
    for (const auto& p : body.points)
    {
      if (std::abs(p.z() - z) <= 5 && std::abs(p.x() - mid) <= 30)
      {
        blo = std::min(blo, p.y());
        bhi = std::max(bhi, p.y());
      }
    }
    if (blo > bhi)
    {
      continue;
    }
    (void)ylo;
    (void)yhi;
    const Vec start(mid, 0.5 * (blo + bhi), z);
    if (bodyDistance.signedDistance(start) >= 0)
    {
      continue; // the level is not inside the trunk at all (checked by the inside-body test)
    }
    double width = 0;
    for (double dir : { -1.0, 1.0 })
    {
      Vec p = start;
      for (int step = 0; step < 400; ++step)
      {
        const double d = bodyDistance.signedDistance(p);
        if (d >= 0)
        {
          break;
        }
        p.x() += dir * std::max(1.0, -d);
      }
      width += std::abs(p.x() - start.x());
    }
    const double need = (hi - lo) + 2 * wall;
    const double misfit = 0.5 * (need - widening * width);
    if (misfit > worst)
    {
      worst = misfit;
      if (levelOut)
        *levelOut = z;
      if (uterusWidthOut)
        *uterusWidthOut = hi - lo;
      if (trunkWidthOut)
        *trunkWidthOut = width;
    }
  }
  return worst;
}

FoldFigures foldFigures(const TriangleMesh& before,
  const std::vector<Eigen::Vector3d>& after,
  const std::vector<std::uint8_t>* mask)
{
  FoldFigures f;
  auto faceNormal = [](const std::vector<Vec>& p, const std::array<int, 3>& t)
  {
    const Vec n =
      (p[std::size_t(t[1])] - p[std::size_t(t[0])]).cross(p[std::size_t(t[2])] - p[std::size_t(t[0])]);
    const double l = n.norm();
    return l > 0 ? Vec(n / l) : Vec::Zero();
  };
  auto area = [](const std::vector<Vec>& p, const std::array<int, 3>& t)
  {
    return 0.5 *
           (p[std::size_t(t[1])] - p[std::size_t(t[0])]).cross(p[std::size_t(t[2])] - p[std::size_t(t[0])]).norm();
  };
  // Slivers (a marching-cubes mesh has many) would dominate: only triangles of at least a tenth of
  // the mean area, edges of at least a third of the mean length.
  double meanArea = 0, meanEdge = 0;
  for (const auto& t : before.triangles)
  {
    meanArea += area(before.points, t);
    meanEdge += (before.points[std::size_t(t[1])] - before.points[std::size_t(t[0])]).norm();
  }
  meanArea /= double(std::max<std::size_t>(1, before.triangles.size()));
  meanEdge /= double(std::max<std::size_t>(1, before.triangles.size()));
  const double minimumArea = 0.1 * meanArea, minimumEdge = meanEdge / 3;
  std::map<std::pair<int, int>, int> edges;
  for (std::size_t t = 0; t < before.triangles.size(); ++t)
  {
    const auto& tri = before.triangles[t];
    for (int k = 0; k < 3; ++k)
    {
      const int a = tri[k], b = tri[(k + 1) % 3];
      if (mask && (!(*mask)[std::size_t(a)] || !(*mask)[std::size_t(b)]))
      {
        continue;
      }
      const auto key = std::minmax(a, b);
      auto it = edges.find(key);
      if (it == edges.end())
      {
        edges.emplace(key, int(t));
        const double l0 = (before.points[std::size_t(a)] - before.points[std::size_t(b)]).norm();
        const double l1 = (after[std::size_t(a)] - after[std::size_t(b)]).norm();
        if (l0 > minimumEdge)
        {
          f.largestStretch = std::max(f.largestStretch, l1 / l0);
          f.largestCompression = std::min(f.largestCompression, l1 / l0);
        }
        continue;
      }
      const auto& other = before.triangles[std::size_t(it->second)];
      if (area(before.points, tri) < minimumArea || area(before.points, other) < minimumArea)
      {
        continue; // slivers of the mesher: their normals mean little
      }
      auto angle = [](const Vec& u, const Vec& v)
      { return std::acos(std::clamp(u.dot(v), -1.0, 1.0)) * 180 / M_PI; };
      const double a0 = angle(faceNormal(before.points, tri), faceNormal(before.points, other));
      const double a1 = angle(faceNormal(after, tri), faceNormal(after, other));
      f.largestDihedralChange = std::max(f.largestDihedralChange, std::abs(a1 - a0));
      f.sharpestBefore = std::max(f.sharpestBefore, a0);
      f.sharpestAfter = std::max(f.sharpestAfter, a1);
    }
  }
  return f;
}

} // namespace gravida
