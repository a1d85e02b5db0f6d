// The body deformed to host the whole uterus (seed 001, section 3.2 and Fig. 4; seed 000,
// section 3: "the woman body ... is deformed to host the whole uterus"). After about 14 weeks the
// uterus rises out of the pelvis and out of a non-pregnant body; embedUfu then calls this stage.
//
// What the body must enclose:
// - the maternal bulk's skin: where the segmentation holds maternal tissue (labels "maternal
//   tissue", "maternal body", with "subcutaneous fat"), the boundary between it and air inside the
//   field of view (the bulk meshes' bounding box: a reconstruction caps tissues at the image's
//   extent). Inside the field of view the skin follows it both ways (the body shrinks where the
//   image shows less, grows where it shows more);
// - the uterus grown by a wall thickness, one-sided: wherever that lies outside the skin, the skin
//   is pushed out to it, and nowhere else. For a unit without maternal tissue this alone decides
//   the belly ("just enough to enclose the uterus").
//
// How (docs/embedding.md has the choices and the figures of what was tried first): the targets
// come from rays. Each body vertex is seen from its projection onto a vertical segment through
// the uterus (the middle half of its height, moved back until it lies 40 mm deep in the rest body),
// and its target is where that ray meets the bulk's skin (two-sided, faded over `fadeWidth` to
// staying at the field of view's border) or the uterus grown by the wall (one-sided: only where the
// vertex lies short of it). Body and bulk are both star-shaped from that segment over the abdomen,
// so the rays map one onto the other without folds; a vertex facing away from its ray, or hidden
// behind other skin (a breast's underside), gets no target. The displacement D of the free skin
// (within fixedBeyond of the uterus, head, neck and arms excluded, the thighs without targets) then
// minimises the skin's bending energy plus the targets' misfit,
//
//   |L D|^2 + beta sum_targets |D_i - d_i|^2,   D = 0 on every other vertex,
//
// L the mesh's graph Laplacian (inverse edge lengths), screened so that the displacement fades
// over stayLength: one sparse Cholesky solve a round, and a round adds the wall targets the last
// one left short. Untargeted skin then moves with the skin within sheetRadius in space, so that
// two sheets close together (a breast over the belly) do not pass through each other. The moved
// skin is then relaxed along itself (its stretched slivers evened out) and fitted again from
// there; where it still crosses itself, its displacement is smoothed in space around the crossing
// until it does not.
//
// The FFD lattice of the physics stage was the first choice (a direct fit with its FEM as the
// smoother): its trilinear cells fold the skin wherever a crease (groin, the breasts' fold) shares
// a cell with a belly moved 130 mm, and closest-point targets (non-rigid ICP) drew spikes; the
// figures are in docs/embedding.md.
//
// The body keeps its points and their order; points farther than fixedBeyond from the uterus
// never move.
#pragma once

#include "Box3.h"
#include "Progress.h"
#include "TriangleMesh.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gravida
{

/// The maternal bulk's skin: the part of the maternal meshes' boundary that faces air inside the
/// field of view, as a mesh (open) with its field of view.
struct BulkSkin
{
  TriangleMesh skin;      ///< triangles of the maternal meshes whose vertices all face air
  Box3 fieldOfView;       ///< the maternal meshes' bounding box
  /// Which faces of that box cut the bulk (a flat cap of the reconstruction lies on them: the
  /// image ends there), lo x, lo y, lo z, hi x, hi y, hi z. A face the bulk only touches (the belly's
  /// front inside the image) is not a border of the field of view.
  std::array<bool, 6> cut{ { false, false, false, false, false, false } };
  std::size_t points = 0; ///< vertices of skin

  /// Distance (mm) from p to the nearest cutting face, negative beyond it; +infinity when none cuts.
  double distanceToBorder(const Eigen::Vector3d& p) const;
};

/// `maternal`: the maternal bulk's meshes (closed, outward); `others`: every other tissue mesh
/// (UFU, maternal bone). A vertex of a maternal mesh faces air when the point `probe` mm along its
/// normal is outside every mesh and inside the field of view, and the vertex is farther than
/// `capMargin` from the field of view's faces (there the reconstruction capped the tissue).
BulkSkin extractBulkSkin(const std::vector<const TriangleMesh*>& maternal,
  const std::vector<const TriangleMesh*>& others,
  double probe = 2.0,
  double capMargin = 1.5);

/// What a body point does in the deformation.
enum HostingRole : std::uint8_t
{
  HostingTarget = 0,   ///< may get a target (trunk, abdomen)
  HostingExcluded = 1, ///< never moves (head, neck, arms)
  HostingFollow = 2    ///< moves with its neighbours, no target of its own (thighs: the image's
                       ///< bulk there is cut by the field of view and has no legs)
};

struct UterusHostingOptions
{
  /// How much a target weighs against the bending energy (per vertex; the larger, the closer the
  /// skin comes to its targets and the sharper the bend at their rim).
  double dataWeight = 100;
  double fixedBeyond = 450;     ///< mm from the uterus: nothing moves
  int maxRounds = 8;            ///< solves (each may add wall targets the last left short)
  double convergence = 0.5;     ///< mm: a round that moves no point more than this ends the fit
  double maxMatchDistance = 250; ///< mm: how far a target may lie from its body point
  double fadeWidth = 25;        ///< mm: the bulk's targets fade to zero at the field of view
  /// cos of the largest angle between a ray and the normals at both its ends (the body vertex's,
  /// the bulk's skin's) for a target: grazing rays (the groin, the navel's pit) give none.
  double minimumFacing = 0.3;
  /// mm above the fundus up to which the body follows the bulk (then fades over fadeWidth).
  double aboveFundus = 20;
  /// mm below the fundus from which up a bulk target never takes the skin inwards (0: off): there
  /// the image's trunk is the lower chest, whose breasts a segmentation made for the uterus rarely
  /// holds (the phantom's maternal tissue has none), and pulling the skin onto it flattened the
  /// breasts (the seeds' 32-week model: the breast's apex 54 mm down and 51 mm inwards). Targets
  /// that push the skin out still hold there.
  double chestBelowFundus = 40;
  double spineDepth = 40; ///< mm: the rays' spine lies at least this deep in the rest body
  /// mm over which the displacement fades away from its targets (the screening of the bending
  /// energy; without it the back would move with the belly).
  double stayLength = 120;
  /// mm: untargeted skin moves with the skin this close in space (0: off), so that two sheets
  /// close together (a breast over the belly) do not pass through each other.
  double sheetRadius = 30;
  /// mm: a wall target clears the uterus grown by the wall also on six rays this far around its
  /// own (at the target's distance), so that the skin between the vertices clears it (0: its ray
  /// alone).
  double wallSpread = 12;
  /// mm beyond the wall at which the wall targets lie: the targets are soft (the bending energy
  /// holds the skin a little short of them), and the wall is a minimum (the 35-week scene's skin
  /// came to 4.77 mm of the uterus with targets at the 5 mm wall; 1 mm folded the breast of the
  /// registration tests' TheStretchedSkinIsRelaxedAndFittedAgain, 175 degrees).
  double wallMargin = 0.5;
  /// Rounds of tangential relaxation of the moved skin, then a second fit from it (0: off): a
  /// stretched marching-cubes sliver becomes a needle whose normal is noise (a fat layer's offset
  /// folds there); each moved vertex steps halfway to its neighbours' centroid within the tangent
  /// plane and back onto the deformed surface, so the shape stays and the triangles even out. A
  /// vertex moved less than relaxFrom mm does not slide; the step grows to full over the next
  /// 10 mm. The second fit, from the relaxed skin, is screened over refitStayLength mm.
  int relaxRounds = 10;
  double relaxFrom = 1;
  double refitStayLength = 40;
  /// mm: where the deformed skin still crosses itself (two sheets pushed apart unequally, a
  /// crease folded), its displacement is blended with its mean in space over this radius around
  /// the crossing triangles, the radius growing by half each round (0: off).
  double untangleRadius = 20;
  int untangleRounds = 6; ///< at most this many such rounds (0 to 12)
  /// mm of tissue the skin keeps over the bones given to hostUterus: a bulk target that would take
  /// the skin inwards closer to a bone than this stops where its ray comes that close (the image's
  /// trunk may be narrower than the built-in skeleton: the iliac crest went 4 mm through the flank
  /// at 33 weeks). The bulk's targets never take the skin into that cover (the fit is soft: the
  /// skin may end about a millimetre inside it); outwards nothing changes; 0: off.
  double boneCover = 5;

  void validate() const;
};

struct UterusHostingReport
{
  bool deformed = false;
  std::size_t freePoints = 0, fixedPoints = 0; ///< body points that may move, and that may not
  int rounds = 0;
  bool converged = false;
  double lastRoundChange = 0;    ///< mm
  std::size_t bulkTargets = 0;   ///< skin points of the bulk
  std::size_t wallTargets = 0;   ///< uterus-plus-wall points the skin had to be pushed to
  double maxDisplacement = 0;    ///< mm, of a body point
  std::size_t pointsMoved = 0;   ///< by more than 0.1 mm
  std::size_t farPointsMoved = 0; ///< beyond fixedBeyond (0)
  /// The bulk's skin to the deformed body (mm), over its points at least fadeWidth inside the
  /// followed zone whose nearest skin is the trunk's (not a thigh's: they have no targets).
  double fitMean = 0, fitP95 = 0, fitMax = 0;
  std::size_t fitPoints = 0;
  /// The body's fully targeted vertices to the bulk's skin (mm, p95).
  double bodyToBulkP95 = 0;
  /// Pairs of crossing triangles of the deformed skin before it was untangled, and after.
  std::size_t crossingPairsFound = 0, crossingPairsLeft = 0;
  int untangleRounds = 0;         ///< rounds of untangling that ran
  /// The relaxation and the second fit (step 3c): the fields above are then the second fit's, from
  /// the relaxed skin, but wallTargets (the first fit's, from the rest body); the first fit's
  /// rounds and convergence, the second fit's wall targets, the points slid along the skin and
  /// the farthest slide, the second fit's largest move.
  bool refitted = false;
  int firstRounds = 0;
  bool firstConverged = false;
  std::size_t secondWallTargets = 0;
  std::size_t pointsRelaxed = 0;
  double largestSlide = 0;     ///< mm
  double refitLargestMove = 0; ///< mm
  /// The bone cover kept (mm; 0 when off or without bones), and the bulk targets it stopped short
  /// (of the fit whose figures these are).
  double boneCover = 0;
  std::size_t boneStops = 0;
  /// Bulk targets left out because they would take the skin of the chest inwards
  /// (chestBelowFundus).
  std::size_t chestTargetsDropped = 0;
  double untangleRadiusUsed = 0;  ///< mm, of the last round
  std::size_t pointsUntangled = 0; ///< body points whose displacement the untangling blended
  double seconds = 0;
};

/// Deforms `body` (closed, outward) so that it follows `bulk` (may be empty) and encloses the
/// uterus grown by `wall` mm (only where that lies outside the body). `uterus` is the outer
/// uterine surface (also the origin of the fixedBeyond distance). `roles`: one HostingRole per
/// body point, or empty (all Target). `bones` (may be empty): meshes the skin must keep
/// options.boneCover over where the bulk would take it inwards. Returns the deformed points, same order. Throws
/// std::invalid_argument for bad options, roles not one per point, or no point near the uterus
/// that may move.
std::vector<Eigen::Vector3d> hostUterus(const TriangleMesh& body,
  const std::vector<std::uint8_t>& roles,
  const TriangleMesh& uterus,
  const BulkSkin* bulk,
  double wall,
  const UterusHostingOptions& options,
  UterusHostingReport* report = nullptr,
  const ProgressCallback& progress = {},
  const std::vector<const TriangleMesh*>& bones = {});

/// How much the uterus (grown by `wall`) is wider than the body's trunk could become: at every
/// 10 mm level of the uterus, its left-right extent against the trunk's width there (found by
/// marching left and right from the uterus's middle through the body) times `widening`. Positive:
/// mm by which it does not fit at the worst level (`level`: its height, LPS z).
double lateralMisfit(const TriangleMesh& body,
  const TriangleMesh& uterus,
  double wall,
  double widening,
  double* level = nullptr,
  double* uterusWidth = nullptr,
  double* trunkWidth = nullptr);

/// Dihedral figures of a deformation of a closed mesh: the largest change of the angle between the
/// normals of two faces sharing an edge (degrees), and the sharpest fold after (the largest such
/// angle, degrees); over triangles of at least a tenth of the mean area and edges of at least a
/// third of the mean length (a mesher's slivers would dominate).
struct FoldFigures
{
  double largestDihedralChange = 0;
  double sharpestAfter = 0, sharpestBefore = 0;
  double largestStretch = 1, largestCompression = 1; ///< edge length ratios
};
FoldFigures foldFigures(const TriangleMesh& before,
  const std::vector<Eigen::Vector3d>& after,
  const std::vector<std::uint8_t>* mask = nullptr);

} // namespace gravida
