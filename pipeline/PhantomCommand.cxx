#include "PhantomCommand.h"

#include "AtomicFile.h"
#include "JsonReport.h"
#include "IOError.h"
#include "ImageIO.h"
#include "LabelTableIO.h"
#include "LandmarkIO.h"
#include "MeshIO.h"
#include "PhantomImaging.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>

namespace gravida
{

void runPhantomJob(const PhantomJob& job, std::ostream& log, const ProgressCallback& progress)
{
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto& table = defaultLabelTable();
  requireOutputFolder(job.outputFolder);

  auto stage = [&](double from, double to)
  {
    return [&progress, from, to](double f, const std::string& step)
    { reportProgress(progress, from + (to - from) * f, step); };
  };
  // 1. Compute everything in memory.
  UteroFetalPhantom phantom(job.parameters, stage(0.0, 0.15));
  const ImageGeometry grid = phantom.acquisitionGeometry();
  LabelMap labels = rasterizeLabels(phantom, grid, stage(0.15, 0.3));
  IntensityImage image;
  if (job.writeImage)
  {
    image = synthesizeImage(phantom, labels, stage(0.3, 0.55));
  }
  std::map<LabelValue, TriangleMesh> truth;
  const auto hist = labelHistogram(labels);
  if (job.writeTruth)
  {
    int done = 0;
    for (Tissue t : phantom.tissues())
    {
      TriangleMesh mesh = phantom.regionMesh(t,
        stage(0.55 + 0.4 * done / phantom.tissues().size(),
          0.55 + 0.4 * (done + 1) / phantom.tissues().size()));
      ++done;
      if (!mesh.empty())
      {
        truth[labelOf(t)] = std::move(mesh);
      }
    }
  }

  // 2. Write.
  reportProgress(progress, 0.96, "writing");
  std::filesystem::create_directories(job.outputFolder);
  const auto& dir = job.outputFolder;
  writeLabelMap(dir / "labels.nii.gz", labels);
  if (job.writeImage)
  {
    writeIntensityImage(dir / "image.nii.gz", image);
  }
  LabelTable present;
  present.set(*table.find(0));
  for (const auto& [value, count] : hist)
  {
    if (const LabelEntry* e = table.find(value))
    {
      present.set(*e);
    }
    (void)count;
  }
  writeLabelTable(dir / "labels.txt", present, LabelTableFormat::ItkSnap);
  writeLandmarks(dir / "landmarks.mrk.json", phantom.landmarks());
  if (job.writeTruth)
  {
    std::filesystem::create_directories(dir / "truth");
    for (const auto& [value, mesh] : truth)
    {
      writeMesh(dir / "truth" / (fileStemForTissue(table.nameOf(value)) + ".vtp"), mesh);
    }
  }
  const FetalBiometry& b = phantom.biometry();
  const PhantomParameters& p = phantom.parameters();
  nlohmann::json doc;
  doc["generator"] = "gravida phantom";
  doc["parameters"] = { { "gestational_age_weeks", p.gestationalAgeWeeks },
    { "modality", toString(p.modality) },
    { "presentation", toString(p.presentation) },
    { "placenta", toString(p.placenta) },
    { "seed", p.seed } };
  doc["biometry_targets_mm"] = { { "crown_rump_length", b.crownRumpLength },
    { "biparietal_diameter", b.biparietalDiameter },
    { "occipitofrontal_diameter", b.occipitoFrontalDiameter },
    { "head_circumference", b.headCircumference },
    { "abdominal_circumference", b.abdominalCircumference },
    { "femur_length", b.femurLength },
    { "placental_thickness", b.placentalThickness },
    { "mean_sac_diameter", b.meanSacDiameter } };
  doc["biometry_source"] = b.hadlock
                             ? "Hadlock 1984 (BPD, HC, AC, FL), Hadlock 1991 (weight)"
                             : "Robinson & Fleming 1975 (CRL), model proportions of the CRL";
  doc["fetal_weight_target_g"] = b.fetalWeight;
  doc["fetal_volume_ml"] = phantom.calibratedFetalVolumeMl();
  doc["amniotic_fluid_target_ml"] = b.amnioticFluidVolume;
  nlohmann::json tissues = nlohmann::json::array();
  for (const auto& [value, count] : hist)
  {
    if (value == 0)
      continue;
    tissues.push_back({ { "label", value },
      { "name", table.nameOf(value) },
      { "voxels", count },
      { "volume_ml", count * grid.voxelVolume() / 1000.0 } });
  }
  doc["tissues"] = tissues;
  doc["grid"] = { { "size", { grid.size[0], grid.size[1], grid.size[2] } },
    { "spacing_mm", { grid.spacing[0], grid.spacing[1], grid.spacing[2] } },
    { "origin_lps_mm", { grid.origin[0], grid.origin[1], grid.origin[2] } } };
  writeJsonReport(dir / "phantom.json", doc);
  reportProgress(progress, 1.0, "done");

  const double seconds = std::chrono::duration<double>(clock::now() - t0).count();
  log << "phantom: " << toString(p.modality) << " at " << p.gestationalAgeWeeks << " WA, "
      << toString(p.presentation) << ", placenta " << toString(p.placenta) << ", seed " << p.seed
      << "\n";
  log << "  grid " << grid.size[0] << " x " << grid.size[1] << " x " << grid.size[2]
      << " voxels of " << grid.spacing[0] << " x " << grid.spacing[1] << " x " << grid.spacing[2]
      << " mm\n";
  log << std::fixed << std::setprecision(1);
  if (b.hadlock)
  {
    log << "  BPD " << b.biparietalDiameter << " mm, HC " << b.headCircumference << " mm, AC "
        << b.abdominalCircumference << " mm, FL " << b.femurLength << " mm, weight "
        << b.fetalWeight << " g\n";
  }
  else
  {
    log << "  CRL " << b.crownRumpLength << " mm, mean sac diameter " << b.meanSacDiameter
        << " mm\n";
  }
  for (const auto& t : tissues)
  {
    log << "  " << std::setw(3) << t["label"].get<int>() << "  " << std::left << std::setw(22)
        << t["name"].get<std::string>() << std::right << std::setw(10)
        << t["volume_ml"].get<double>() << " mL\n";
  }
  log << "  wrote " << dir.string() << " in " << seconds << " s\n";
}

} // namespace gravida
