// The `gravida` command line: one subcommand per job. It only composes library calls.
#include "BodyCommand.h"
#include "BuildCommand.h"
#include "CheckCommand.h"
#include "CohortCommand.h"
#include "ContentHash.h"
#include "ConvertCommand.h"
#include "DielectricCommand.h"
#include "EmbedCommand.h"
#include "FatCommand.h"
#include "InfoCommand.h"
#include "PhantomCommand.h"
#include "ReconstructCommand.h"
#include "RegisterCommand.h"
#include "SimulateCommand.h"
#include "SnapshotCommand.h"
#include "VoxelizeCommand.h"
#include "LabelTableIO.h"
#include "MeshIO.h"
#include "MeshRender.h"

#include "TerminalProgress.h"
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPolyData.h>

#include <CLI/CLI.hpp>

#include <iostream>
#include <map>
#include <sstream>

namespace
{
// VTK prints some parser errors straight to the terminal, with colour codes, besides reporting
// them to the reader (where io/ turns them into one clear sentence). Keep only the sentence.
class QuietOutputWindow : public vtkOutputWindow
{
public:
  static QuietOutputWindow* New();
  vtkTypeMacro(QuietOutputWindow, vtkOutputWindow) void DisplayText(const char* text) override
  {
    if (std::getenv("GRAVIDA_VTK_MESSAGES"))
    {
      std::cerr << text;
    }
  }
};
vtkStandardNewMacro(QuietOutputWindow)
} // namespace

int main(int argc, char** argv)
{
  vtkNew<QuietOutputWindow> quietWindow;
  vtkOutputWindow::SetInstance(quietWindow);
  if (!std::getenv("GRAVIDA_VTK_MESSAGES"))
  {
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  CLI::App app{ "Gravida: computational models of pregnant women for electromagnetic dosimetry" };
  app.require_subcommand(1);
  app.set_version_flag("--version", [] { return gravida::programIdentity(); });
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "No progress bar");

  // info
  auto* info =
    app.add_subcommand("info", "Describe an image, label map, mesh, landmark file or label table");
  std::string infoFile, infoLabels;
  info->add_option("FILE", infoFile, "The file (or DICOM folder)")->required();
  info->add_option("--labels", infoLabels, "Label table naming the labels of an image");

  // convert
  auto* convert = app.add_subcommand(
    "convert", "Convert between formats of one kind (image, mesh, landmarks, label table)");
  std::string convIn, convOut, convTable;
  convert->add_option("INPUT", convIn, "Input file (or DICOM folder)")->required();
  convert->add_option("OUTPUT", convOut, "Output file; a name without extension is a DICOM folder")
    ->required();
  convert->add_option(
    "--labels", convTable, "Label table for the segment names of a .seg.nrrd output");

  // phantom
  auto* phantom = app.add_subcommand(
    "phantom", "Write a synthetic utero-fetal unit (label map, image, landmarks, exact surfaces)");
  gravida::PhantomJob job;
  std::string modality = "mri", presentation = "cephalic", placenta = "anterior", out;
  bool noTruth = false;
  phantom
    ->add_option(
      "--ga", job.parameters.gestationalAgeWeeks, "Gestational age, weeks of amenorrhea (8-40)")
    ->required()
    ->check(CLI::Range(8.0, 40.0));
  phantom->add_option("--modality", modality, "mri (1x1x4 mm SSFP) or us (0.6 mm 3-D ultrasound)")
    ->check(CLI::IsMember({ "mri", "us" }));
  phantom->add_option("--presentation", presentation, "cephalic, breech or transverse")
    ->check(CLI::IsMember({ "cephalic", "breech", "transverse" }));
  phantom->add_option("--placenta", placenta, "anterior, posterior or fundal")
    ->check(CLI::IsMember({ "anterior", "posterior", "fundal" }));
  phantom->add_option(
    "--seed", job.parameters.seed, "Random seed: fetal position and noise (default 1)");
  phantom->add_flag("--no-truth", noTruth, "Skip the exact surface meshes");
  phantom->add_option("-o,--output", out, "Output folder")->required();

  // body
  auto* bodyCmd = app.add_subcommand("body",
    "Write the built-in woman body, her pelvis and lumbar skeleton and the three landmarks");
  gravida::BodyJob bj;
  double bodyBmi = 0;
  std::string bodyOut;
  bodyCmd
    ->add_option(
      "--stature", bj.parameters.stature, "Stature, mm (default 1670; other sizes scale with it)")
    ->check(CLI::Range(1000.0, 2000.0));
  bodyCmd
    ->add_option(
      "--bmi", bodyBmi, "Body mass index: widens or narrows the default girths (default 22)")
    ->check(CLI::Range(15.0, 45.0));
  auto* optBust = bodyCmd->add_option("--bust", bj.parameters.bust, "Bust circumference, mm");
  auto* optUnder =
    bodyCmd->add_option("--under-bust", bj.parameters.underBust, "Under-bust circumference, mm");
  auto* optWaist = bodyCmd->add_option("--waist", bj.parameters.waist, "Waist circumference, mm");
  auto* optHip = bodyCmd->add_option("--hip", bj.parameters.hip, "Hip (buttock) circumference, mm");
  auto* optThigh = bodyCmd->add_option("--thigh", bj.parameters.thigh, "Thigh circumference, mm");
  auto* optShoulder = bodyCmd->add_option(
    "--shoulder-breadth", bj.parameters.shoulderBreadth, "Biacromial breadth, mm");
  auto* optHipB = bodyCmd->add_option("--hip-breadth", bj.parameters.hipBreadth, "Hip breadth, mm");
  bodyCmd->add_option("--spacing", bj.spacing, "Grid step of the body surface, mm (default 4)")
    ->check(CLI::Range(0.5, 20.0));
  bodyCmd->add_option("--format", bj.format, "vtp, stl, ply or obj")
    ->check(CLI::IsMember({ "vtp", "stl", "ply", "obj" }));
  bodyCmd->add_option("-o,--output", bodyOut, "Output folder")->required();

  // embed
  auto* embed = app.add_subcommand("embed",
    "Place a utero-fetal unit into a body by the three landmarks; the body is deformed to host a "
    "uterus that does not fit (the maternal bulk's skin, or the uterus with --wall)");
  gravida::EmbedJob ej;
  std::string embedUfu, embedUfuLandmarks, embedBodyLandmarks, embedOut;
  bool embedNoRender = false;
  embed
    ->add_option(
      "--ufu", embedUfu, "Folder of UFU meshes (gravida reconstruct output, or a phantom folder)")
    ->required();
  embed->add_option("--ufu-landmarks",
    embedUfuLandmarks,
    "UFU landmarks (default: landmarks.mrk.json in the folder or its parent)");
  embed->add_option("--body",
    ej.body,
    "default (the built-in woman) or a body mesh: OBJ, STL, PLY, VTP (units and axes detected)");
  embed->add_option("--body-landmarks",
    embedBodyLandmarks,
    "Femoral heads and L3/L4 disc of a body mesh, in its file's coordinates");
  embed
    ->add_option(
      "--stature", ej.bodyParameters.stature, "Stature of the built-in body, mm (default 1670)")
    ->check(CLI::Range(1000.0, 2000.0));
  embed->add_flag("--similarity", ej.similarity, "Scale the UFU as well (7 degrees of freedom)");
  double embedInclination = 0;
  auto* inclinationOption = embed
    ->add_option("--inclination",
      embedInclination,
      "Degrees of the uterus's long axis from the body's vertical, fundus forward (default: as "
      "the landmarks place it)")
    ->check(CLI::Range(-60.0, 80.0));
  std::string embedDeform = "auto";
  embed
    ->add_option("--deform",
      embedDeform,
      "Deform the body to host the uterus: auto (when it does not fit), always, never")
    ->check(CLI::IsMember({ "auto", "always", "never" }));
  embed
    ->add_option("--wall",
      ej.defaultWall,
      "mm of abdominal wall given to a uterus without maternal tissue around it (default 15)")
    ->check(CLI::Range(5.0, 60.0));
  embed->add_flag(
    "--strict", ej.strict, "A failed placement check is an error (nothing is written)");
  embed->add_flag("--no-render", embedNoRender, "Skip embed.png");
  embed->add_option("-o,--output", embedOut, "Output folder")->required();

  // dielectric
  auto* dielectric = app.add_subcommand("dielectric",
    "Conductivity and relative permittivity of Gabriel's tissues at any frequency (10 Hz - 100 GHz)");
  gravida::DielectricJob dj;
  dielectric->add_option("NAME", dj.tissues, "Tissues: muscle, fat, blood, skin, bone, csf, ...");
  dielectric->add_option("--frequency", dj.frequencies,
    "Frequencies, Hz (default 50, 64e6, 128e6, 900e6, 2.45e9)");
  dielectric->add_flag("--json", dj.json, "A JSON list instead of the table");
  dielectric->add_flag("--list", dj.list, "The tissue names the table knows");

  // voxelize
  auto* voxelize = app.add_subcommand("voxelize",
    "A model folder into a labelled grid with tissue properties, for FDTD codes (NIfTI, MetaImage, "
    "gprMax)");
  gravida::VoxelizeJob vj;
  std::string voxModel, voxOut, voxFormats = "nifti,mha,gprmax";
  bool voxNoPictures = false;
  std::string voxDispersion = "none";
  voxelize->add_option("MODEL_DIR", voxModel, "Model folder (embed, simulate or fat output)")->required();
  voxelize->add_option("--spacing", vj.options.spacing, "Voxel size, mm (default 2)");
  voxelize->add_option("--frequency", vj.frequencies, "Frequencies of the tissue properties, Hz (default 64e6)");
  voxelize->add_option("--format", voxFormats, "nifti, mha, gprmax, comma separated (default all)");
  voxelize->add_flag("--no-self-intersection-check", [&](std::int64_t) { vj.options.checkSelfIntersections = false; },
    "Voxelise a mesh that crosses itself by its winding number instead of refusing it (and skip the check's seconds)");
  voxelize->add_flag("--no-pictures", voxNoPictures, "Skip the slice pictures");
  voxelize->add_option("--dispersion", voxDispersion,
    "gprMax materials: none (the properties at the first frequency, default) or debye (multi-pole Debye fits of the Cole-Cole model, 50 MHz - 3 GHz and the frequencies asked)")
    ->check(CLI::IsMember({ "none", "debye" }));
  voxelize->add_option("-o,--output", voxOut, "Output folder")->required();

  // check
  auto* check = app.add_subcommand("check",
    "The mesh checks of a model folder: each mesh closed, manifold, not crossing itself (CGAL), no "
    "tissue inside another, everything inside the body; exit status 2 when one fails");
  gravida::CheckJob cj;
  std::string checkModel, checkOut;
  bool checkNoPictures = false;
  check->add_option("MODEL_DIR", checkModel, "Model folder (embed, simulate or fat output), or a folder of meshes without a body (gravida reconstruct output): its tissues")->required();
  check->add_option("--tolerance", cj.tolerance, "mm a vertex may lie on the wrong side of another mesh (default 0.001)")
    ->check(CLI::Range(0.0, 10.0));
  check->add_flag("--no-pictures", checkNoPictures, "Skip unit.png, the unit close up");
  check->add_option("-o,--output", checkOut, "Output folder (checks.json, unit.png)")->required();

  // simulate
  auto* simulate = app.add_subcommand("simulate",
    "Stand a model up: the UFU turns about the femoral heads and pushes the abdominal wall "
    "(FFD lattice, corotational hexahedral FEM)");
  gravida::SimulateJob simJob;
  std::string simModel, simPosture = "standing", simBvh, simOut;
  bool simNoRender = false;
  simulate->add_option("MODEL_DIR", simModel, "Model folder (gravida embed output)")->required();
  simulate->add_option("--posture", simPosture, "standing (default) or supine")
    ->check(CLI::IsMember({ "standing", "supine" }));
  simulate->add_option("--angle", simJob.options.angleDegrees,
    "Rotation of the UFU about the femoral-head axis, degrees, fundus forward (default 35)");
  simulate->add_flag("--through-bone", [&](std::int64_t) { simJob.options.keepClearOfSkeleton = false; },
    "Turn by --angle even where the uterus enters the skeleton (default: turn less, as far as it stays clear)");
  simulate->add_option("--bvh", simBvh, "The UFU's motion as a BVH file instead of --angle");
  simulate->add_option("--young", simJob.options.material.youngModulus,
    "Young's modulus of the trunk, kPa (default 20)");
  simulate->add_option("--poisson", simJob.options.material.poissonRatio,
    "Poisson ratio of the trunk, in [0, 0.5) (default 0.45)");
  simulate->add_option("--cell", simJob.options.cellSize, "Lattice cell size, mm (default 20)");
  simulate->add_option("--time-step", simJob.options.solver.timeStep,
    "Time step, s (default 0.02)");
  simulate->add_option("--wall", simJob.options.wallThickness,
    "Least skin-to-UFU distance the contact keeps, mm (default 10, or what the model had)");
  simulate->add_option("--frames", simJob.options.frames,
    "Also write N frames of the motion (frames/, simulate.pvd)");
  simulate->add_flag("--no-render", simNoRender, "Skip simulate.png");
  simulate->add_option("-o,--output", simOut, "Output folder")->required();

  // fat
  auto* fat = app.add_subcommand("fat",
    "Sculpt a fat layer on a model's skin (Wendland brush strokes, no-fat marks), tetrahedralise "
    "it (TetGen) and, with --settle, let it settle under gravity (corotational tetrahedral FEM)");
  gravida::FatJob fatJob;
  std::string fatModel, fatStrokes, fatNoFat, fatPosture, fatOut;
  bool fatNoRender = false;
  fat->add_option("MODEL_DIR", fatModel, "Model folder (gravida embed or simulate output)")->required();
  fat->add_option("--strokes", fatStrokes, "Brush strokes, JSON (docs/fat.md)")->required();
  fat->add_option("--no-fat", fatNoFat,
    "No-fat marks: a JSON file, default (the built-in body's linea alba, inguinal and "
    "inframammary folds; the default for the built-in body) or none");
  fat->add_option("--posture", fatPosture,
    "Gravity's posture: standing (down is -z) or supine (down is +y); default: the model's own")
    ->check(CLI::IsMember({ "standing", "supine" }));
  fat->add_flag("--settle", fatJob.options.settle, "Let the layer settle under gravity");
  fat->add_flag("--strokes-on-rest-body", fatJob.strokesOnRestBody,
    "The strokes were drawn on the built-in body at rest (gravida body): carry them onto the "
    "model's skin as it moved (hosting a large uterus, standing), as the default no-fat lines are");
  fat->add_option("--young", fatJob.options.settling.material.youngModulus,
    "Young's modulus of fat, kPa (default 3.25, Samani et al. 2007)");
  fat->add_option("--poisson", fatJob.options.settling.material.poissonRatio,
    "Poisson ratio of fat, in [0, 0.5) (default 0.45)");
  fat->add_option("--max-tet-volume", fatJob.options.volume.maxVolume,
    "Largest tetrahedron, mm^3 (TetGen -a; default: the quality bound decides)");
  fat->add_option("--radius-edge", fatJob.options.volume.radiusEdgeRatio,
    "TetGen's radius-edge ratio bound, > 1 (default 2)");
  fat->add_flag("--no-render", fatNoRender, "Skip fat.png");
  fat->add_option("-o,--output", fatOut, "Output folder")->required();

  // build
  auto* buildCmd = app.add_subcommand("build",
    "Build a model from a scene file (docs/scene.md): every stage it asks for, in order, each kept "
    "in a cache so that a change reruns only the stages after it; OUT is replaced in one step");
  gravida::BuildJob buildJob;
  std::string buildScene, buildOut, buildCache;
  buildCmd->add_option("SCENE", buildScene, "Scene file (JSON)")->required();
  buildCmd->add_option("--set", buildJob.settings,
    "Override one value of the scene by its dotted key, e.g. voxels.spacing_mm=1 (repeatable)");
  buildCmd->add_flag("--dry-run", buildJob.dryRun,
    "Print the stages, one a line, with what would run and what is cached; build nothing");
  buildCmd->add_option("--cache", buildCache,
    "Cache folder of the stages' results (default: .gravida-cache beside OUT)");
  buildCmd->add_option("-o,--output", buildOut, "Output folder")->required();

  // cohort
  auto* cohortCmd = app.add_subcommand("cohort",
    "Expand a parameter grid over a base scene into one scene per variant, with a Snakefile that "
    "builds them all (snakemake --cores N, or a cluster profile; docs/cohort.md)");
  gravida::CohortJob cohortJob;
  std::string cohortSpec, cohortOut;
  cohortCmd->add_option("SPEC", cohortSpec, "Cohort spec (JSON)")->required();
  cohortCmd->add_option("-o,--output", cohortOut, "Output folder")->required();

  // reconstruct
  auto* recon = app.add_subcommand(
    "reconstruct", "Smooth closed meshes of every tissue of a label map (MLS point set surfaces)");
  gravida::ReconstructJob rj;
  std::string reconLabels, reconTable, reconMethod = "mls", reconFit = "sphere", reconOut;
  recon->add_option("LABELS", reconLabels, "Label map")->required();
  recon->add_option("--labels", reconTable, "Label table (names and colours)");
  recon->add_option("--only", rj.only, "Label values or names to reconstruct (default: all)");
  recon
    ->add_option("--method",
      reconMethod,
      "mls (Poisson for tissues with large holes), poisson (CGAL, every tissue on its own), "
      "mc (direct marching cubes) or slicer (3D Slicer's chain)")
    ->check(CLI::IsMember({ "mls", "poisson", "mc", "slicer" }));
  recon->add_option("--hole-threshold",
    rj.options.holeThreshold,
    "mls: tissues whose sampling has a hole wider than this (mm) are meshed by Poisson "
    "(default 2 x the support, at least 10; inf: never)");
  recon
    ->add_option("--fit",
      reconFit,
      "mls: the local fit, sphere (APSS, the default: keeps small curved tissues) or plane "
      "(the paper's planar MLS)")
    ->check(CLI::IsMember({ "sphere", "plane" }));
  recon->add_flag("--adaptive-support",
    rj.options.adaptiveSupport,
    "mls: shrink the support where a tissue is thinner than it (to 0.9 x the thickness, at "
    "least a voxel)");
  recon->add_option("--resolution", rj.options.resolution, "Marching grid, mm (default: the finest voxel spacing)");
  recon->add_option("--k", rj.options.neighbours, "Neighbours of the PCA normals (default from the spacing, 50-120)");
  recon->add_option("--support", rj.options.support, "MLS support h, mm (default 1.6 x the coarsest spacing, at least 2.5 x the finest)");
  recon->add_option("--outlier-threshold", rj.options.outlierThreshold, "Final Plane Fit Criterion bound, mm");
  recon->add_option("--outlier-iterations", rj.options.outlierIterations,
    "mls, poisson: Plane Fit Criterion passes (default 3, the paper's; 1, at the final bound "
    "at once, gave the same atlas figures, docs/reconstruction.md; 0 skips the outlier removal)");
  bool noNormalsAfterOutliers = false, noNormalsAfterSmoothing = false;
  recon->add_flag("--no-normals-after-outliers", noNormalsAfterOutliers,
    "mls, poisson: keep the raw samples' PCA normals through the outlier removal (faster)");
  recon->add_flag("--no-normals-after-smoothing", noNormalsAfterSmoothing,
    "mls, poisson: keep the normals of before the smoothing projection (faster)");
  recon->add_option("--format", rj.format, "vtp, stl, ply or obj")->check(CLI::IsMember({ "vtp", "stl", "ply", "obj" }));
  recon->add_option("-o,--output", reconOut, "Output folder")->required();

  // register
  auto* reg = app.add_subcommand("register",
    "Rigid (or similarity) registration of two landmark files: the transform that carries the "
    "moving landmarks onto the fixed ones, paired by label");
  gravida::RegisterJob regJob;
  std::string regFixed, regMoving, regOut, regReport;
  bool regSimilarity = false;
  reg->add_option("FIXED", regFixed, "Fixed landmarks (.mrk.json or .fcsv)")->required();
  reg->add_option("MOVING", regMoving, "Moving landmarks; every label must be in FIXED")
    ->required();
  reg->add_option("-o,--output", regOut, "ITK transform file (.tfm, .txt or .h5), fixed -> moving")
    ->required();
  reg->add_flag("--similarity", regSimilarity, "Also fit one uniform scale");
  reg->add_option("--report", regReport, "JSON report: both matrices, residuals, RMS");
  reg->footer(gravida::RegistrationFileConvention);

  // snapshot
  auto* snap =
    app.add_subcommand("snapshot", "Write a PNG of one slice of an image with a label map over it");
  gravida::SnapshotJob sj;
  std::string snapImage, snapLabels, snapTable, snapOut;
  snap->add_option("--image", snapImage, "Intensity image (grey)");
  snap->add_option("--labels", snapLabels, "Label map (coloured overlay)");
  snap->add_option("--label-table",
    snapTable,
    "Label table for the colours (default: the file's own, labels.txt or FILE.txt beside it, or Gravida's)");
  snap->add_option("--plane", sj.plane, "axial, coronal or sagittal")
    ->check(CLI::IsMember({ "axial", "coronal", "sagittal" }));
  snap->add_option("--index", sj.index, "Slice index (default: the middle)");
  snap->add_option("--opacity", sj.opacity, "Overlay opacity 0..1")->check(CLI::Range(0.0, 1.0));
  snap->add_option("-o,--output", snapOut, "PNG file")->required();

  // render
  auto* render = app.add_subcommand(
    "render", "Render surface meshes offscreen into a PNG (needs an X display: xvfb-run)");
  std::vector<std::string> renderMeshes, renderViews{ "anterior", "left" };
  std::string renderOut;
  double renderOpacity = 1.0;
  int renderSize = 700;
  render
    ->add_option("MESHES",
      renderMeshes,
      "Meshes; named like a tissue (amniotic_fluid.vtp), or like a label of the labels.txt beside them (gravida reconstruct keeps one), they take its colour")
    ->required();
  render->add_option("--views", renderViews, "anterior, left, right, superior, oblique");
  render->add_option("--opacity", renderOpacity, "Opacity of every mesh")
    ->check(CLI::Range(0.0, 1.0));
  render->add_option("--size", renderSize, "Pixels per view")->check(CLI::Range(64, 4096));
  render->add_option("-o,--output", renderOut, "PNG file")->required();

  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    return app.exit(e);
  }

  try
  {
    if (info->parsed())
    {
      std::optional<std::filesystem::path> table;
      if (!infoLabels.empty())
      {
        table = infoLabels;
      }
      // Printed only when the whole file was read: no half report before an error.
      std::ostringstream report;
      gravida::printFileInfo(infoFile, report, table);
      std::cout << report.str();
    }
    else if (bodyCmd->parsed())
    {
      // Girths given on the command line win over the ones derived from the stature and BMI.
      gravida::BodyParameters given = bj.parameters;
      bj.parameters = gravida::BodyParameters::forStature(given.stature, bodyBmi);
      const std::pair<CLI::Option*, double gravida::BodyParameters::*> explicitOptions[] = {
        { optBust, &gravida::BodyParameters::bust },
        { optUnder, &gravida::BodyParameters::underBust },
        { optWaist, &gravida::BodyParameters::waist },
        { optHip, &gravida::BodyParameters::hip },
        { optThigh, &gravida::BodyParameters::thigh },
        { optShoulder, &gravida::BodyParameters::shoulderBreadth },
        { optHipB, &gravida::BodyParameters::hipBreadth }
      };
      for (const auto& [opt, member] : explicitOptions)
      {
        if (opt->count() > 0)
        {
          bj.parameters.*member = given.*member;
        }
      }
      bj.outputFolder = bodyOut;
      gravida::TerminalProgress bar(quiet);
      gravida::runBodyJob(bj, std::cout, bar.callback("body"));
    }
    else if (embed->parsed())
    {
      ej.ufuFolder = embedUfu;
      if (!embedUfuLandmarks.empty())
        ej.ufuLandmarks = embedUfuLandmarks;
      if (!embedBodyLandmarks.empty())
        ej.bodyLandmarks = embedBodyLandmarks;
      if (ej.body == "default")
        ej.bodyParameters = gravida::BodyParameters::forStature(ej.bodyParameters.stature);
      ej.render = !embedNoRender;
      ej.outputFolder = embedOut;
      if (inclinationOption->count())
        ej.inclination = embedInclination;
      ej.deform = embedDeform == "always" ? gravida::HostingMode::Always
                  : embedDeform == "never"  ? gravida::HostingMode::Never
                                            : gravida::HostingMode::Auto;
      gravida::TerminalProgress bar(quiet);
      gravida::runEmbedJob(ej, std::cout, bar.callback("embed"));
    }
    else if (dielectric->parsed())
    {
      gravida::runDielectricJob(dj, std::cout);
    }
    else if (voxelize->parsed())
    {
      vj.modelFolder = voxModel;
      vj.outputFolder = voxOut;
      vj.pictures = !voxNoPictures;
      vj.debye = voxDispersion == "debye";
      vj.formats.clear();
      std::istringstream formats(voxFormats);
      for (std::string f; std::getline(formats, f, ',');)
      {
        vj.formats.push_back(f);
      }
      gravida::TerminalProgress bar(quiet);
      gravida::runVoxelizeJob(vj, std::cout, bar.callback("voxelize"));
    }
    else if (check->parsed())
    {
      cj.modelFolder = checkModel;
      cj.outputFolder = checkOut;
      cj.render = !checkNoPictures;
      gravida::TerminalProgress bar(quiet);
      const nlohmann::json doc = gravida::runCheckJob(cj, std::cout, bar.callback("check"));
      return doc.value("passed", false) ? 0 : 2;
    }
    else if (simulate->parsed())
    {
      simJob.modelFolder = simModel;
      simJob.options.posture =
        simPosture == "supine" ? gravida::Posture::Supine : gravida::Posture::Standing;
      if (!simBvh.empty())
        simJob.bvh = simBvh;
      simJob.render = !simNoRender;
      simJob.outputFolder = simOut;
      gravida::TerminalProgress bar(quiet);
      gravida::runSimulateJob(simJob, std::cout, bar.callback("simulate"));
    }
    else if (fat->parsed())
    {
      fatJob.modelFolder = fatModel;
      fatJob.strokes = fatStrokes;
      fatJob.noFat = fatNoFat;
      if (!fatPosture.empty())
        fatJob.posture =
          fatPosture == "supine" ? gravida::Posture::Supine : gravida::Posture::Standing;
      fatJob.render = !fatNoRender;
      fatJob.outputFolder = fatOut;
      gravida::TerminalProgress bar(quiet);
      gravida::runFatJob(fatJob, std::cout, bar.callback("fat"));
    }
    else if (buildCmd->parsed())
    {
      buildJob.scene = buildScene;
      buildJob.outputFolder = buildOut;
      if (!buildCache.empty())
        buildJob.cacheFolder = buildCache;
      gravida::TerminalProgress bar(quiet || buildJob.dryRun);
      buildJob.progress = [&bar](const std::string& stage) { return bar.callback(stage); };
      gravida::runBuildJob(buildJob, std::cout);
    }
    else if (cohortCmd->parsed())
    {
      cohortJob.spec = cohortSpec;
      cohortJob.outputFolder = cohortOut;
      gravida::runCohortJob(cohortJob, std::cout);
    }
    else if (recon->parsed())
    {
      rj.labels = reconLabels;
      if (!reconTable.empty())
        rj.labelTable = reconTable;
      rj.options.method = gravida::reconstructionMethod(reconMethod);
      rj.options.fit = gravida::mlsFit(reconFit);
      rj.options.normalsAfterOutliers = !noNormalsAfterOutliers;
      rj.options.normalsAfterSmoothing = !noNormalsAfterSmoothing;
      rj.outputFolder = reconOut;
      gravida::TerminalProgress bar(quiet);
      gravida::runReconstructJob(rj, std::cout, bar.callback("reconstruct"));
    }
    else if (reg->parsed())
    {
      regJob.fixed = regFixed;
      regJob.moving = regMoving;
      regJob.output = regOut;
      if (!regReport.empty())
        regJob.report = regReport;
      regJob.options.mode =
        regSimilarity ? gravida::RegistrationMode::Similarity : gravida::RegistrationMode::Rigid;
      gravida::runRegisterJob(regJob, std::cout);
    }
    else if (convert->parsed())
    {
      std::optional<std::filesystem::path> table;
      if (!convTable.empty())
        table = convTable;
      if (const std::string w = gravida::convertFile(convIn, convOut, table); !w.empty())
      {
        std::cerr << "warning: " << w << "\n";
      }
    }
    else if (render->parsed())
    {
      std::vector<vtkSmartPointer<vtkPolyData>> keep;
      std::vector<gravida::RenderItem> items;
      for (const auto& file : renderMeshes)
      {
        keep.push_back(gravida::readPolyData(file));
        gravida::RenderItem item;
        item.mesh = keep.back();
        if (const auto rgb = gravida::meshColour(file))
        {
          item.color = { (*rgb)[0] / 255.0, (*rgb)[1] / 255.0, (*rgb)[2] / 255.0 };
        }
        item.opacity = renderOpacity;
        items.push_back(item);
      }
      gravida::RenderOptions ro;
      ro.width = ro.height = renderSize;
      ro.views = renderViews;
      gravida::renderMeshesToPng(items, ro, renderOut);
    }
    else if (snap->parsed())
    {
      if (!snapImage.empty())
        sj.image = snapImage;
      if (!snapLabels.empty())
        sj.labels = snapLabels;
      if (!snapTable.empty())
        sj.labelTable = snapTable;
      sj.output = snapOut;
      gravida::runSnapshot(sj);
    }
    else if (phantom->parsed())
    {
      job.parameters.modality =
        modality == "us" ? gravida::Modality::Ultrasound : gravida::Modality::MRI;
      static const std::map<std::string, gravida::Presentation> pres = {
        { "cephalic", gravida::Presentation::Cephalic },
        { "breech", gravida::Presentation::Breech },
        { "transverse", gravida::Presentation::Transverse }
      };
      static const std::map<std::string, gravida::PlacentaSite> site = {
        { "anterior", gravida::PlacentaSite::Anterior },
        { "posterior", gravida::PlacentaSite::Posterior },
        { "fundal", gravida::PlacentaSite::Fundal }
      };
      job.parameters.presentation = pres.at(presentation);
      job.parameters.placenta = site.at(placenta);
      job.outputFolder = out;
      job.writeTruth = !noTruth;
      gravida::TerminalProgress bar(quiet);
      gravida::runPhantomJob(job, std::cout, bar.callback("phantom"));
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "gravida: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
