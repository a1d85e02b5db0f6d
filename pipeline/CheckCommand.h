// `gravida check MODEL -o OUT`: the mesh checks of a model folder, for the validation report (the
// build's check stage runs it on the last model): every mesh (body, each tissue of the unit, each
// bone, the fat layer's tetrahedra) closed, manifold and not crossing itself (CGAL's
// Polygon_mesh_processing::self_intersections), no tissue of the unit inside another, no bone in
// the unit or in the fat, no fat in the unit, and every part inside the body; and a picture of the
// unit close up (front and side, the body and the uterine wall translucent). Writes OUT/checks.json
// and OUT/unit.png. A folder of meshes without a body (gravida reconstruct's, meshes from another
// tool) is checked the same way, its meshes as the unit's tissues: each closed, manifold, not
// crossing itself, and none inside another.
#pragma once

#include "Progress.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iosfwd>

namespace gravida
{

struct CheckJob
{
  std::filesystem::path modelFolder;
  std::filesystem::path outputFolder;
  bool render = true;       ///< unit.png (needs an X display)
  int renderSize = 600;
  double tolerance = 1e-3;  ///< mm a vertex may lie on the wrong side of another mesh
};

/// Reads the model, checks it, writes OUT/checks.json (and unit.png); returns checks.json's
/// document ("passed": every check passed). Throws IOError naming the folder or file for bad
/// input (a missing or unreadable model, an open tissue mesh); nothing is written before every
/// check is done, and a picture that cannot be drawn is a warning in checks.json.
nlohmann::json runCheckJob(const CheckJob& job, std::ostream& log, const ProgressCallback& progress = {});

} // namespace gravida
