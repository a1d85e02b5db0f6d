#include "SliceSubsampling.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gravida
{

LabelMap keepEveryNthSlice(const LabelMap& labels, int n, int first)
{
  const auto& size = labels.geometry.size;
  if (n < 1)
  {
    throw std::invalid_argument(
      "keepEveryNthSlice: the step must be at least 1, not " + std::to_string(n));
  }
  if (first < 0 || first >= size[2])
  {
    throw std::invalid_argument("keepEveryNthSlice: the first slice " + std::to_string(first) +
                                " is outside the map's " + std::to_string(size[2]) + " slices");
  }
  ImageGeometry g = labels.geometry;
  g.size[2] = (size[2] - first + n - 1) / n;
  g.spacing[2] *= n;
  g.origin = labels.geometry.indexToWorld(Eigen::Vector3d(0, 0, first));
  LabelMap out(g);
  const std::size_t slice = static_cast<std::size_t>(size[0]) * size[1];
  for (int k = 0; k < g.size[2]; ++k)
  {
    const auto from = labels.data.begin() + static_cast<std::ptrdiff_t>((first + k * n) * slice);
    std::copy(from,
      from + static_cast<std::ptrdiff_t>(slice),
      out.data.begin() + static_cast<std::ptrdiff_t>(k * slice));
  }
  return out;
}

} // namespace gravida
