#include "UteroFetalPhantom.h"

#include "GrowthCurves.h"
#include "ImplicitSurfaceMesher.h"

#include <vtkSMPTools.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>

namespace gravida
{
namespace
{
constexpr double Far = 1e9; // value for a tissue the phantom does not have

using Vec = Eigen::Vector3d;
using Mat = Eigen::Matrix3d;

// Deterministic uniform numbers in [0, 1) for a seed: splitmix64 (fixed, unlike std::
// distributions).
struct SeededRandom
{
  std::uint64_t state;
  explicit SeededRandom(unsigned seed)
    : state(0x9E3779B97F4A7C15ull * (seed + 1))
  {
  }
  double uniform()
  {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
  }
  double symmetric(double amplitude) { return amplitude * (2.0 * uniform() - 1.0); }
};

void transformEllipsoid(Ellipsoid& e, const Mat& R, const Vec& t)
{
  e.center = R * e.center + t;
  e.axes = R * e.axes;
}
void transformCone(RoundCone& c, const Mat& R, const Vec& t)
{
  c.a = R * c.a + t;
  c.b = R * c.b + t;
}
void transformTube(Tube& tube, const Mat& R, const Vec& t)
{
  for (auto& p : tube.points)
  {
    p = R * p + t;
  }
}

Ellipsoid ellipsoid(const Vec& c, const Vec& r, const Mat& axes = Mat::Identity())
{
  Ellipsoid e;
  e.center = c;
  e.radii = r;
  e.axes = axes;
  return e;
}

// Dimensions that drive the fetal rig (mm).
struct FetalDims
{
  double ga = 32;
  double bpd = 80, ofd = 100;
  double acSemiLateral = 45, acSemiAP = 40;
  double trunkLength = 180; // rump to neck
  double fullness = 1.0;    // girth of thorax, pelvis and limbs relative to the waist (AC)
  double fl = 60;
};

// The fetus in its own frame: X fetal left, Y ventral, Z cranial, origin at the abdomen centre.
struct Fetus
{
  Ellipsoid head, abdomen, thorax, pelvis;
  RoundCone neck;
  std::vector<RoundCone> limbs;
  std::vector<Ellipsoid> extremities; // hands and feet
  Ellipsoid brain, csfOuter, ventricle[2], eye[2], lung[2], heart, stomach, bladder;
  Tube spine;
  double kTrunk = 1, kNeck = 1, kLimb = 1;
  Box3 box, headBox, trunkBox;
  Vec umbilicus{ 0, 0, 0 }, umbilicalNormal{ 0, 1, 0 }, crown{ 0, 0, 0 }, rump{ 0, 0, 0 };
  Vec hip[2], knee[2];
  Mat headAxes = Mat::Identity(), trunkAxes = Mat::Identity();
  bool organs = true;
  double extraPad = 0; // room for the cavity's blend around the fetus (see Model::cavity)
  double pad = 0;

  double trunk(const Vec& p) const
  {
    return smoothUnion(
      smoothUnion(abdomen.distance(p), thorax.distance(p), kTrunk), pelvis.distance(p), kTrunk);
  }
  double body(const Vec& p) const
  {
    if (!box.contains(p))
    {
      // A lower bound of the distance: the body lies at least `pad` minus the blend reach inside.
      return box.distanceOutside(p) + pad - 0.25 * std::max({ kTrunk, kNeck, kLimb });
    }
    double d = trunk(p);
    d = smoothUnion(d, neck.distance(p), kNeck);
    d = smoothUnion(d, head.distance(p), kNeck);
    for (const auto& l : limbs)
    {
      d = smoothUnion(d, l.distance(p), kLimb);
    }
    for (const auto& e : extremities)
    {
      d = smoothUnion(d, e.distance(p), kLimb);
    }
    return d;
  }
  void transform(const Mat& R, const Vec& t)
  {
    for (Ellipsoid* e : { &head,
           &abdomen,
           &thorax,
           &pelvis,
           &brain,
           &csfOuter,
           &ventricle[0],
           &ventricle[1],
           &eye[0],
           &eye[1],
           &lung[0],
           &lung[1],
           &heart,
           &stomach,
           &bladder })
    {
      transformEllipsoid(*e, R, t);
    }
    transformCone(neck, R, t);
    for (auto& l : limbs)
    {
      transformCone(l, R, t);
    }
    for (auto& e : extremities)
    {
      transformEllipsoid(e, R, t);
    }
    transformTube(spine, R, t);
    for (Vec* v : { &umbilicus, &crown, &rump, &hip[0], &hip[1], &knee[0], &knee[1] })
    {
      *v = R * *v + t;
    }
    umbilicalNormal = R * umbilicalNormal;
    headAxes = R * headAxes;
    trunkAxes = R * trunkAxes;
    updateBoxes();
  }
  void updateBoxes()
  {
    box = Box3();
    for (const Ellipsoid* e : { &head, &abdomen, &thorax, &pelvis })
    {
      box.extend(e->bounds());
    }
    box.extend(neck.bounds());
    for (const auto& l : limbs)
    {
      box.extend(l.bounds());
    }
    for (const auto& e : extremities)
    {
      box.extend(e.bounds());
    }
    pad = 2.0 * std::max({ kTrunk, kNeck, kLimb }) + 3.0 + extraPad;
    box = box.padded(pad);
    headBox = head.bounds().padded(3.0);
    trunkBox = Box3();
    for (const Ellipsoid* e : { &abdomen, &thorax, &pelvis })
    {
      trunkBox.extend(e->bounds());
    }
    trunkBox.extend(spine.bounds());
    trunkBox = trunkBox.padded(3.0);
  }
};

// Distance from `from` (inside, f < 0) along `dir` to the first point where f turns positive:
// sphere tracing on the distance-like f finds the first exit (a plain bisection over the whole
// ray could land on the far side of a limb), then bisection refines it.
double rayExit(const std::function<double(const Vec&)>& f,
  const Vec& from,
  const Vec& dir,
  double maxT)
{
  double t = 0;
  double value = f(from);
  while (value < 0 && t < maxT)
  {
    t += std::max(0.8 * -value, 0.02);
    value = f(from + t * dir);
  }
  if (value < 0)
  {
    return maxT;
  }
  // Step back to the last inside point, then bisect between it and the first outside one.
  double lo = t, hi = t;
  for (double back = 0.02; lo > 0; back *= 2)
  {
    lo = std::max(0.0, t - back);
    if (f(from + lo * dir) < 0)
    {
      break;
    }
  }
  for (int i = 0; i < 50; ++i)
  {
    const double mid = 0.5 * (lo + hi);
    (f(from + mid * dir) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// How far the legs have taken the attitude of universal flexion (0 until 20 weeks, 1 from 26).
double legTuck(double ga)
{
  return std::clamp((ga - 20.0) / 6.0, 0.0, 1.0);
}

Fetus buildFetus(const FetalDims& d, bool organs)
{
  Fetus f;
  f.organs = organs;
  const double T = d.trunkLength;
  const double ax = d.acSemiLateral, ay = d.acSemiAP;
  const double a = d.bpd / 2, b = d.ofd / 2, c = 0.42 * d.ofd;
  // One trunk posture at every age (the legs' attitude changes from 20 weeks: legTuck, below).
  // A kyphotic C: thorax and pelvis lean ventrally, the back is convex. Shoulders and hips are a
  // little fuller than the waist, where AC is measured.
  f.abdomen = ellipsoid(Vec(0, 0, 0), Vec(ax, ay, 0.32 * T));
  const double g = d.fullness;
  f.thorax = ellipsoid(Vec(0, 0.10 * ay, 0.27 * T),
    Vec(1.04 * g * ax, 0.98 * g * ay, 0.28 * T),
    rotationDegrees(Vec::UnitX(), -18));
  f.pelvis = ellipsoid(Vec(0, 0.12 * ay, -0.27 * T),
    Vec(1.06 * g * ax, 0.95 * g * ay, 0.25 * T),
    rotationDegrees(Vec::UnitX(), 22));
  f.kTrunk = 0.25 * ay;
  f.kNeck = 0.12 * a;
  f.kLimb = 0.06 * d.fl + 0.3;

  const Vec neckBase(0, 0.05 * ay, 0.50 * T);
  const Mat headAxes = rotationDegrees(Vec::UnitX(), -25); // chin to chest: the face tilts down
  const Vec headCenter = neckBase + Vec(0, 0.35 * b, 0.80 * c);
  f.head = ellipsoid(headCenter, Vec(a, b, c), headAxes);
  f.headAxes = headAxes;
  const Vec neckTop = headCenter - headAxes.col(2) * (0.55 * c) - headAxes.col(1) * (0.15 * b);
  f.neck = RoundCone{ neckBase, neckTop, 0.55 * ay, 0.42 * a };
  f.crown = headCenter + headAxes.col(2) * c;

  // Limbs, as round cones between joints. Index 0 is fetal right (-X), 1 left.
  const double fl = d.fl, tibia = 0.88 * d.fl, humerus = 0.93 * d.fl, ulna = 0.82 * humerus;
  for (int s = 0; s < 2; ++s)
  {
    const double side = s == 0 ? -1.0 : 1.0;
    const Vec hip = f.pelvis.center + Vec(side * 0.55 * ax, 0.15 * ay, -0.05 * T);
    // The legs' attitude: from 26 weeks on, the thighs lie up along the belly, the shins come
    // down in front of them and the feet turn in across the midline (universal flexion); with the
    // feet pointing out in front of the rump, as the younger fetus holds them, they stood 70 mm
    // out of the trunk at 32 weeks and the amniotic sac grew two horns round them.
    const double tuck = legTuck(d.ga);
    auto attitude = [&](const Vec& young, const Vec& tucked)
    { return ((1 - tuck) * young.normalized() + tuck * tucked.normalized()).normalized(); };
    const Vec knee = hip + fl * attitude(Vec(side * 0.28, 0.86, 0.42), Vec(side * 0.30, 0.55, 0.78));
    const Vec ankle =
      knee + tibia * attitude(Vec(-side * 0.30, 0.20, -1.0), Vec(-side * 0.45, 0.25, -0.86));
    const Vec toe =
      ankle + 0.75 * fl * attitude(Vec(-side * 0.1, 0.9, -0.25), Vec(-side * 0.8, -0.3, 0.5));
    f.hip[s] = hip;
    f.knee[s] = knee;
    f.limbs.push_back({ hip, knee, 0.31 * g * fl, 0.20 * g * fl });
    f.limbs.push_back({ knee, ankle, 0.19 * g * fl, 0.12 * g * fl });
    f.limbs.push_back({ ankle, toe, 0.11 * g * fl, 0.09 * g * fl });
    const Vec shoulder = f.thorax.center + Vec(side * 0.90 * ax, -0.1 * ay, 0.17 * T);
    const Vec elbow = shoulder + humerus * Vec(side * 0.15, 0.55, -0.82).normalized();
    const Vec wrist = elbow + ulna * Vec(-side * 0.55, 0.45, 0.70).normalized();
    f.limbs.push_back({ shoulder, elbow, 0.19 * g * fl, 0.14 * g * fl });
    f.limbs.push_back({ elbow, wrist, 0.14 * g * fl, 0.10 * g * fl });
    f.extremities.push_back(ellipsoid(wrist + 0.22 * fl * Vec(-side * 0.5, 0.5, 0.7).normalized(),
      Vec(0.12 * fl, 0.07 * fl, 0.16 * fl)));
  }
  f.rump = f.pelvis.center + f.pelvis.axes.col(2) * (-f.pelvis.radii[2]);
  f.umbilicus = Vec(0, ay, -0.10 * T);
  f.umbilicalNormal = Vec(0, 1, 0);

  if (organs)
  {
    // Head: brain inside skull and scalp, a thin CSF layer, lateral ventricles, eyes in the face.
    const double skull = 0.05 * d.bpd;
    const Vec brainCenter = headCenter + headAxes * Vec(0, -0.02 * b, 0.06 * c);
    const Vec brainR(a - skull - 0.03 * d.bpd, b - skull - 0.03 * d.bpd, 0.80 * c);
    f.brain = ellipsoid(brainCenter, brainR, headAxes);
    f.csfOuter = ellipsoid(brainCenter, brainR + Vec::Constant(0.025 * d.bpd), headAxes);
    for (int s = 0; s < 2; ++s)
    {
      const double side = s == 0 ? -1.0 : 1.0;
      f.ventricle[s] = ellipsoid(
        brainCenter + headAxes * Vec(side * 0.16 * brainR[0], -0.05 * brainR[1], 0.15 * brainR[2]),
        Vec(0.06 * brainR[0] + 0.4, 0.45 * brainR[1], 0.18 * brainR[2]),
        headAxes);
    }
    const double eyeR = 0.5 * growth::ocularDiameterMm(d.bpd);
    for (int s = 0; s < 2; ++s)
    {
      const double side = s == 0 ? -1.0 : 1.0;
      // Eyes sit low in the face, as far forward as a tissue cover all round them allows.
      const Vec local(side * 0.22 * d.bpd, 0.0, -0.42 * c);
      const Vec dir = headAxes.col(1);
      const Vec base = headCenter + headAxes * local;
      const double cover = 2.0 + 0.03 * d.bpd;
      auto depth = [&](double t) { return -f.head.distance(base + t * dir); };
      double lo = 0,
             hi = rayExit([&](const Vec&p) { return f.head.distance(p); }, base, dir, 2 * b);
      for (int it = 0; it < 50; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        (depth(mid) >= eyeR + cover ? lo : hi) = mid;
      }
      const Vec center = base + dir * lo;
      f.eye[s] = ellipsoid(center, Vec::Constant(eyeR));
    }
    // Thorax: lungs either side of the heart; abdomen: stomach on the left; pelvis: bladder.
    const Vec tc = f.thorax.center;
    const Mat ta = f.thorax.axes;
    const Vec tr = f.thorax.radii;
    for (int s = 0; s < 2; ++s)
    {
      const double side = s == 0 ? -1.0 : 1.0;
      f.lung[s] = ellipsoid(tc + ta * Vec(side * 0.42 * tr[0], 0.02 * tr[1], 0.12 * tr[2]),
        Vec(0.33 * tr[0], 0.50 * tr[1], 0.50 * tr[2]),
        ta);
    }
    f.heart = ellipsoid(tc + ta * Vec(0.10 * tr[0], 0.30 * tr[1], -0.15 * tr[2]),
      Vec(0.30 * tr[0], 0.28 * tr[1], 0.30 * tr[2]),
      ta * rotationDegrees(Vec::UnitY(), 30));
    f.stomach = ellipsoid(Vec(0.38 * ax, 0.10 * ay, 0.06 * T),
      Vec(0.20 * ax, 0.17 * ay, 0.10 * T),
      rotationDegrees(Vec::UnitY(), -30));
    f.bladder = ellipsoid(
      f.pelvis.center + f.pelvis.axes * Vec(0, 0.38 * f.pelvis.radii[1], 0.05 * f.pelvis.radii[2]),
      Vec::Constant(0.22 * f.pelvis.radii[1]));
    // Spine: along the back, from the sacrum up the neck to the skull base.
    const double rs = 0.10 * ax + 0.3;
    std::vector<Vec> pts;
    const int n = 14;
    for (int i = 0; i <= n; ++i)
    {
      const double z = -0.42 * T + (0.50 * T + 0.42 * T) * i / n;
      const Vec from(0, 0, z);
      const double back =
        rayExit([&](const Vec& p) { return f.trunk(p); }, from, Vec(0, -1, 0), 3 * ay);
      pts.push_back(Vec(0, -(back - 1.6 * rs - 0.6), z));
    }
    const Vec skullBase = headCenter + headAxes * Vec(0, -0.35 * b, -0.62 * c);
    pts.push_back(0.5 * (pts.back() + skullBase) + Vec(0, -0.05 * ay, 0));
    pts.push_back(skullBase);
    f.spine.points = pts;
    f.spine.radii.assign(pts.size(), rs);
    f.spine.radii.back() = 0.8 * rs;
  }
  f.trunkAxes = Mat::Identity();
  f.updateBoxes();
  return f;
}

// Measured abdominal circumference: the perimeter of the trunk's cross-section in the plane
// z = 0 of the fetal frame (ray casting from the centre, 720 rays).
double measureAbdominalCircumference(const Fetus& f)
{
  const int n = 720;
  std::vector<Vec> ring;
  for (int i = 0; i < n; ++i)
  {
    const double t = 2 * M_PI * i / n;
    const Vec dir(std::cos(t), std::sin(t), 0);
    // The trunk's outline, limbs left out, as in the clinical plane (from 26 weeks the thighs lie
    // along the belly and the body's outline there takes them in).
    ring.push_back(dir * rayExit([&](const Vec& p) { return f.trunk(p); }, Vec(0, 0, 0), dir, 500));
  }
  double per = 0;
  for (int i = 0; i < n; ++i)
  {
    per += (ring[(i + 1) % n] - ring[i]).norm();
  }
  return per;
}

double measureVolume(const std::function<double(const Vec&)>& inside, const Box3& box, double h)
{
  const Vec size = box.size();
  const int nx = static_cast<int>(std::ceil(size[0] / h)),
            ny = static_cast<int>(std::ceil(size[1] / h)),
            nz = static_cast<int>(std::ceil(size[2] / h));
  std::vector<std::size_t> perSlice(static_cast<std::size_t>(std::max(nz, 0)), 0);
  vtkSMPTools::For(0,
    nz,
    [&](int k0, int k1)
    {
      for (int k = k0; k < k1; ++k)
      {
        std::size_t count = 0;
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i)
          {
            count += inside(box.lo + h * Vec(i + 0.5, j + 0.5, k + 0.5)) < 0 ? 1 : 0;
          }
        perSlice[k] = count;
      }
    });
  std::size_t count = 0;
  for (std::size_t c : perSlice)
  {
    count += c;
  }
  return count * h * h * h;
}

// Secant iteration on a monotonic scalar relation g(x) = target.
template<typename G>
double solveSecant(G g, double target, double x0, double x1, int iterations, double relTol)
{
  double f0 = g(x0) - target;
  double f1 = g(x1) - target;
  for (int i = 0; i < iterations && std::abs(f1) > relTol * std::abs(target); ++i)
  {
    if (f1 == f0)
    {
      break;
    }
    const double x2 = std::max(0.1 * x1, x1 - f1 * (x1 - x0) / (f1 - f0));
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = g(x1) - target;
  }
  return x1;
}
} // namespace

struct UteroFetalPhantom::Model
{
  Fetus fetus;
  Ellipsoid cavityEllipsoid;
  double cavityMargin = 2, cavityBlend = 10;
  Vec placentaSite{ 0, 0, 0 }, placentaNormal{ 0, 0, 1 }; // insertion and outward wall normal
  double placentaThickness = 10, placentaRadius = 50;
  Vec uterusCenter{ 0, 0, 0 };
  Tube cord;
  double endometrium = 0, wall = 8;
  Box3 cavityBox, placentaBox, cordBox, uterusBox;
  Box3 wallBox; // culls the wall and endometrium: wider than uterusBox, whose faces would cut the
                // wall flat
  // Mother (MRI): abdomen as an elliptic cylinder along S joined to the uterus; bones.
  bool mother = false;
  Eigen::Vector2d abdomenCenter{ 0, 20 }, abdomenRadii{ 150, 105 };
  Ellipsoid femoralHead[2], vertebra[2];
  Box3 boneBox;
  Vec landmarkRight{ -86, 0, 0 }, landmarkLeft{ 86, 0, 0 }, landmarkDisc{ 0, 55, 150 };

  // Culled evaluations return the distance to the shape's box: a lower bound of the true distance,
  // which keeps signs right and lets narrow-band sampling skip empty space safely.
  //
  // The amniotic sac (fluid and fetus) is an ellipsoid joined smoothly to the fetus grown by a
  // margin. Not culled: the fetus box is padded by the blend width, so its lower bound outside
  // the box leaves the union exact.
  double sacWithBody(const Vec& p, double body) const
  {
    return smoothUnion(cavityEllipsoid.distance(p), body - cavityMargin, cavityBlend);
  }
  double sac(const Vec& p) const { return sacWithBody(p, fetus.body(p)); }
  // The placenta lies between the sac and the uterine wall: a layer outside the sac whose
  // thickness falls from T at the insertion to 0 at the rim, t(s) = T (1 - s^2 / R^2), s the arc
  // length from the insertion seen from the uterus centre (so it never wraps round a small sac).
  double placentaLayer(const Vec& p, bool cull = true) const
  {
    if (cull && !placentaBox.contains(p))
    {
      return 0.0;
    }
    const Vec a = (p - uterusCenter).normalized();
    const Vec b = (placentaSite - uterusCenter);
    const double rho = b.norm();
    const double arc = rho * std::acos(std::clamp(a.dot(b / rho), -1.0, 1.0));
    return std::max(0.0, placentaThickness * (1.0 - arc * arc / (placentaRadius * placentaRadius)));
  }
  /// Everything inside the uterine wall (or the endometrium): sac and placenta. The layer unculled:
  /// the wall and endometrium are offsets of the cavity, and where they reach beyond the
  /// placenta's box (the ultrasound unit's 17 mm at the placenta's rim) a culled layer jumps to 0
  /// and splits the wall in two along the box's face.
  double cavity(const Vec& p) const { return sac(p) - placentaLayer(p, false); }
  double placenta(const Vec& p) const
  {
    if (!placentaBox.contains(p))
    {
      return placentaBox.distanceOutside(p);
    }
    const double s = sac(p);
    return std::max(s - placentaLayer(p), -s);
  }
  double cordDistance(const Vec& p) const
  {
    return cordBox.contains(p) ? cord.distance(p) : cordBox.distanceOutside(p);
  }
  double abdomen(const Vec& p) const
  {
    // Elliptic cylinder (first-order distance), joined smoothly with the uterus grown by 22 mm
    // (the fetus's box leaves room for it: no cull inside, see extraPad).
    const Eigen::Vector2d q =
      (Eigen::Vector2d(p[0], p[1]) - abdomenCenter).cwiseQuotient(abdomenRadii);
    const double k0 = q.norm();
    const double k1 = (Eigen::Vector2d(p[0], p[1]) - abdomenCenter)
                        .cwiseQuotient(abdomenRadii.cwiseProduct(abdomenRadii))
                        .norm();
    const double cyl = k1 > 0 ? k0 * (k0 - 1) / k1 : -abdomenRadii.minCoeff();
    // The uterus grown by 22 mm (the cavity's placenta layer is unculled: its box's faces would cut
    // steps into the skin 30 mm out).
    const Box3 belly = uterusBox.padded(60);
    const double uterus =
      belly.contains(p) ? cavity(p) - wall - endometrium - 22.0 : belly.distanceOutside(p) + 60.0;
    return smoothUnion(cyl, uterus, 50.0);
  }
  double bone(const Vec& p) const
  {
    if (!boneBox.contains(p))
    {
      return boneBox.distanceOutside(p);
    }
    return std::min({ femoralHead[0].distance(p),
      femoralHead[1].distance(p),
      vertebra[0].distance(p),
      vertebra[1].distance(p) });
  }
};

void PhantomParameters::validate() const
{
  if (!(gestationalAgeWeeks >= 8.0 && gestationalAgeWeeks <= 40.0))
  {
    throw std::invalid_argument("gestational age " + std::to_string(gestationalAgeWeeks) +
                                " weeks is outside the supported range 8-40 weeks of amenorrhea");
  }
}

UteroFetalPhantom::UteroFetalPhantom(const PhantomParameters& parameters,
  const ProgressCallback& progress)
  : Parameters(parameters)
{
  Parameters.validate();
  const double ga = Parameters.gestationalAgeWeeks;
  const bool mri = Parameters.modality == Modality::MRI;
  SeededRandom rng(Parameters.seed);
  M = new Model;

  // 1. Biometry targets.
  FetalBiometry& bio = Biometry;
  bio.gestationalAgeWeeks = ga;
  bio.crownRumpLength = growth::crownRumpLengthMm(std::min(ga, 14.0));
  bio.hadlock = ga >= 14.0;
  if (bio.hadlock)
  {
    bio.biparietalDiameter = growth::biparietalDiameterMm(ga);
    bio.headCircumference = growth::headCircumferenceMm(ga);
    bio.abdominalCircumference = growth::abdominalCircumferenceMm(ga);
    bio.femurLength = growth::femurLengthMm(ga);
    bio.fetalWeight = growth::fetalWeightG(ga);
  }
  else
  {
    // First trimester: sizes are proportions of the CRL (model proportions, docs/growth-curves.md).
    const double crl = bio.crownRumpLength;
    bio.biparietalDiameter = crl * (0.30 + 0.02 * (14.0 - ga));
    bio.headCircumference =
      growth::ellipsePerimeter(bio.biparietalDiameter / 2, 0.62 * bio.biparietalDiameter);
    bio.abdominalCircumference = crl * (1.0 + 0.03 * (14.0 - ga));
    bio.femurLength = 0.16 * crl;
  }
  bio.occipitoFrontalDiameter =
    growth::occipitoFrontalDiameterMm(bio.biparietalDiameter, bio.headCircumference);
  bio.placentalThickness = growth::placentalThicknessMm(ga);
  if (mri)
  {
    bio.amnioticFluidVolume = growth::amnioticFluidVolumeMl(ga);
  }
  else
  {
    bio.meanSacDiameter = growth::meanSacDiameterMm(std::min(ga, 14.0));
  }

  // 2. The fetus, calibrated: AC by its cross-section, the trunk length by weight or CRL.
  reportProgress(progress, 0.0, "fetus");
  FetalDims dims;
  dims.ga = ga;
  dims.bpd = bio.biparietalDiameter;
  dims.ofd = bio.occipitoFrontalDiameter;
  dims.fl = bio.femurLength;
  const double apRatio = 0.88;
  dims.acSemiLateral = bio.abdominalCircumference / (M_PI * (1 + apRatio)); // near-circle guess
  dims.acSemiAP = apRatio * dims.acSemiLateral;
  dims.trunkLength = 1.6 * bio.crownRumpLength * (bio.hadlock ? 0.55 : 0.6) + 10;
  const double h = std::clamp(dims.ofd / 40.0, 0.2, 3.0);
  for (int round = 0; round < 3; ++round)
  {
    for (int i = 0; i < 3; ++i)
    {
      const double ac = measureAbdominalCircumference(buildFetus(dims, false));
      const double s = bio.abdominalCircumference / ac;
      dims.acSemiLateral *= s;
      dims.acSemiAP *= s;
    }
    if (bio.hadlock)
    {
      // Length from proportion (rump to neck about 1.9 OFD: a crown-rump length near the standard);
      // weight from girth: thorax, pelvis and limbs fill out until the volume is Hadlock's weight.
      dims.trunkLength = 1.9 * dims.ofd;
      const double targetMl = bio.fetalWeight / growth::fetalDensityGPerMl;
      auto volumeOf = [&](double g)
      {
        FetalDims d2 = dims;
        d2.fullness = g;
        Fetus f = buildFetus(d2, false);
        return measureVolume([&](const Vec& p) { return f.body(p); }, f.box, h) / 1000.0;
      };
      dims.fullness =
        solveSecant(volumeOf, targetMl, dims.fullness, 1.05 * dims.fullness, 12, 0.002);
    }
    else
    {
      auto crlOf = [&](double T)
      {
        FetalDims d2 = dims;
        d2.trunkLength = T;
        Fetus f = buildFetus(d2, false);
        return (f.crown - f.rump).norm();
      };
      dims.trunkLength =
        solveSecant(crlOf, bio.crownRumpLength, dims.trunkLength, 1.1 * dims.trunkLength, 20, 1e-5);
    }
    reportProgress(progress, 0.15 * (round + 1), "fetus");
  }
  for (int i = 0; i < 2; ++i)
  {
    const double ac = measureAbdominalCircumference(buildFetus(dims, false));
    dims.acSemiLateral *= bio.abdominalCircumference / ac;
    dims.acSemiAP *= bio.abdominalCircumference / ac;
  }
  Fetus fetus = buildFetus(dims, mri);
  CalibratedFetalVolumeMl =
    measureVolume([&](const Vec& p) { return fetus.body(p); }, fetus.box, h) / 1000.0;

  // 3. Orientation in the uterus. Uterine frame: e1 ~ maternal left, u cervix -> fundus.
  const Vec O(0, 0, 0);                            // femoral-head midpoint
  const Vec uAxis = Vec(0, -0.45, 1).normalized(); // anteverted uterus of a supine woman
  const Mat dextro = rotationDegrees(uAxis, -8.0 + rng.symmetric(4.0)); // slight dextrorotation
  const Vec e1 = dextro * Vec(1, 0, 0);
  const Vec e2 = uAxis.cross(e1);
  Mat Ru;
  Ru.col(0) = e1;
  Ru.col(1) = e2;
  Ru.col(2) = uAxis;
  // Fetal axes in the uterine frame.
  Vec fz(0, 0, -1), fy(1, 0, 0);
  const double backSide =
    rng.uniform() < 0.65 ? 1.0 : -1.0; // fetal back to maternal left (more common)
  switch (Parameters.presentation)
  {
  case Presentation::Cephalic:
    fz = Vec(0, 0, -1);
    fy = Vec(-backSide, 0.6, 0).normalized();
    break;
  case Presentation::Breech:
    fz = Vec(0, 0, 1);
    fy = Vec(-backSide, 0.6, 0).normalized();
    break;
  case Presentation::Transverse:
    fz = Vec(backSide, 0, 0);
    fy = Vec(0, 0.3, -1).normalized();
    break;
  }
  fy = (fy - fy.dot(fz) * fz).normalized();
  Mat Rf;
  Rf.col(2) = fz;
  Rf.col(1) = fy;
  Rf.col(0) = fy.cross(fz);
  Rf =
    rotationDegrees(fz, rng.symmetric(15.0)) * rotationDegrees(Rf.col(0), rng.symmetric(8.0)) * Rf;
  // Centre the fetus (see fetalCenter below) at the cavity centre, shifted away from the placenta.
  Vec siteDir(0, 0, 1);
  switch (Parameters.placenta)
  {
  case PlacentaSite::Anterior:
    siteDir = Ru.transpose() * Vec(0, -1, 0);
    break;
  case PlacentaSite::Posterior:
    siteDir = Ru.transpose() * Vec(0, 1, 0);
    break;
  case PlacentaSite::Fundal:
    siteDir = Vec(0, 0, 1);
    break;
  }
  siteDir =
    (siteDir + Vec(rng.symmetric(0.15), rng.symmetric(0.15), rng.symmetric(0.15))).normalized();
  fetus.transform(Rf, Vec::Zero());
  // The fetus's centre: its box's, or, as the legs fold against the belly (legTuck), the middle of
  // its crown-rump axis, which then lies on the uterus's axis: the box's centre, pulled towards
  // the folded legs, set the head off the axis and into the left hip bone at 32 weeks.
  const double tuck = legTuck(ga);
  const Vec fetalCenter = (1 - tuck) * fetus.box.center() + tuck * Vec(0.5 * (fetus.crown + fetus.rump));
  fetus.transform(Mat::Identity(), -fetalCenter - siteDir * (bio.placentalThickness + 5.0));
  M->fetus = fetus;

  // 4. Cavity, placenta and cord, calibrated on the fluid (MRI) or sac (ultrasound) volume.
  reportProgress(progress, 0.5, "uterus");
  Model& m = *M;
  m.endometrium = mri ? 0.0 : 5.0;
  m.wall = mri ? std::max(6.0, 14.0 - 0.25 * ga) : 12.0;
  m.cavityMargin = std::max(1.5, 0.02 * dims.ofd);
  const Box3 fbox = fetus.box.padded(-fetus.pad);
  const Vec half = 0.5 * (fbox.hi - fbox.lo).cwiseAbs() + fbox.center().cwiseAbs();
  // The cavity blends over a fixed width; the fetus box makes room for it (see Model::cavity).
  m.cavityBlend = 0.3 * (half + Vec::Constant(0.5 * bio.placentalThickness)).minCoeff();
  // ... and for the endometrium and wall, which are offsets of the cavity.
  fetus.extraPad = m.cavityBlend + m.cavityMargin + m.endometrium + m.wall + 2.0;
  if (mri)
  {
    // ... and, with a mother, for her abdominal skin over the uterus (Model::abdomen): its 22 mm
    // of maternal tissue and the blend with the trunk (up to 12.5 mm). A cull inside that reach
    // jumps from the box's lower bound to the fetus's own value and cracks the skin.
    fetus.extraPad += 22.0 + 12.5 + 3.0;
  }
  fetus.updateBoxes();
  M->fetus = fetus;
  const double tp = bio.placentalThickness;
  const double diameter = mri
                            ? growth::placentalDiameterMm(ga)
                            : std::min(growth::placentalDiameterMm(ga), 1.3 * bio.meanSacDiameter);
  auto shapeCavity = [&](double s)
  {
    m.cavityEllipsoid = ellipsoid(Vec::Zero(), s * (half + Vec::Constant(0.5 * tp)));
    m.cavityBox = m.cavityEllipsoid.bounds();
    m.cavityBox.extend(fetus.box.padded(-fetus.pad));
    m.cavityBox = m.cavityBox.padded(0.25 * m.cavityBlend + 3);
    // Placenta: the cap of a sphere that enters the cavity wall by its thickness.
    const double t = rayExit(
      [&](const Vec& p) { return m.sac(p); }, Vec::Zero(), siteDir, 2 * m.cavityBox.size().norm());
    const Vec site = siteDir * t;
    const double eps = 0.05;
    Vec grad(m.sac(site + Vec(eps, 0, 0)) - m.sac(site - Vec(eps, 0, 0)),
      m.sac(site + Vec(0, eps, 0)) - m.sac(site - Vec(0, eps, 0)),
      m.sac(site + Vec(0, 0, eps)) - m.sac(site - Vec(0, 0, eps)));
    grad /= 2 * eps;
    const Vec nOut = grad.normalized();
    m.placentaSite = site;
    m.placentaNormal = nOut;
    // The layer is measured in units of the sac function (not exactly a distance): take the value
    // tp mm out along the wall normal, so that the placenta is tp thick at its insertion.
    m.placentaThickness = std::max(0.5 * tp, m.sac(site + nOut * tp));
    m.placentaRadius = 0.5 * diameter;
    m.placentaBox = Box3();
    m.placentaBox.extend(site);
    m.placentaBox = m.placentaBox.padded(0.5 * diameter + 1.5 * tp + 3);
    // Cord: from the umbilicus out into the fluid, then to the placenta's fetal surface.
    const Vec insertion = site - nOut * 1.0;
    const Vec p0 = fetus.umbilicus;
    const Vec p1 = p0 + fetus.umbilicalNormal * (0.25 * dims.ofd + 5);
    const Vec p2 = insertion - nOut * (0.3 * dims.ofd + 5);
    const Vec p3 = insertion;
    m.cord.points.clear();
    const int nseg = 24;
    for (int i = 0; i <= nseg; ++i)
    {
      const double u = double(i) / nseg;
      const double w = 1 - u;
      m.cord.points.push_back(
        w * w * w * p0 + 3 * w * w * u * p1 + 3 * w * u * u * p2 + u * u * u * p3);
    }
    m.cord.radii.assign(m.cord.points.size(), 0.5 * growth::umbilicalCordDiameterMm(ga));
    m.cordBox = m.cord.bounds().padded(1);
  };
  // The calibrated quantity: fluid (MRI) or the whole sac, fluid + embryo (ultrasound).
  auto calibrated = [&](double s)
  {
    shapeCavity(s);
    const double hv = std::clamp(m.cavityEllipsoid.radii.minCoeff() / 25.0, 0.3, 2.0);
    CalibratedFluidMl = measureVolume(
                          [&](const Vec& p)
                          {
                            const double body = fetus.body(p);
                            if (m.sacWithBody(p, body) >= 0)
                              return 1.0;
                            if (mri && (body < 0 || m.cordDistance(p) < 0))
                              return 1.0;
                            return -1.0;
                          },
                          m.cavityBox,
                          hv) /
                        1000.0;
    return CalibratedFluidMl;
  };
  const double targetMl =
    mri ? bio.amnioticFluidVolume : M_PI / 6.0 * std::pow(bio.meanSacDiameter, 3) / 1000.0;
  const double s = solveSecant(calibrated, targetMl, 1.0, 1.15, 14, 0.003);
  calibrated(s);
  reportProgress(progress, 0.8, "uterus");

  // 5. Place the unit in the mother: the lower pole of the uterus just above the femoral heads.
  const double lowerPole =
    rayExit([&](const Vec& p) { return m.cavity(p); }, Vec::Zero(), Vec(0, 0, -1), 1000);
  const Vec cervix = O + Vec(0, -15.0 - 0.5 * ga, mri ? 25.0 : 15.0);
  const Vec t = cervix + uAxis * (lowerPole + m.wall + m.endometrium);
  M->fetus.transform(Ru, t);
  transformEllipsoid(m.cavityEllipsoid, Ru, t);
  m.placentaSite = Ru * m.placentaSite + t;
  m.uterusCenter = Ru * m.uterusCenter + t;
  m.placentaNormal = Ru * m.placentaNormal;
  transformTube(m.cord, Ru, t);
  // Boxes anew in the world frame: the smooth union reaches at most blend/4 beyond its parts.
  m.cavityBox = m.cavityEllipsoid.bounds();
  m.cavityBox.extend(M->fetus.box.padded(-M->fetus.pad));
  m.cavityBox = m.cavityBox.padded(0.25 * m.cavityBlend + 3);
  m.placentaBox = Box3();
  m.placentaBox.extend(m.placentaSite);
  m.placentaBox = m.placentaBox.padded(m.placentaRadius + 1.5 * bio.placentalThickness + 3);
  m.cordBox = m.cord.bounds().padded(1);
  Box3 inner = m.cavityBox;
  inner.extend(m.placentaBox);
  m.uterusBox = inner.padded(m.wall + m.endometrium + 2);
  m.wallBox = m.uterusBox.padded(10);
  m.mother = mri;
  if (mri)
  {
    for (int s2 = 0; s2 < 2; ++s2)
    {
      m.femoralHead[s2] = ellipsoid(s2 == 0 ? m.landmarkRight : m.landmarkLeft, Vec::Constant(22));
      m.vertebra[s2] =
        ellipsoid(m.landmarkDisc + Vec(0, 0, s2 == 0 ? 19.0 : -19.0), Vec(24, 17, 13));
    }
    m.boneBox = Box3();
    for (int s2 = 0; s2 < 2; ++s2)
    {
      m.boneBox.extend(m.femoralHead[s2].bounds());
      m.boneBox.extend(m.vertebra[s2].bounds());
    }
    m.boneBox = m.boneBox.padded(3);
    Tissues = { Tissue::MaternalBone,
      Tissue::Eyes,
      Tissue::CerebrospinalFluid,
      Tissue::FetalBrain,
      Tissue::Spine,
      Tissue::Heart,
      Tissue::Lungs,
      Tissue::Stomach,
      Tissue::UrinaryBladder,
      Tissue::FetalBody,
      Tissue::Placenta,
      Tissue::UmbilicalCord,
      Tissue::AmnioticFluid,
      Tissue::UterineWall,
      Tissue::MaternalTissue };
  }
  else
  {
    Tissues = { Tissue::FetalBody,
      Tissue::Placenta,
      Tissue::AmnioticFluid,
      Tissue::Endometrium,
      Tissue::UterineWall };
  }
  reportProgress(progress, 1.0, "uterus");
}

UteroFetalPhantom::~UteroFetalPhantom()
{
  delete M;
}

UteroFetalPhantom::UteroFetalPhantom(UteroFetalPhantom&& o) noexcept
  : Parameters(o.Parameters)
  , Biometry(o.Biometry)
  , Tissues(std::move(o.Tissues))
  , M(o.M)
  , CalibratedFluidMl(o.CalibratedFluidMl)
  , CalibratedFetalVolumeMl(o.CalibratedFetalVolumeMl)
{
  o.M = nullptr;
}

double UteroFetalPhantom::shape(Tissue tissue, const Eigen::Vector3d& p) const
{
  const Model& m = *M;
  const Fetus& f = m.fetus;
  switch (tissue)
  {
  case Tissue::MaternalBone:
    return m.bone(p);
  case Tissue::Eyes:
    return f.headBox.contains(p) ? std::min(f.eye[0].distance(p), f.eye[1].distance(p))
                                 : f.headBox.distanceOutside(p);
  case Tissue::CerebrospinalFluid:
    if (!f.headBox.contains(p))
      return f.headBox.distanceOutside(p);
    return std::min({ std::max(f.csfOuter.distance(p), -f.brain.distance(p)),
      f.ventricle[0].distance(p),
      f.ventricle[1].distance(p) });
  case Tissue::FetalBrain:
    return f.headBox.contains(p) ? f.brain.distance(p) : f.headBox.distanceOutside(p);
  case Tissue::Spine:
    return f.box.contains(p) ? f.spine.distance(p) : f.box.distanceOutside(p);
  case Tissue::Heart:
    return f.trunkBox.contains(p) ? f.heart.distance(p) : f.trunkBox.distanceOutside(p);
  case Tissue::Lungs:
    return f.trunkBox.contains(p) ? std::min(f.lung[0].distance(p), f.lung[1].distance(p))
                                  : f.trunkBox.distanceOutside(p);
  case Tissue::Stomach:
    return f.trunkBox.contains(p) ? f.stomach.distance(p) : f.trunkBox.distanceOutside(p);
  case Tissue::UrinaryBladder:
    return f.trunkBox.contains(p) ? f.bladder.distance(p) : f.trunkBox.distanceOutside(p);
  case Tissue::FetalBody:
    return f.body(p);
  case Tissue::Placenta:
    return m.placenta(p);
  case Tissue::UmbilicalCord:
    return m.cordDistance(p);
  case Tissue::AmnioticFluid:
    return m.sac(p);
  case Tissue::Endometrium:
    return m.wallBox.contains(p) ? m.cavity(p) - m.endometrium : m.wallBox.distanceOutside(p);
  case Tissue::UterineWall:
    return m.wallBox.contains(p) ? m.cavity(p) - m.endometrium - m.wall
                                 : m.wallBox.distanceOutside(p);
  case Tissue::MaternalTissue:
    return m.abdomen(p);
  default:
    return Far;
  }
}

LabelValue UteroFetalPhantom::labelAt(const Eigen::Vector3d& p) const
{
  for (Tissue t : Tissues)
  {
    if (shape(t, p) < 0)
    {
      return labelOf(t);
    }
  }
  return 0;
}

double UteroFetalPhantom::regionFunction(Tissue tissue, const Eigen::Vector3d& p) const
{
  double g = -Far;
  for (Tissue t : Tissues)
  {
    const double s = shape(t, p);
    if (t == tissue)
    {
      return std::max(g, s);
    }
    g = std::max(g, -s);
  }
  return Far; // not a tissue of this phantom
}

TriangleMesh UteroFetalPhantom::regionMesh(Tissue tissue, const ProgressCallback& progress) const
{
  const Box3 box = regionBounds(tissue);
  if (!box.valid())
  {
    return {};
  }
  ImplicitMeshOptions o;
  o.spacing = std::clamp(box.size().maxCoeff() / 250.0, 0.12, 1.5);
  o.restoreCrossings = true; // the truth of every later check must not cross itself
  return meshImplicitFunction([&](const Eigen::Vector3d& p) { return regionFunction(tissue, p); }, box, o, progress);
}

Box3 UteroFetalPhantom::regionBounds(Tissue tissue) const
{
  const Model& m = *M;
  const Fetus& f = m.fetus;
  switch (tissue)
  {
  case Tissue::MaternalBone:
    return m.mother ? m.boneBox : Box3();
  case Tissue::Eyes:
  case Tissue::CerebrospinalFluid:
  case Tissue::FetalBrain:
    return f.headBox;
  case Tissue::Spine:
    return f.spine.bounds().padded(2);
  case Tissue::Heart:
  case Tissue::Lungs:
  case Tissue::Stomach:
  case Tissue::UrinaryBladder:
    return f.trunkBox;
  case Tissue::FetalBody:
    return f.box;
  case Tissue::Placenta:
    return m.placentaBox;
  case Tissue::UmbilicalCord:
    return m.cordBox;
  case Tissue::AmnioticFluid:
    return m.cavityBox;
  case Tissue::Endometrium:
  case Tissue::UterineWall:
    return m.wallBox;
  case Tissue::MaternalTissue:
  {
    Box3 b;
    const ImageGeometry g = acquisitionGeometry();
    b.extend(g.indexToWorld(Eigen::Vector3d(-0.5, -0.5, -0.5)));
    b.extend(g.indexToWorld(Eigen::Vector3d(g.size[0] - 0.5, g.size[1] - 0.5, g.size[2] - 0.5)));
    return b;
  }
  default:
    return Box3();
  }
}

ImageGeometry UteroFetalPhantom::acquisitionGeometry() const
{
  const Model& m = *M;
  ImageGeometry g;
  Box3 fov = m.uterusBox;
  if (Parameters.modality == Modality::MRI)
  {
    g.spacing = Eigen::Vector3d(1.0, 1.0, 4.0);
    fov.extend(m.boneBox);
    fov = fov.padded(25);
    // The maternal abdomen's skin in front of the uterus lies about 35 mm beyond it (the wall,
    // 22 mm of maternal tissue, the blend with the trunk): an abdominal MRI sees it.
    fov.lo.y() -= 25;
  }
  else
  {
    g.spacing = Eigen::Vector3d::Constant(0.6);
    fov = fov.padded(12);
  }
  for (int d = 0; d < 3; ++d)
  {
    g.size[d] = static_cast<int>(std::ceil((fov.hi[d] - fov.lo[d]) / g.spacing[d]));
    // Voxel centres on a round grid, as scanners do.
    g.origin[d] = std::floor(fov.lo[d]) + 0.5 * g.spacing[d];
  }
  return g;
}

LandmarkSet UteroFetalPhantom::landmarks() const
{
  const Model& m = *M;
  return {
    { landmark_names::RightFemoralHead, m.landmarkRight, "centre of the right femoral head" },
    { landmark_names::LeftFemoralHead, m.landmarkLeft, "centre of the left femoral head" },
    { landmark_names::L3L4Disc, m.landmarkDisc, "centre of the L3/L4 intervertebral disc" }
  };
}

FetalFrame UteroFetalPhantom::fetalFrame() const
{
  const Fetus& f = M->fetus;
  FetalFrame fr;
  fr.headCenter = f.head.center;
  fr.headAxes = f.head.axes;
  fr.abdomenCenter = f.abdomen.center;
  fr.trunkAxes = f.abdomen.axes;
  fr.crown = f.crown;
  fr.rump = f.rump;
  for (int s = 0; s < 2; ++s)
  {
    fr.hip[s] = f.hip[s];
    fr.knee[s] = f.knee[s];
  }
  return fr;
}

double UteroFetalPhantom::fetalEnvelope(const Eigen::Vector3d& lps) const
{
  return M->fetus.body(lps);
}

Box3 UteroFetalPhantom::fetusBounds() const
{
  return M->fetus.box;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> UteroFetalPhantom::placentaInsertion() const
{
  return { M->placentaSite, M->placentaNormal };
}

std::string toString(Modality m)
{
  return m == Modality::MRI ? "mri" : "us";
}
std::string toString(Presentation p)
{
  switch (p)
  {
  case Presentation::Cephalic:
    return "cephalic";
  case Presentation::Breech:
    return "breech";
  default:
    return "transverse";
  }
}
std::string toString(PlacentaSite s)
{
  switch (s)
  {
  case PlacentaSite::Anterior:
    return "anterior";
  case PlacentaSite::Posterior:
    return "posterior";
  default:
    return "fundal";
  }
}

} // namespace gravida
