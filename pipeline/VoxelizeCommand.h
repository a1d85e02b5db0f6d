// `gravida voxelize`: a model folder into the labelled grid FDTD codes take, with its tissue
// properties at the frequencies asked (filters/voxelization/ModelVoxelization.h): NIfTI and
// MetaImage label maps, the ITK-SNAP label table, tissues.csv, gprMax's geometry, slice pictures
// and report.json.
#pragma once

#include "ModelVoxelization.h"
#include "WomanModel.h"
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

/// The job's checks (output folder, spacing, frequencies, formats; std::invalid_argument or
/// IOError): its frequencies, 64 MHz when it names none.
std::vector<double> checkVoxelizeJob(const VoxelizeJob& job);

/// Writes `vm`, the voxel model of `model` (voxelizeModel with job.options), into
/// job.outputFolder as runVoxelizeJob does (the formats, tissue tables, pictures, report.json);
/// job.modelFolder is recorded as the folder the model came from (empty: none, as the
/// workstation's model computed in memory). The workstation's "Save voxel model" calls it.
void writeVoxelModelFolder(const VoxelizeJob& job, const WomanModel& model, const VoxelModel& vm,
  std::ostream& log, const ProgressCallback& progress = {});

} // namespace gravida
