// The standing posture (seed 000, section 3.4): the body's trunk as a sparse FFD lattice turned
// into a corotational hexahedral FEM (SparseGrid, CorotationalHexahedronFem), the utero-fetal unit
// as a rigid body driven by a BVH motion, here a rotation about the axis through the two
// femoral-head centres, fundus forward, that pushes the abdominal wall through the UFU's collision
// model (PenaltyContact) while the lattice carries the skin (LatticeMapping), then quasi-static
// equilibrium. What gravida simulate and the workstation both call; docs/physics.md has the
// choices and their figures.
//
// What moves and what does not:
// - lattice: the trunk from 200 mm below the femoral heads to 150 mm above the L3/L4 disc (or 2
//   cells above the UFU when it reaches higher), without the head, neck and arms of a body with
//   regions; its nodes at the border with the rest of the body, inside a bone, or farther than
//   `fixedBeyond` from the uterus (less the reach of a node's mapping) are fixed;
// - the body's points follow the lattice; points outside it do not move; the skeleton and the
//   landmarks do not move (the pelvis carries the trunk);
// - contact: every skin vertex that the UFU could reach keeps at least `wallThickness` from the
//   UFU's collision surface, or as much as it had at rest when that was less.
// - no gravity on the body: its mesh is already the loaded, standing shape (gravity acts on the
//   fat layer of the fat stage).
#pragma once

#include "BvhMotion.h"
#include "HexahedronElement.h"
#include "ImplicitEulerSolver.h"
#include "Progress.h"
#include "SparseGrid.h"
#include "WomanModel.h"

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gravida
{

enum class Posture
{
  Supine,  ///< as imaged: the UFU stays where the registration put it
  Standing ///< the UFU turns about the femoral-head axis
};
const char* toString(Posture p);

struct PostureOptions
{
  Posture posture = Posture::Standing;
  double angleDegrees = 35; ///< fundus forward (the seeds' clinical value)
  /// Turn by at most angleDegrees, as far as the uterus stays out of the skeleton: a unit low in
  /// the pelvis (the first trimester) cannot turn 35 degrees without entering the pubic bones.
  /// false: the angle as given (a warning when the uterus enters a bone).
  bool keepClearOfSkeleton = true;
  /// A motion for the UFU instead of the rotation by angleDegrees (its root's motion relative to
  /// frame 0, in the model's LPS mm).
  std::optional<BvhMotion> motion;
  double motionSeconds = 1.0; ///< duration of the default rotation
  /// The trunk's material: E 20 kPa (the abdominal wall's longitudinal modulus at physiological
  /// strain, Foerstemann et al., J Biomech 44:600, 2011), nu 0.45 (nearly incompressible soft
  /// tissue; closer to 0.5 locks trilinear hexahedra).
  ElasticMaterial material{ 20.0, 0.45 };
  double density = 1.0e-6;   ///< kg/mm^3 (1000 kg/m^3)
  double cellSize = 20;      ///< mm (docs/physics.md: why 20)
  double wallThickness = 10; ///< mm
  /// mm: the skin may stay this much short of the wall thickness at the end (the penalty's give;
  /// the multipliers are raised until it holds or maxAugmentRounds)
  double contactTolerance = 1.0;
  int maxAugmentRounds = 12;
  /// mm: skin that lies this close to a bone at rest (over the spinous processes, the iliac
  /// crests) moves with the skeleton: the lattice nodes of its cells are fixed (0: off).
  double boneCover = 5;
  /// Boundary cells' stiffness is their matter fraction, at least this much of a full cell's.
  double minimumStiffnessFraction = 0.25;
  double contactStiffness = 0; ///< mN/mm a contact point; 0: E x cell size
  double fixedBeyond = 400;    ///< mm from the uterus: nothing moves
  ImplicitEulerOptions solver = defaultSolver();
  /// CG tolerance of the steps during the motion (the equilibrium uses solver.cgTolerance)
  double motionCgTolerance = 1e-4;
  SettleOptions settle = defaultSettle();
  int frames = 0; ///< snapshots of the motion for a time series (0: none)

  static ImplicitEulerOptions defaultSolver();
  static SettleOptions defaultSettle();
  /// Throws std::invalid_argument naming the parameter.
  void validate() const;
};

/// min, p5 and median of a set of distances (mm).
struct DistanceStatistics
{
  double min = 0, p5 = 0, median = 0;
  std::size_t count = 0;
};

/// A bone the unit reaches into: how many of the unit's points lie inside it and how deep.
struct BoneOverlap
{
  std::string bone;
  std::size_t points = 0;
  double depth = 0; ///< mm, the deepest point
};

/// The bones of `skeleton` that points of `unit` moved by `motion` lie inside (signed distance
/// below zero), each with its count and depth; bones without any are left out.
std::vector<BoneOverlap> unitInsideBones(const TriangleMesh& unit,
  const Eigen::Isometry3d& motion,
  const std::vector<NamedMesh>& skeleton);

struct PostureReport
{
  bool converged = false;
  int steps = 0; ///< dynamic steps plus settling steps
  int dynamicSteps = 0;
  double seconds = 0;
  double setupSeconds = 0, motionSeconds = 0, equilibriumSeconds = 0; ///< parts of seconds
  long cgIterations = 0;
  int cgCappedSteps = 0;
  double relativeResidual = 0; ///< of the last linear solve (||r|| / ||b||)
  double forceResidual = 0;    ///< at the end: ||f|| / largest ||f_field||
  int augmentRounds = 0;
  double contactViolation = 0;  ///< mm: the largest shortfall of the wall thickness at the end
  double maxPenetration = 0;    ///< mm: deepest skin vertex inside the UFU collision model, end
  double penetrationBefore = 0; ///< the same at rest
  std::size_t contactPoints = 0, activeContacts = 0;
  DistanceStatistics skinToUterusBefore, skinToUterusAfter;
  std::string uterusTissue; ///< the tissue the distance is measured to
  std::size_t cells = 0, nodes = 0, fixedNodes = 0, boneNodes = 0;
  /// Nodes fixed because their cell holds skin within boneCover of a bone, and those skin points;
  /// the cover (mm) when the rule held any skin, else 0.
  std::size_t boneCoverNodes = 0, boneCoverSkinPoints = 0;
  double boneCover = 0;
  double cellSize = 0;
  double maxDisplacement = 0;     ///< mm, of a body point
  std::size_t farPointsMoved = 0; ///< body points beyond fixedBeyond that moved (0)
  std::size_t invertedCells = 0;
  double ufuRotationDegrees = 0; ///< the angle of the UFU's final motion
  /// The uterus (the outer tissue) inside a bone, at rest and in the end: the posture turns the
  /// unit but not the skeleton, so a unit low in the pelvis may swing into it (a warning).
  std::vector<BoneOverlap> boneOverlapBefore, boneOverlapAfter;
  std::vector<std::string> notes, warnings;
};

struct PostureFrame
{
  double time = 0;
  Eigen::Isometry3d ufuMotion = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> body;
  Eigen::VectorXd latticeNodes;
};

struct PostureResult
{
  WomanModel model;             ///< the body deformed (same points, same order), the UFU moved
  SparseGrid lattice;           ///< at rest
  Eigen::VectorXd latticeNodes; ///< deformed, 3 per node
  std::vector<std::uint8_t> fixedNodes;
  BvhMotion motion;                                            ///< the motion used
  Eigen::Isometry3d ufuMotion = Eigen::Isometry3d::Identity(); ///< the UFU's final motion
  std::vector<PostureFrame> frames;
  PostureReport report;
};

/// Thrown for a model that cannot be simulated (missing landmarks, no UFU collision model, a UFU
/// outside the lattice), naming what is missing.
class PostureInputError : public std::invalid_argument
{
public:
  using std::invalid_argument::invalid_argument;
};

/// The posture step by step, for a live view (the workstation runs, pauses and steps it): the
/// constructor builds the lattice and the contact; each step() is one time step of the motion or
/// one quasi-static step of the equilibrium; result() finishes and gives the deformed model.
class PostureSimulator
{
public:
  enum class Stage
  {
    Motion,      ///< the UFU follows its motion, one time step a step()
    Equilibrium, ///< quasi-static settling (with the contact's augmentation rounds)
    Done
  };

  /// Throws as simulatePosture does.
  PostureSimulator(const WomanModel& model,
    const PostureOptions& options,
    const ProgressCallback& progress = {});
  ~PostureSimulator();
  PostureSimulator(const PostureSimulator&) = delete;
  PostureSimulator& operator=(const PostureSimulator&) = delete;

  Stage stage() const;
  /// Where the steps report their progress from now on (a caller stepping in several jobs).
  void setProgress(const ProgressCallback& progress);
  /// One step; false once done. Throws SimulationDiverged.
  bool step();
  /// Every remaining step.
  void run();
  /// Simulated time of the motion (s) and its duration.
  double time() const;
  double duration() const;
  /// The figures so far (complete after result()).
  const PostureReport& report() const;
  /// The body's points, the UFU's motion and the lattice now.
  std::vector<Eigen::Vector3d> body() const;
  Eigen::Isometry3d ufuMotion() const;
  const SparseGrid& lattice() const;
  const Eigen::VectorXd& latticeNodes() const;
  const std::vector<std::uint8_t>& fixedNodes() const;
  /// Runs what remains, then the deformed model and the final figures.
  PostureResult result();

private:
  struct State;
  std::unique_ptr<State> S;
};

/// Runs the posture. Throws PostureInputError, std::invalid_argument for bad options, and
/// SimulationDiverged when the simulation diverges.
PostureResult simulatePosture(const WomanModel& model,
  const PostureOptions& options,
  const ProgressCallback& progress = {});

} // namespace gravida
