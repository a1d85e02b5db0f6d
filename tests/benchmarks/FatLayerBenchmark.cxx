// The fat layer's volume and mechanics on the built-in woman body (issue 17: tetrahedralisation
// and settling of a 50,000-tetrahedron layer in at most 10 s on this machine), against baselines
// measured in the same run: TetGen on the same surfaces without quality refinement (-pY, what any
// tetrahedral layer costs), and one quasi-static step of the same system (what settling repeats).
// Not a test: prints the figures (docs/fat.md quotes them). Run:
//   build/tests/benchmarks/gravida_fat_layer_benchmark [--tets N] [--posture standing|supine]
#include "DefaultFatMarks.h"
#include "FatBrush.h"
#include "FatSettling.h"
#include "FatVolume.h"
#include "ImplicitEulerSolver.h"
#include "WomanBody.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace gravida;
using Clock = std::chrono::steady_clock;

namespace
{
double secondsSince(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
} // namespace

int main(int argc, char** argv)
{
  double targetTets = 50000;
  Posture posture = Posture::Standing;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    if (!std::strcmp(argv[i], "--tets"))
      targetTets = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--posture"))
      posture = std::strcmp(argv[i + 1], "supine") ? Posture::Standing : Posture::Supine;
  }
  const WomanBody woman;
  const TriangleMesh skin = woman.mesh().mesh;
  // A belly of fat in pockets: strokes every 5 mm over the abdomen, the default no-fat lines.
  FatSculpture sculpture(skin);
  sculpture.markNoFat(defaultNoFatMarks(woman));
  const BodyLevels& L = woman.levels();
  for (int row = 0; row < 8; ++row)
  {
    FatStroke s;
    s.radius = 40;
    s.depth = 1.2;
    for (double x = -110; x <= 110; x += 5)
    {
      s.points.emplace_back(x, -400, L.iliacCrest - 60 + 25 * row);
    }
    sculpture.apply(s);
  }
  const TriangleMesh& outer = sculpture.sculpted();
  const auto t = sculpture.thickness();
  std::printf("built-in body: %zu points; fat up to %.1f mm, %.1f ml between the skins\n",
    skin.points.size(),
    *std::max_element(t.begin(), t.end()),
    volumeBetweenSkins(skin, outer) / 1000);

  // Baseline: the layer without quality refinement.
  FatVolumeOptions plain;
  plain.refine = false;
  auto t0 = Clock::now();
  const FatVolume coarse = buildFatVolume(skin, outer, plain);
  const double baseline = secondsSince(t0);
  // The measured layer: refined to about targetTets by TetGen's volume bound.
  FatVolumeOptions refined;
  refined.maxVolume = coarse.tetrahedraVolume / targetTets * 1.1;
  t0 = Clock::now();
  FatVolume layer = buildFatVolume(skin, outer, refined);
  double meshing = secondsSince(t0);
  if (std::abs(double(layer.tetrahedra.size()) - targetTets) > 0.15 * targetTets)
  {
    refined.maxVolume *= double(layer.tetrahedra.size()) / targetTets;
    t0 = Clock::now();
    layer = buildFatVolume(skin, outer, refined);
    meshing = secondsSince(t0);
  }
  std::printf("TetGen without refinement (baseline): %zu tetrahedra in %.2f s\n",
    coarse.tetrahedra.size(),
    baseline);
  std::printf("TetGen -q2 -a%.1f: %zu tetrahedra, %zu nodes (%zu Steiner) in %.2f s "
              "(%.1f x the baseline); %.2f ml held, min dihedral %.3f deg, max radius-edge %.1f\n",
    refined.maxVolume,
    layer.tetrahedra.size(),
    layer.points.size(),
    layer.steinerPoints,
    meshing,
    meshing / baseline,
    layer.tetrahedraVolume / 1000,
    layer.minDihedralDegrees,
    layer.maxRadiusEdgeRatio);

  // One quasi-static step of the system (baseline), then the whole settling.
  FatSettleOptions o;
  o.gravity = gravityInPosture(posture);
  FatSettleOptions one = o;
  one.settle.maxSteps = 1;
  t0 = Clock::now();
  settleFatLayer(layer, sculpture.noFat(), one);
  const double step = secondsSince(t0);
  t0 = Clock::now();
  const FatSettleResult r = settleFatLayer(layer, sculpture.noFat(), o);
  const double settling = secondsSince(t0);
  std::printf("one quasi-static step (baseline, set-up included): %.2f s\n", step);
  std::printf("settling (%s): %s in %d steps, %ld CG iterations, %.2f s (%.1f x one step); "
              "centroid moved (%.3f, %.3f, %.3f) mm, largest motion %.2f mm, %zu inverted\n",
    toString(posture),
    r.settle.converged ? "converged" : "NOT converged",
    r.settle.steps,
    r.settle.cgIterations,
    settling,
    settling / step,
    r.centroidShift.x(),
    r.centroidShift.y(),
    r.centroidShift.z(),
    r.maxDisplacement,
    r.invertedTetrahedra);
  std::printf("tetrahedralisation + settling: %.2f s (issue 17: at most 10 s)\n",
    meshing + settling);
  return 0;
}
