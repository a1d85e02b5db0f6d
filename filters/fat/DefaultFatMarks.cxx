#include "DefaultFatMarks.h"

#include "PelvisSkeleton.h"

#include <algorithm>
#include <cmath>

namespace gravida
{
namespace
{
using Vec = Eigen::Vector3d;

// The skin in front of `inside` (LPS: anterior is -y): the first exit of the body's implicit
// surface along -y, refined by bisection.
Vec skinInFront(const WomanBody& body, const Vec& inside)
{
  const Vec dir(0, -1, 0);
  double lo = 0, hi = 0;
  while (body.implicitFunction(inside + hi * dir) < 0 && hi < 1000)
  {
    lo = hi;
    hi += 2.0;
  }
  for (int k = 0; k < 40; ++k)
  {
    const double mid = 0.5 * (lo + hi);
    (body.implicitFunction(inside + mid * dir) < 0 ? lo : hi) = mid;
  }
  return inside + 0.5 * (lo + hi) * dir;
}

// A polyline on the skin in front of the straight segment a-b (points every `step` mm along it).
std::vector<Vec> lineOnSkin(const WomanBody& body, const Vec& a, const Vec& b, double step)
{
  const int n = std::max(1, int(std::ceil((b - a).norm() / step)));
  std::vector<Vec> line;
  for (int i = 0; i <= n; ++i)
  {
    line.push_back(skinInFront(body, a + (b - a) * (double(i) / n)));
  }
  return line;
}
} // namespace

NoFatMarks defaultNoFatMarks(const WomanBody& body, double step)
{
  const PelvisSkeleton pelvis(body.landmarks());
  const Eigen::Affine3d& place = pelvis.placement();
  const BodyLevels& L = body.levels();
  const LandmarkSet lm = body.landmarks();
  const Vec heads = 0.5 * (lm[0].position + lm[1].position);
  // Inside the trunk at every level of the lines: the femoral heads' midpoint, moved up or down.
  auto inside = [&](double x, double z) { return Vec(x, heads.y(), z); };
  NoFatMarks marks;
  // The linea alba: from the symphysis (the pubic bodies' front, canonical (0, -52, -24)) up to
  // the under-bust level.
  const Vec symphysis = place * Vec(0, -52, -24);
  marks.lines.push_back(lineOnSkin(body, inside(0, symphysis.z()), inside(0, L.underBust), step));
  for (double sx : { -1.0, 1.0 })
  {
    // The inguinal fold: from the anterior superior iliac spine (PelvisSkeleton's wing) to the
    // pubic tubercle (the superior ramus's inner end).
    const Vec asis = place * Vec(sx * 112, -28, 102);
    const Vec tubercle = place * Vec(sx * 20, -50, -14);
    marks.lines.push_back(
      lineOnSkin(body, inside(asis.x(), asis.z()), inside(tubercle.x(), tubercle.z()), step));
    // The inframammary fold: under the breast, from beside the sternum to its side (0.2 to 0.8 of
    // the half-width of the chest at the under-bust level, taken from the body's circumference).
    const double half = body.trunkCircumference(L.underBust) / (2 * M_PI);
    marks.lines.push_back(lineOnSkin(
      body, inside(sx * 0.2 * half, L.underBust), inside(sx * 0.8 * half, L.underBust), step));
  }
  return marks;
}

} // namespace gravida
