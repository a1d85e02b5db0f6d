// The model folder (../shared/DESIGN.md): the contract between the stages after reconstruction.
//
//   body.vtp                 the skin, LPS mm (point data: "region", further scalars)
//   ufu/<tissue>.vtp         one closed mesh per tissue, file stem = tissue name, '_' for ' '
//   skeleton/<bone>.vtp      the bones
//   collision/ufu.vtp, collision/body.vtp, collision/skeleton.vtp
//   fat/outer.vtp, fat/inner.vtp  the fat layer's surfaces (the fat stage)
//   fat/fat.vtu              its tetrahedra
//   landmarks.mrk.json       the body's landmarks
//   transform.tfm            the registration (ITK: body -> UFU)
//
// Stage reports (embed.json, report.json, ...) and pictures sit beside them; they are the stages'
// own business and not read here.
#pragma once

#include "WomanModel.h"

#include <filesystem>
#include <string>
#include <vector>

namespace gravida
{

struct ModelFolderReadOptions
{
  bool requireUfu = true;       ///< a folder without ufu/ meshes is refused
  bool requireSkeleton = false; ///< a folder without skeleton/ meshes is refused
  bool readCollision = true;
};

/// True when the folder looks like a model folder: body.vtp with ufu/, skeleton/, fat/ or
/// landmarks.mrk.json beside it.
bool isModelFolder(const std::filesystem::path& folder);

/// The folders Gravida's stages write.
enum class GravidaFolder
{
  None,           ///< none of these (a DICOM series, a folder of images)
  Build,          ///< gravida build: build.json (the model in model/, each stage's folder)
  Model,          ///< gravida embed, simulate, fat, body: isModelFolder
  VoxelModel,     ///< gravida voxelize: report.json by "gravida voxelize"
  Phantom,        ///< gravida phantom: labels.nii.gz or phantom.json
  Reconstruction, ///< gravida reconstruct: report.json, or meshes alone
};
/// Which of Gravida's folders `dir` is, by the file each stage leaves, in the order above; the
/// workstation opens each kind so and gravida info describes it so.
GravidaFolder gravidaFolderKind(const std::filesystem::path& dir);

/// Reads a model folder. Throws IOError naming the folder or the file when the folder is missing,
/// body.vtp is missing or not a closed surface, a required part is absent, a UFU mesh is open, or
/// a file cannot be read. Meshes of ufu/ and skeleton/ are read in file-name order.
WomanModel readModelFolder(const std::filesystem::path& folder,
  const ModelFolderReadOptions& options = {});

/// Writes every part the model holds (empty collision meshes and a missing transform are skipped),
/// each file atomically; creates the folder and its sub-folders. Throws IOError on a failed write.
void writeModelFolder(const std::filesystem::path& folder, const WomanModel& model);

/// The mesh files (.vtp, .stl, .ply, .obj) of a folder, in natural name order (label_2 before
/// label_10); none when it is no folder.
std::vector<std::filesystem::path> meshFilesIn(const std::filesystem::path& dir);

/// "amniotic_fluid" -> "amniotic fluid"
std::string tissueNameForFileStem(const std::string& stem);
/// "amniotic fluid" -> "amniotic_fluid" (spaces and slashes become underscores)
std::string fileStemForTissue(const std::string& name);

} // namespace gravida
