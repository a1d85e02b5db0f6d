// reconstructTissues: the stages of the method in order (docs/reconstruction.md), each in its
// own file: TissueSampling (sampling, normals, outlier removal, projection), TissuePartition and
// TissueMeshing (partition and meshing), StrayPieces, ReconstructionReport; the baselines in
// VoxelSurfaces; the options in ReconstructionOptions.
#include "TissueReconstruction.h"

#include "BoundarySampling.h"
#include "FieldOfView.h"
#include "LabelHistogram.h"
#include "ReconstructionReport.h"
#include "TissueMeshing.h"
#include "TissuePartition.h"
#include "TissueSampling.h"
#include "VoxelSurfaces.h"

#include <algorithm>
#include <array>
#include <climits>
#include <chrono>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>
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

std::string millimetres(double x)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << x << " mm";
  return s.str();
}
// Where a label map says less than the surface needs, the report says so: a label on the image
// border is cut by the field of view (its surface there is the border's plane, not anatomy), and
// a label one voxel thick along an axis has no voxel on either side of it across that axis (its
// surface there lies within half a voxel of the samples, a guess of the support's).
void warnOfHardShapes(const LabelMap& labels, std::vector<TissueSurface>& out)
{
  struct Extent
  {
    std::array<int, 3> lo{ { INT_MAX, INT_MAX, INT_MAX } }, hi{ { -1, -1, -1 } };
    std::size_t onBorder = 0;
  };
  std::map<LabelValue, Extent> extents;
  for (const auto& s : out)
  {
    if (s.labelVolume > 0)
    {
      extents[s.label] = Extent{};
    }
  }
  if (extents.empty())
  {
    return;
  }
  const auto& n = labels.geometry.size;
  std::vector<Extent*> of(65536, nullptr);
  for (auto& [v, e] : extents)
  {
    of[v] = &e;
  }
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        Extent* e = of[labels.at(i, j, k)];
        if (!e)
        {
          continue;
        }
        const int idx[3] = { i, j, k };
        bool border = false;
        for (int d = 0; d < 3; ++d)
        {
          e->lo[d] = std::min(e->lo[d], idx[d]);
          e->hi[d] = std::max(e->hi[d], idx[d]);
          border = border || idx[d] == 0 || idx[d] == n[d] - 1;
        }
        e->onBorder += border ? 1 : 0;
      }
  const char* axis[3] = { "i", "j", "k" };
  for (auto& s : out)
  {
    const auto it = extents.find(s.label);
    if (it == extents.end())
    {
      continue;
    }
    const Extent& e = it->second;
    const std::string name = "label " + std::to_string(s.label);
    if (e.onBorder)
    {
      s.warnings.push_back(name + " touches the image border (" + std::to_string(e.onBorder) +
        " voxels on it): its surface there is capped by the border's plane, which is not anatomy");
    }
    for (int d = 0; d < 3; ++d)
    {
      if (e.lo[d] == e.hi[d] && n[d] > 1)
      {
        s.warnings.push_back(name + " is one voxel thick along the " + axis[d] + " axis (slice " +
          std::to_string(e.lo[d]) + ", " + millimetres(labels.geometry.spacing[d]) +
          "): its surface across it is placed by the smoothing, within half a voxel of the faces");
      }
    }
  }
}
} // namespace

std::vector<TissueSurface> reconstructTissues(const LabelMap& input,
  std::vector<LabelValue> which,
  const ReconstructionOptions& options,
  const ProgressCallback& progress)
{
  const ReconstructionOptions o = resolvedOptions(options, input.geometry);
  const auto histogram = labelHistogram(input);
  if (which.empty())
  {
    for (const auto& [v, c] : histogram)
    {
      if (v != 0)
      {
        which.push_back(v);
      }
      (void)c;
    }
  }
  std::vector<TissueSurface> out;
  LabelMap labels = input;
  for (LabelValue v : which)
  {
    TissueSurface s;
    s.label = v;
    s.method = toString(o.method);
    s.methodReason = "requested";
    const bool present =
      std::any_of(histogram.begin(), histogram.end(), [v](const auto& p) { return p.first == v; });
    if (!present || v == 0)
    {
      s.warnings.push_back("label " + std::to_string(v) + " is not in the label map");
      out.push_back(s);
      continue;
    }
    auto t0 = Clock::now();
    s.specks = removeSpecks(labels, v, o.speckVoxels);
    std::size_t voxels = std::count(labels.data.begin(), labels.data.end(), v);
    s.labelVolume = voxels * labels.geometry.voxelVolume();
    if (voxels == 0)
    {
      s.warnings.push_back("every piece of label " + std::to_string(v) + " is smaller than " +
                           std::to_string(o.speckVoxels) + " voxels (specks): no surface");
      out.push_back(s);
      continue;
    }
    s.secondsSampling = since(t0);
    out.push_back(s);
  }
  warnOfHardShapes(labels, out);
  auto surfaceOf = [&out](LabelValue v) -> TissueSurface&
  {
    return *std::find_if(
      out.begin(), out.end(), [v](const TissueSurface& s) { return s.label == v; });
  };
  if (o.method == ReconstructionMethod::MarchingCubes || o.method == ReconstructionMethod::Slicer)
  {
    const double total = static_cast<double>(out.size());
    int done = 0;
    // Slicer contours its shared labelmap with each segment's value: one padded copy for all.
    std::unique_ptr<PaddedLabelImage> padded;
    if (o.method == ReconstructionMethod::Slicer)
    {
      padded = std::make_unique<PaddedLabelImage>(labels);
    }
    for (auto& s : out)
    {
      if (s.labelVolume == 0)
      {
        continue;
      }
      reportProgress(progress, done++ / total, "meshing label " + std::to_string(s.label));
      const auto t0 = Clock::now();
      s.mesh = o.method == ReconstructionMethod::MarchingCubes ? marchingCubes(labels, s.label)
                                                               : slicerChain(*padded, s.label);
      s.secondsMeshing = since(t0);
    }
  }
  const std::vector<TissueSamples> samples =
    o.method == ReconstructionMethod::MLS || o.method == ReconstructionMethod::Poisson
      ? filteredSamples(labels, out, o, progress)
      : std::vector<TissueSamples>{};
  std::map<LabelValue, MeshProperties> propertiesOf; // of the meshes kept, when known
  if (!samples.empty())
  {
    const FieldOfView view(labels.geometry);
    // The shared partition is for MLS only: Poisson meshes every tissue on its own.
    const auto partition = o.method == ReconstructionMethod::MLS
                             ? std::make_unique<TissuePartition>(labels,
                                 samples,
                                 o.support,
                                 surfaceReach(labels, o),
                                 o.fit == MlsFit::Sphere,
                                 o.adaptiveSupport ? labels.geometry.spacing.maxCoeff() : 0.0,
            o.boundByLabelMap,
            boundReachPerAxis(o, labels.geometry))
                             : nullptr;
    // MLS: every tissue's mesh from one evaluation of the partition. Its time is shared out
    // in proportion to the tissues' samples.
    std::vector<TriangleMesh> mls;
    std::vector<std::vector<std::string>> mlsWarnings;
    double secondsPartition = 0;
    std::size_t allSamples = 0;
    if (partition)
    {
      reportProgress(progress, 0.5, "meshing the partition of all tissues");
      const auto t0 = Clock::now();
      mls = mlsMeshes(*partition, samples, labels, o, mlsWarnings);
      secondsPartition = since(t0);
      for (const auto& ts : samples)
      {
        allSamples += ts.points.size();
      }
    }
    for (std::size_t t = 0; t < samples.size(); ++t)
    {
      TissueSurface& s = surfaceOf(samples[t].label);
      reportProgress(
        progress, 0.8 + 0.2 * t / samples.size(), "checking label " + std::to_string(s.label));
      const auto t0 = Clock::now();
      if (!partition)
      {
        if (meshByPoisson(s, samples[t], labels, o))
        {
          s.largestHole = largestHole(s.mesh, *samples[t].index, view, o.support);
        }
        s.secondsMeshing = since(t0);
        continue;
      }
      // Where the sampling has a hole wider than the threshold (samples lost to filtering),
      // the MLS surface there is only the label map's staircase: the tissue is meshed by
      // Poisson instead, on its own. A side cut by the field of view is not a hole: the
      // partition caps it with the image border's planes.
      s.largestHole = largestHole(mls[t], *samples[t].index, view, o.support);
      const MeshProperties mlsProperties = computeMeshProperties(mls[t]);
      const bool open = !mls[t].empty() && !mlsProperties.closed;
      const bool fallBack = open || s.largestHole > o.holeThreshold;
      const std::string why = open ? "the MLS mesh is not closed"
                                   : "hole of " + millimetres(s.largestHole) + " (threshold " +
                                       millimetres(o.holeThreshold) + ")";
      if (fallBack && meshByPoisson(s, samples[t], labels, o))
      {
        s.method = toString(ReconstructionMethod::Poisson);
        s.methodReason = "automatic: " + why;
      }
      else
      {
        if (fallBack)
        {
          s.warnings.push_back("the MLS mesh is kept despite the " + why);
        }
        s.mesh = std::move(mls[t]);
        propertiesOf[s.label] = mlsProperties;
        s.warnings.insert(s.warnings.end(), mlsWarnings[t].begin(), mlsWarnings[t].end());
      }
      s.secondsMeshing = since(t0) + secondsPartition * samples[t].points.size() /
                                       std::max<std::size_t>(1, allSamples);
    }
  }
  describeMeshes(out, propertiesOf);
  reportProgress(progress, 1.0, "done");
  return out;
}

} // namespace gravida
