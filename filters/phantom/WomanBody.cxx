#include "WomanBody.h"

#include "ImplicitShapes.h"
#include "ImplicitSurfaceMesher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace gravida
{
namespace
{
using Vec = Eigen::Vector3d;
constexpr double Pi = 3.14159265358979323846;
constexpr double ReferenceStature = 1670.0;
constexpr double ReferenceBmi = 22.0;

// Monotone cubic interpolation (Fritsch-Carlson) of y(x) through knots: smooth lofting without
// overshoot, so a profile never bulges past the values of its two neighbouring levels.
class MonotoneCubic
{
public:
  void set(std::vector<double> x, std::vector<double> y)
  {
    X = std::move(x);
    Y = std::move(y);
    const std::size_t n = X.size();
    std::vector<double> d(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i)
    {
      d[i] = (Y[i + 1] - Y[i]) / (X[i + 1] - X[i]);
    }
    M.assign(n, 0.0);
    M[0] = d[0];
    M[n - 1] = d[n - 2];
    for (std::size_t i = 1; i + 1 < n; ++i)
    {
      M[i] = (d[i - 1] * d[i] <= 0) ? 0.0 : 0.5 * (d[i - 1] + d[i]);
    }
    for (std::size_t i = 0; i + 1 < n; ++i)
    {
      if (d[i] == 0)
      {
        M[i] = M[i + 1] = 0;
        continue;
      }
      const double a = M[i] / d[i], b = M[i + 1] / d[i];
      const double s = a * a + b * b;
      if (s > 9)
      {
        const double t = 3 / std::sqrt(s);
        M[i] = t * a * d[i];
        M[i + 1] = t * b * d[i];
      }
    }
  }
  double operator()(double x) const
  {
    if (x <= X.front())
    {
      return Y.front();
    }
    if (x >= X.back())
    {
      return Y.back();
    }
    const std::size_t i = std::upper_bound(X.begin(), X.end(), x) - X.begin() - 1;
    const double h = X[i + 1] - X[i];
    const double t = (x - X[i]) / h;
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * Y[i] + (t3 - 2 * t2 + t) * h * M[i] +
           (-2 * t3 + 3 * t2) * Y[i + 1] + (t3 - t2) * h * M[i + 1];
  }

private:
  std::vector<double> X, Y, M;
};

// Anatomical levels of the trunk for a 167 cm woman: height, half-width, front and back depth from
// the coronal plane of the femoral heads, superellipse exponent. The depths follow the pelvis and
// lumbar spine (PelvisSkeleton.h): the back lies about 85 mm behind the L3/L4 disc centre, the
// lower abdomen in front of a first-trimester uterus; half-widths are then calibrated to the
// circumferences.
struct LevelRow
{
  double z, halfWidth, front, back, exponent;
};
constexpr std::array<LevelRow, 11> ReferenceLevels{ {
  { 760, 125, 45, 100, 2.2 },   // crotch
  { 835, 178, 100, 125, 2.3 },  // buttocks (hip circumference), cheeks added on the back
  { 860, 176, 108, 128, 2.3 },  // femoral heads
  { 920, 160, 120, 138, 2.3 },  // lower abdomen
  { 985, 140, 106, 142, 2.25 }, // iliac crest
  { 1040, 120, 88, 140, 2.2 },  // natural waist
  { 1117, 131, 92, 132, 2.1 },  // under-bust
  { 1202, 138, 95, 122, 2.1 },  // bust, breasts added in front
  { 1262, 148, 85, 100, 2.4 },  // axilla
  { 1338, 158, 58, 70, 2.6 },   // shoulders
  { 1400, 68, 34, 44, 2.0 },    // neck base
} };
enum LevelIndex
{
  Crotch = 0,
  Hip = 1,
  FemoralHeads = 2,
  IliacCrest = 4,
  Waist = 5,
  UnderBust = 6,
  Bust = 7,
  Shoulder = 9,
  NeckBase = 10
};

struct Limb
{
  Tube tube;
  Box3 box;
};

double superellipseRadius(double u, double v, double n)
{
  return std::pow(std::pow(std::abs(u), n) + std::pow(std::abs(v), n), 1.0 / n);
}

// Andrew's monotone chain: perimeter of the convex hull of 2-D points.
double convexHullPerimeter(std::vector<Eigen::Vector2d> p)
{
  std::sort(p.begin(),
    p.end(),
    [](const Eigen::Vector2d& a, const Eigen::Vector2d& b)
    { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
  { return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x()); };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0)
    {
      --k;
    }
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i)
  {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0)
    {
      --k;
    }
    h[k++] = p[i - 1];
  }
  double perimeter = 0;
  for (std::size_t i = 0; i + 1 < k; ++i)
  {
    perimeter += (h[i + 1] - h[i]).norm();
  }
  return perimeter;
}

} // namespace

struct WomanBody::Model
{
  double s = 1; // stature / 1670
  std::vector<double> z, halfWidth, front, back, exponent;
  MonotoneCubic aOf, frontOf, backOf, nOf;
  Ellipsoid breast[2], buttock[2];
  Ellipsoid cranium, jaw, nose, ear[2];
  RoundCone neck;
  Limb arm[2], leg[2];
  Ellipsoid hand[2], calf[2];
  Tube foot[2]; // in a frame squashed vertically by FootFlattening
  static constexpr double FootFlattening = 1.5;
  // Parts are culled by their box padded with Margin; outside it they return the distance to the
  // box plus Margin, more than every blend width, so that smooth unions ignore them (a small value
  // there would make two distant parts blend into a sheet).
  double margin() const { return 40 * s; }
  Box3 trunkBox, headBox, armBox[2], legBox[2];

  void build()
  {
    aOf.set(z, halfWidth);
    frontOf.set(z, front);
    backOf.set(z, back);
    nOf.set(z, exponent);
    trunkBox = Box3{};
    trunkBox.lo = Vec(-260 * s, -260 * s, z.front() - margin());
    trunkBox.hi = Vec(260 * s, 240 * s, z.back() + margin());
  }

  double section(const Vec& p) const
  {
    const double zc = std::clamp(p.z(), z.front(), z.back());
    const double a = aOf(zc), bf = frontOf(zc), bb = backOf(zc), n = nOf(zc);
    const double b = p.y() < 0 ? bf : bb;
    const double r = superellipseRadius(p.x() / a, p.y() / b, n);
    double f = (r - 1.0) * std::min(a, b);
    // Flat caps below the crotch and above the neck base: the legs and the neck cover them.
    f = std::max(f, std::max(z.front() - p.z(), p.z() - z.back()));
    return f;
  }

  double trunk(const Vec& p) const
  {
    if (trunkBox.distanceOutside(p) > 0)
    {
      return trunkBox.distanceOutside(p) + margin();
    }
    double f = section(p);
    for (int side = 0; side < 2; ++side)
    {
      f = smoothUnion(f, breast[side].distance(p), 36 * s);
    }
    for (int side = 0; side < 2; ++side)
    {
      f = smoothUnion(f, buttock[side].distance(p), 28 * s);
    }
    return f;
  }

  double head(const Vec& p) const
  {
    const double d = headBox.distanceOutside(p);
    if (d > 0)
    {
      return d + margin();
    }
    double f = smoothUnion(cranium.distance(p), jaw.distance(p), 30 * s);
    f = smoothUnion(f, nose.distance(p), 8 * s);
    f = smoothUnion(f, ear[0].distance(p), 6 * s);
    return smoothUnion(f, ear[1].distance(p), 6 * s);
  }

  double armOf(int side, const Vec& p) const
  {
    const double d = armBox[side].distanceOutside(p);
    if (d > 0)
    {
      return d + margin();
    }
    return smoothUnion(arm[side].tube.distance(p), hand[side].distance(p), 12 * s);
  }

  double legOf(int side, const Vec& p) const
  {
    const double d = legBox[side].distanceOutside(p);
    if (d > 0)
    {
      return d + margin();
    }
    double f = smoothUnion(leg[side].tube.distance(p), calf[side].distance(p), 25 * s);
    const Vec q(p.x(), p.y(), p.z() * FootFlattening);
    return smoothUnion(f, foot[side].distance(q) / FootFlattening, 18 * s);
  }

  std::array<double, 5> groups(const Vec& p) const
  {
    return { head(p),
      neck.distance(p),
      std::min(armOf(0, p), armOf(1, p)),
      std::min(legOf(0, p), legOf(1, p)),
      trunk(p) };
  }

  // Everything but the arms: what a tape measure round the trunk and thighs goes over.
  double torso(const Vec& p) const
  {
    double f = smoothUnion(trunk(p), neck.distance(p), 28 * s);
    f = smoothUnion(f, head(p), 22 * s); // on the neck
    f = smoothUnion(f, legOf(0, p), 26 * s);
    return smoothUnion(f, legOf(1, p), 26 * s);
  }

  double body(const Vec& p) const
  {
    return smoothUnion(smoothUnion(torso(p), armOf(0, p), 16 * s), armOf(1, p), 16 * s);
  }

  double circumference(double zLevel) const
  {
    const double y0 = 0.5 * (backOf(zLevel) - frontOf(zLevel));
    std::vector<Eigen::Vector2d> pts;
    const int rays = 240;
    const double start = 2.2 * std::max(aOf(zLevel), std::max(frontOf(zLevel), backOf(zLevel)));
    pts.reserve(rays);
    for (int i = 0; i < rays; ++i)
    {
      const double t = 2 * Pi * i / rays;
      const Vec dir(std::cos(t), std::sin(t), 0);
      const Vec c(0, y0, zLevel);
      // March inward from outside: the outermost crossing is what the tape touches.
      double hi = start, lo = hi;
      while (lo > 0 && torso(c + lo * dir) > 0)
      {
        lo -= 3.0;
      }
      hi = lo + 3.0;
      for (int k = 0; k < 18; ++k)
      {
        const double m = 0.5 * (lo + hi);
        (torso(c + m * dir) > 0 ? hi : lo) = m;
      }
      const Vec q = c + 0.5 * (lo + hi) * dir;
      pts.emplace_back(q.x(), q.y());
    }
    return convexHullPerimeter(pts);
  }
};

BodyParameters BodyParameters::forStature(double statureMm, double bmi)
{
  BodyParameters p;
  const double k = statureMm / p.stature;
  const double w = bmi > 0 ? std::sqrt(bmi / ReferenceBmi) : 1.0;
  p.stature = statureMm;
  for (double* v :
    { &p.bust, &p.underBust, &p.waist, &p.hip, &p.thigh, &p.shoulderBreadth, &p.hipBreadth })
  {
    *v *= k * w;
  }
  p.shoulderBreadth /= w; // bones do not widen with the body mass index
  return p;
}

void BodyParameters::validate() const
{
  auto check = [](double v, double lo, double hi, const char* name)
  {
    if (!std::isfinite(v) || v < lo || v > hi)
    {
      throw std::invalid_argument(std::string("body parameter ") + name + " = " +
                                  std::to_string(v) + " mm is outside the range " +
                                  std::to_string(int(lo)) + "-" + std::to_string(int(hi)) + " mm");
    }
  };
  check(stature, 1000, 2000, "stature");
  const double k = stature / ReferenceStature;
  check(underBust, 560 * k, 1300 * k, "under-bust");
  check(bust, 600 * k, 1500 * k, "bust");
  check(waist, 520 * k, 1400 * k, "waist");
  check(hip, 760 * k, 1600 * k, "hip");
  check(thigh, 400 * k, 900 * k, "thigh");
  check(shoulderBreadth, 300 * k, 460 * k, "shoulder breadth");
  check(hipBreadth, 280 * k, 520 * k, "hip breadth");
  if (bust < underBust + 20 * k)
  {
    throw std::invalid_argument("body parameter bust (" + std::to_string(bust) +
                                " mm) must exceed the under-bust (" + std::to_string(underBust) +
                                " mm) by at least 20 mm");
  }
}

std::string toString(BodyRegion r)
{
  switch (r)
  {
  case BodyRegion::Head:
    return "head";
  case BodyRegion::Neck:
    return "neck";
  case BodyRegion::Arms:
    return "arms";
  case BodyRegion::Legs:
    return "legs";
  case BodyRegion::Trunk:
    return "trunk";
  case BodyRegion::AbdominalWall:
    return "abdominal wall";
  }
  return "unknown";
}

WomanBody::~WomanBody() = default;
WomanBody::WomanBody(WomanBody&&) noexcept = default;

WomanBody::WomanBody(const BodyParameters& parameters)
  : Parameters(parameters)
  , M(std::make_unique<Model>())
{
  Parameters.validate();
  Model& m = *M;
  const double s = Parameters.stature / ReferenceStature;
  m.s = s;
  // Width of the soft tissue relative to the reference at this stature (BMI-like), for the limbs.
  const double girth = Parameters.hip / (BodyParameters{}.hip * s);
  for (const auto& row : ReferenceLevels)
  {
    m.z.push_back(row.z * s);
    m.halfWidth.push_back(row.halfWidth * s);
    m.front.push_back(row.front * s * std::sqrt(girth));
    m.back.push_back(row.back * s * std::sqrt(girth));
    m.exponent.push_back(row.exponent);
  }
  // The shoulders follow the biacromial breadth.
  m.halfWidth[Shoulder] = 0.5 * Parameters.shoulderBreadth - 24 * s;
  Levels.crotch = m.z[Crotch];
  Levels.hip = m.z[Hip];
  Levels.femoralHeads = m.z[FemoralHeads];
  Levels.iliacCrest = m.z[IliacCrest];
  Levels.waist = m.z[Waist];
  Levels.underBust = m.z[UnderBust];
  Levels.bust = m.z[Bust];
  Levels.shoulder = m.z[Shoulder];
  Levels.vertex = Parameters.stature;
  Levels.chin = 1452 * s;

  // Head and neck.
  m.cranium =
    Ellipsoid{ Vec(0, 6 * s, 1572 * s), Eigen::Matrix3d::Identity(), Vec(74, 95, 98) * s };
  m.jaw = Ellipsoid{ Vec(0, -32 * s, 1502 * s), Eigen::Matrix3d::Identity(), Vec(50, 54, 50) * s };
  m.nose =
    Ellipsoid{ Vec(0, -88 * s, 1542 * s), rotationDegrees(Vec::UnitX(), -15), Vec(10, 15, 23) * s };
  for (int side = 0; side < 2; ++side)
  {
    const double sx = side == 0 ? -1 : 1; // 0 right (-x), 1 left (+x)
    m.ear[side] = Ellipsoid{
      Vec(sx * 74 * s, 8 * s, 1550 * s), Eigen::Matrix3d::Identity(), Vec(8, 17, 27) * s
    };
  }
  m.headBox = m.cranium.bounds();
  m.headBox.extend(m.jaw.bounds());
  m.headBox.extend(m.nose.bounds());
  m.headBox.extend(m.ear[0].bounds());
  m.headBox.extend(m.ear[1].bounds());
  m.headBox = m.headBox.padded(m.margin());
  const double neckRadius = 52 * s * std::pow(girth, 0.25);
  m.neck =
    RoundCone{ Vec(0, 8 * s, 1375 * s), Vec(0, 14 * s, 1485 * s), neckRadius * 1.08, neckRadius };

  // Buttocks on the back of the hip level; breasts in front of the bust level.
  for (int side = 0; side < 2; ++side)
  {
    const double sx = side == 0 ? -1 : 1;
    m.buttock[side] = Ellipsoid{ Vec(sx * 62 * s, m.back[Hip] - 52 * s * girth, m.z[Hip] + 5 * s),
      rotationDegrees(Vec::UnitY(), sx * 8),
      Vec(72 * s * girth, 72 * s * girth, 98 * s) };
  }

  // Arms hang about 10 degrees from the body, so that the hands clear the hips.
  const double shoulderX = 0.5 * Parameters.shoulderBreadth - 16 * s;
  for (int side = 0; side < 2; ++side)
  {
    const double sx = side == 0 ? -1 : 1;
    const double g = std::sqrt(girth);
    Tube t;
    t.points = { Vec(sx * shoulderX, 14 * s, 1334 * s),
      Vec(sx * (shoulderX + 48 * s), 20 * s, 1200 * s),
      Vec(sx * (shoulderX + 86 * s), 26 * s, 1052 * s),
      Vec(sx * (shoulderX + 108 * s), 16 * s, 930 * s),
      Vec(sx * (shoulderX + 128 * s), 4 * s, 808 * s) };
    t.radii = { 50 * s * g, 44 * s * g, 35 * s * g, 36 * s * g, 25 * s * g };
    m.arm[side].tube = t;
    const Vec wrist = t.points.back();
    const Vec forearm = (wrist - t.points[2]).normalized();
    Eigen::Matrix3d axes;
    axes.col(2) = forearm;
    axes.col(0) = Vec::UnitY().cross(forearm).normalized();
    axes.col(1) = forearm.cross(axes.col(0));
    m.hand[side] = Ellipsoid{ wrist + forearm * 88 * s, axes, Vec(16, 44, 90) * s };
    m.armBox[side] = t.bounds();
    m.armBox[side].extend(m.hand[side].bounds());
    m.armBox[side] = m.armBox[side].padded(m.margin());
  }

  // Legs: the thigh is sized so that its circumference just below the gluteal fold is `thigh`.
  const double foldZ = 735 * s, hipZ = 790 * s, kneeZ = 478 * s;
  const double kneeRadius = 57 * s * std::sqrt(girth);
  const double foldRadius = Parameters.thigh / (2 * Pi);
  const double f = (hipZ - foldZ) / (hipZ - kneeZ);
  const double hipRadius = (foldRadius - f * kneeRadius) / (1 - f);
  for (int side = 0; side < 2; ++side)
  {
    const double sx = side == 0 ? -1 : 1;
    const double g = std::sqrt(girth);
    Tube t;
    t.points = { Vec(sx * 100 * s, 12 * s, hipZ),
      Vec(sx * 70 * s, 4 * s, kneeZ),
      Vec(sx * 74 * s, 22 * s, 90 * s) };
    t.radii = { hipRadius, kneeRadius, 33 * s };
    m.leg[side].tube = t;
    m.calf[side] = Ellipsoid{
      Vec(sx * 70 * s, 30 * s, 360 * s), Eigen::Matrix3d::Identity(), Vec(44 * g, 43 * g, 108) * s
    };
    const double F = Model::FootFlattening;
    Tube ft;
    ft.points = { Vec(sx * 74 * s, 30 * s, 34 * s * F),
      Vec(sx * 80 * s, -110 * s, 28 * s * F),
      Vec(sx * 84 * s, -150 * s, 19 * s * F) };
    ft.radii = { 34 * s * F * 0.8, 28 * s * F * 0.8, 19 * s * F * 0.8 };
    // Soles on the floor: the lowest point of the foot at z = 0.
    for (std::size_t i = 0; i < ft.points.size(); ++i)
    {
      ft.points[i].z() = ft.radii[i];
    }
    m.foot[side] = ft;
    m.legBox[side] = t.bounds();
    m.legBox[side].extend(m.calf[side].bounds());
    Box3 fb = ft.bounds();
    fb.lo.z() /= F;
    fb.hi.z() /= F;
    m.legBox[side].extend(fb);
    m.legBox[side] = m.legBox[side].padded(m.margin());
  }

  // Calibrate the trunk's half-widths to the circumferences, then the breasts to the bust.
  auto calibrate =
    [&m](
      int level, double target, const std::function<void(double)>& setWidth, double lo, double hi)
  {
    for (int it = 0; it < 24; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      setWidth(mid);
      m.build();
      (m.circumference(m.z[level]) > target ? hi : lo) = mid;
    }
    setWidth(0.5 * (lo + hi));
    m.build();
  };
  auto setBreasts = [&m, s](double projection)
  {
    for (int side = 0; side < 2; ++side)
    {
      const double sx = side == 0 ? -1 : 1;
      const double base = 64 * s;
      Eigen::Matrix3d axes =
        rotationDegrees(Vec::UnitZ(), -sx * 14) * rotationDegrees(Vec::UnitX(), 12);
      m.breast[side] = Ellipsoid{ Vec(sx * 86 * s, -m.front[Bust] + 26 * s, m.z[Bust] + 12 * s),
        axes,
        Vec(base, std::max(projection, 5 * s), base * 0.95) };
    }
  };
  setBreasts(30 * s);
  m.build();
  auto width = [&m](int level) { return [&m, level](double a) { m.halfWidth[level] = a; }; };
  for (int pass = 0; pass < 2; ++pass)
  {
    calibrate(Waist, Parameters.waist, width(Waist), 60 * s, 260 * s);
    calibrate(Hip, Parameters.hip, width(Hip), 90 * s, 320 * s);
    calibrate(UnderBust, Parameters.underBust, width(UnderBust), 70 * s, 280 * s);
    calibrate(Bust, Parameters.bust, setBreasts, 5 * s, 160 * s);
  }
  m.build();
}

double WomanBody::implicitFunction(const Eigen::Vector3d& p) const
{
  return M->body(p);
}

double WomanBody::trunkCircumference(double z) const
{
  return M->circumference(z);
}

BodyRegion WomanBody::regionAt(const Eigen::Vector3d& p) const
{
  const auto g = M->groups(p);
  const int best = int(std::min_element(g.begin(), g.end()) - g.begin());
  static constexpr BodyRegion order[5] = {
    BodyRegion::Head, BodyRegion::Neck, BodyRegion::Arms, BodyRegion::Legs, BodyRegion::Trunk
  };
  if (order[best] == BodyRegion::Trunk && p.y() < 0 && p.z() > Levels.femoralHeads - 50 * M->s &&
      p.z() < Levels.underBust - 10 * M->s && std::abs(p.x()) < 0.8 * M->aOf(p.z()))
  {
    return BodyRegion::AbdominalWall;
  }
  return order[best];
}

Box3 WomanBody::bounds() const
{
  Box3 b = M->trunkBox;
  b.extend(M->headBox);
  for (int side = 0; side < 2; ++side)
  {
    b.extend(M->armBox[side]);
    b.extend(M->legBox[side]);
  }
  return b;
}

LandmarkSet WomanBody::landmarks() const
{
  const double s = M->s;
  const double z = Levels.femoralHeads;
  return {
    { landmark_names::RightFemoralHead, Vec(-86 * s, 0, z), "centre of the right femoral head" },
    { landmark_names::LeftFemoralHead, Vec(86 * s, 0, z), "centre of the left femoral head" },
    { landmark_names::L3L4Disc,
      Vec(0, 55 * s, z + 150 * s),
      "centre of the L3/L4 intervertebral disc" }
  };
}

BodySurface WomanBody::mesh(double spacing, const ProgressCallback& progress) const
{
  if (!(spacing > 0.2 && spacing <= 20))
  {
    throw std::invalid_argument(
      "body mesh spacing " + std::to_string(spacing) + " mm is outside 0.2-20 mm");
  }
  ImplicitMeshOptions options;
  options.spacing = spacing;
  options.lipschitz = 2.5;
  BodySurface out;
  out.mesh = meshImplicitFunction(
    [this](const Vec& p) { return M->body(p); }, bounds().padded(2 * spacing), options, progress);
  removeSmallComponents(out.mesh, 1000.0);
  out.regions.reserve(out.mesh.points.size());
  for (const auto& p : out.mesh.points)
  {
    out.regions.push_back(regionAt(p));
  }
  return out;
}

} // namespace gravida
