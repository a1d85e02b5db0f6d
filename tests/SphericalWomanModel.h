// A woman model of spheres and a box whose volumes are known in closed form, for the voxel model's
// tests: a body (R 100) with a unit (uterine wall R 45, amniotic fluid R 38, fetal body R 15) in
// front, a vertebra (a box) behind and a fat layer 8 mm thick under the skin (outer: the skin).
#pragma once

#include "AnalyticMeshes.h"
#include "WomanModel.h"

namespace gravida
{
namespace testing
{

inline WomanModel sphericalModel()
{
  WomanModel m;
  m.body = sphereAt({ 0, 0, 0 }, 100);
  m.ufu.push_back({ "uterine wall", sphereAt({ 0, -40, 0 }, 45) });
  m.ufu.push_back({ "amniotic fluid", sphereAt({ 0, -40, 0 }, 38) });
  m.ufu.push_back({ "fetal body", sphereAt({ 5, -40, 3 }, 15) });
  m.skeleton.push_back({ "L3", box({ -12, 50, -12 }, { 12, 75, 12 }) });
  m.fatOuter = sphereAt({ 0, 0, 0 }, 100);
  m.fatInner = sphereAt({ 0, 0, 0 }, 92);
  return m;
}

} // namespace testing
} // namespace gravida
