// A small label map shared by the command-line and workstation tests.
#pragma once

#include "ImageVolume.h"

namespace gravida
{
namespace testing
{
/// 16 x 14 x 12 voxels of 1 mm holding two touching blocks of 5 x 8 x 6 voxels (0.24 mL each):
/// `left` at i 3-7, `right` at i 8-12 (j 3-10, k 3-8).
inline LabelMap twoBlocks(LabelValue left, LabelValue right)
{
  ImageGeometry g;
  g.size = { 16, 14, 12 };
  LabelMap map(g, 0);
  for (int k = 3; k < 9; ++k)
    for (int j = 3; j < 11; ++j)
      for (int i = 3; i < 13; ++i)
        map.at(i, j, k) = i < 8 ? left : right;
  return map;
}
} // namespace testing
} // namespace gravida
