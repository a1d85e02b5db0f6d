// Scene files in the workstation (docs/scene.md, docs/workstation.md). Opening a scene builds it
// with `gravida build`'s library call (runBuildJob) into a build folder of the user's cache, where
// the stages are cached (a scene opened again opens at once, a changed one reruns the stages after
// the change), sets the tools' controls from it, and opens what the build made: the unit (the
// phantom folder, or the segmentation's label map, image and landmarks) and the voxel model with
// its model folder (or the model alone). Saving writes the session as a scene: the unit opened,
// the tools' settings, and the fat tool's strokes and marks as files beside it.
#pragma once

#include "Progress.h"
#include "SceneFile.h"

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <vector>

namespace gravida
{
class MainWindow;

/// A `.json` file holding "gravida_scene" (landmark files, `.mrk.json`, are not scenes).
bool isSceneFile(const std::filesystem::path& path);

/// Where the workstation builds a scene: $XDG_CACHE_HOME/gravida/builds/STEM-HASH (HASH of the
/// scene's absolute path; ~/.cache when XDG_CACHE_HOME is not set), the stages' cache beside it.
std::filesystem::path sceneBuildFolder(const std::filesystem::path& scene);

/// Builds the scene (cached stages are not run again) and returns what to open. Throws as
/// runBuildJob; `rethrow` lets a cancellation through as it is.
std::vector<std::filesystem::path> buildSceneForViewing(const std::filesystem::path& scene,
  std::ostream& log,
  const ProgressCallback& progress = {},
  const std::function<bool(const std::exception&)>& rethrow = {});

/// The tools' controls set from a scene: reconstruction, body, posture and materials, voxel size
/// and frequency.
void applySceneToTools(MainWindow& window, const SceneDescription& scene);

/// The session as a scene for `file`: `opened` (the scene the session was opened from, if any)
/// with the tools' settings over it; else the unit from what is open (a phantom folder's
/// parameters, or the shown label map with a landmark set and the image). The fat tool's strokes
/// (and marks, when they are not the default lines or none) are written beside `file`
/// (STEM.strokes.json, STEM.marks.json). The result is checked as `gravida build` checks it;
/// throws SceneError (or std::invalid_argument: nothing open to make a unit of) otherwise.
nlohmann::json sessionScene(const MainWindow& window,
  const std::optional<SceneDescription>& opened,
  const std::filesystem::path& file);

/// sessionScene, written atomically.
void saveSessionScene(const MainWindow& window,
  const std::optional<SceneDescription>& opened,
  const std::filesystem::path& file);

} // namespace gravida
