// The scene file: everything one model is built from, in one versioned JSON document
// (docs/scene.md): the unit (a phantom's parameters, or a segmentation with its label table and
// landmarks), the reconstruction, the body, the embedding, the posture and materials, the fat
// layer, the voxel model and the frequencies, the outputs. Read, checked key by key (an error names
// the file, the key and the problem), with `--set key.path=value` overrides applied first; paths
// are relative to the scene file. `gravida build` runs it (BuildCommand.h); the workstation saves
// and opens it.
#pragma once

#include "FatLayer.h"
#include "PostureSimulation.h"
#include "TissueReconstruction.h"
#include "UfuEmbedding.h"
#include "UteroFetalPhantom.h"
#include "WomanBody.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gravida
{

/// The version this program writes and reads ("gravida_scene": 1).
constexpr int SceneFormatVersion = 1;

/// A scene that cannot be used: "FILE: KEY: problem".
class SceneError : public std::invalid_argument
{
public:
  SceneError(const std::filesystem::path& file, const std::string& key, const std::string& problem);
  const std::string& key() const { return Key; }

private:
  std::string Key;
};

struct SceneSegmentation
{
  std::filesystem::path labels;
  std::optional<std::filesystem::path> labelTable;
  std::filesystem::path landmarks;
  std::optional<std::filesystem::path> image; ///< shown by the workstation, not used by the build
};

struct SceneFat
{
  std::filesystem::path strokes;
  std::string noFat = "default"; ///< "default", "none" or a marks file (absolute after reading)
  /// "rest": the strokes were drawn on the built-in body at rest and are carried onto the model's
  /// skin; "model": on the model's skin as it is.
  std::string drawnOn = "rest";
  FatLayerOptions options;       ///< options.settle, the settling material, TetGen's bounds
};

struct SceneVoxels
{
  double spacing = 2; ///< mm
  std::vector<std::string> formats{ "nifti", "mha", "gprmax" };
  bool debye = false;
  bool checkSelfIntersections = true;
};

struct SceneDescription
{
  std::filesystem::path file; ///< the scene file (absolute)
  /// The document as used: after the overrides, with every default filled in (what build.json
  /// records and the cache keys are made of).
  nlohmann::json document;
  std::string name;

  std::optional<PhantomParameters> phantom;
  std::optional<SceneSegmentation> segmentation;

  /// "truth" (a phantom's exact surfaces, no reconstruction) or a reconstruction method.
  std::string reconstructionMethod = "mls";
  ReconstructionOptions reconstruction;

  /// "builtin" or a body mesh file (absolute).
  std::string body = "builtin";
  BodyParameters bodyParameters;
  std::optional<std::filesystem::path> bodyLandmarks;
  double bodySpacing = 4;

  bool similarity = false;
  HostingMode deform = HostingMode::Auto;
  double wall = 15;
  std::optional<double> inclination;

  PostureOptions posture; ///< posture.posture: supine (no physics) or standing

  std::optional<SceneFat> fat;
  std::optional<SceneVoxels> voxels;
  std::vector<double> frequencies{ 64e6 };
  bool pictures = true;
  bool checks = true; ///< the check stage (the model's mesh checks, the unit close up)
};

/// Sets one value of a scene document by its dotted key ("voxels.spacing_mm=1"); the value is read
/// as JSON when it is JSON (numbers, true, null, [..], {..}) and as a string otherwise. Throws
/// SceneError (naming `file`) for a malformed setting or a key that goes through a non-object.
void applySceneSetting(nlohmann::json& document, const std::string& setting,
  const std::filesystem::path& file = "--set");

/// The scene's file names (segmentation, body mesh and landmarks, strokes, marks): each relative
/// one, taken relative to `from`, made relative to `to` (absolute when `to` is empty). For scenes
/// written elsewhere than their source (gravida cohort).
void rebaseScenePaths(nlohmann::json& document, const std::filesystem::path& from,
  const std::filesystem::path& to);

/// Checks a scene document key by key and fills in the defaults. Throws SceneError naming the
/// key: unknown keys (with the known ones), wrong types, values out of range, files that do not
/// exist, a unit that is neither or both of phantom and segmentation, a newer format version.
SceneDescription parseScene(const nlohmann::json& document, const std::filesystem::path& file);

/// Reads a scene file, applies the settings in order, and parses it. Throws SceneError (a file
/// that cannot be read or is not JSON: the key is empty).
SceneDescription readScene(const std::filesystem::path& file,
  const std::vector<std::string>& settings = {});

} // namespace gravida
