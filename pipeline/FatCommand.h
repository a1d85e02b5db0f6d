// `gravida fat`: sculpts the fat layer on a model's skin and gives it volume and mechanics (seed
// 000 sections 3.3-3.4; filters/fat/FatLayer.h). Reads a model folder (what gravida embed or
// gravida simulate writes), a strokes file and no-fat marks (a file, the built-in body's default
// lines, or none), and writes a model folder of the same layout: body.vtp the outer skin with
// point data fat_thickness_mm, fat/inner.vtp, fat/outer.vtp (the body's points in its order),
// fat/fat.vtu (the tetrahedra), fat.png and report.json (+ fat.json).
#pragma once

#include "FatLayer.h"
#include "PostureSimulation.h"
#include "Progress.h"

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

namespace gravida
{

struct FatJob
{
  std::filesystem::path modelFolder;
  std::filesystem::path strokes;
  /// The strokes were drawn on the built-in body at rest (gravida body's skin): each point is
  /// carried onto the model's skin as the rest skin's nearest vertex moved (the hosting of a large
  /// uterus, the standing posture), as the default no-fat lines are.
  bool strokesOnRestBody = false;
  /// A marks file, "default" (the built-in body's lines), "none", or empty: "default" when the
  /// model's body is the built-in one, else "none".
  std::string noFat;
  /// Gravity's posture; empty: the model's own (standing after gravida simulate, else supine).
  /// Standing on a lying model stands it up first (the posture simulation), the fat with it.
  std::optional<Posture> posture;
  FatLayerOptions options; ///< options.settle: --settle
  /// The posture simulation's options, when a lying model is stood up (--posture standing on an
  /// embed output).
  PostureOptions postureOptions;
  bool render = true;      ///< fat.png (needs an X display)
  int renderSize = 600;
  std::filesystem::path outputFolder;
};

/// Everything is read and computed before the first file is written. Throws IOError naming the
/// folder or file for bad input (a stroke far from the skin names the strokes file),
/// std::invalid_argument for bad parameters, SimulationDiverged.
void runFatJob(const FatJob& job, std::ostream& log, const ProgressCallback& progress = {});

} // namespace gravida
