// `gravida embed`: places a utero-fetal unit (UFU) into a woman's body by the three landmarks of
// the seeds (femoral head centres, L3/L4 disc); a unit that does not fit (after about 14 weeks)
// makes the body deform to host it (UterusHosting.h). Checks that the unit lies inside the body and the pelvic
// region and does not cut the skeleton, and writes the placed meshes, their collision models, the
// transform (ITK), a report and a picture.
#pragma once

#include "Progress.h"
#include "UfuEmbedding.h"
#include "WomanBody.h"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

namespace gravida
{

struct EmbedJob
{
  /// Folder with one closed mesh per UFU tissue (`gravida reconstruct` output, or a phantom folder
  /// whose truth/ is used), named after the tissues. Maternal tissues in it are left out.
  std::filesystem::path ufuFolder;
  /// Default: landmarks.mrk.json in the UFU folder or its parent.
  std::optional<std::filesystem::path> ufuLandmarks;
  /// "default" (the built-in body) or a body mesh (OBJ, STL, PLY, VTP; units and axes detected).
  std::string body = "default";
  /// Required for a body mesh: its femoral heads and L3/L4 disc, in the mesh file's coordinates.
  std::optional<std::filesystem::path> bodyLandmarks;
  BodyParameters bodyParameters;
  double bodySpacing = 4.0;
  bool similarity = false; ///< scale the UFU too (7 degrees of freedom)
  bool render = true;      ///< embed.png (needs an X display: xvfb-run)
  int renderSize = 600;
  bool strict = false; ///< a failed placement check is an error (nothing written)
  std::optional<double> inclination; ///< degrees; empty: as the landmarks place the unit
  HostingMode deform = HostingMode::Auto;
  double defaultWall = 15;           ///< mm, for a unit without maternal tissue
  std::filesystem::path outputFolder;
};

/// Everything is computed and checked before the first file is written. Throws on bad input
/// (missing or open meshes, missing landmarks, degenerate landmarks, a body whose units cannot be
/// told) and, with `strict`, on a failed check.
void runEmbedJob(const EmbedJob& job, std::ostream& log, const ProgressCallback& progress = {});

} // namespace gravida
