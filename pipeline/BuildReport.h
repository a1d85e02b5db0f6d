// The validation report of a build: OUT/report.html, one file that opens in any browser (its
// pictures inline as PNG data), for the clinician who validates a model. Made from what the stages
// wrote (their JSON reports and pictures), so it costs no more than reading them: the checks (a
// failed one in red at the top), the 3-D views and the voxel model's slices, the tissues' volumes
// and masses, the fetal biometry and estimated weight against the growth curves, the unit's
// position and presentation, the skin-to-uterus distance, the fat's thickness, the meshes'
// closure, the registration's residuals and the physics' convergence.
#pragma once

#include "SceneFile.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace gravida
{

struct ReportCheck
{
  std::string name;
  bool passed = true;
  std::string detail;
};

/// The checks of a build's folder (OUT or its stand-in), in the report's order.
std::vector<ReportCheck> buildChecks(const std::filesystem::path& folder, const SceneDescription& scene);

/// Writes folder/report.html from folder's stage folders; `build` is build.json's document.
void writeBuildReport(const std::filesystem::path& folder, const nlohmann::json& build,
  const SceneDescription& scene);

} // namespace gravida
