#include "VoxelizeCommand.h"

#include "AtomicFile.h"
#include "DebyeFit.h"
#include "GprMaxIO.h"
#include "IOError.h"
#include "ImageIO.h"
#include "JsonReport.h"
#include "LabelTableIO.h"
#include "ModelFolder.h"
#include "SnapshotCommand.h"
#include "TissuePropertiesIO.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <set>
#include <sstream>

namespace gravida
{
namespace
{
std::string frequencyName(double f)
{
  std::ostringstream s;
  s << std::setprecision(12) << f;
  return s.str();
}

// The file a part of the model came from, for messages.
std::filesystem::path partFile(const std::filesystem::path& folder, const std::string& part)
{
  if (part.rfind("ufu/", 0) == 0)
  {
    return folder / "ufu" / (fileStemForTissue(part.substr(4)) + ".vtp");
  }
  if (part.rfind("skeleton/", 0) == 0)
  {
    return folder / "skeleton" / (fileStemForTissue(part.substr(9)) + ".vtp");
  }
  if (part.find(".vtp") != std::string::npos || part.find(".vtu") != std::string::npos)
  {
    return folder / part;
  }
  return folder;
}

void writeText(const std::filesystem::path& file, const std::string& text)
{
  writeAtomically(file,
    [&](const std::filesystem::path& tmp)
    {
      std::ofstream out(tmp);
      out << text;
      if (!out)
      {
        throw IOError(file, "cannot be written");
      }
    });
}
} // namespace

std::vector<double> checkVoxelizeJob(const VoxelizeJob& job)
{
  requireOutputFolder(job.outputFolder);
  if (!(job.options.spacing > 0) || !std::isfinite(job.options.spacing))
  {
    std::ostringstream s;
    s << job.options.spacing;
    throw std::invalid_argument("the voxel spacing must be positive and finite (got " + s.str() + " mm)");
  }
  std::vector<double> freqs = job.frequencies.empty() ? std::vector<double>{ 64e6 } : job.frequencies;
  for (double f : freqs)
  {
    if (!(f >= 10 && f <= 10e9))
    {
      throw std::invalid_argument("frequency " + frequencyName(f) +
        " Hz is outside 10 Hz - 10 GHz (Gabriel's model, as the voxel model uses it)");
    }
  }
  const std::set<std::string> knownFormats{ "nifti", "mha", "gprmax" };
  for (const auto& f : job.formats)
  {
    if (!knownFormats.count(f))
    {
      throw std::invalid_argument("unknown format '" + f + "' (nifti, mha, gprmax)");
    }
  }
  return freqs;
}

void runVoxelizeJob(const VoxelizeJob& job, std::ostream& log, const ProgressCallback& progress)
{
  checkVoxelizeJob(job);
  reportProgress(progress, 0.0, "reading the model");
  ModelFolderReadOptions read;
  read.requireUfu = false;
  read.readCollision = false;
  const WomanModel model = readModelFolder(job.modelFolder, read);
  const TissuePropertyTable& table = defaultTissueProperties();
  VoxelModel vm;
  try
  {
    vm = voxelizeModel(model, table, job.options,
      [&](double f, const std::string& s) { reportProgress(progress, 0.05 + 0.75 * f, s); });
  }
  catch (const VoxelizationInputError& e)
  {
    throw IOError(partFile(job.modelFolder, e.part()), e.what() + e.part().size() + 2);
  }
  writeVoxelModelFolder(job, model, vm, log,
    [&](double f, const std::string& s) { reportProgress(progress, 0.8 + 0.2 * f, s); });
}

void writeVoxelModelFolder(const VoxelizeJob& job, const WomanModel& model, const VoxelModel& vm,
  std::ostream& log, const ProgressCallback& progress)
{
  const std::vector<double> freqs = checkVoxelizeJob(job);
  auto wants = [&](const char* f)
  { return std::find(job.formats.begin(), job.formats.end(), f) != job.formats.end(); };
  const ImageGeometry& g = vm.labels.geometry;
  const double voxelMl = g.voxelVolume() / 1000.0;

  // Everything to write, computed first.
  reportProgress(progress, 0.0, "tissue properties");
  LabelTable present;
  for (const auto* t : vm.tissues)
  {
    if (const LabelEntry* e = defaultLabelTable().find(t->label))
    {
      present.set(*e);
    }
  }
  if (const LabelEntry* clear = defaultLabelTable().find(0))
  {
    present.set(*clear);
  }
  std::vector<std::string> csv;
  nlohmann::json tissuesJson = nlohmann::json::array();
  for (double f : freqs)
  {
    std::ostringstream s;
    s << "id,name,gabriel_tissue,conductivity_s_per_m,relative_permittivity,density_kg_per_m3,"
         "voxels,volume_ml,mass_g\n";
    s << std::setprecision(8);
    for (std::size_t i = 0; i < vm.tissues.size(); ++i)
    {
      const TissueProperty& t = *vm.tissues[i];
      const Dielectric d = t.dielectricAt(f);
      const double volume = double(vm.figures[i].voxels) * voxelMl;
      s << int(t.label) << "," << t.name << ",\"" << t.gabriel << "\"," << d.conductivity << ","
        << d.relativePermittivity << "," << t.density << "," << vm.figures[i].voxels << "," << volume
        << "," << volume * t.density * 1e-3 << "\n";
    }
    csv.push_back(s.str());
  }
  double totalMass = 0;
  for (std::size_t i = 0; i < vm.tissues.size(); ++i)
  {
    const TissueProperty& t = *vm.tissues[i];
    const VoxelTissueFigures& fig = vm.figures[i];
    nlohmann::json props = nlohmann::json::array();
    for (double f : freqs)
    {
      const Dielectric d = t.dielectricAt(f);
      props.push_back({ { "frequency_hz", f },
        { "conductivity_s_per_m", d.conductivity },
        { "relative_permittivity", d.relativePermittivity } });
    }
    const double volume = double(fig.voxels) * voxelMl;
    totalMass += volume * t.density * 1e-3;
    tissuesJson.push_back({ { "label", t.label },
      { "name", t.name },
      { "gabriel_tissue", t.gabriel },
      { "priority", t.priority },
      { "density_kg_per_m3", t.density },
      { "voxels", fig.voxels },
      { "volume_ml", volume },
      { "mass_g", volume * t.density * 1e-3 },
      { "mesh_volume_ml", fig.meshVolume / 1000.0 },
      { "inside_voxel_volume_ml", double(fig.insideVoxels) * voxelMl },
      { "taken_by_higher_priorities_ml", double(fig.unionVoxels - std::min(fig.unionVoxels, fig.voxels)) * voxelMl },
      { "overlap_of_its_own_meshes_ml", double(fig.insideVoxels - fig.unionVoxels) * voxelMl },
      { "volume_within_a_tenth_voxel_layer", fig.volumeAgrees },
      { "properties", props } });
  }
  std::vector<GprMaxMaterial> materials; // one per index used: the tissues with voxels
  nlohmann::json debyeJson = nlohmann::json::array();
  for (std::size_t i = 0; i < vm.tissues.size(); ++i)
  {
    const TissueProperty* t = vm.tissues[i];
    if (vm.figures[i].voxels == 0)
    {
      continue;
    }
    const Dielectric d = t->dielectricAt(freqs.front());
    materials.push_back({ std::uint8_t(t->label), t->name, d.relativePermittivity, d.conductivity, 1, 0, {} });
    if (job.debye)
    {
      DebyeFitOptions fo;
      fo.minFrequency = std::min(fo.minFrequency, *std::min_element(freqs.begin(), freqs.end()));
      fo.maxFrequency = std::max(fo.maxFrequency, *std::max_element(freqs.begin(), freqs.end()));
      // gprMax needs every relaxation time above its time step (the Courant limit of the grid).
      const auto& s = g.spacing;
      fo.minimumTau = 2 / (299792458.0 * std::sqrt(1e6 / (s[0] * s[0]) + 1e6 / (s[1] * s[1]) + 1e6 / (s[2] * s[2])));
      const DebyeModel m = fitDebye([&](double f) { return t->complexPermittivity(f); }, fo);
      materials.back().relativePermittivity = m.epsInfinity;
      materials.back().conductivity = m.conductivity;
      double worst = 0;
      for (double f : freqs)
      {
        const Dielectric cc = t->dielectricAt(f), db = dielectricOf(m.complexPermittivity(f), f);
        worst = std::max({ worst, std::abs(db.conductivity / cc.conductivity - 1),
          std::abs(db.relativePermittivity / cc.relativePermittivity - 1) });
      }
      nlohmann::json poles = nlohmann::json::array();
      for (const auto& pole : m.poles)
      {
        materials.back().debyePoles.emplace_back(pole.delta, pole.tau);
        poles.push_back({ { "delta", pole.delta }, { "tau_s", pole.tau } });
      }
      debyeJson.push_back({ { "tissue", t->name }, { "eps_infinity", m.epsInfinity },
        { "static_conductivity_s_per_m", m.conductivity }, { "poles", poles },
        { "band_hz", { fo.minFrequency, fo.maxFrequency } },
        { "largest_relative_error_at_the_frequencies", worst } });
    }
  }
  std::sort(materials.begin(), materials.end(),
    [](const GprMaxMaterial& a, const GprMaxMaterial& b) { return a.label < b.label; });
  // The slices through the unit's centre (the body's when there is none).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const TriangleMesh& focus = model.ufu.empty() ? model.body : model.ufu.front().mesh;
  for (const auto& p : focus.points)
  {
    centre += p / double(focus.points.size());
  }
  const Eigen::Vector3d ci = g.worldToIndex(centre);

  // Write.
  reportProgress(progress, 0.25, "writing");
  const auto& dir = job.outputFolder;
  std::filesystem::create_directories(dir);
  if (wants("nifti"))
  {
    writeLabelVolume(dir / "labels.nii.gz", vm.labels);
  }
  if (wants("mha"))
  {
    writeLabelVolume(dir / "labels.mha", vm.labels);
  }
  writeLabelTable(dir / "labels.txt", present, LabelTableFormat::ItkSnap);
  if (freqs.size() == 1)
  {
    writeText(dir / "tissues.csv", csv.front());
  }
  else
  {
    for (std::size_t i = 0; i < freqs.size(); ++i)
    {
      writeText(dir / ("tissues_" + frequencyName(freqs[i]) + "Hz.csv"), csv[i]);
    }
  }
  if (wants("gprmax"))
  {
    writeGprMaxModel(dir / "gprmax", vm.labels, materials, freqs.front());
  }
  if (job.pictures)
  {
    // The legend: every tissue of the grid, its properties at the first frequency.
    std::vector<std::pair<LabelValue, std::string>> legend;
    for (std::size_t i = 0; i < vm.tissues.size(); ++i)
    {
      if (vm.figures[i].voxels == 0)
      {
        continue;
      }
      const TissueProperty& t = *vm.tissues[i];
      const Dielectric d = t.dielectricAt(freqs.front());
      std::ostringstream s;
      // ASCII: VTK's embedded fonts have no Greek letters.
      s << std::setprecision(3) << t.name << " (" << t.gabriel << "): sigma " << d.conductivity
        << " S/m, eps_r " << d.relativePermittivity << " at " << freqs.front() / 1e6 << " MHz, "
        << std::fixed << std::setprecision(1) << double(vm.figures[i].voxels) * voxelMl << " mL";
      legend.emplace_back(t.label, s.str());
    }
    const std::pair<const char*, int> planes[] = { { "axial", int(std::lround(ci.z())) },
      { "coronal", int(std::lround(ci.y())) }, { "sagittal", int(std::lround(ci.x())) } };
    // The meshes the voxels were made from, cut on each slice's plane (through voxel centres).
    std::vector<const TriangleMesh*> meshes{ &model.body };
    for (const auto& parts : { &model.ufu, &model.skeleton })
    {
      for (const auto& m : *parts)
      {
        meshes.push_back(&m.mesh);
      }
    }
    const TriangleMesh fat = fatLayerSurface(model);
    meshes.push_back(&fat);
    for (const auto& [plane, index] : planes)
    {
      const int w = plane[0] == 'a' ? 2 : plane[0] == 'c' ? 1 : 0;
      std::vector<LineSegment> outlines;
      for (const TriangleMesh* m : meshes)
      {
        cutMeshWithPlane(*m, Eigen::Vector3d::Unit(w), g.origin[w] + index * g.spacing[w], outlines);
      }
      // Pixels of a millimetre at most: a coarse grid is drawn large enough to read.
      writeLabelSlicePng(vm.labels, present, plane, index, dir / (std::string(plane) + ".png"),
        std::min({ 1.0, g.spacing[0], g.spacing[1], g.spacing[2] }), legend, outlines);
    }
  }
  nlohmann::json doc;
  doc["generator"] = "gravida voxelize";
  doc["model"] = job.modelFolder.empty()
    ? std::string()
    : std::filesystem::absolute(job.modelFolder).lexically_normal().string();
  doc["spacing_mm"] = job.options.spacing;
  doc["grid"] = { { "size", g.size },
    { "origin_lps_mm", { g.origin.x(), g.origin.y(), g.origin.z() } },
    { "voxels", g.voxelCount() },
    { "bytes", voxelGridBytes(g) } };
  doc["frequencies_hz"] = freqs;
  doc["formats"] = job.formats;
  doc["priority_rule"] = "higher priority wins; equal priorities: the smaller mesh volume, then the "
                         "higher label";
  doc["inside_test"] = "non-zero winding number along voxel columns (exact, simulation of simplicity)";
  doc["tissues"] = tissuesJson;
  doc["total_mass_kg"] = totalMass / 1000.0;
  doc["seconds"] = vm.seconds;
  doc["gprmax"] = wants("gprmax") ? nlohmann::json{ { "geometry", "gprmax/model.h5" },
                                      { "materials", "gprmax/materials.txt" },
                                      { "input", "gprmax/model.in" },
                                      { "frequency_hz", freqs.front() },
                                      { "dispersion", job.debye ? nlohmann::json{ { "model", "multi-pole Debye (#add_dispersion_debye), fitted to Gabriel's Cole-Cole" }, { "materials", debyeJson } }
                                                                : nlohmann::json("none: each tissue's properties at that frequency") } }
                                  : nlohmann::json();
  doc["notes"] = vm.notes;
  doc["warnings"] = nlohmann::json::array();
  writeJsonReport(dir / "report.json", doc);
  reportProgress(progress, 1.0, "done");

  log << "voxelize: " << g.size[0] << " x " << g.size[1] << " x " << g.size[2] << " voxels of "
      << job.options.spacing << " mm, " << vm.tissues.size() << " tissues, "
      << std::setprecision(3) << vm.seconds << " s\n";
  for (std::size_t i = 0; i < vm.tissues.size(); ++i)
  {
    log << "  " << std::setw(3) << int(vm.tissues[i]->label) << "  " << std::left << std::setw(22)
        << vm.tissues[i]->name << std::right << std::setw(12) << vm.figures[i].voxels << " voxels "
        << std::setw(10) << std::setprecision(4) << double(vm.figures[i].voxels) * voxelMl << " mL\n";
  }
  for (const auto& n : vm.notes)
  {
    log << "  note: " << n << "\n";
  }
  log << "  wrote " << dir.string() << "\n";
}

} // namespace gravida
