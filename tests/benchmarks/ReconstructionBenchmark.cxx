// Accuracy and speed of the reconstruction methods against the phantoms' exact surfaces.
// Not a test: prints a table (docs/reconstruction.md quotes it). Run:
//   build/tests/benchmarks/gravida_reconstruction_benchmark [--ga 32] [--noisy] [--only LABEL] [--where]
//     [--method mls --method poisson ...]   (default: mls, poisson, slicer, mc)
//   or --write-labels FILE.nrrd to write the label map measured (with --noisy, the noisy one) and stop,
//   --fit sphere|plane, --adaptive-support, --k N and --support MM measure with those options (as
//   `gravida reconstruct`), --keep-partition-pieces without the partition's clean-up, --unbounded
//   without the label map's bound on the partition, --bound-reach V,T the bound's reach (voxels,
//   fine axes and thick axis);
//   or --floor for the least work the method asks on the whole phantom (one kD-tree, one
//   k-nearest PCA pass and one projection step over every sample, one fit at each node of the
//   marching grid beside the label map's boundary) against Slicer's whole chain, timed in the
//   same run (with --k, --support, --resolution: those),
//   or, for the speed of the whole phantom (every label, seconds per step, no accuracy):
//   build/tests/benchmarks/gravida_reconstruction_benchmark --ga 32 --all --method mls
//   or, on a real atlas (a 1 mm label map) cut to 1 x 1 x 4 mm by keeping every fourth slice:
//   build/tests/benchmarks/gravida_reconstruction_benchmark --atlas FILE.nii.gz [--labels 3,7,12]
//     [--step 4] [--nesting] [--where]: MLS and Slicer's chain on the thick map, each label scored against two
//     references on the 1 mm map (Slicer's chain, and the raw discrete flying-edges surface) and
//     their average; the volume against the thick map's voxels; the wall-time ratio MLS / Slicer;
//     with --nesting, the vertices of each MLS mesh inside another's, and self-intersections;
//     with --where, each label's directed p95 (mesh to anatomy, anatomy to mesh).
// For each tissue and method: symmetric mean and 95th-percentile surface distance to the exact
// surface, Hausdorff distance, mean normal deviation (degrees), volume error (%), components and
// wall time, with the ratios to Slicer's chain measured in the same run.
#include "BoundarySampling.h"
#include "ImageIO.h"
#include "ImplicitSurfaceMesher.h"
#include "LabelHistogram.h"
#include "LabelTableIO.h"
#include "MeshChecks.h"
#include "MeshSelfIntersection.h"
#include "MlsSurface.h"
#include "PhantomImaging.h"
#include "PointCloudIndex.h"
#include "SliceSubsampling.h"
#include "TriangleMeshDistance.h"
#include "TissuePartition.h"
#include "TissueReconstruction.h"
#include "UteroFetalPhantom.h"
#include "VoxelSurfaces.h"
#include "VtkMeshConversion.h"

#include <vtkImageData.h>
#include <vtkImplicitPolyDataDistance.h>
#include <vtkSMPTools.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>

#include <numeric>
#include <vtkPointData.h>
#include <vtkDataArray.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <random>
#include <string>

using namespace gravida;

namespace
{
struct Figures
{
  double mean = 0, p95 = 0, hausdorff = 0, normalDeg = 0, volumeErr = 0, seconds = 0;
  std::size_t components = 0;
};

std::vector<double> distances(const TriangleMesh& from, vtkPolyData* to)
{
  vtkNew<vtkImplicitPolyDataDistance> d;
  d->SetInput(to);
  std::vector<double> out;
  out.reserve(from.points.size());
  for (const auto& p : from.points)
  {
    double x[3] = { p[0], p[1], p[2] };
    out.push_back(std::abs(d->EvaluateFunction(x)));
  }
  return out;
}

bool printWhere = false; // --where: where each mesh is farthest from the truth and back; atlases: each label's directed p95

// The numbers of a comma-separated list ("3,4,7", "0.49,0.3125").
std::vector<double> commaList(const char* text)
{
  std::vector<double> out;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ','))
    out.push_back(std::stod(item));
  return out;
}

// The 95th percentile of some distances (NAN for none).
double percentile95(std::vector<double> x)
{
  if (x.empty())
    return NAN;
  std::sort(x.begin(), x.end());
  return x[static_cast<std::size_t>(0.95 * (x.size() - 1))];
}

void printFarthest(const char* what, const TriangleMesh& m, const std::vector<double>& d)
{
  const std::size_t i = std::max_element(d.begin(), d.end()) - d.begin();
  // The connected piece of the mesh that vertex is on: its triangles and enclosed volume.
  std::vector<int> parent(m.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&parent](int v)
  {
    while (parent[v] != v)
    {
      v = parent[v] = parent[parent[v]];
    }
    return v;
  };
  for (const auto& t : m.triangles)
  {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  const int piece = find(static_cast<int>(i));
  std::size_t triangles = 0;
  double volume = 0;
  for (const auto& t : m.triangles)
  {
    if (find(t[0]) == piece)
    {
      ++triangles;
      volume += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6.0;
    }
  }
  std::printf("#   farthest %s: %.2f mm at (%.1f, %.1f, %.1f), on a piece of %zu triangles, %.1f mm^3\n", what,
    d[i], m.points[i][0], m.points[i][1], m.points[i][2], triangles, volume);
  std::map<int, std::pair<double, Eigen::Vector3d>> pieces;
  for (const auto& t : m.triangles)
  {
    auto& p = pieces[find(t[0])];
    p.first += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6.0;
    p.second = m.points[t[0]];
  }
  if (pieces.size() > 3)
  {
    std::printf("#   pieces (mm^3):");
    for (const auto& [root, p] : pieces)
    {
      std::printf(" %.0f@(%.0f,%.0f,%.0f)", p.first, p.second[0], p.second[1], p.second[2]);
    }
    std::printf("\n");
  }
}

Figures measure(const TriangleMesh& mesh, const TriangleMesh& truth, const UteroFetalPhantom& ph, Tissue t)
{
  Figures f;
  if (mesh.empty())
  {
    f.mean = f.p95 = f.hausdorff = NAN;
    return f;
  }
  auto truthPd = toPolyData(truth);
  auto meshPd = toPolyData(mesh);
  std::vector<double> a = distances(mesh, truthPd), b = distances(truth, meshPd);
  if (printWhere)
  {
    printFarthest("mesh vertex from the truth", mesh, a);
    printFarthest("truth vertex from the mesh", truth, b);
  }
  std::vector<double> all = a;
  all.insert(all.end(), b.begin(), b.end());
  double sum = 0;
  for (double x : all)
  {
    sum += x;
  }
  f.mean = sum / all.size();
  f.hausdorff = *std::max_element(all.begin(), all.end());
  f.p95 = percentile95(std::move(all));
  // Normal deviation: mesh vertex normals against the gradient of the exact region function.
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(meshPd);
  normals->SplittingOff();
  normals->ComputePointNormalsOn();
  normals->Update();
  vtkDataArray* n = normals->GetOutput()->GetPointData()->GetNormals();
  double dev = 0;
  std::size_t count = 0;
  for (vtkIdType i = 0; i < normals->GetOutput()->GetNumberOfPoints(); i += 7)
  {
    double p[3], m[3];
    normals->GetOutput()->GetPoint(i, p);
    n->GetTuple(i, m);
    const Eigen::Vector3d q(p[0], p[1], p[2]);
    Eigen::Vector3d g;
    const double e = 1e-3;
    for (int k = 0; k < 3; ++k)
    {
      Eigen::Vector3d dq = Eigen::Vector3d::Zero();
      dq[k] = e;
      g[k] = ph.regionFunction(t, q + dq) - ph.regionFunction(t, q - dq);
    }
    if (g.norm() > 0)
    {
      dev += std::acos(std::clamp(g.normalized().dot(Eigen::Vector3d(m[0], m[1], m[2]).normalized()), -1.0, 1.0));
      ++count;
    }
  }
  f.normalDeg = count ? dev / count * 180.0 / M_PI : NAN;
  const double vTruth = computeMeshProperties(truth).signedVolume;
  const MeshProperties pm = computeMeshProperties(mesh);
  f.volumeErr = 100.0 * (pm.signedVolume - vTruth) / vTruth;
  f.components = pm.components;
  return f;
}

// Hand-segmentation noise: boundary voxels flipped to a neighbour's label with probability 0.3,
// and one-voxel specks of the tissue scattered in the fluid.
void addNoise(LabelMap& m, const std::vector<LabelValue>& tissues, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const LabelMap src = m;
  const auto& n = m.geometry.size;
  for (int k = 1; k + 1 < n[2]; ++k)
    for (int j = 1; j + 1 < n[1]; ++j)
      for (int i = 1; i + 1 < n[0]; ++i)
      {
        const LabelValue v = src.at(i, j, k);
        const LabelValue nb[4] = { src.at(i - 1, j, k), src.at(i + 1, j, k), src.at(i, j - 1, k), src.at(i, j + 1, k) };
        for (LabelValue w : nb)
        {
          if (w != v && u(rng) < 0.3)
          {
            m.at(i, j, k) = w;
            break;
          }
        }
      }
  for (LabelValue t : tissues)
  {
    for (int s = 0; s < 5; ++s)
    {
      for (int tries = 0; tries < 10000; ++tries)
      {
        const int i = 1 + rng() % (n[0] - 2), j = 1 + rng() % (n[1] - 2), k = 1 + rng() % (n[2] - 2);
        if (m.at(i, j, k) == labelOf(Tissue::AmnioticFluid))
        {
          m.at(i, j, k) = t;
          break;
        }
      }
    }
  }
}

// Mean and 95th percentile of the distances of a's vertices to b and of b's to a, pooled; with
// `directed`, also the 95th percentile of each direction alone (a to b, b to a).
std::pair<double, double> symmetricDistance(const TriangleMesh& a, vtkPolyData* aPd, const TriangleMesh& b, vtkPolyData* bPd,
  double* directed = nullptr)
{
  std::vector<double> all = distances(a, bPd), ba = distances(b, aPd);
  if (directed)
  {
    directed[0] = percentile95(all);
    directed[1] = percentile95(ba);
  }
  all.insert(all.end(), ba.begin(), ba.end());
  if (all.empty())
    return { NAN, NAN };
  double sum = 0;
  for (double x : all)
    sum += x;
  return { sum / all.size(), percentile95(std::move(all)) };
}

// Label names of the table beside the atlas (MRIcron's FILE.nii.txt), when there is one.
std::map<int, std::string> atlasNames(const std::string& atlas)
{
  std::map<int, std::string> names;
  if (const auto beside = labelTableBeside(atlas))
  {
    const LabelTable table = readLabelTable(*beside);
    for (const auto& e : table.entries())
    {
      names[e.value] = e.name.substr(0, 28);
    }
  }
  return names;
}

double median(std::vector<double> x)
{
  if (x.empty())
    return NAN;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

// --atlas: the real-anatomy benchmark of docs/reconstruction.md.
// --nesting: the partition's promise on the whole atlas: no vertex of one label's MLS mesh
// inside another label's mesh (signed distance below -1e-6 mm), counted for every ordered pair.
void checkNesting(const char* method, const std::map<LabelValue, TissueSurface>& meshes)
{
  std::vector<const TissueSurface*> list;
  for (const auto& [v, s] : meshes)
    if (!s.mesh.empty())
      list.push_back(&s);
  std::vector<std::size_t> inside(list.size() * list.size(), 0);
  std::vector<double> deepest(list.size() * list.size(), 0.0);
  std::vector<MeshProperties> props(list.size());
  for (std::size_t b = 0; b < list.size(); ++b)
    props[b] = computeMeshProperties(list[b]->mesh);
  vtkSMPTools::For(0, static_cast<vtkIdType>(list.size()),
    [&](vtkIdType b0, vtkIdType b1)
    {
      for (vtkIdType b = b0; b < b1; ++b)
      {
        const TriangleMeshDistance distance(list[b]->mesh);
        for (std::size_t a = 0; a < list.size(); ++a)
        {
          if (a == static_cast<std::size_t>(b))
            continue;
          // The check stage's test (MeshChecks.h).
          const WrongSide w = pointsOnWrongSide(list[a]->mesh.points, distance, props[b], false, 1e-6);
          inside[a * list.size() + b] = w.vertices;
          deepest[a * list.size() + b] = -w.deepest;
        }
      }
    });
  std::size_t pairs = 0, vertices = 0;
  double worst = 0;
  for (std::size_t a = 0; a < list.size(); ++a)
    for (std::size_t b = 0; b < list.size(); ++b)
    {
      const std::size_t n = inside[a * list.size() + b];
      if (!n)
        continue;
      ++pairs;
      vertices += n;
      worst = std::min(worst, deepest[a * list.size() + b]);
      if (pairs <= 10)
        std::printf("#   nesting: %zu vertices of label %d inside label %d, deepest %.3f mm\n", n, list[a]->label,
        list[b]->label, -deepest[a * list.size() + b]);
    }
  std::printf("# nesting of the %zu %s meshes: %zu ordered pairs with vertices inside another's mesh, %zu "
              "vertices, deepest %.3f mm\n",
    list.size(), method, pairs, vertices, -worst);
}

// The least work of seed 001's method on `labels`, every label, against Slicer's whole chain
// in the same run (--floor).
int runFloor(const LabelMap& labels, const ReconstructionOptions& chosenOptions)
{
  // What seed 001's method cannot do without, for every tissue of the map: the face samples,
  // one kD-tree of them and one pass of k-nearest PCA normals (the method does it three times,
  // and filters and meshes besides). Against the whole Slicer chain in the same run. With --k,
  // that k.
  const ReconstructionOptions o = resolvedOptions(chosenOptions, labels.geometry);
  std::vector<LabelValue> present;
  for (const auto& [v, count] : labelHistogram(labels))
  {
    if (v != 0 && count > 0)
    {
      present.push_back(v);
    }
  }
  for (int run = 0; run < 2; ++run)
  {
    auto t0 = std::chrono::steady_clock::now();
    auto seconds = [&t0]()
    {
      const auto t1 = std::chrono::steady_clock::now();
      const double s = std::chrono::duration<double>(t1 - t0).count();
      t0 = t1;
      return s;
    };
    const auto interfaces = sampleInterfaces(labels, present);
    std::vector<Eigen::Vector3d> pts, hints;
    for (const auto& f : interfaces)
    {
      pts.insert(pts.end(), f.samples.points.begin(), f.samples.points.end());
      hints.insert(hints.end(), f.samples.outward.begin(), f.samples.outward.end());
    }
    const double tSampling = seconds();
    const auto tree = std::make_shared<const PointCloudIndex>(pts);
    const double tTree = seconds();
    const auto normals = estimatePcaNormals(pts, hints, o.neighbours, *tree);
    const double tNormals = seconds();
    // The smoothing the method asks: one MLS projection step of every sample (one radius
    // query at h and one plane), where the defaults iterate up to 5.
    const MlsSurface mls(pts, normals, o.support, false, tree);
    std::vector<Eigen::Vector3d> projected(pts.size());
    vtkSMPTools::For(0, static_cast<vtkIdType>(pts.size()), [&](vtkIdType b, vtkIdType e) {
      for (vtkIdType i = b; i < e; ++i)
      {
        projected[i] = mls.project(pts[i], 1);
      }
    });
    const double tProjection = seconds();
    // The partition's least evaluation: the product's partition (TissuePartition::nodeBlock,
    // every tissue's samples with these normals, the label map's bound) at only the nodes of
    // the marching grid beside the label map's boundary (a node whose nearest voxel's label
    // differs from that of one of its 6 neighbours), by blocks of 4 x 4 x 4 nodes as the
    // mesher asks. The contour runs between such nodes, so the method decides each of them by
    // a fit; the mesher evaluates every node of the band around the samples besides. The
    // nodes are listed before the clock starts.
    std::map<LabelValue, std::size_t> slot;
    std::vector<TissueSamples> perTissue;
    for (const auto& f : interfaces)
    {
      for (const LabelValue l : { f.lower, f.upper })
      {
        if (l == 0)
        {
          continue;
        }
        if (!slot.count(l))
        {
          slot[l] = perTissue.size();
          perTissue.emplace_back();
          perTissue.back().label = l;
        }
      }
    }
    {
      std::size_t at = 0;
      for (const auto& f : interfaces)
      {
        for (std::size_t i = 0; i < f.samples.points.size(); ++i, ++at)
        {
          for (const LabelValue l : { f.lower, f.upper })
          {
            if (l != 0)
            {
              TissueSamples& t = perTissue[slot[l]];
              t.points.push_back(pts[at]);
              t.normals.push_back(l == f.lower ? normals[at] : Eigen::Vector3d(-normals[at]));
            }
          }
        }
      }
    }
    const auto& g = labels.geometry;
    int nodes[3];
    for (int d = 0; d < 3; ++d)
    {
      nodes[d] = static_cast<int>(std::floor((g.size[d] - 1) * g.spacing[d] / o.resolution)) + 1;
    }
    const Eigen::Matrix3d toWorld = g.indexToWorldMatrix();
    auto labelAt = [&](int a, int b, int c)
    {
      const int v[3] = { a, b, c };
      int idx[3];
      for (int d = 0; d < 3; ++d)
      {
        idx[d] = std::clamp(static_cast<int>(std::lround(v[d] * o.resolution / g.spacing[d])), 0, g.size[d] - 1);
      }
      return labels.at(idx[0], idx[1], idx[2]);
    };
    constexpr int Block = 4;
    const int blocks[3] = { (nodes[0] + Block - 1) / Block, (nodes[1] + Block - 1) / Block,
      (nodes[2] + Block - 1) / Block };
    std::vector<std::vector<std::vector<Eigen::Vector3d>>> blockNodes(blocks[2]);
    vtkSMPTools::For(0, blocks[2], [&](vtkIdType zb, vtkIdType ze) {
      for (vtkIdType zc = zb; zc < ze; ++zc)
        for (int yc = 0; yc < blocks[1]; ++yc)
          for (int xc = 0; xc < blocks[0]; ++xc)
          {
            std::vector<Eigen::Vector3d> qs;
            for (int c = static_cast<int>(zc) * Block; c < std::min(nodes[2], (static_cast<int>(zc) + 1) * Block); ++c)
              for (int b = yc * Block; b < std::min(nodes[1], (yc + 1) * Block); ++b)
                for (int a = xc * Block; a < std::min(nodes[0], (xc + 1) * Block); ++a)
                {
                  const auto here = labelAt(a, b, c);
                  if ((a > 0 && labelAt(a - 1, b, c) != here) || (a + 1 < nodes[0] && labelAt(a + 1, b, c) != here) ||
                    (b > 0 && labelAt(a, b - 1, c) != here) || (b + 1 < nodes[1] && labelAt(a, b + 1, c) != here) ||
                    (c > 0 && labelAt(a, b, c - 1) != here) || (c + 1 < nodes[2] && labelAt(a, b, c + 1) != here))
                  {
                    qs.push_back(g.origin +
                      toWorld * Eigen::Vector3d(a * o.resolution / g.spacing[0], b * o.resolution / g.spacing[1],
                                  c * o.resolution / g.spacing[2]));
                  }
                }
            if (!qs.empty())
            {
              blockNodes[zc].push_back(std::move(qs));
            }
          }
    });
    std::size_t fits = 0;
    for (const auto& slab : blockNodes)
    {
      for (const auto& qs : slab)
      {
        fits += qs.size();
      }
    }
    seconds(); // the listing is not the method's work
    const TissuePartition partition(labels, perTissue, o.support, surfaceReach(labels, o), o.fit == MlsFit::Sphere,
      0.0, o.boundByLabelMap, boundReachPerAxis(o, g));
    std::vector<double> sinkPerSlab(blocks[2], 0.0);
    vtkSMPTools::For(0, blocks[2], [&](vtkIdType zb, vtkIdType ze) {
      std::vector<PartitionNode> decided;
      for (vtkIdType zc = zb; zc < ze; ++zc)
      {
        for (const auto& qs : blockNodes[zc])
        {
          partition.nodeBlock(qs, decided);
          for (const auto& v : decided)
          {
            sinkPerSlab[zc] += v.margin;
          }
        }
      }
    });
    const double sink = std::accumulate(sinkPerSlab.begin(), sinkPerSlab.end(), 0.0);
    const double tFits = seconds();
    ReconstructionOptions so;
    so.method = ReconstructionMethod::Slicer;
    const auto slicer = reconstructTissues(labels, present, so);
    const double tSlicer = seconds();
    const double together = tSampling + tTree + tNormals + tProjection + tFits;
    std::printf("# run %d: %zu labels, %zu samples (k = %d, h = %.2f mm, grid %.2f mm): sampling %.2f s, "
                "kD-tree %.2f s, one PCA pass %.2f s, one projection step %.2f s, %zu fits at the nodes "
                "beside the boundary %.2f s, together %.2f s; Slicer's whole chain %.2f s (%zu meshes): "
                "the floor is %.2f x Slicer's chain, without the contouring (checksum %.3g)\n",
      run + 1, present.size(), pts.size(), o.neighbours, o.support, o.resolution, tSampling, tTree, tNormals,
      tProjection, fits, tFits, together, tSlicer, slicer.size(), together / tSlicer, sink);
  }
  return 0;
}

int runAtlas(const std::string& path, std::vector<LabelValue> chosen, int step, const ReconstructionOptions& chosenOptions,
  bool nesting, const char* writeLabels, bool floor)
{
  const LabelMap fine = readLabelMap(path);
  const LabelMap thick = keepEveryNthSlice(fine, step);
  if (floor)
  {
    std::printf("# atlas %s cut to %d slices of %.2f mm\n", path.c_str(), thick.geometry.size[2], thick.geometry.spacing[2]);
    return runFloor(thick, chosenOptions);
  }
  if (writeLabels)
  {
    // The thick map, for gravida reconstruct and a look.
    writeLabelMap(writeLabels, thick);
    std::printf("# wrote %s\n", writeLabels);
  }
  const auto names = atlasNames(path);
  if (chosen.empty())
    for (const auto& [v, count] : labelHistogram(fine))
      if (v != 0 && count > 0)
        chosen.push_back(v);
  std::printf("# atlas %s: %d x %d x %d of %.2f x %.2f x %.2f mm, cut to %d slices of %.2f mm "
              "(every %d-th), %zu labels\n",
    path.c_str(), fine.geometry.size[0], fine.geometry.size[1], fine.geometry.size[2], fine.geometry.spacing[0],
    fine.geometry.spacing[1], fine.geometry.spacing[2], thick.geometry.size[2], thick.geometry.spacing[2], step,
    chosen.size());
  auto timed = [](const LabelMap& m, const std::vector<LabelValue>& which, ReconstructionOptions o, ReconstructionMethod method, double& seconds)
  {
    o.method = method;
    const auto t0 = std::chrono::steady_clock::now();
    auto s = reconstructTissues(m, which, o);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::map<LabelValue, TissueSurface> byLabel;
    for (auto& x : s)
      byLabel[x.label] = std::move(x);
    return byLabel;
  };
  double tMls = 0, tSlicer = 0, tRef = 0;
  auto mls = timed(thick, chosen, chosenOptions, ReconstructionMethod::MLS, tMls);
  auto slicer = timed(thick, chosen, chosenOptions, ReconstructionMethod::Slicer, tSlicer);
  auto reference = timed(fine, chosen, chosenOptions, ReconstructionMethod::Slicer, tRef);
  std::printf("# wall time on the 1 x 1 x %g mm map: mls %.2f s, slicer %.2f s, ratio %.2f\n", thick.geometry.spacing[2], tMls,
    tSlicer, tMls / tSlicer);
  {
    // The steps' seconds, each interface's normals and filtering counted once (they are shared by
    // its two tissues' figures, so the tissues' sums would count them twice).
    double sampling = 0, meshing = 0;
    for (const auto& [v, s] : mls)
    {
      sampling += s.secondsSampling;
      meshing += s.secondsMeshing;
    }
    std::printf("# mls steps: sampling %.2f s, meshing %.2f s (summed over the labels), the rest (normals, "
                "filtering, the partition's set-up, the report): %.2f s\n",
      sampling, meshing, tMls - sampling - meshing);
  }
  // Per label: [method][reference] mean and p95; the thick map's voxel volume.
  struct Row
  {
    LabelValue label = 0;
    double mean[2][2] = { { NAN, NAN }, { NAN, NAN } }, p95[2][2] = { { NAN, NAN }, { NAN, NAN } };
    double volErr[2] = { NAN, NAN };
    // [method][reference]: p95 of the mesh's vertices to the 1 mm anatomy, and back.
    double out[2][2] = { { NAN, NAN }, { NAN, NAN } }, in[2][2] = { { NAN, NAN }, { NAN, NAN } };
    std::size_t vertices[2] = { 0, 0 };
    double fineVolErr = NAN;  // the MLS mesh's volume against the 1 mm map's voxels
    double thickVolErr = NAN; // the thick map's voxels against the 1 mm map's
    double phaseSpread = NAN; // the thick map's voxels over the n choices of the first slice, max - min (%)
    std::size_t components = 0;
    std::size_t voxels = 0;
    std::vector<std::string> warnings;
  };
  std::vector<Row> rows(chosen.size());
  const auto histogram = labelHistogram(thick);
  // The raw flying-edges references, one after the other (a VTK pipeline on one shared image is
  // not for several threads).
  std::map<LabelValue, TriangleMesh> rawReference;
  {
    const PaddedLabelImage finePadded(fine);
    for (LabelValue v : chosen)
      rawReference[v] = discreteFlyingEdges(finePadded, v);
  }
  // The truth of the volumes is the 1 mm map; the thick map's voxels are one systematic sample of
  // it (Cavalieri), whose error the other choices of the first kept slice show.
  std::map<LabelValue, double> fineVolume;
  for (const auto& [v, c] : labelHistogram(fine))
    fineVolume[v] = c * fine.geometry.voxelVolume();
  std::map<LabelValue, std::vector<double>> phaseVolumes; // a phase that misses a label: 0
  for (LabelValue v : chosen)
    phaseVolumes[v].assign(step, 0.0);
  for (int first = 0; first < step; ++first)
  {
    const LabelMap shifted = keepEveryNthSlice(fine, step, first);
    for (const auto& [v, c] : labelHistogram(shifted))
      if (phaseVolumes.count(v))
        phaseVolumes[v][first] = c * shifted.geometry.voxelVolume();
  }
  vtkSMPTools::For(0, static_cast<vtkIdType>(chosen.size()),
    [&](vtkIdType r0, vtkIdType r1)
    {
      for (vtkIdType r = r0; r < r1; ++r)
      {
        Row& row = rows[r];
        row.label = chosen[r];
        for (const auto& [v, c] : histogram)
          if (v == row.label)
            row.voxels = c;
        const double labelVolume = row.voxels * thick.geometry.voxelVolume();
        // Read-only look-ups: the maps are shared by the threads.
        static const TissueSurface none;
        auto of = [](const std::map<LabelValue, TissueSurface>& m, LabelValue v) -> const TissueSurface&
        {
          const auto it = m.find(v);
          return it == m.end() ? none : it->second;
        };
        const TriangleMesh refs[2] = { of(reference, row.label).mesh, rawReference.at(row.label) };
        vtkSmartPointer<vtkPolyData> refPd[2] = { toPolyData(refs[0]), toPolyData(refs[1]) };
        const TriangleMesh* meshes[2] = { &of(mls, row.label).mesh, &of(slicer, row.label).mesh };
        row.warnings = of(mls, row.label).warnings;
        for (int m = 0; m < 2; ++m)
        {
          if (meshes[m]->empty() || refs[0].empty())
            continue;
          auto pd = toPolyData(*meshes[m]);
          row.vertices[m] = meshes[m]->points.size();
          for (int f = 0; f < 2; ++f)
          {
            double directed[2];
            std::tie(row.mean[m][f], row.p95[m][f]) = symmetricDistance(*meshes[m], pd, refs[f], refPd[f], directed);
            row.out[m][f] = directed[0];
            row.in[m][f] = directed[1];
          }
          const MeshProperties p = computeMeshProperties(*meshes[m]);
          row.volErr[m] = labelVolume > 0 ? 100.0 * (p.signedVolume - labelVolume) / labelVolume : NAN;
          if (m == 0)
          {
            row.components = p.components;
            const auto f = fineVolume.find(row.label);
            if (f != fineVolume.end() && f->second > 0)
            {
              row.fineVolErr = 100.0 * (p.signedVolume - f->second) / f->second;
              row.thickVolErr = 100.0 * (labelVolume - f->second) / f->second;
              const auto& pv = phaseVolumes.at(row.label);
              row.phaseSpread = 100.0 * (*std::max_element(pv.begin(), pv.end()) - *std::min_element(pv.begin(), pv.end())) / f->second;
            }
          }
        }
      }
    });
  std::printf("# mean and p95 (mm) against the 1 mm map: S = Slicer's chain at 1 mm, F = raw discrete "
              "flying edges at 1 mm, avg = their average; ratio = mls / slicer; vol %% against the "
              "thick map's voxels; vol1%% the mls mesh's and thick%% the thick map's voxels against the 1 mm "
              "map's voxels, phase%% the spread of the thick map's voxels over the %d choices of the first "
              "kept slice (of the 1 mm volume)\n", step);
  std::printf("%-5s %-28s %7s | %6s %6s %6s %6s %6s | %6s %6s %6s %6s %6s | %6s %6s %4s | %6s %6s %6s\n", "label", "name",
    "voxels", "mS", "mF", "mavg", "slavg", "ratio", "p95S", "p95F", "p95avg", "slavg", "ratio", "vol%", "sl%", "comp",
    "vol1%", "thick%", "phase%");
  std::vector<double> meanRatio[3], p95Ratio[3];
  int volumeOk = 0, scored = 0, fineOk = 0, thickOk = 0, closer = 0, spreadBelow4 = 0, stableOk = 0, unstableOk = 0;
  std::vector<double> spreads, mlsToFine, thickToFine;
  for (const Row& row : rows)
  {
    auto avg = [](const double x[2]) { return 0.5 * (x[0] + x[1]); };
    const double mA = avg(row.mean[0]), sA = avg(row.mean[1]), pA = avg(row.p95[0]), psA = avg(row.p95[1]);
    const auto name = names.count(row.label) ? names.at(row.label) : std::string("-");
    std::printf("%-5d %-28s %7zu | %6.3f %6.3f %6.3f %6.3f %6.2f | %6.3f %6.3f %6.3f %6.3f %6.2f | %6.2f %6.2f %4zu | "
                "%6.2f %6.2f %6.2f\n",
      row.label, name.c_str(), row.voxels, row.mean[0][0], row.mean[0][1], mA, sA, mA / sA, row.p95[0][0],
      row.p95[0][1], pA, psA, pA / psA, row.volErr[0], row.volErr[1], row.components, row.fineVolErr, row.thickVolErr,
      row.phaseSpread);
    if (printWhere)
      std::printf("#   directed p95 (average reference), mesh to anatomy / anatomy to mesh: mls %.3f / %.3f, slicer %.3f / %.3f\n",
        avg(row.out[0]), avg(row.in[0]), avg(row.out[1]), avg(row.in[1]));
    if (std::isnan(mA) || std::isnan(sA))
    {
      for (const auto& w : row.warnings)
        std::printf("#   label %d: %s\n", row.label, w.c_str());
      continue;
    }
    ++scored;
    for (int f = 0; f < 2; ++f)
    {
      meanRatio[f].push_back(row.mean[0][f] / row.mean[1][f]);
      p95Ratio[f].push_back(row.p95[0][f] / row.p95[1][f]);
    }
    meanRatio[2].push_back(mA / sA);
    p95Ratio[2].push_back(pA / psA);
    volumeOk += std::abs(row.volErr[0]) <= 2.0;
    fineOk += std::abs(row.fineVolErr) <= 2.0;
    thickOk += std::abs(row.thickVolErr) <= 2.0;
    closer += std::abs(row.fineVolErr) <= std::abs(row.thickVolErr);
    spreadBelow4 += row.phaseSpread <= 4.0;
    // The target docs/reconstruction.md proposes: within 2 % of the thick map's volume where that
    // is stable (spread <= 4 %), elsewhere within half the spread of the 1 mm volume.
    if (row.phaseSpread <= 4.0)
      stableOk += std::abs(row.volErr[0]) <= 2.0;
    else
      unstableOk += std::abs(row.fineVolErr) <= 0.5 * row.phaseSpread;
    spreads.push_back(row.phaseSpread);
    mlsToFine.push_back(std::abs(row.fineVolErr));
    thickToFine.push_back(std::abs(row.thickVolErr));
  }
  const char* refName[3] = { "Slicer 1 mm", "flying edges 1 mm", "average" };
  for (int f = 0; f < 3; ++f)
  {
    auto atMost = [](const std::vector<double>& x, double bound)
    { return std::count_if(x.begin(), x.end(), [bound](double v) { return v <= bound; }); };
    std::printf("# against %-17s: mean ratio <= 1 for %ld of %d labels, median %.2f, worst %.2f; p95 ratio <= 1 "
                "for %ld of %d, median %.2f, worst %.2f\n",
      refName[f], atMost(meanRatio[f], 1.0), scored, median(meanRatio[f]),
      meanRatio[f].empty() ? NAN : *std::max_element(meanRatio[f].begin(), meanRatio[f].end()),
      atMost(p95Ratio[f], 1.0), scored, median(p95Ratio[f]),
      p95Ratio[f].empty() ? NAN : *std::max_element(p95Ratio[f].begin(), p95Ratio[f].end()));
  }
  std::printf("# mls volume within 2 %% of the thick map's for %d of %d labels; wall time mls / slicer %.2f "
              "(%.2f s / %.2f s)\n",
    volumeOk, scored, tMls / tSlicer, tMls, tSlicer);
  std::printf("# against the 1 mm map's voxels: mls volume within 2 %% for %d of %d labels, the thick map's own "
              "voxels within 2 %% for %d; mls at least as near as the thick map for %d; the thick map's spread over "
              "the first slice within 4 %% (+-2 %%) for %d\n",
    fineOk, scored, thickOk, closer, spreadBelow4);
  std::printf("# median |mls - 1 mm| %.2f %%, median |thick - 1 mm| %.2f %%, the thick map's spread median %.2f %% "
              "(max %.2f %%); proposed target: %d of %d stable labels within 2 %% of the thick map, %d of %d others "
              "within half their spread of the 1 mm volume\n",
    median(mlsToFine), median(thickToFine), median(spreads),
    spreads.empty() ? NAN : *std::max_element(spreads.begin(), spreads.end()), stableOk, spreadBelow4, unstableOk,
    scored - spreadBelow4);
  {
    // Which side the tails are on: the p95 of each direction alone (each the average over the two
    // references), and the comparison with both directions weighted alike (the pooled p95 above
    // weighs each mesh by its vertices, and the MLS meshes have several times Slicer's).
    std::vector<double> out[2], in[2], vertexRatio;
    int alike = 0, compared = 0;
    for (const Row& row : rows)
    {
      auto avg = [](const double x[2]) { return 0.5 * (x[0] + x[1]); };
      if (std::isnan(avg(row.out[0])) || std::isnan(avg(row.out[1])))
        continue;
      for (int m = 0; m < 2; ++m)
      {
        out[m].push_back(avg(row.out[m]));
        in[m].push_back(avg(row.in[m]));
      }
      vertexRatio.push_back(double(row.vertices[0]) / std::max<std::size_t>(1, row.vertices[1]));
      ++compared;
      alike += 0.5 * (avg(row.out[0]) + avg(row.in[0])) <= 0.5 * (avg(row.out[1]) + avg(row.in[1])) ? 1 : 0;
      if (printWhere)
        std::printf("#   directed p95 (mm), label %d: mls mesh to anatomy %.3f, anatomy to mesh %.3f; slicer %.3f, "
                    "%.3f; vertices %zu / %zu\n",
          row.label, avg(row.out[0]), avg(row.in[0]), avg(row.out[1]), avg(row.in[1]), row.vertices[0],
          row.vertices[1]);
    }
    std::printf("# directed p95, median over the labels: mls mesh to anatomy %.2f mm, anatomy to mesh %.2f; slicer "
                "%.2f, %.2f; vertices mls / slicer median %.2f; with both directions weighted alike, mls <= slicer "
                "for %d of %d labels\n",
      median(out[0]), median(in[0]), median(out[1]), median(in[1]), median(vertexRatio), alike, compared);
  }
  if (nesting)
  {
    // Self-intersections (CGAL), every label's mesh.
    for (const auto* which : { &mls, &slicer })
    {
      std::size_t crossing = 0, pairs = 0, touching = 0, unchecked = 0;
      for (const auto& [v, surface] : *which)
      {
        if (surface.mesh.empty())
          continue;
        const SelfIntersectionReport r = selfIntersections(surface.mesh);
        unchecked += r.checked ? 0 : 1;
        crossing += r.pairs ? 1 : 0;
        pairs += r.pairs;
        touching += r.touching;
        if (r.pairs > r.touching && which == &mls)
          std::printf("#   self-intersections: label %d, %zu pairs of triangles (%zu touching at a point), the first "
                      "crossing near (%.2f, %.2f, %.2f)\n",
            v, r.pairs, r.touching, r.firstCrossing.x(), r.firstCrossing.y(), r.firstCrossing.z());
      }
      std::printf("# self-intersections of the %s meshes: %zu labels with intersecting triangles (%zu pairs, %zu of "
                  "them touching at a vertex's place only), %zu not manifold (not checked)\n",
        which == &mls ? "mls" : "slicer", crossing, pairs, touching, unchecked);
    }
    checkNesting("mls", mls);
    // For contrast, each label meshed on its own (the smoothing may fold a mesh over itself,
    // where the sign of the distance, and so the depth, is not reliable).
    checkNesting("slicer", slicer);
  }
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  double ga = 32;
  bool noisy = false;
  int only = 0;
  bool all = false;
  const char* writeLabels = nullptr;
  std::string atlas;
  std::vector<LabelValue> atlasLabels;
  int step = 4;
  bool nesting = false;
  bool floor = false;
  // The options --fit, --adaptive-support, --k and --support set, as `gravida reconstruct`.
  ReconstructionOptions chosenOptions;
  std::vector<ReconstructionMethod> methods;
  for (int i = 1; i < argc; ++i)
  {
    if (!std::strcmp(argv[i], "--ga") && i + 1 < argc)
      ga = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--noisy"))
      noisy = true;
    else if (!std::strcmp(argv[i], "--where"))
      printWhere = true;
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--method") && i + 1 < argc)
      methods.push_back(reconstructionMethod(argv[++i]));
    else if (!std::strcmp(argv[i], "--all"))
      all = true;
    else if (!std::strcmp(argv[i], "--fit") && i + 1 < argc)
      chosenOptions.fit = mlsFit(argv[++i]);
    else if (!std::strcmp(argv[i], "--adaptive-support"))
      chosenOptions.adaptiveSupport = true;
    else if (!std::strcmp(argv[i], "--k") && i + 1 < argc)
      chosenOptions.neighbours = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--support") && i + 1 < argc)
      chosenOptions.support = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc)
      chosenOptions.resolution = std::stod(argv[++i]);
    else if (!std::strcmp(argv[i], "--outlier-iterations") && i + 1 < argc)
      chosenOptions.outlierIterations = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-normals-after-outliers"))
      chosenOptions.normalsAfterOutliers = false;
    else if (!std::strcmp(argv[i], "--no-normals-after-smoothing"))
      chosenOptions.normalsAfterSmoothing = false;
    else if (!std::strcmp(argv[i], "--unbounded"))
      chosenOptions.boundByLabelMap = false;
    else if (!std::strcmp(argv[i], "--bound-reach") && i + 1 < argc)
    {
      const std::vector<double> v = commaList(argv[++i]);
      chosenOptions.boundReach = v.at(0);
      chosenOptions.boundReachThick = v.size() > 1 ? v[1] : v[0];
    }
    else if (!std::strcmp(argv[i], "--keep-partition-pieces"))
      chosenOptions.removePartitionPieces = false;
    else if (!std::strcmp(argv[i], "--floor"))
      floor = true;
    else if (!std::strcmp(argv[i], "--write-labels") && i + 1 < argc)
      writeLabels = argv[++i];
    else if (!std::strcmp(argv[i], "--atlas") && i + 1 < argc)
      atlas = argv[++i];
    else if (!std::strcmp(argv[i], "--nesting"))
      nesting = true;
    else if (!std::strcmp(argv[i], "--step") && i + 1 < argc)
      step = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--labels") && i + 1 < argc)
    {
      for (double v : commaList(argv[++i]))
        atlasLabels.push_back(static_cast<LabelValue>(v));
    }
    else
    {
      std::fprintf(stderr, "unknown or incomplete option %s\n", argv[i]);
      return 2;
    }
  }
  if (!atlas.empty())
    return runAtlas(atlas, atlasLabels, step, chosenOptions, nesting, writeLabels, floor);
  if (methods.empty())
    methods = { ReconstructionMethod::MLS,
      ReconstructionMethod::Poisson,
      ReconstructionMethod::Slicer,
      ReconstructionMethod::MarchingCubes };
  PhantomParameters p;
  p.gestationalAgeWeeks = ga;
  p.modality = ga >= 15 ? Modality::MRI : Modality::Ultrasound;
  const UteroFetalPhantom ph(p);
  LabelMap labels = rasterizeLabels(ph, ph.acquisitionGeometry());
  std::vector<Tissue> tissues = p.modality == Modality::MRI
    ? std::vector<Tissue>{ Tissue::FetalBody, Tissue::FetalBrain, Tissue::Eyes, Tissue::Lungs, Tissue::Heart,
        Tissue::Stomach, Tissue::UrinaryBladder, Tissue::Placenta, Tissue::AmnioticFluid }
    : std::vector<Tissue>{ Tissue::FetalBody, Tissue::Placenta, Tissue::AmnioticFluid };
  std::vector<Tissue> chosen;
  for (Tissue t : tissues)
    if (!only || labelOf(t) == only)
      chosen.push_back(t);
  tissues = chosen;
  std::vector<LabelValue> values;
  for (Tissue t : tissues)
    values.push_back(labelOf(t));
  if (noisy)
    addNoise(labels, values, 7);
  std::printf("# phantom %s %.0f WA, grid %d x %d x %d of %.1f x %.1f x %.1f mm%s\n", toString(p.modality).c_str(), ga,
    labels.geometry.size[0], labels.geometry.size[1], labels.geometry.size[2], labels.geometry.spacing[0],
    labels.geometry.spacing[1], labels.geometry.spacing[2], noisy ? ", noisy segmentation" : "");
  if (writeLabels)
  {
    // The very label map measured here (noisy or not), for `gravida reconstruct` and a look.
    writeLabelMap(writeLabels, labels);
    std::printf("# wrote %s\n", writeLabels);
    return 0;
  }
  if (floor)
    return runFloor(labels, chosenOptions);
  if (all)
  {
    // Speed only: every tissue of the map (or --only), as `gravida reconstruct` does, with the
    // seconds per step. Normals and filtering are per interface and counted for both of its
    // tissues, so only the meshing column adds up; the wall time is the honest total.
    for (ReconstructionMethod m : methods)
    {
      ReconstructionOptions o = chosenOptions;
      o.method = m;
      const auto t0 = std::chrono::steady_clock::now();
      const auto surfaces = reconstructTissues(labels,
        only ? std::vector<LabelValue>{ static_cast<LabelValue>(only) } : std::vector<LabelValue>{},
        o);
      const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      double meshing = 0;
      std::printf("%-8s %-7s %9s %9s %9s %9s %9s %9s %22s\n",
        "label",
        "method",
        "sampling",
        "normals",
        "filtering",
        "meshing",
        "mL",
        "vertices",
        "coordinate sum");
      for (const auto& s : surfaces)
      {
        meshing += s.secondsMeshing;
        // A fingerprint of the mesh: speed work that keeps the result keeps it to the last digit.
        double sum = 0;
        for (const auto& x : s.mesh.points)
          sum += x[0] + 2.0 * x[1] + 3.0 * x[2];
        std::printf("%-8d %-7s %9.2f %9.2f %9.2f %9.2f %9.1f %9zu %22.15e\n",
          s.label,
          s.method.c_str(),
          s.secondsSampling,
          s.secondsNormals,
          s.secondsFiltering,
          s.secondsMeshing,
          s.meshVolume / 1000.0,
          s.mesh.points.size(),
          sum);
        if (s.methodReason != "requested")
          std::printf("#   label %d: %s\n", s.label, s.methodReason.c_str());
        for (const auto& w : s.warnings)
          std::printf("#   label %d: %s\n", s.label, w.c_str());
      }
      std::printf("# %s: all %zu tissues in %.1f s wall, meshing %.1f s, the rest %.1f s\n",
        toString(m).c_str(),
        surfaces.size(),
        seconds,
        meshing,
        seconds - meshing);
    }
    return 0;
  }
  std::map<Tissue, TriangleMesh> truth;
  for (Tissue t : tissues)
  {
    ImplicitMeshOptions o;
    o.spacing = std::clamp(ph.regionBounds(t).size().maxCoeff() / 300.0, 0.1, 0.6);
    truth[t] = meshImplicitFunction([&](const Eigen::Vector3d& q) { return ph.regionFunction(t, q); }, ph.regionBounds(t), o);
  }
  std::map<std::string, std::map<Tissue, Figures>> results;
  for (ReconstructionMethod m : methods)
  {
    ReconstructionOptions o = chosenOptions;
    o.method = m;
    const auto t0 = std::chrono::steady_clock::now();
    const auto surfaces = reconstructTissues(labels, values, o);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& s : surfaces)
    {
      const Tissue t = static_cast<Tissue>(s.label);
      Figures f = measure(s.mesh, truth[t], ph, t);
      f.seconds = s.secondsSampling + s.secondsNormals + s.secondsFiltering + s.secondsMeshing;
      results[toString(m)][t] = f;
      if (s.methodReason != "requested")
        std::printf("# %s: label %d by %s (%s)\n",
          toString(m).c_str(),
          s.label,
          s.method.c_str(),
          s.methodReason.c_str());
      else if (m == ReconstructionMethod::MLS || m == ReconstructionMethod::Poisson)
        std::printf(
          "# %s: label %d, largest hole %.1f mm\n", toString(m).c_str(), s.label, s.largestHole);
    }
    std::printf("# %s: all %zu tissues in %.1f s wall\n", toString(m).c_str(), values.size(), seconds);
  }
  std::printf("%-22s %-7s %8s %8s %9s %8s %8s %5s %8s\n", "tissue", "method", "mean", "p95", "Hausdorff", "normal",
    "vol %", "comp", "s");
  for (Tissue t : tissues)
  {
    for (ReconstructionMethod m : methods)
    {
      const Figures& f = results[toString(m)][t];
      std::printf("%-22d %-7s %8.3f %8.3f %9.3f %8.2f %8.2f %5zu %8.2f\n",
        static_cast<int>(labelOf(t)),
        toString(m).c_str(),
        f.mean,
        f.p95,
        f.hausdorff,
        f.normalDeg,
        f.volumeErr,
        f.components,
        f.seconds);
    }
    if (!results.count("slicer"))
      continue;
    const Figures& b = results["slicer"][t];
    for (const char* m : { "mls", "poisson" })
    {
      if (!results.count(m))
        continue;
      const Figures& a = results[m][t];
      std::printf("%-22s %-7s %8.2f %8.2f %9.2f %8.2f %8s %5s %8.2f\n",
        "",
        (std::string(m).substr(0, 3) + "/sl").c_str(),
        a.mean / b.mean,
        a.p95 / b.p95,
        a.hausdorff / b.hausdorff,
        a.normalDeg / b.normalDeg,
        "",
        "",
        a.seconds / b.seconds);
    }
  }
  return 0;
}
