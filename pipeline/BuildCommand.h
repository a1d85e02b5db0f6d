// `gravida build SCENE.json -o OUT`: every stage a scene asks for, in order (docs/scene.md):
//
//   phantom -> reconstruct -> embed -> simulate (standing) -> fat -> voxelize
//
// each one the library call of its own command (runPhantomJob, runReconstructJob, ...). Each
// stage's result is kept in a cache folder under a key made of its options, its inputs' contents,
// the keys of the stages it reads and the program's identity: a stage whose key is in the cache is
// not run again, so changing a late parameter reruns only the stages after it. A stage writes into
// the cache under a temporary name renamed when it is done; OUT is put together beside itself
// (hard links into the cache) and swapped in at the end in one rename, so a build that is stopped
// (Ctrl-C, a kill, a stage that fails) leaves the previous OUT as it was and the next build resumes
// from the stages done. OUT holds a folder per stage, `model` (the last model folder), build.json
// and log.txt.
#pragma once

#include "Progress.h"
#include "SceneFile.h"

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace gravida
{

struct BuildJob
{
  std::filesystem::path scene;
  std::vector<std::string> settings; ///< --set KEY=VALUE, in order
  std::filesystem::path outputFolder;
  /// Where the stages' results are kept; default: `.gravida-cache` beside OUT (builds in one
  /// folder share it, as a cohort's do).
  std::optional<std::filesystem::path> cacheFolder;
  bool dryRun = false;
  /// A progress callback per stage (the terminal's bar); empty: none.
  std::function<ProgressCallback(const std::string& stage)> progress;
  /// Exceptions a stage throws that pass through as they are (the workstation's cancellation,
  /// thrown from its progress callback); the others are reported as the stage's failure.
  std::function<bool(const std::exception&)> rethrow;
};

struct BuildStage
{
  std::string name;   ///< phantom, reconstruct, embed, simulate, fat, voxelize
  std::string what;   ///< one line: what it makes
  std::string key;    ///< 16 hex digits
  std::string status; ///< "ran", "cached"; in a dry run "run" or "cached"
  double seconds = 0;
  std::filesystem::path cacheFolder;
};

struct BuildResult
{
  SceneDescription scene;
  std::vector<BuildStage> stages;
  std::filesystem::path cache;
  std::string model; ///< the stage whose folder is the final model
  double seconds = 0;
};

/// Runs (or, dry, plans) the build; `out` gets the terminal's text (what log.txt keeps). Throws
/// SceneError for a bad scene, std::runtime_error naming the stage for a stage that fails (OUT
/// untouched), IOError for an OUT that exists and is not a build's folder.
BuildResult runBuildJob(const BuildJob& job, std::ostream& out);

} // namespace gravida
