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
  // Filtered samples per interface, normals outward from its lower label.
  std::vector<std::vector<Eigen::Vector3d>> kept(interfaces.size()), keptNormals(interfaces.size());
  const double contextReach = 2.0 * o.support;
  int done = 0;
  for (const auto& [owner, mine] : owned)
  {
    reportProgress(
      progress, 0.5 * done++ / std::max<std::size_t>(1, owned.size()), "filtering samples");
    t0 = Clock::now();
    // The owner's cloud: the samples of the interfaces it owns (tagged with the interface) and,
    // as context (tag -1), those of its other interfaces within twice the support of them;
    // hints outward from the owner.
    std::vector<Eigen::Vector3d> pts, hints;
    std::vector<int> tags;
    auto add = [&](std::size_t i,
                 int tag,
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
          tags.push_back(tag);
        }
      }
    };
    for (std::size_t i : mine)
    {
      add(i,
        static_cast<int>(i),
        [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return true; });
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
            -1,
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
      if (tags[j] >= 0)
      {
        const InterfaceSamples& f = interfaces[tags[j]];
        kept[tags[j]].push_back(pts[j]);
        keptNormals[tags[j]].push_back(
          owner == f.lower ? normals[j] : Eigen::Vector3d(-normals[j]));
      }
    }
    // The owner and the tissues across the interfaces it owns share the times of this cloud.
    std::vector<LabelValue> concerned;
    for (std::size_t i : mine)
    {
      const std::size_t removed = interfaces[i].samples.points.size() - kept[i].size();
      for (LabelValue v : { interfaces[i].lower, interfaces[i].upper })
      {
        if (surfaceOf.count(v))
        {
          surfaceOf[v]->outliers += removed;
          if (std::find(concerned.begin(), concerned.end(), v) == concerned.end())
          {
            concerned.push_back(v);
          }
        }
      }
    }
    for (LabelValue v : concerned)
    {
      surfaceOf[v]->secondsNormals += tNormals;
      surfaceOf[v]->secondsFiltering += tFilter;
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
