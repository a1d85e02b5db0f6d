// Offscreen pictures of surface meshes (VTK, OpenGL through GLX: run under Xvfb on a headless
// machine). Used by `gravida render`, the README pictures and the image tests.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

class vtkPolyData;

namespace gravida
{

struct RenderItem
{
  RenderItem() = default;
  RenderItem(vtkPolyData* m, const std::array<double, 3>& c, double o = 1.0)
    : mesh(m)
    , color(c)
    , opacity(o)
  {
  }
  vtkPolyData* mesh = nullptr;
  std::array<double, 3> color{ { 0.8, 0.8, 0.8 } }; ///< 0..1
  double opacity = 1.0;
  /// Colour by this point-data array instead (empty: the solid colour): from `color` at
  /// scalarRange[0] to scalarColor at scalarRange[1] (clamped beyond).
  std::string scalars;
  std::array<double, 2> scalarRange{ { 0.0, 1.0 } };
  std::array<double, 3> scalarColor{ { 0.9, 0.6, 0.1 } };
};

struct RenderOptions
{
  int width = 800;
  int height = 800;
  /// Views side by side: "anterior" (coronal, looking from the front), "left" (sagittal, looking
  /// from the patient's left), "superior", "oblique".
  std::vector<std::string> views{ "anterior", "left" };
  std::array<double, 3> background{ { 1.0, 1.0, 1.0 } };
  /// Frame this box (xmin, xmax, ymin, ymax, zmin, zmax; LPS mm) instead of every mesh.
  std::optional<std::array<double, 6>> focus;
};

/// A tissue's colour (0..1) from the default label table by its name; light grey for a name it
/// does not know.
std::array<double, 3> tissueColour(const std::string& name);

/// Renders and writes a PNG (atomically). Throws on an empty scene or a failed render.
void renderMeshesToPng(const std::vector<RenderItem>& items,
  const RenderOptions& options,
  const std::filesystem::path& output);

/// Several scenes side by side (before and after), each in every view of the options, framed the
/// same way.
void renderPanelsToPng(const std::vector<std::vector<RenderItem>>& panels,
  const RenderOptions& options,
  const std::filesystem::path& output);

} // namespace gravida
