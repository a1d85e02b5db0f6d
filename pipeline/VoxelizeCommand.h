// `gravida voxelize`: a model folder into the labelled grid FDTD codes take, with its tissue
// properties at the frequencies asked (filters/voxelization/ModelVoxelization.h): NIfTI and
// MetaImage label maps, the ITK-SNAP label table, tissues.csv, gprMax's geometry, slice pictures
// and report.json.
#pragma once

#include "ModelVoxelization.h"
#include "Progress.h"

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace gravida
{

struct VoxelizeJob
{
  std::filesystem::path modelFolder;
  ModelVoxelizationOptions options;
  std::vector<double> frequencies;                         ///< Hz; empty: 64 MHz
  std::vector<std::string> formats{ "nifti", "mha", "gprmax" };
  bool pictures = true;
  /// gprMax materials as multi-pole Debye media fitted to the Cole-Cole model over a band holding
  /// 50 MHz - 3 GHz and every frequency asked (#add_dispersion_debye); false: constant properties at
  /// the first frequency.
  bool debye = false;
  std::filesystem::path outputFolder;
};

/// Everything is computed before the first file is written. Throws IOError naming the folder or
/// the mesh file for bad input, std::invalid_argument for bad options.
void runVoxelizeJob(const VoxelizeJob& job, std::ostream& log, const ProgressCallback& progress = {});

} // namespace gravida
