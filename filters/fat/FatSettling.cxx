#include "FatSettling.h"

#include "CorotationalTetrahedronFem.h"
#include "MechanicalSystem.h"

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace gravida
{

Eigen::Vector3d gravityInPosture(Posture posture)
{
  return posture == Posture::Standing ? Eigen::Vector3d(0, 0, -9810)
                                      : Eigen::Vector3d(0, 9810, 0);
}

ImplicitEulerOptions FatSettleOptions::defaultSolver()
{
  ImplicitEulerOptions o;
  o.maxCgIterations = 3000; // the rim's flat wedges make the system stiff in places
  o.cgTolerance = 1e-6;
  return o;
}

SettleOptions FatSettleOptions::defaultSettle()
{
  SettleOptions s;
  s.maxSteps = 60;
  s.forceTolerance = 1e-4;
  s.motionTolerance = 1e-3;
  return s;
}

void FatSettleOptions::validate() const
{
  try
  {
    material.validate();
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument(std::string("fat material: ") + e.what());
  }
  if (!(std::isfinite(density) && density > 0))
  {
    throw std::invalid_argument("fat material: the density must be positive and finite");
  }
  if (!gravity.allFinite())
  {
    throw std::invalid_argument("fat settling: gravity must be finite");
  }
  solver.validate();
}

Eigen::Vector3d layerCentroid(const std::vector<Eigen::Vector3d>& p,
  const std::vector<std::array<int, 4>>& tets)
{
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double volume = 0;
  for (const auto& t : tets)
  {
    const auto& a = p[std::size_t(t[0])];
    const auto& b = p[std::size_t(t[1])];
    const auto& c = p[std::size_t(t[2])];
    const auto& d = p[std::size_t(t[3])];
    const double v = std::abs(tetrahedronVolume(a, b, c, d));
    sum += v * (a + b + c + d) / 4;
    volume += v;
  }
  return volume > 0 ? Eigen::Vector3d(sum / volume) : Eigen::Vector3d::Zero();
}

FatSettleResult settleFatLayer(const FatVolume& layer,
  const std::vector<std::uint8_t>& noFat,
  const FatSettleOptions& options,
  const ProgressCallback& progress)
{
  options.validate();
  if (layer.empty())
  {
    throw std::invalid_argument("fat settling: the layer has no tetrahedra");
  }
  if (!noFat.empty() && noFat.size() != layer.outerNode.size())
  {
    throw std::invalid_argument("fat settling: " + std::to_string(noFat.size()) +
                                " no-fat flags for " + std::to_string(layer.outerNode.size()) +
                                " skin vertices");
  }
  const auto start = std::chrono::steady_clock::now();
  reportProgress(progress, 0.0, "building the fat layer's FEM");
  auto fem = std::make_shared<CorotationalTetrahedronFem>(
    layer.points, layer.tetrahedra, std::vector<ElasticMaterial>{ options.material });
  MechanicalSystem system(layer.points);
  std::vector<double> masses(layer.points.size(), 0);
  for (std::size_t e = 0; e < layer.tetrahedra.size(); ++e)
  {
    for (int n : layer.tetrahedra[e])
    {
      masses[std::size_t(n)] += options.density * fem->restVolume(e) / 4;
    }
  }
  system.setNodeMasses(masses);
  system.setGravity(options.gravity);
  system.addForceField(fem);
  FatSettleResult r;
  for (std::size_t i = 0; i < layer.points.size(); ++i)
  {
    if (layer.surface[i] == 1)
    {
      system.fixNode(i);
    }
  }
  for (std::size_t v = 0; v < noFat.size(); ++v)
  {
    if (noFat[v] && layer.outerNode[v] >= 0)
    {
      system.fixNode(std::size_t(layer.outerNode[v]));
    }
  }
  // A bridge under a thin vertex inside the layer holds like the skin it lies on (whether or not
  // a no-fat mark made it thin): a free node 0.1 mm over the skin would turn its tetrahedra over.
  for (std::size_t v = 0; v < layer.bridged.size(); ++v)
  {
    if (layer.bridged[v] && layer.outerNode[v] >= 0)
    {
      system.fixNode(std::size_t(layer.outerNode[v]));
    }
  }
  r.fixedNodes = system.fixedCount();
  r.centroidBefore = layerCentroid(layer.points, layer.tetrahedra);
  reportProgress(progress, 0.1, "settling the fat layer under gravity");
  ImplicitEulerSolver solver(options.solver);
  r.settle = solver.settle(system, options.settle);
  r.points.resize(layer.points.size());
  for (std::size_t i = 0; i < layer.points.size(); ++i)
  {
    r.points[i] = system.position(i);
    r.maxDisplacement = std::max(r.maxDisplacement, (r.points[i] - layer.points[i]).norm());
  }
  fem->update(system.positions());
  r.invertedTetrahedra = fem->invertedCells();
  r.centroidShift = layerCentroid(r.points, layer.tetrahedra) - r.centroidBefore;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reportProgress(progress, 1.0, "settled");
  return r;
}

} // namespace gravida
