#include "TissueSampling.h"

#include "BoundarySampling.h"
#include "FarFromPoints.h"
#include "MlsSurface.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <string>

namespace gravida
{
namespace
{
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
} // namespace

std::vector<TissueSamples> filteredSamples(const LabelMap& labels,
  std::vector<TissueSurface>& out,
  const ReconstructionOptions& o,
  const ProgressCallback& progress)
{
  std::vector<LabelValue> active;
  for (const auto& s : out)
  {
    if (s.labelVolume > 0)
    {
      active.push_back(s.label);
    }
  }
  auto t0 = Clock::now();
  std::vector<InterfaceSamples> interfaces = sampleInterfaces(labels, active);
  const double sampling = since(t0);
  std::map<LabelValue, TissueSamples> byLabel;
  std::map<LabelValue, TissueSurface*> surfaceOf;
  for (auto& s : out)
  {
    surfaceOf[s.label] = &s;
    s.secondsSampling += sampling / std::max<std::size_t>(1, active.size());
  }
  // Each interface is filtered with the tissue of its two that has fewer samples (its owner; the
  // background owns none), together with the samples of that tissue's other interfaces near it:
  // the neighbourhoods of the PCA normals, the Plane Fit Criterion and the smoothing are those of
  // the owner's whole surface, not of a patch of it (an eye touches the body, the brain and the
  // CSF: three patches of 90-555 samples alone, with k = 120, got poor normals and planes). Both
  // tissues of an interface still get the very same filtered samples.
  //
  //
  // The other tissue's cloud holds the same interface as context where it continues that
  // tissue's own surfaces (within twice the support of them, facing the same way), and projects
  // it there too: such a sample lies at the mean of the two projections, each weighted by the
  // share of its tissue's samples the interface is (1 / the tissue's raw count). Two tissues of a
  // size both guide the face between them (white-matter tracts, where the smaller one's view
  // alone rounded its end into itself: JHU's left sagittal stratum, p95 1.06 x Slicer's -> 0.99);
  // a small organ in a large one keeps most of the say (the fetal brain in the body: the body's
  // view of the face between them lies 1.3 mm on average from the brain's, drawn towards the
  // body's other surfaces around it; with equal weights the brain's mean distance went 0.154 ->
  // 0.187 mm).
  std::map<LabelValue, std::size_t> rawCount;
  for (auto& face : interfaces)
  {
    for (LabelValue v : { face.lower, face.upper })
    {
      if (surfaceOf.count(v))
      {
        rawCount[v] += face.samples.points.size();
        surfaceOf[v]->samples += face.samples.points.size();
      }
    }
  }
  auto ownerOf = [&](const InterfaceSamples& f)
  {
    if (!surfaceOf.count(f.lower))
    {
      return f.upper;
    }
    if (!surfaceOf.count(f.upper))
    {
      return f.lower;
    }
    return rawCount[f.lower] <= rawCount[f.upper] ? f.lower : f.upper;
  };
  std::map<LabelValue, std::vector<std::size_t>> owned;
  for (std::size_t i = 0; i < interfaces.size(); ++i)
  {
    owned[ownerOf(interfaces[i])].push_back(i);
  }
  // Per interface and raw sample, the owner's projection and the other tissue's (its context),
  // normals outward from the lower label; the owner's outlier removal decides which are kept.
  struct View
  {
    std::vector<Eigen::Vector3d> point, normal;
    std::vector<char> seen;
  };
  std::vector<View> ownerView(interfaces.size()), otherView(interfaces.size());
  for (std::size_t i = 0; i < interfaces.size(); ++i)
  {
    for (View* v : { &ownerView[i], &otherView[i] })
    {
      v->point.resize(interfaces[i].samples.points.size());
      v->normal.resize(interfaces[i].samples.points.size());
      v->seen.assign(interfaces[i].samples.points.size(), 0);
    }
  }
  const double contextReach = 2.0 * o.support;
  int done = 0;
  for (const auto& [owner, mine] : owned)
  {
    reportProgress(
      progress, 0.5 * done++ / std::max<std::size_t>(1, owned.size()), "filtering samples");
    t0 = Clock::now();
    // The owner's cloud: the samples of the interfaces it owns and, as context, those of its
    // other interfaces within twice the support of them; hints outward from the owner. Each
    // sample is tagged with its place in `where` (interface, raw sample), context negative
    // (-2 - place).
    std::vector<Eigen::Vector3d> pts, hints;
    std::vector<int> tags;
    std::vector<std::pair<std::size_t, std::size_t>> where;
    auto add = [&](std::size_t i,
                 bool context,
                 const std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>& take)
    {
      const InterfaceSamples& f = interfaces[i];
      const double sign = owner == f.lower ? 1.0 : -1.0;
      for (std::size_t j = 0; j < f.samples.points.size(); ++j)
      {
        const Eigen::Vector3d hint = sign * f.samples.outward[j];
        if (take(f.samples.points[j], hint))
        {
          pts.push_back(f.samples.points[j]);
          hints.push_back(hint);
          const int place = static_cast<int>(where.size());
          tags.push_back(context ? -2 - place : place);
          where.push_back({ i, j });
        }
      }
    };
    for (std::size_t i : mine)
    {
      add(i, false, [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return true; });
    }
    if (pts.empty())
    {
      continue;
    }
    {
      const std::vector<Eigen::Vector3d> own = pts; // the index refers to it while pts grows
      const PointCloudIndex ownIndex(own);
      const FarFromPoints ownFar(own, contextReach);
      // Context faces the way the owned samples near it face: the other side of a thin plate
      // (the placenta's uterine side behind its fluid side) is not context.
      std::vector<std::size_t> nearest;
      std::vector<double> d2;
      for (std::size_t i = 0; i < interfaces.size(); ++i)
      {
        const InterfaceSamples& f = interfaces[i];
        if ((f.lower == owner || f.upper == owner) && ownerOf(f) != owner)
        {
          add(i,
            true,
            [&](const Eigen::Vector3d& q, const Eigen::Vector3d& hint)
            {
              if (ownFar.far(q, contextReach))
              {
                return false;
              }
              ownIndex.nearest(q, 1, nearest, d2);
              return !nearest.empty() && d2[0] <= contextReach * contextReach &&
                     hint.dot(hints[nearest[0]]) > 0; // an owned sample's hint
            });
        }
      }
    }
    const int k = std::min<int>(o.neighbours, static_cast<int>(pts.size()));
    // One kD-tree of the raw samples for their normals and the first outlier pass.
    const auto tree = std::make_shared<PointCloudIndex>(pts);
    std::vector<Eigen::Vector3d> normals = estimatePcaNormals(pts, hints, std::max(k, 3), *tree);
    const double tNormals = since(t0);
    t0 = Clock::now();
    if (pts.size() >= 16)
    {
      MlsFilterOptions fo;
      fo.support = o.support;
      fo.outlierThreshold = o.outlierThreshold;
      fo.normalNeighbours = std::max(k, 3);
      fo.sphereFit = o.fit == MlsFit::Sphere;
      fo.outlierIterations = o.outlierIterations;
      fo.normalsAfterOutliers = o.normalsAfterOutliers;
      fo.normalsAfterSmoothing = o.normalsAfterSmoothing;
      filterPointSet(pts, normals, fo, tree, &tags);
    }
    const double tFilter = since(t0);
    for (std::size_t j = 0; j < pts.size(); ++j)
    {
      const bool context = tags[j] < 0;
      const auto [i, r] = where[context ? -2 - tags[j] : tags[j]];
      View& v = context ? otherView[i] : ownerView[i];
      v.point[r] = pts[j];
      v.normal[r] = owner == interfaces[i].lower ? normals[j] : Eigen::Vector3d(-normals[j]);
      v.seen[r] = 1;
    }
    // The owner and the tissues across the interfaces it owns share the times of this cloud.
    std::vector<LabelValue> concerned;
    for (std::size_t i : mine)
    {
      for (LabelValue v : { interfaces[i].lower, interfaces[i].upper })
      {
        if (surfaceOf.count(v) && std::find(concerned.begin(), concerned.end(), v) == concerned.end())
        {
          concerned.push_back(v);
        }
      }
    }
    for (LabelValue v : concerned)
    {
      surfaceOf[v]->secondsNormals += tNormals;
      surfaceOf[v]->secondsFiltering += tFilter;
    }
  }
  // Filtered samples per interface, normals outward from its lower label: the owner's, moved
  // towards the other tissue's view where it has one.
  std::vector<std::vector<Eigen::Vector3d>> kept(interfaces.size()), keptNormals(interfaces.size());
  for (std::size_t i = 0; i < interfaces.size(); ++i)
  {
    const InterfaceSamples& f = interfaces[i];
    const LabelValue owner = ownerOf(f), other = owner == f.lower ? f.upper : f.lower;
    const double wOwner = 1.0 / std::max<std::size_t>(1, rawCount[owner]);
    const double wOther = surfaceOf.count(other) ? 1.0 / std::max<std::size_t>(1, rawCount[other]) : 0.0;
    const View& a = ownerView[i];
    const View& b = otherView[i];
    for (std::size_t j = 0; j < a.seen.size(); ++j)
    {
      if (!a.seen[j])
      {
        continue; // an outlier of the owner's
      }
      if (b.seen[j])
      {
        kept[i].push_back((wOwner * a.point[j] + wOther * b.point[j]) / (wOwner + wOther));
        keptNormals[i].push_back((wOwner * a.normal[j] + wOther * b.normal[j]).normalized());
      }
      else
      {
        kept[i].push_back(a.point[j]);
        keptNormals[i].push_back(a.normal[j]);
      }
    }
    const std::size_t removed = a.seen.size() - kept[i].size();
    for (LabelValue v : { f.lower, f.upper })
    {
      if (surfaceOf.count(v))
      {
        surfaceOf[v]->outliers += removed;
      }
    }
  }
  for (std::size_t i = 0; i < interfaces.size(); ++i)
  {
    const InterfaceSamples& face = interfaces[i];
    for (LabelValue v : { face.lower, face.upper })
    {
      if (!surfaceOf.count(v))
      {
        continue; // the background side
      }
      TissueSamples& ts = byLabel[v];
      ts.label = v;
      const double sign = v == face.lower ? 1.0 : -1.0; // outward from v
      for (std::size_t j = 0; j < kept[i].size(); ++j)
      {
        ts.points.push_back(kept[i][j]);
        ts.normals.push_back(sign * keptNormals[i][j]);
      }
    }
  }
  std::vector<TissueSamples> samples;
  for (auto& [v, ts] : byLabel)
  {
    if (ts.points.size() < 16)
    {
      surfaceOf[v]->warnings.push_back("label " + std::to_string(v) + " has only " +
                                       std::to_string(ts.points.size()) +
                                       " samples after filtering: too few for a surface");
      continue;
    }
    samples.push_back(std::move(ts));
  }
  // Indices refer to the sample vectors: build them once those no longer move.
  for (auto& ts : samples)
  {
    ts.index = std::make_unique<PointCloudIndex>(ts.points);
  }
  return samples;
}

} // namespace gravida
