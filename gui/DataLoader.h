// What a PATH of the workstation holds, read into scene objects through io/ (no Qt):
//   - a model folder (gravida embed and later stages): body.vtp, ufu/, skeleton/, collision/,
//     landmarks.mrk.json;
//   - a phantom folder (gravida phantom): labels.nii.gz with labels.txt, image.nii.gz,
//     landmarks.mrk.json, truth/<tissue>.vtp;
//   - a voxel model folder (gravida voxelize): the grid with labels.txt and the tissue properties
//     of tissues.csv per label, and the model folder of its report when that still exists;
//   - a reconstruct output folder (report.json and one mesh per tissue), with the label map it
//     was made from (report.json's "input") and the image beside that when they still exist;
//   - a folder of meshes; otherwise a folder is read as a DICOM series;
//   - single files: images and label maps (NIfTI, NRRD, .seg.nrrd, MetaImage), meshes (VTP, STL,
//     PLY, OBJ), landmarks (.mrk.json, .fcsv).
// An image file is a label map when it is a .seg.nrrd, its name says so (label, seg, mask), or
// it holds whole numbers that hold over most neighbouring voxels (intensityImageReason: at most
// 16 values, or at most 60 % of neighbours differing); otherwise an intensity image.
// Files are read in parallel.
#pragma once

#include "Progress.h"
#include "SceneObject.h"

#include <filesystem>
#include <optional>
#include <vector>

namespace gravida
{

struct LoadedData
{
  std::vector<SceneObjectPtr> objects;
  std::vector<std::string> notes; ///< what was guessed or left out, one sentence each
};

/// Reads every path. Throws IOError naming the file that cannot be read (nothing is returned then).
LoadedData loadPaths(const std::vector<std::filesystem::path>& paths,
  const ProgressCallback& progress = {});

/// One mesh object from a kernel mesh (for computed meshes: reconstruction, embedding).
SceneObjectPtr makeMeshObject(const std::string& name,
  MeshRole role,
  TriangleMesh mesh,
  const std::string& group,
  const LabelTable* table = nullptr);

/// What the status bar says after a voxel model's tissue name: "(Gabriel tissue: σ 0.5 S/m,
/// εr 60 at 64 MHz, 1050 kg/m³)".
std::string tissuePropertyDetail(const std::string& gabriel,
  double conductivity,
  double permittivity,
  double frequency,
  double density);

/// The label table that goes with a label map file (labelTableForMap: `given`, its own segments,
/// the table beside it, or the project's, then said in `missing`); labels missing from it get
/// generated names and colours.
LabelTable labelTableFor(const std::filesystem::path& labelFile,
  const LabelTable& embedded,
  const LabelMap& labels,
  std::string* missing = nullptr,
  const std::optional<std::filesystem::path>& given = std::nullopt);

} // namespace gravida
