#include "FatLayer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gravida
{

FatLayerResult buildFatLayer(const TriangleMesh& skin,
  const std::vector<FatStroke>& strokes,
  const NoFatMarks& marks,
  const FatLayerOptions& options,
  const ProgressCallback& progress)
{
  options.volume.validate();
  options.settling.validate(); // given, it must be right, settled or not
  reportProgress(progress, 0.0, "sculpting");
  FatLayerResult r;
  FatSculpture sculpture(skin);
  // Every stroke point must lie on (or near) the skin: within the stroke's radius of a vertex.
  for (std::size_t s = 0; s < strokes.size(); ++s)
  {
    for (std::size_t i = 0; i < strokes[s].points.size(); ++i)
    {
      const double off = sculpture.distanceToSkin(strokes[s].points[i]);
      if (!(off <= strokes[s].radius))
      {
        throw FatStrokeError("strokes[" + std::to_string(s) + "].points[" + std::to_string(i) +
                             "] lies " + std::to_string(int(std::lround(off))) +
                             " mm from the skin, farther than the stroke's radius (" +
                             std::to_string(int(std::lround(strokes[s].radius))) + " mm)");
      }
    }
  }
  r.markedVertices = sculpture.markNoFat(marks, options.markReach);
  for (const auto& s : strokes)
  {
    sculpture.apply(s);
    r.applications += s.points.size();
  }
  r.inner = skin;
  r.outer = sculpture.sculpted();
  r.noFat = sculpture.noFat();
  reportProgress(progress, 0.2, "tetrahedralising the layer (TetGen)");
  r.volume = buildFatVolume(r.inner, r.outer, options.volume);
  // The outer skin is the layer's outer sheet (the same points, but where a no-fat line crosses
  // the layer: its bridge, FatVolume::bridgedPoints).
  for (std::size_t v = 0; v < r.outer.points.size(); ++v)
  {
    const int o = r.volume.outerNode.empty() ? -1 : r.volume.outerNode[v];
    if (o >= 0 && o != r.volume.innerNode[v])
    {
      r.outer.points[v] = r.volume.points[std::size_t(o)];
    }
  }
  if (options.carry)
  {
    reportProgress(progress, 0.35, "moving the layer with the body");
    options.carry(r.inner.points);
    options.carry(r.outer.points);
    options.carry(r.volume.points);
    const std::size_t inverted = measureFatVolume(r.volume);
    if (inverted > 0)
    {
      throw std::invalid_argument(std::to_string(inverted) +
                                  " fat tetrahedra turn inside out as the body deforms: the layer "
                                  "cannot follow this deformation");
    }
  }
  r.betweenVolume = volumeBetweenSkins(r.inner, r.outer);
  r.points = r.volume.points;
  if (r.volume.empty())
  {
    r.warnings.push_back("no fat: no skin vertex is thicker than " +
                         std::to_string(options.volume.minThickness) + " mm");
  }
  else if (options.settle)
  {
    r.settled = settleFatLayer(r.volume,
      r.noFat,
      options.settling,
      [&](double f, const std::string& step) { reportProgress(progress, 0.4 + 0.55 * f, step); });
    r.points = r.settled->points;
    for (std::size_t v = 0; v < skin.points.size(); ++v)
    {
      const int o = r.volume.outerNode[v];
      if (o >= 0 && o != r.volume.innerNode[v])
      {
        r.outer.points[v] = r.points[std::size_t(o)];
      }
    }
    if (!r.settled->settle.converged)
    {
      r.warnings.push_back("the fat layer did not settle within " +
                           std::to_string(r.settled->settle.steps) +
                           " steps (force residual " +
                           std::to_string(r.settled->settle.forceResidual) + ")");
    }
    if (r.settled->invertedTetrahedra > 0)
    {
      r.warnings.push_back(std::to_string(r.settled->invertedTetrahedra) +
                           " fat tetrahedra inverted under gravity");
    }
  }
  if (!r.volume.empty())
  {
    const double lost = r.betweenVolume - r.volume.tetrahedraVolume;
    if (std::abs(lost) > 0.01 * std::abs(r.betweenVolume))
    {
      r.warnings.push_back("the tetrahedra hold " + std::to_string(r.volume.tetrahedraVolume) +
                           " mm^3 of the " + std::to_string(r.betweenVolume) +
                           " mm^3 between the skins (more than 1 % apart)");
    }
  }
  r.thickness.resize(skin.points.size());
  for (std::size_t v = 0; v < skin.points.size(); ++v)
  {
    r.thickness[v] = (r.outer.points[v] - r.inner.points[v]).norm();
  }
  reportProgress(progress, 1.0, "done");
  return r;
}

} // namespace gravida
