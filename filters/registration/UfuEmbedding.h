// The utero-fetal unit (UFU) placed into a woman's body by the three landmarks of the seeds
// (femoral head centres, L3/L4 disc; seed 000, section 3.2): rigidly at 8-14 weeks, when the
// abdomen does not change yet; a unit that does not fit makes the body deform to host it
// (UterusHosting.h, step 3b).
//
//   1. (optional) the body mesh's units and axes are detected and converted to LPS mm
//      (BodyFrameDetection.h), its landmarks with it;
//   2. the pelvis and lumbar skeleton is laid on the body's landmarks (PelvisSkeleton.h);
//   3. the UFU's landmarks (moving) are registered onto the body's (fixed), rigid or similarity
//      (LandmarkRegistration.h);
//   3b. a uterus without minimumWall of body in front of it: the body follows the maternal bulk's
//       skin (or encloses the uterus with defaultWall), or the unit is refused when it is wider
//       than the trunk;
//   4. the three representations (SceneComponent.h): the UFU is a rigid component whose rest pose
//      is the imaging frame; the registration becomes its pose and its mappings move the visual
//      meshes and the collision model (around the uterus: MeshGeometry.h) together. The body gets a
//      collision model (gaps between the thighs closed when needed) and a rigid behaviour in the
//      slot of the FFD lattice; the skeleton a collision model per bone;
//   5. checks by signed distances: every UFU vertex inside the body, the share of the uterus
//      inside the pelvic region (in the skeleton's canonical frame), no vertex of the uterus inside
//      a bone and no bone vertex inside the uterus.
//
// Inputs: the UFU as closed tissue meshes in its imaging frame (LPS mm) with its three landmarks;
// the body as a closed mesh (LPS mm, or in a file's units and axes with detectBodyFrame) with
// optional per-point regions and its three landmarks in the mesh's coordinates.
// Output: a WomanModel (body, placed UFU, skeleton, collision models, the body's landmarks and
// the transform in ITK's convention) and an EmbeddingReport with the figures of every step.
// Callers: `gravida embed` (pipeline/EmbedCommand.cxx) and the workstation.
#pragma once

#include "BodyFrameDetection.h"
#include "LandmarkRegistration.h"
#include "Progress.h"
#include "UterusHosting.h"
#include "WomanModel.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gravida
{
class WomanBody;

struct UfuEmbeddingInput
{
  /// One closed mesh per tissue (either orientation), named as the tissue table spells it.
  /// Maternal tissues (maternal tissue, maternal body, subcutaneous fat, maternal bone) are left
  /// out with a note.
  std::vector<NamedMesh> ufu;
  /// RightFemoralHead, LeftFemoralHead and L3L4Disc of the UFU, LPS mm (further ones ignored).
  LandmarkSet ufuLandmarks;
  /// The skin, closed. LPS mm unless detectBodyFrame.
  TriangleMesh body;
  /// Per-point regions of the body (BodyRegion values), or empty.
  std::vector<std::uint8_t> bodyRegions;
  /// The body's three landmarks, in the body mesh's coordinates.
  LandmarkSet bodyLandmarks;
  /// The body comes from elsewhere: detect its units and axes and convert it (and its landmarks)
  /// to LPS millimetres.
  bool detectBodyFrame = false;
  /// What the notes call the body ("victoria.obj"); empty: nothing.
  std::string bodyName;
  /// The highest the uterus may reach in the body (LPS z, mm, in the body's frame after any frame
  /// detection): the built-in body's bust level (setBuiltInBody); above it lie the rib cage, the
  /// lungs and the heart. Empty (a body mesh from elsewhere): no height limit.
  std::optional<double> highestUterus;
};

/// When the body is deformed to host the uterus (UterusHosting.h).
enum class HostingMode
{
  Auto,   ///< when the uterus lacks minimumWall of body in front of it anywhere
  Always, ///< follow the maternal bulk (or enclose the uterus) even when the unit fits
  Never   ///< rigid placement only (the first-trimester behaviour); a misfit is a warning
};
const char* toString(HostingMode m);

struct UfuEmbeddingOptions
{
  bool similarity = false;      ///< scale the UFU too (7 degrees of freedom)
  /// Degrees of the uterus's long axis from the body's vertical, fundus forward positive, in the
  /// sagittal plane; the unit is turned about the femoral-head axis to it. Empty: as the landmarks
  /// place it (the imaging posture's inclination).
  std::optional<double> inclinationDegrees;
  HostingMode hosting = HostingMode::Auto;
  /// mm of abdominal wall the checks ask for in front of the uterus (and that decides Auto).
  double minimumWall = 5;
  /// mm of wall the deformation gives a uterus without maternal tissue around it (the skin is
  /// pushed out to the uterus grown by this much where it lies closer).
  double defaultWall = 15;
  /// How much wider than the body's trunk at a level a deformed belly may become: a unit whose
  /// uterus (with minimumWall each side) is wider than widening x the trunk is refused. 1: the
  /// belly grows forward, the flanks hardly widen (docs/embedding.md).
  double widening = 1.0;
  UterusHostingOptions deformation;
  bool strict = false;          ///< a failed check throws instead of being a warning
  double skeletonSpacing = 1.5; ///< grid step of the bone meshes (mm, canonical frame)
  double poorFitRms = 10;       ///< mm: an RMS above this is a warning
};

struct BoneClearance
{
  std::string bone;
  double clearance = 0; ///< mm, smallest of both directions (negative: they intersect)
  std::size_t ufuPointsInsideBone = 0;
  std::size_t bonePointsInsideUfu = 0;
};

struct EmbeddingChecks
{
  bool insideBody = false;
  std::size_t ufuPointsOutsideBody = 0;
  double skinClearance = 0;        ///< mm, smallest depth of a UFU vertex under the skin
  double pelvicRegionFraction = 0; ///< of the uterus's vertices
  bool clearOfSkeleton = false;
  double skeletonClearance = 0; ///< mm
  std::vector<BoneClearance> bones;
};

/// The figures of one component's representations.
struct RepresentationFigures
{
  std::size_t visualTriangles = 0;
  std::size_t collisionTriangles = 0;
  double collisionExtraVolumeFraction = 0;
  double collisionGapsClosed = 0; ///< mm, the closing radius the collision model needed
  std::size_t collisionParts = 0; ///< partwise models (the skeleton's bones)
  std::string collisionTissue;    ///< the tissue the collision model encloses (the UFU's uterus)
  std::string behaviour;
};

/// The deformation that hosts the uterus and what it did to the body.
struct HostingFigures
{
  std::string mode;          ///< "none", "maternal bulk" or "uterus with the default wall"
  std::string reason;        ///< why it ran (or why not)
  UterusHostingReport field; ///< the skin's displacement field
  FoldFigures body;          ///< the whole body
  FoldFigures abdominalWall; ///< the navel region (AbdominalWall points of the built-in body)
  std::size_t selfIntersections = 0; ///< pairs of crossing triangles of the deformed body
  double misfit = 0;         ///< mm (negative: room to spare), lateralMisfit
  double misfitLevel = 0, uterusWidth = 0, trunkWidth = 0;
  /// The uterus's top and the highest it may reach (LPS z, mm; no limit: NaN), and by how much it
  /// rises above it (mm, negative: room to spare; NaN without a limit).
  double uterusTop = 0;
  double highestUterus = std::numeric_limits<double>::quiet_NaN();
  double heightMisfit = std::numeric_limits<double>::quiet_NaN();
};

/// The abdominal wall in front of the uterus: the distance from the uterus's anterior vertices
/// (outward normal forward) to the skin, and the same to the maternal bulk's skin (the wall the
/// image shows), mm.
struct WallFigures
{
  double skinMin = 0, skinMedian = 0;
  double imageMin = -1, imageMedian = -1; ///< -1: no maternal tissue in the segmentation
  std::size_t points = 0;
};

struct EmbeddingReport
{
  HostingFigures hosting;
  WallFigures wall;
  double inclinationDegrees = 0;       ///< of the uterus's long axis, as placed
  double inclinationFromLandmarks = 0; ///< before --inclination
  LandmarkRegistrationResult registration; ///< UFU (moving) onto body (fixed)
  std::optional<BodyFrame> bodyFrame;      ///< when detectBodyFrame
  EmbeddingChecks checks;
  RepresentationFigures ufu, body, skeleton;
  std::vector<std::string> notes;
  std::vector<std::string> warnings; ///< failed checks and missing collision models
};

/// Bad embedding input, with the part it is about so that a caller can name the file it read:
/// what() is a whole sentence ("the body is not closed (...)"), problem() the same without its
/// subject ("is not closed (...)").
class EmbeddingInputError : public std::invalid_argument
{
public:
  enum class Part
  {
    Ufu,       ///< the UFU as a whole
    UfuTissue, ///< one tissue mesh, named by tissue()
    Body
  };
  EmbeddingInputError(Part part, std::string tissue, const std::string& problem);
  Part part() const { return Which; }
  const std::string& tissue() const { return Tissue; }
  const std::string& problem() const { return Problem; }

private:
  Part Which;
  std::string Tissue, Problem;
};

/// Places the UFU into the body. Throws LandmarkRegistrationError (its role tells which landmark
/// set) when a landmark is missing or the three are degenerate; EmbeddingInputError when the UFU
/// is empty (or only maternal tissues), a UFU mesh is open, or the body is open or its units
/// cannot be told; std::runtime_error("placement check failed: ...") with `strict` when a check
/// fails. Fills `report` when given.
WomanModel embedUfu(const UfuEmbeddingInput& input,
  const UfuEmbeddingOptions& options = {},
  EmbeddingReport* report = nullptr,
  const ProgressCallback& progress = {});

/// Fills the body of `input` with the built-in woman's surface (grid step `spacing` mm), its
/// regions and its landmarks.
void setBuiltInBody(UfuEmbeddingInput& input,
  const WomanBody& body,
  double spacing = 4.0,
  const ProgressCallback& progress = {});

/// The tissues that belong to the mother, not to the utero-fetal unit.
bool isMaternalTissue(const std::string& name);
/// Of those, the ones that make the maternal bulk the body follows (maternal tissue, maternal body,
/// subcutaneous fat; not bone).
bool isMaternalBulkTissue(const std::string& name);

} // namespace gravida
