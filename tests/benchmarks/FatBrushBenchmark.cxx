// One application of the fat brush on the built-in woman body (issue 17: at most 5 ms), against a
// baseline measured in the same run: one pass of area-weighted normals over the whole skin (what
// a brush that refreshed every normal would pay per application). Not a test: prints the figures
// (docs/fat.md quotes them). Run:
//   build/tests/benchmarks/gravida_fat_brush_benchmark [--radius MM] [--depth MM] [--strokes N]
//     [--write DIR]
// --write DIR also writes DIR/body.vtp (the sculpted skin, the default no-fat lines marked) and
// DIR/marks.vtp (a small ball at every point of the lines), for the picture in docs/fat.md.
#include "AnalyticMeshes.h"
#include "DefaultFatMarks.h"
#include "FatBrush.h"
#include "MeshGeometry.h"
#include "MeshIO.h"
#include "WomanBody.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

using namespace gravida;
using Clock = std::chrono::steady_clock;

namespace
{
double millisecondsSince(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
} // namespace

int main(int argc, char** argv)
{
  double radius = 30, depth = 2;
  int strokes = 200;
  std::string write;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    if (!std::strcmp(argv[i], "--write"))
      write = argv[i + 1];
    if (!std::strcmp(argv[i], "--radius"))
      radius = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--depth"))
      depth = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--strokes"))
      strokes = std::atoi(argv[i + 1]);
  }
  const WomanBody woman;
  const TriangleMesh skin = woman.mesh().mesh;
  std::printf(
    "built-in body: %zu points, %zu triangles\n", skin.points.size(), skin.triangles.size());
  auto t0 = Clock::now();
  FatSculpture sculpture(skin);
  std::printf("set-up (adjacency, normals, kD-tree): %.1f ms\n", millisecondsSince(t0));

  // Stroke points over the belly: a zig-zag in front of the abdomen (LPS: anterior is -y).
  const BodyLevels& L = woman.levels();
  std::vector<double> apply, baseline;
  std::size_t moved = 0;
  for (int k = 0; k < strokes; ++k)
  {
    const double u = double(k) / std::max(1, strokes - 1);
    const Eigen::Vector3d q(-80 + 160 * u, -400, L.iliacCrest + 60 * std::sin(12 * u));
    t0 = Clock::now();
    moved += sculpture.apply(q, radius, depth);
    apply.push_back(millisecondsSince(t0));
    if (k % 10 == 0)
    {
      t0 = Clock::now();
      const auto n = areaWeightedVertexNormals(sculpture.sculpted());
      baseline.push_back(millisecondsSince(t0));
      if (n.empty())
        return 1;
    }
  }
  const double a = median(apply), b = median(baseline);
  std::printf(
    "radius %.0f mm, depth %.1f mm, %d applications, %.0f vertices moved each on average\n",
    radius,
    depth,
    strokes,
    double(moved) / strokes);
  std::printf("one application: median %.3f ms (max %.3f ms)\n",
    a,
    *std::max_element(apply.begin(), apply.end()));
  std::printf("baseline, normals of the whole skin once: median %.3f ms\n", b);
  std::printf("ratio baseline / application: %.1f\n", b / a);
  if (!write.empty())
  {
    // The default lines marked on bare skin, then the same strokes: the belly's fat in pockets
    // bound by the midline, the inguinal folds and the folds under the breasts.
    FatSculpture marked(skin);
    const NoFatMarks marks = defaultNoFatMarks(woman);
    marked.markNoFat(marks, marked.meanEdgeLength());
    for (int k = 0; k < strokes; ++k)
    {
      const double u = double(k) / std::max(1, strokes - 1);
      marked.apply(
        Eigen::Vector3d(-110 + 220 * u, -400, L.iliacCrest - 40 + 140 * std::abs(std::sin(9 * u))),
        2 * radius,
        0.5 * depth);
    }
    TriangleMesh balls;
    for (const auto& line : marks.lines)
    {
      for (const auto& p : line)
      {
        TriangleMesh ball = testing::sphereAt(p, 3.0, 2);
        const int offset = int(balls.points.size());
        balls.points.insert(balls.points.end(), ball.points.begin(), ball.points.end());
        for (auto t : ball.triangles)
        {
          balls.triangles.push_back({ t[0] + offset, t[1] + offset, t[2] + offset });
        }
      }
    }
    std::filesystem::create_directories(write);
    writeMesh(std::filesystem::path(write) / "body.vtp", marked.sculpted());
    writeMesh(std::filesystem::path(write) / "marks.vtp", balls);
    const auto t = marked.thickness();
    std::printf(
      "wrote %s: fat up to %.1f mm\n", write.c_str(), *std::max_element(t.begin(), t.end()));
  }
  return 0;
}
