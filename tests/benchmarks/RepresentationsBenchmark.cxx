// Collision models of analytic shapes: size, enclosure, looseness and time. Not a test: prints a
// table (docs/representations.md quotes it), the built-in woman body last. Run:
//   build/tests/benchmarks/gravida_representations_benchmark [--max-triangles N] [--margin MM]
//     [--no-body]
#include "AnalyticMeshes.h"
#include "CollisionModel.h"
#include "PelvisSkeleton.h"
#include "WomanBody.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace gravida;

int main(int argc, char** argv)
{
  CollisionModelOptions o;
  bool body = true;
  for (int i = 1; i < argc; ++i)
  {
    body = body && std::strcmp(argv[i], "--no-body") != 0;
  }
  for (int i = 1; i + 1 < argc; i += 2)
  {
    if (!std::strcmp(argv[i], "--max-triangles"))
    {
      o.maxTriangles = static_cast<std::size_t>(std::atol(argv[i + 1]));
    }
    else if (!std::strcmp(argv[i], "--margin"))
    {
      o.margin = std::atof(argv[i + 1]);
    }
  }
  struct Shape
  {
    std::string name;
    std::function<TriangleMesh()> make;
  };
  // Sizes of a utero-fetal unit (radius 100 mm) and of its finer and coarser meshes.
  std::vector<Shape> shapes = {
    { "sphere R100, 10k", [] { return testing::uvSphere(100, 50, 100); } },
    { "sphere R100, 100k", [] { return testing::uvSphere(100, 158, 316); } },
    { "sphere R100, 500k", [] { return testing::uvSphere(100, 354, 708); } },
    { "icosphere R100, 328k", [] { return testing::icosphere(100, 7); } },
    { "torus 100/30, 100k", [] { return testing::torus(100, 30, 500, 100); } },
    { "two spheres R60 d40", [] { return testing::twoSpheres(60, 40, 1.0); } },
    { "L prism 80x80x60, 20", [] { return testing::lPrism(80, 60); } },
  };
  if (body)
  {
    // Touching thighs: its progressive hull crosses itself, so the gaps are closed first.
    shapes.push_back({ "woman body (4 mm grid)", [] { return WomanBody().mesh().mesh; } });
  }
  std::printf("maxTriangles %zu, margin %.2f mm\n\n", o.maxTriangles, o.margin);
  std::printf("| shape | visual tris | collision tris | samples | passes | seconds (before the repair) | "
              "max sample distance (mm) | max excess (mm) | extra volume %% | hull crossings | gaps closed (mm) |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const auto& s : shapes)
  {
    const TriangleMesh visual = s.make();
    CollisionModelReport r;
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&]
    { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    double decimation = 0;
    o.progress = [&](double, const std::string& step)
    {
      if (step == "enclosing" && decimation == 0) // sampling, gap closing and decimation
      {
        decimation = elapsed();
      }
    };
    makeCollisionModel(visual, o, &r);
    const double seconds = elapsed();
    std::printf("| %s | %zu | %zu | %zu | %d | %.2f (%.2f) | %.3f | %.2f | %.2f | %lld | %.0f |\n",
      s.name.c_str(),
      r.visualTriangles,
      r.collisionTriangles,
      r.samples,
      r.repairPasses,
      seconds,
      decimation,
      r.maxSampleDistance,
      r.maxExcess,
      100 * r.extraVolumeFraction(),
      r.hullCrossings,
      r.gapClosingRadius);
    std::fflush(stdout);
  }
  if (body)
  {
    // Eleven bones and the discs, touching and interlocking: one model per part.
    std::vector<TriangleMesh> parts;
    for (const auto& part : PelvisSkeleton(WomanBody().landmarks()).meshes(1.5))
    {
      parts.push_back(part.mesh);
    }
    CollisionModelReport r;
    const auto t0 = std::chrono::steady_clock::now();
    CollisionModelOptions po = o;
    po.maxTriangles = 4500; // what gravida embed gives the skeleton
    makePartwiseCollisionModel(parts, po, &r);
    std::printf("| pelvis and lumbar skeleton, 11 parts (1.5 mm grid) | %zu | %zu | %zu | %d | %.2f | "
                "%.3f | %.2f | %.2f | %lld | %.0f |\n",
      r.visualTriangles,
      r.collisionTriangles,
      r.samples,
      r.repairPasses,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
      r.maxSampleDistance,
      r.maxExcess,
      100 * r.extraVolumeFraction(),
      r.hullCrossings,
      r.gapClosingRadius);
  }
  return 0;
}
