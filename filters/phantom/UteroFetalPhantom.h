// An analytic utero-fetal unit: the embedded default data of Gravida, since real fetal MRI and
// ultrasound cannot ship. Every tissue is the zero set of a smooth implicit function, so the
// label map, the synthetic image and the exact ("truth") surfaces all come from one model.
//
// Sizes follow published growth standards (GrowthCurves.h): crown-rump length and mean sac
// diameter in the first trimester; BPD, HC, AC, FL and Hadlock's weight standard later; amniotic
// fluid volume (Brace & Wolf), placental thickness by week. The fetus is curled: a flexed head on a
// neck, a trunk of thorax, abdomen and pelvis around a curved spine, flexed arms and legs, in the
// chosen presentation. Free proportions are calibrated numerically so that the measured fetus
// meets the standards (AC by ray casting its cross-section, weight by volume integration, fluid
// volume by integration over the cavity).
//
// Frames: everything is evaluated in LPS millimetres of a supine mother whose femoral-head
// midpoint is the world origin; the three landmarks of the seeds are returned by landmarks().
#pragma once

#include "ImageVolume.h"
#include "ImplicitShapes.h"
#include "Landmarks.h"
#include "Progress.h"
#include "Tissue.h"
#include "TriangleMesh.h"

#include <string>
#include <vector>

namespace gravida
{

enum class Modality
{
  MRI,
  Ultrasound
};
enum class Presentation
{
  Cephalic,
  Breech,
  Transverse
};
enum class PlacentaSite
{
  Anterior,
  Posterior,
  Fundal
};

struct PhantomParameters
{
  double gestationalAgeWeeks = 32.0; ///< 8-40 WA
  Modality modality = Modality::MRI;
  Presentation presentation = Presentation::Cephalic;
  PlacentaSite placenta = PlacentaSite::Anterior;
  unsigned seed = 1;

  /// Throws std::invalid_argument naming the parameter when out of range.
  void validate() const;
};

/// The targets the phantom was built to, from the growth standards (mm, g, mL).
struct FetalBiometry
{
  double gestationalAgeWeeks = 0;
  double crownRumpLength = 0;
  double biparietalDiameter = 0;
  double occipitoFrontalDiameter = 0;
  double headCircumference = 0;
  double abdominalCircumference = 0;
  double femurLength = 0;
  double fetalWeight = 0;           ///< Hadlock 1991 standard (g), GA >= 14
  double amnioticFluidVolume = 0;   ///< Brace & Wolf (mL), MRI phantoms
  double meanSacDiameter = 0;       ///< Daya (mm), ultrasound phantoms
  double placentalThickness = 0;
  bool hadlock = false;             ///< BPD/HC/AC/FL from Hadlock (GA >= 14) or from CRL
};

/// Where the fetus is, for measuring it: all in LPS.
struct FetalFrame
{
  Eigen::Vector3d headCenter{ 0, 0, 0 };
  Eigen::Matrix3d headAxes = Eigen::Matrix3d::Identity(); ///< columns: left, face, vertex
  Eigen::Vector3d abdomenCenter{ 0, 0, 0 };
  Eigen::Matrix3d trunkAxes = Eigen::Matrix3d::Identity(); ///< columns: left, ventral, cranial
  Eigen::Vector3d crown{ 0, 0, 0 };
  Eigen::Vector3d rump{ 0, 0, 0 };
  Eigen::Vector3d hip[2], knee[2]; ///< femur ends: [0] right, [1] left
};

class UteroFetalPhantom
{
public:
  explicit UteroFetalPhantom(const PhantomParameters& parameters, const ProgressCallback& progress = {});
  ~UteroFetalPhantom();
  UteroFetalPhantom(UteroFetalPhantom&&) noexcept;

  const PhantomParameters& parameters() const { return Parameters; }
  const FetalBiometry& biometry() const { return Biometry; }
  /// Labelled tissues, highest priority first (a point belongs to the first that contains it).
  const std::vector<Tissue>& tissues() const { return Tissues; }

  /// The label at an LPS point.
  LabelValue labelAt(const Eigen::Vector3d& lps) const;
  /// Negative inside the region that carries this label (its exact boundary is the zero set).
  double regionFunction(Tissue tissue, const Eigen::Vector3d& lps) const;
  /// A box that holds the region of this tissue (empty box if it has none).
  Box3 regionBounds(Tissue tissue) const;
  /// The region's exact surface as a closed mesh (the truth of `gravida phantom`): its function
  /// contoured on a grid of 1 / 250 of its box's size (0.12-1.5 mm) and projected onto the zero
  /// set, no triangle crossing another (ImplicitMeshOptions::restoreCrossings); empty if the
  /// tissue has no region.
  TriangleMesh regionMesh(Tissue tissue, const ProgressCallback& progress = {}) const;

  /// The modality's acquisition grid: MRI 1 x 1 x 4 mm axial, ultrasound 0.6 mm isotropic.
  ImageGeometry acquisitionGeometry() const;
  /// Right and left femoral head centres and the L3/L4 disc centre (LPS).
  LandmarkSet landmarks() const;
  FetalFrame fetalFrame() const;
  /// The fetal envelope alone (negative inside the fetus, organs included).
  double fetalEnvelope(const Eigen::Vector3d& lps) const;
  Box3 fetusBounds() const;
  /// Centre of the placenta's fetal surface (on the amniotic sac) and the outward normal there.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> placentaInsertion() const;
  /// Measured while building: what the calibration reached (for the report).
  double calibratedAmnioticFluidMl() const { return CalibratedFluidMl; }
  double calibratedFetalVolumeMl() const { return CalibratedFetalVolumeMl; }

  struct Model; // the primitives; defined in the .cxx

private:
  double shape(Tissue tissue, const Eigen::Vector3d& p) const;

  PhantomParameters Parameters;
  FetalBiometry Biometry;
  std::vector<Tissue> Tissues;
  Model* M = nullptr;
  double CalibratedFluidMl = 0;
  double CalibratedFetalVolumeMl = 0;
};

std::string toString(Modality m);
std::string toString(Presentation p);
std::string toString(PlacentaSite s);

} // namespace gravida
