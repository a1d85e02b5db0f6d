#include "PostureSimulation.h"

#include "CorotationalHexahedronFem.h"
#include "LatticeBehaviour.h"
#include "LatticeMapping.h"
#include "MechanicalSystem.h"
#include "MeshGeometry.h"
#include "PenaltyContact.h"
#include "TriangleMeshDistance.h"
#include "WomanBody.h"

#include <vtkSMPTools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <unordered_set>
#include <sstream>

namespace gravida
{
namespace
{
using Vec = Eigen::Vector3d;

const Landmark& landmark(const WomanModel& model, const char* name)
{
  for (const auto& l : model.landmarks)
  {
    if (l.label == name)
    {
      return l;
    }
  }
  throw PostureInputError(
    std::string("the model has no ") + name +
    " landmark (landmarks.mrk.json holds the femoral heads and the L3/L4 disc)");
}

DistanceStatistics statistics(std::vector<double> d)
{
  DistanceStatistics s;
  s.count = d.size();
  if (d.empty())
  {
    return s;
  }
  std::sort(d.begin(), d.end());
  s.min = d.front();
  s.p5 = d[std::size_t(std::floor(0.05 * double(d.size() - 1)))];
  s.median = d[(d.size() - 1) / 2];
  return s;
}

// Distances from the anterior half of the uterus (vertices whose outward normal points forward,
// -y in LPS, by more than 60 degrees from the sides) to the skin.
DistanceStatistics skinToUterus(const TriangleMesh& uterus, const TriangleMesh& body)
{
  const TriangleMeshDistance skin(body);
  const std::vector<Vec> normals = areaWeightedVertexNormals(uterus);
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < uterus.points.size(); ++i)
  {
    if (normals[i].y() < -0.5)
    {
      front.push_back(i);
    }
  }
  std::vector<double> d(front.size());
  vtkSMPTools::For(0,
    front.size(),
    [&](std::size_t b, std::size_t e)
    {
      for (std::size_t i = b; i < e; ++i)
      {
        d[i] = skin.closest(uterus.points[front[i]]).distance;
      }
    });
  return statistics(std::move(d));
}

TriangleMesh transformed(TriangleMesh m, const Eigen::Isometry3d& T)
{
  for (auto& p : m.points)
  {
    p = T * p;
  }
  return m;
}

double largestCornerMotion(const Box3& box, const Eigen::Isometry3d& T)
{
  double d = 0;
  for (int c = 0; c < 8; ++c)
  {
    const Vec p((c & 1) ? box.hi.x() : box.lo.x(),
      (c & 2) ? box.hi.y() : box.lo.y(),
      (c & 4) ? box.hi.z() : box.lo.z());
    d = std::max(d, (T * p - p).norm());
  }
  return d;
}

std::string format(double v, int precision = 3)
{
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}
} // namespace

const char* toString(Posture p)
{
  return p == Posture::Standing ? "standing" : "supine";
}

ImplicitEulerOptions PostureOptions::defaultSolver()
{
  ImplicitEulerOptions o;
  o.timeStep = 0.02;
  o.rayleighMass = 0.1;
  o.rayleighStiffness = 0.1;
  o.maxCgIterations = 100;
  o.cgTolerance = 1e-6;
  o.preconditioner = Preconditioner::Multigrid;
  return o;
}

SettleOptions PostureOptions::defaultSettle()
{
  SettleOptions s;
  s.maxSteps = 100;
  s.forceTolerance = 5e-3;
  s.motionTolerance = 0.01;
  return s;
}

void PostureOptions::validate() const
{
  if (!(boneCover >= 0) || !std::isfinite(boneCover))
  {
    throw std::invalid_argument("the bones' cover must be 0 or more mm");
  }
  material.validate();
  solver.validate();
  auto positive = [](double v, const char* what)
  {
    if (!(v > 0) || !std::isfinite(v))
    {
      throw std::invalid_argument(
        std::string(what) + " must be positive and finite (got " + format(v) + ")");
    }
  };
  positive(cellSize, "the lattice cell size");
  positive(contactTolerance, "the contact tolerance");
  if (!(minimumStiffnessFraction > 0 && minimumStiffnessFraction <= 1))
  {
    throw std::invalid_argument("the minimum stiffness fraction must lie in (0, 1]");
  }
  if (maxAugmentRounds < 1)
  {
    throw std::invalid_argument("at least one equilibrium round is needed");
  }
  positive(density, "the density");
  positive(fixedBeyond, "the distance beyond which nothing moves");
  positive(motionSeconds, "the duration of the motion");
  if (!(wallThickness >= 0) || !std::isfinite(wallThickness))
  {
    throw std::invalid_argument("the wall thickness must be non-negative and finite");
  }
  if (!(contactStiffness >= 0) || !std::isfinite(contactStiffness))
  {
    throw std::invalid_argument("the contact stiffness must be non-negative and finite");
  }
  if (!std::isfinite(angleDegrees) || std::abs(angleDegrees) > 90)
  {
    throw std::invalid_argument(
      "the posture angle must lie within +-90 degrees (got " + format(angleDegrees) + ")");
  }
  if (frames < 0)
  {
    throw std::invalid_argument("the number of frames must not be negative");
  }
}

/// The bones as signed-distance fields with their boxes, built once and asked many times.
class BoneSet
{
public:
  explicit BoneSet(const std::vector<NamedMesh>& skeleton)
  {
    for (const auto& bone : skeleton)
    {
      if (bone.mesh.points.empty())
      {
        continue;
      }
      Bone b{ bone.name, Box3(), &bone.mesh, nullptr };
      for (const auto& p : bone.mesh.points)
      {
        b.box.extend(p);
      }
      bones.push_back(std::move(b));
    }
  }

  /// For each point moved by `motion`: its smallest signed distance to a bone where that is less
  /// than its `reach`, else a lower bound of it that is at least the reach (the distance to the
  /// bones' boxes): enough to tell which points can enter a bone moving no farther than that.
  std::vector<double> distances(const std::vector<Eigen::Vector3d>& points,
    const Eigen::Isometry3d& motion,
    const std::vector<double>& reach)
  {
    std::vector<double> d(points.size(), std::numeric_limits<double>::infinity());
    for (auto& bone : bones)
    {
      if (!bone.distance)
      {
        bone.distance = std::make_unique<TriangleMeshDistance>(*bone.mesh);
      }
      vtkSMPTools::For(0, vtkIdType(points.size()),
        [&](vtkIdType b, vtkIdType e)
        {
          for (vtkIdType i = b; i < e; ++i)
          {
            const std::size_t k = std::size_t(i);
            const Eigen::Vector3d p = motion * points[k];
            const double outside = bone.box.distanceOutside(p);
            d[k] = std::min(d[k], outside >= reach[k] ? outside : bone.distance->signedDistance(p));
          }
        });
    }
    return d;
  }

  std::vector<BoneOverlap> overlaps(const TriangleMesh& unit, const Eigen::Isometry3d& motion)
  {
    std::vector<Eigen::Vector3d> points(unit.points.size());
    Box3 box;
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      points[i] = motion * unit.points[i];
      box.extend(points[i]);
    }
    std::vector<BoneOverlap> out;
    for (auto& bone : bones)
    {
      if (!bone.box.intersects(box))
      {
        continue;
      }
      if (!bone.distance)
      {
        bone.distance = std::make_unique<TriangleMeshDistance>(*bone.mesh); // when first needed
      }
      std::vector<double> d(points.size(), 1.0);
      vtkSMPTools::For(0, vtkIdType(points.size()),
        [&](vtkIdType b, vtkIdType e)
        {
          for (vtkIdType i = b; i < e; ++i)
          {
            const Eigen::Vector3d& p = points[std::size_t(i)];
            if (bone.box.contains(p))
            {
              d[std::size_t(i)] = bone.distance->signedDistance(p);
            }
          }
        });
      BoneOverlap o;
      o.bone = bone.name;
      for (double v : d)
      {
        if (v < 0)
        {
          ++o.points;
          o.depth = std::max(o.depth, -v);
        }
      }
      if (o.points > 0)
      {
        out.push_back(o);
      }
    }
    return out;
  }

private:
  struct Bone
  {
    std::string name;
    Box3 box;
    const TriangleMesh* mesh;
    std::unique_ptr<TriangleMeshDistance> distance;
  };
  std::vector<Bone> bones;
};

struct PostureSimulator::State
{
  WomanModel model;
  PostureOptions o;
  ProgressCallback progress;
  std::chrono::steady_clock::time_point t0, tSetup, tMotion;
  PostureResult result;
  TriangleMesh uterus;
  std::unique_ptr<BoneSet> bones; ///< the skeleton's distance fields, built when first asked
  std::unique_ptr<TriangleMeshDistance> uterusDistance;
  std::unique_ptr<MechanicalSystem> system;
  std::shared_ptr<LatticeBehaviour> lattice;
  std::unique_ptr<LatticeMapping> bodyMap;
  std::shared_ptr<PenaltyContact> contact;
  std::unique_ptr<ImplicitEulerSolver> motionSolver, solver;
  double duration = 0;
  int dynamicSteps = 0, stepIndex = 0, nextFrame = 0;
  Stage stage = Stage::Motion;
  int round = 0, roundSteps = 0;
  bool settled = false, finished = false;

  void snapshot(double t, const Eigen::Isometry3d& motion)
  {
    PostureFrame f;
    f.time = t;
    f.ufuMotion = motion;
    f.latticeNodes = system->positions();
    bodyMap->apply(f.latticeNodes, f.body);
    result.frames.push_back(std::move(f));
  }
  void setup();
  void motionStep();
  void equilibriumStep();
  void endRound();
  void finish();
};

PostureSimulator::PostureSimulator(const WomanModel& model,
  const PostureOptions& options,
  const ProgressCallback& progress)
  : S(std::make_unique<State>())
{
  S->model = model;
  S->o = options;
  S->progress = progress;
  S->setup();
}

PostureSimulator::~PostureSimulator() = default;

PostureSimulator::Stage PostureSimulator::stage() const
{
  return S->stage;
}

void PostureSimulator::setProgress(const ProgressCallback& progress)
{
  S->progress = progress;
}

double PostureSimulator::time() const
{
  return std::min(S->stepIndex * S->o.solver.timeStep, S->duration);
}

double PostureSimulator::duration() const
{
  return S->duration;
}

const PostureReport& PostureSimulator::report() const
{
  return S->result.report;
}

const SparseGrid& PostureSimulator::lattice() const
{
  return S->result.lattice;
}

const Eigen::VectorXd& PostureSimulator::latticeNodes() const
{
  return S->system->positions();
}

const std::vector<std::uint8_t>& PostureSimulator::fixedNodes() const
{
  return S->result.fixedNodes;
}

std::vector<Eigen::Vector3d> PostureSimulator::body() const
{
  std::vector<Eigen::Vector3d> points;
  S->bodyMap->apply(S->system->positions(), points);
  return points;
}

Eigen::Isometry3d PostureSimulator::ufuMotion() const
{
  return S->stage == Stage::Motion ? S->result.motion.rootMotion(time()) : S->result.ufuMotion;
}

bool PostureSimulator::step()
{
  if (S->stage == Stage::Motion)
  {
    S->motionStep();
  }
  else if (S->stage == Stage::Equilibrium)
  {
    S->equilibriumStep();
  }
  return S->stage != Stage::Done;
}

void PostureSimulator::run()
{
  while (step())
  {
  }
}

PostureResult PostureSimulator::result()
{
  run();
  if (!S->finished)
  {
    S->finish();
  }
  return S->result;
}

void PostureSimulator::State::setup()
{
  t0 = std::chrono::steady_clock::now();
  o.validate();
  PostureReport& report = result.report;
  const Vec right = landmark(model, landmark_names::RightFemoralHead).position;
  const Vec left = landmark(model, landmark_names::LeftFemoralHead).position;
  const Vec disc = landmark(model, landmark_names::L3L4Disc).position;
  if ((left - right).norm() < 1)
  {
    throw PostureInputError("the femoral-head landmarks coincide: no axis to turn about");
  }
  if (model.ufuCollision.empty())
  {
    throw PostureInputError(
      "the model has no collision model of the UFU (collision/ufu.vtp): run gravida embed");
  }
  const MeshProperties bodyProps = computeMeshProperties(model.body);
  if (!bodyProps.closed)
  {
    throw PostureInputError("the body is not a closed surface");
  }
  // The tissue the abdominal wall is measured to: the one enclosing the most (the uterine wall).
  uterus = outerUterineSurface(model.ufu, &report.uterusTissue);
  if (uterus.points.empty())
  {
    throw PostureInputError("the model has no UFU tissue meshes (ufu/)");
  }
  // 1. The motion.
  reportProgress(progress, 0.0, "motion");
  if (o.posture == Posture::Supine)
  {
    result.motion = rotationAboutAxisMotion(right, left, 0.0, 2, o.motionSeconds);
    report.notes.push_back("supine: the UFU stays as registered (the imaging posture)");
  }
  else if (o.motion)
  {
    result.motion = *o.motion;
    if (result.motion.frames.empty() || result.motion.joints.empty())
    {
      throw std::invalid_argument("the BVH motion has no frames");
    }
  }
  else
  {
    const int frames = std::max(2, int(std::lround(o.motionSeconds / 0.04)) + 1);
    double angle = o.angleDegrees;
    if (o.keepClearOfSkeleton && !model.skeleton.empty() && angle != 0)
    {
      // The largest turn up to the angle asked that keeps the uterus out of every bone, to a
      // quarter of a degree (bisection; the overlap grows with the angle). Only the points of the
      // uterus that can reach a bone are turned: a turn by `angle` moves a point by at most its
      // distance to the axis times the angle (radians).
      reportProgress(progress, 0.0, "clearance of the skeleton");
      bones = std::make_unique<BoneSet>(model.skeleton);
      auto turn = [&](double a) { return rotationAboutAxisMotion(right, left, a, 2, 1.0).rootMotion(1.0); };
      // Each round keeps only the points that can still enter a bone between the angle known
      // clear and the one known to hit, so the rounds get cheaper.
      // The uterus's vertices, one per cell of 1.5 mm (its mesh has 10^5 of them): every vertex
      // lies within a cell's diagonal of one kept, so the kept ones must stay that far out.
      const double cell = 1.5, margin = std::sqrt(3.0) * cell;
      const Eigen::Vector3d axis = (left - right).normalized();
      std::vector<Eigen::Vector3d> points;
      {
        std::unordered_set<long long> seen;
        for (const auto& p : uterus.points)
        {
          const Eigen::Vector3d c = (p / cell).array().floor();
          const long long key = (static_cast<long long>(c.x()) & 0x1FFFFF) |
                                ((static_cast<long long>(c.y()) & 0x1FFFFF) << 21) |
                                ((static_cast<long long>(c.z()) & 0x1FFFFF) << 42);
          if (seen.insert(key).second)
          {
            points.push_back(p);
          }
        }
      }
      std::vector<double> radius(points.size()); // distance to the axis
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        const Eigen::Vector3d q = points[i] - right;
        radius[i] = (q - q.dot(axis) * axis).norm();
      }
      auto reachOver = [&](double degrees)
      {
        std::vector<double> r(points.size());
        for (std::size_t i = 0; i < points.size(); ++i)
        {
          r[i] = radius[i] * std::abs(degrees) * M_PI / 180 + margin;
        }
        return r;
      };
      // dClear: each point's distance (or a lower bound of it) at the angle known clear.
      std::vector<double> dClear;
      auto keepWithin = [&](const std::vector<double>& reach)
      {
        std::size_t n = 0;
        for (std::size_t i = 0; i < points.size(); ++i)
        {
          if (dClear[i] < reach[i])
          {
            points[n] = points[i];
            radius[n] = radius[i];
            dClear[n] = dClear[i];
            ++n;
          }
        }
        points.resize(n);
        radius.resize(n);
        dClear.resize(n);
      };
      dClear = bones->distances(points, Eigen::Isometry3d::Identity(), reachOver(angle));
      const bool clearAtRest = std::all_of(dClear.begin(), dClear.end(), [&](double v) { return v >= margin; });
      keepWithin(reachOver(angle));
      TriangleMesh candidates;
      candidates.points = points;
      const std::vector<BoneOverlap> full = bones->overlaps(candidates, turn(angle));
      const std::vector<double> dFull = bones->distances(points, turn(angle), std::vector<double>(points.size(), margin));
      const bool hitsAtFull = std::any_of(dFull.begin(), dFull.end(), [&](double v) { return v < margin; });
      if (clearAtRest && hitsAtFull)
      {
        double clear = 0, hit = angle;
        while (std::abs(hit - clear) > 0.25)
        {
          const double mid = 0.5 * (clear + hit);
          const std::vector<double> d = bones->distances(points, turn(mid), reachOver(hit - mid));
          if (std::all_of(d.begin(), d.end(), [&](double v) { return v >= margin; }))
          {
            clear = mid;
            dClear = d;
          }
          else
          {
            hit = mid;
          }
          keepWithin(reachOver(hit - clear)); // what can still enter between clear and hit
        }
        std::string why = "would come within " + format(margin) + " mm of the skeleton";
        if (!full.empty())
        {
          const auto deepest = std::max_element(full.begin(), full.end(),
            [](const BoneOverlap& a, const BoneOverlap& b) { return a.depth < b.depth; });
          why = "would reach " + format(deepest->depth) + " mm into the " + deepest->bone;
        }
        report.notes.push_back("turned " + format(clear) + " degrees instead of " + format(angle) +
          ": at " + format(angle) + " the " + report.uterusTissue + " " + why +
          " (a unit low in the pelvis turns with it; --through-bone turns it all the same)");
        angle = clear;
      }
    }
    result.motion =
      rotationAboutAxisMotion(right, left, angle, frames, o.motionSeconds / (frames - 1));
  }
  duration = result.motion.duration();
  result.ufuMotion = result.motion.rootMotion(duration);
  report.ufuRotationDegrees = Eigen::AngleAxisd(result.ufuMotion.linear()).angle() * 180 / M_PI;
  if (o.motion)
  {
    const Eigen::AngleAxisd aa(result.ufuMotion.linear());
    const double off =
      std::acos(std::min(1.0, std::abs(aa.axis().dot((left - right).normalized()))));
    if (report.ufuRotationDegrees > 0.5 && off * 180 / M_PI > 2)
    {
      report.notes.push_back("the BVH motion turns " + format(off * 180 / M_PI) +
                             " degrees off the femoral-head axis; it is applied as given");
    }
  }

  // 2. The lattice over the trunk.
  reportProgress(progress, 0.02, "lattice");
  const double h = o.cellSize;
  const Box3 ufuBox = meshBounds(model.ufuCollision);
  const double zf = 0.5 * (right.z() + left.z());
  SparseGridOptions go;
  go.cellSize = h;
  go.box.lo.z() = zf - 200;
  go.box.hi.z() = std::max(disc.z() + 150, ufuBox.hi.z() + 2 * h);
  std::vector<std::uint8_t> excluded;
  if (model.bodyRegions.size() == model.body.points.size())
  {
    excluded.resize(model.body.points.size());
    for (std::size_t i = 0; i < excluded.size(); ++i)
    {
      const auto r = BodyRegion(model.bodyRegions[i]);
      excluded[i] = r == BodyRegion::Head || r == BodyRegion::Neck || r == BodyRegion::Arms;
    }
  }
  Box3 trunk;
  for (std::size_t i = 0; i < model.body.points.size(); ++i)
  {
    const Vec& p = model.body.points[i];
    if (p.z() >= go.box.lo.z() && p.z() <= go.box.hi.z() && (excluded.empty() || !excluded[i]))
    {
      trunk.extend(p);
    }
  }
  if (!trunk.valid())
  {
    throw PostureInputError("the body has no trunk between " + format(go.box.lo.z()) + " and " +
                            format(go.box.hi.z()) + " mm (check the landmarks)");
  }
  go.box.lo.head<2>() = trunk.lo.head<2>() - Eigen::Vector2d::Constant(h);
  go.box.hi.head<2>() = trunk.hi.head<2>() + Eigen::Vector2d::Constant(h);
  result.lattice = buildSparseGrid(model.body,
    go,
    excluded,
    [&](double f, const std::string& s) { reportProgress(progress, 0.02 + 0.08 * f, s); });
  const SparseGrid& grid = result.lattice;
  if (!Box3{ grid.origin, grid.origin + h * Vec(grid.cells[0], grid.cells[1], grid.cells[2]) }
         .contains(ufuBox.center()))
  {
    throw PostureInputError("the UFU lies outside the body's trunk lattice");
  }

  // 3. Fixed nodes: the border, the bones, and far from the uterus.
  reportProgress(progress, 0.1, "fixed nodes");
  const std::size_t nodeCount = grid.nodes.size();
  result.fixedNodes.assign(nodeCount, 0);
  uterusDistance = std::make_unique<TriangleMeshDistance>(uterus);
  const double reachMargin = (std::sqrt(3.0) + 0.5) * h;
  std::vector<std::uint8_t> bone(nodeCount, 0);
  std::vector<std::unique_ptr<TriangleMeshDistance>> bones;
  std::vector<Box3> boneBoxes;
  for (const auto& b : model.skeleton)
  {
    if (computeMeshProperties(b.mesh).closed)
    {
      bones.push_back(std::make_unique<TriangleMeshDistance>(b.mesh));
      boneBoxes.push_back(meshBounds(b.mesh));
    }
  }
  vtkSMPTools::For(0,
    nodeCount,
    [&](std::size_t begin, std::size_t end)
    {
      for (std::size_t n = begin; n < end; ++n)
      {
        const Vec& p = grid.nodes[n];
        std::uint8_t fix = grid.borderNode[n];
        if (!fix && uterusDistance->closest(p).distance > o.fixedBeyond - reachMargin)
        {
          fix = 1;
        }
        for (std::size_t b = 0; b < bones.size() && !fix; ++b)
        {
          if (boneBoxes[b].contains(p) && bones[b]->signedDistance(p) < 0)
          {
            fix = 1;
            bone[n] = 1;
          }
        }
        result.fixedNodes[n] = fix;
      }
    });
  // Skin that lies within boneCover of a bone at rest moves with the skeleton: the nodes of its
  // cell are fixed. Free, a cell that holds the thin skin over L1's spinous process beside the
  // soft tissue around it carried that skin inwards past the bone (standing, 39 vertices of L1 up
  // to 1.5 mm outside the 32-week model's back).
  if (o.boneCover > 0 && !bones.empty())
  {
    std::vector<int> cellOf(model.body.points.size(), -1);
    vtkSMPTools::For(0,
      model.body.points.size(),
      [&](std::size_t begin, std::size_t end)
      {
        for (std::size_t i = begin; i < end; ++i)
        {
          const Vec& p = model.body.points[i];
          for (std::size_t b = 0; b < bones.size(); ++b)
          {
            if (boneBoxes[b].distanceOutside(p) < o.boneCover &&
                bones[b]->closest(p).distance < o.boneCover)
            {
              cellOf[i] = grid.locate(p);
              break;
            }
          }
        }
      });
    for (const int cell : cellOf)
    {
      if (cell < 0)
      {
        continue;
      }
      ++report.boneCoverSkinPoints;
      for (const int n : grid.hexahedra[std::size_t(cell)])
      {
        if (!result.fixedNodes[std::size_t(n)])
        {
          result.fixedNodes[std::size_t(n)] = 1;
          ++report.boneCoverNodes;
        }
      }
    }
    report.boneCover = report.boneCoverSkinPoints > 0 ? o.boneCover : 0.0;
  }

  // 4. The mechanics.
  // Stiffness in proportion to the matter, but at least minimumStiffnessFraction of a full cell:
  // the skin's own stiffness, and without it the nodes of nearly empty cells are so loosely held
  // that the quasi-static iterations cycle (docs/physics.md).
  std::vector<double> fractions = grid.matterFraction;
  for (auto& f : fractions)
  {
    f = std::max(f, o.minimumStiffnessFraction);
  }
  auto fem = std::make_shared<CorotationalHexahedronFem>(
    grid.nodes, grid.hexahedra, std::vector<ElasticMaterial>{ o.material }, fractions);
  system = std::make_unique<MechanicalSystem>(grid.nodes);
  std::vector<double> masses(nodeCount, 0.0);
  for (std::size_t e = 0; e < grid.hexahedra.size(); ++e)
  {
    for (int n : grid.hexahedra[e])
    {
      masses[std::size_t(n)] += o.density * h * h * h * grid.matterFraction[e] / 8;
    }
  }
  system->setNodeMasses(masses);
  system->setNodeGridIndex(grid.nodeIndex);
  for (std::size_t n = 0; n < nodeCount; ++n)
  {
    if (result.fixedNodes[n])
    {
      system->fixNode(n);
      ++report.fixedNodes;
      report.boneNodes += bone[n];
    }
  }
  system->addForceField(fem);
  lattice = std::make_shared<LatticeBehaviour>(std::make_shared<const SparseGrid>(grid));
  bodyMap = std::make_unique<LatticeMapping>(lattice, model.body.points);

  // 5. Contact: the skin vertices the UFU can reach.
  reportProgress(progress, 0.14, "contact");
  double sweep = 0;
  for (std::size_t f = 0; f < result.motion.frames.size(); ++f)
  {
    sweep = std::max(sweep,
      largestCornerMotion(ufuBox, result.motion.rootMotion(result.motion.frameTime * double(f))));
  }
  const double band = 5;
  const TriangleMeshDistance ufuCollision(model.ufuCollision);
  std::vector<double> s0(model.body.points.size(), 1e300);
  const double reach = sweep + o.wallThickness + band + h;
  vtkSMPTools::For(0,
    model.body.points.size(),
    [&](std::size_t b, std::size_t e)
    {
      for (std::size_t i = b; i < e; ++i)
      {
        const Vec& p = model.body.points[i];
        if (bodyMap->mapped(i) && ufuBox.distanceOutside(p) <= reach)
        {
          s0[i] = ufuCollision.signedDistance(p);
        }
      }
    });
  std::vector<std::size_t> contactIndex;
  std::vector<Vec> contactPoints;
  std::vector<double> contactDistance;
  double lowest = 1e300;
  for (std::size_t i = 0; i < s0.size(); ++i)
  {
    if (s0[i] <= reach)
    {
      contactIndex.push_back(i);
      contactPoints.push_back(model.body.points[i]);
      contactDistance.push_back(std::min(o.wallThickness, s0[i]));
      lowest = std::min(lowest, s0[i]);
    }
  }
  report.contactPoints = contactPoints.size();
  report.penetrationBefore = contactPoints.empty() ? 0 : std::max(0.0, -lowest);
  if (report.penetrationBefore > 0.5)
  {
    report.warnings.push_back(
      "at rest the skin already lies " + format(report.penetrationBefore) +
      " mm inside the UFU's collision model (the unit does not fit the body: the deformation stage "
      "of later terms has to make room first)");
  }
  if (!contactPoints.empty())
  {
    auto contactMap = std::make_shared<LatticeMapping>(lattice, contactPoints);
    const double k = o.contactStiffness > 0 ? o.contactStiffness : o.material.youngModulus * h;
    contact =
      std::make_shared<PenaltyContact>(contactMap, model.ufuCollision, contactDistance, k, band);
    system->addForceField(contact);
  }
  report.skinToUterusBefore = skinToUterus(uterus, model.body);

  // The solvers: the motion's intermediate states are a continuation towards the equilibrium, so
  // its steps are solved to motionCgTolerance; the equilibrium to the solver's own tolerance.
  ImplicitEulerOptions motionOptions = o.solver;
  motionOptions.cgTolerance = std::max(o.solver.cgTolerance, o.motionCgTolerance);
  motionSolver = std::make_unique<ImplicitEulerSolver>(motionOptions);
  solver = std::make_unique<ImplicitEulerSolver>(o.solver);
  dynamicSteps = duration > 0 ? int(std::ceil(duration / o.solver.timeStep - 1e-9)) : 0;
  report.cells = grid.hexahedra.size();
  report.nodes = nodeCount;
  report.cellSize = h;
  if (o.frames > 0)
  {
    snapshot(0, Eigen::Isometry3d::Identity());
    nextFrame = 1;
  }
  tSetup = std::chrono::steady_clock::now();
  report.setupSeconds = std::chrono::duration<double>(tSetup - t0).count();
  if (dynamicSteps == 0)
  {
    stage = Stage::Equilibrium;
    tMotion = tSetup;
    if (contact)
    {
      contact->setObstaclePose(result.ufuMotion);
    }
  }
}

void PostureSimulator::State::motionStep()
{
  PostureReport& report = result.report;
  ++stepIndex;
  const double t = std::min(stepIndex * o.solver.timeStep, duration);
  const Eigen::Isometry3d motion = result.motion.rootMotion(t);
  if (contact)
  {
    contact->setObstaclePose(motion);
  }
  const StepStatistics st = motionSolver->step(*system);
  ++report.dynamicSteps;
  ++report.steps;
  report.cgIterations += st.cgIterations;
  report.cgCappedSteps += st.cgCapped;
  report.relativeResidual = st.relativeResidual;
  while (o.frames > 0 && nextFrame < o.frames && t >= duration * nextFrame / o.frames - 1e-12)
  {
    snapshot(t, motion);
    ++nextFrame;
  }
  reportProgress(progress, 0.15 + 0.6 * stepIndex / dynamicSteps, "motion");
  if (stepIndex >= dynamicSteps)
  {
    if (contact)
    {
      contact->setObstaclePose(result.ufuMotion);
    }
    tMotion = std::chrono::steady_clock::now();
    report.motionSeconds = std::chrono::duration<double>(tMotion - tSetup).count();
    stage = Stage::Equilibrium;
  }
}

void PostureSimulator::State::equilibriumStep()
{
  PostureReport& report = result.report;
  if (roundSteps == 0)
  {
    system->velocities().setZero();
  }
  double residual = 0;
  const StepStatistics st = solver->quasiStaticStep(*system, &residual);
  ++roundSteps;
  ++report.steps;
  report.cgIterations += st.cgIterations;
  report.cgCappedSteps += st.cgCapped;
  report.relativeResidual = st.relativeResidual;
  report.forceResidual = residual;
  if (residual <= o.settle.forceTolerance && st.maxStep <= o.settle.motionTolerance)
  {
    settled = true;
    endRound();
  }
  else if (roundSteps >= o.settle.maxSteps)
  {
    settled = false;
    endRound();
  }
}

// A round of settling is over: stop, or raise the contact's multipliers and settle again.
void PostureSimulator::State::endRound()
{
  PostureReport& report = result.report;
  ++report.augmentRounds;
  report.forceResidual = ImplicitEulerSolver::forceResidual(*system);
  bool done = !contact;
  if (contact)
  {
    report.contactViolation = contact->violation();
    done = report.contactViolation <= o.contactTolerance || round + 1 >= o.maxAugmentRounds;
  }
  reportProgress(progress,
    std::min(0.95, 0.75 + 0.2 * (round + 1) / std::max(1, o.maxAugmentRounds)),
    "equilibrium");
  if (!done)
  {
    contact->augment();
    ++round;
    roundSteps = 0;
    return;
  }
  stage = Stage::Done;
  report.equilibriumSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - tMotion).count();
  report.converged = settled && (!contact || report.contactViolation <= o.contactTolerance);
  if (!settled)
  {
    report.warnings.push_back("the equilibrium was not reached within " +
                              std::to_string(o.settle.maxSteps) + " steps (force residual " +
                              format(report.forceResidual) + ")");
  }
  else if (contact && report.contactViolation > o.contactTolerance)
  {
    report.warnings.push_back("the skin stays " + format(report.contactViolation) +
                              " mm short of the wall thickness after " +
                              std::to_string(report.augmentRounds) + " rounds");
  }
  if (report.cgCappedSteps > 0)
  {
    report.warnings.push_back(std::to_string(report.cgCappedSteps) +
                              " linear solves stopped at the iteration cap (" +
                              std::to_string(o.solver.maxCgIterations) + ") above the tolerance");
  }
  if (o.frames > 0)
  {
    snapshot(duration, result.ufuMotion);
  }
}

void PostureSimulator::State::finish()
{
  finished = true;
  PostureReport& report = result.report;
  const SparseGrid& grid = result.lattice;
  // 7. The deformed model.
  reportProgress(progress, 0.95, "results");
  result.latticeNodes = system->positions();
  lattice->setState(result.latticeNodes);
  WomanModel& out = result.model;
  out = model;
  bodyMap->apply(result.latticeNodes, out.body.points);
  if (!model.bodyCollision.empty())
  {
    const LatticeMapping collisionMap(lattice, model.bodyCollision.points);
    collisionMap.apply(result.latticeNodes, out.bodyCollision.points);
  }
  for (auto& m : out.ufu)
  {
    m.mesh = transformed(std::move(m.mesh), result.ufuMotion);
  }
  out.ufuCollision = transformed(out.ufuCollision, result.ufuMotion);
  if (model.transform)
  {
    // ITK's body -> UFU map: the UFU moved by D in the body frame.
    Eigen::Affine3d d = Eigen::Affine3d::Identity();
    d.matrix() = result.ufuMotion.matrix();
    out.transform = *model.transform * d.inverse();
  }
  std::vector<double> displacement(out.body.points.size());
  for (std::size_t i = 0; i < displacement.size(); ++i)
  {
    displacement[i] = (out.body.points[i] - model.body.points[i]).norm();
    report.maxDisplacement = std::max(report.maxDisplacement, displacement[i]);
  }
  out.bodyScalars.erase(std::remove_if(out.bodyScalars.begin(),
                          out.bodyScalars.end(),
                          [](const auto& s) { return s.first == "displacement_mm"; }),
    out.bodyScalars.end());
  out.bodyScalars.emplace_back("displacement_mm", displacement);
  // Nothing beyond fixedBeyond moved.
  vtkSMPTools::For(0,
    model.body.points.size(),
    [&](std::size_t b, std::size_t e)
    {
      for (std::size_t i = b; i < e; ++i)
      {
        if (displacement[i] > 0 &&
            uterusDistance->closest(model.body.points[i]).distance > o.fixedBeyond)
        {
          displacement[i] = -1; // flag
        }
      }
    });
  report.farPointsMoved = std::size_t(std::count(displacement.begin(), displacement.end(), -1.0));
  if (report.farPointsMoved > 0)
  {
    report.warnings.push_back(std::to_string(report.farPointsMoved) + " body points farther than " +
                              format(o.fixedBeyond) + " mm from the uterus moved");
  }
  if (contact)
  {
    const auto extremes = contact->extremes(result.latticeNodes);
    report.maxPenetration = extremes.penetration;
    report.activeContacts = contact->activeCount();
  }
  // Inverted cells (a fold of the lattice).
  for (std::size_t e = 0; e < grid.hexahedra.size(); ++e)
  {
    HexahedronNodes rest, now;
    for (int k = 0; k < 8; ++k)
    {
      const int n = grid.hexahedra[e][std::size_t(k)];
      rest[std::size_t(k)] = grid.nodes[std::size_t(n)];
      now[std::size_t(k)] = result.latticeNodes.segment<3>(3 * long(n));
    }
    report.invertedCells +=
      centreDeformationGradient(hexahedronCentreShapeGradients(rest), now).determinant() <= 0;
  }
  if (report.invertedCells > 0)
  {
    report.warnings.push_back(std::to_string(report.invertedCells) + " lattice cells inverted");
  }
  report.skinToUterusAfter = skinToUterus(transformed(uterus, result.ufuMotion), out.body);
  if (!bones)
  {
    bones = std::make_unique<BoneSet>(model.skeleton);
  }
  report.boneOverlapBefore = bones->overlaps(uterus, Eigen::Isometry3d::Identity());
  report.boneOverlapAfter = bones->overlaps(uterus, result.ufuMotion);
  for (const auto& b : report.boneOverlapAfter)
  {
    report.warnings.push_back("the " + report.uterusTissue + " reaches " + format(b.depth) +
      " mm into the " + b.bone + " (" + std::to_string(b.points) +
      " points)");
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  reportProgress(progress, 1.0, "done");
}

std::vector<BoneOverlap> unitInsideBones(const TriangleMesh& unit,
  const Eigen::Isometry3d& motion,
  const std::vector<NamedMesh>& skeleton)
{
  BoneSet bones(skeleton);
  return bones.overlaps(unit, motion);
}

PostureResult simulatePosture(const WomanModel& model,
  const PostureOptions& options,
  const ProgressCallback& progress)
{
  PostureSimulator simulator(model, options, progress);
  return simulator.result();
}

} // namespace gravida
