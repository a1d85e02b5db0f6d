// gprMax (the open-source FDTD code, gprmax.com) geometry: a labelled grid as the HDF5 file that
// #geometry_objects_read takes (one int16 dataset /data of shape (nx, ny, nz) in C order, -1 for
// the cells gprMax keeps as its own background, the root attribute dx_dy_dz in metres), the
// materials file beside it (one "#material: eps_r sigma mu_r sigma* name" line per index, in index
// order), and a minimal runnable input file.
#pragma once

#include "ImageVolume.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gravida
{

struct GprMaxMaterial
{
  std::uint8_t label = 0; ///< the voxel label this index stands for
  std::string name;       ///< no spaces, ':' or braces (they are replaced)
  double relativePermittivity = 1;
  double conductivity = 0; ///< S/m
  double relativePermeability = 1;
  double magneticLoss = 0; ///< Ohm/m
  /// Debye poles (delta e_r, relaxation time s) for #add_dispersion_debye; then
  /// relativePermittivity is e_inf and conductivity the static one. Empty: a constant medium.
  std::vector<std::pair<double, double>> debyePoles;
};

/// Writes folder/model.h5, folder/materials.txt and folder/model.in (creating the folder). Labels
/// not among the materials (0, air) become -1. The grid's x, y, z are gprMax's. `frequency` is only
/// named in the input's title. Throws IOError on a failed write, a label of the grid without a
/// material, more than 32767 materials, or a Debye relaxation time not above the grid's Courant
/// time step (gprMax requires it).
void writeGprMaxModel(const std::filesystem::path& folder, const ImageVolume<std::uint8_t>& labels,
  const std::vector<GprMaxMaterial>& materials, double frequency);

/// Reads a gprMax HDF5 geometry back: the data (x fastest, as Gravida's grids) and dx_dy_dz (m).
/// Throws IOError naming the file.
ImageVolume<std::int16_t> readGprMaxGeometry(const std::filesystem::path& file, Eigen::Vector3d* dxdydz = nullptr);

/// "uterine wall" -> "uterine_wall" (and ':', '{', '}' removed): a gprMax material name.
std::string gprMaxName(const std::string& name);

} // namespace gravida
