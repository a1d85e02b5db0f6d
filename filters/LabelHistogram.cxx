#include "LabelHistogram.h"

#include <cmath>
#include <algorithm>
#include <sstream>

namespace gravida
{

std::vector<std::pair<LabelValue, std::size_t>> labelHistogram(const LabelMap& labels)
{
  std::vector<std::size_t> counts(65536, 0);
  for (LabelValue v : labels.data)
  {
    ++counts[v];
  }
  std::vector<std::pair<LabelValue, std::size_t>> out;
  for (std::size_t v = 0; v < counts.size(); ++v)
  {
    if (counts[v])
    {
      out.emplace_back(static_cast<LabelValue>(v), counts[v]);
    }
  }
  return out;
}

double neighbourDisagreement(const LabelMap& labels)
{
  const auto& n = labels.geometry.size;
  const std::size_t stride[3] = { 1,
    static_cast<std::size_t>(n[0]),
    static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) };
  std::size_t pairs = 0, differing = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        const std::size_t at = i + stride[1] * j + stride[2] * k;
        const LabelValue v = labels.data[at];
        const bool inside[3] = { i + 1 < n[0], j + 1 < n[1], k + 1 < n[2] };
        for (int a = 0; a < 3; ++a)
        {
          if (!inside[a])
          {
            continue;
          }
          const LabelValue w = labels.data[at + stride[a]];
          if (v != 0 || w != 0)
          {
            ++pairs;
            differing += v != w ? 1 : 0;
          }
        }
      }
  return pairs ? static_cast<double>(differing) / static_cast<double>(pairs) : 0.0;
}

std::string intensityImageReason(const LabelMap& labels, const std::string& source)
{
  const std::size_t values = labelHistogram(labels).size();
  if (values <= 16)
  {
    return {};
  }
  const double share = neighbourDisagreement(labels);
  if (share <= IntensityImageDisagreement)
  {
    return {};
  }
  std::ostringstream s;
  s << source << ": looks like an intensity image, not a label map: its " << values
    << " values differ between " << std::lround(100.0 * share)
    << " % of neighbouring voxels, where a segmentation's labels hold over most of them (9-20 % "
       "differ on real atlases); give the label map (segmentation) of the image instead";
  return s.str();
}

std::optional<LabelMap> asLabelMap(const IntensityImage& image, const std::string& source, std::string* why)
{
  if (why)
  {
    why->clear();
  }
  for (const float v : image.data)
  {
    if (!(v >= 0 && v <= 65535 && v == std::floor(v)))
    {
      return std::nullopt;
    }
  }
  LabelMap map(image.geometry);
  std::transform(image.data.begin(), image.data.end(), map.data.begin(), [](float v) { return static_cast<LabelValue>(v); });
  if (std::string reason = intensityImageReason(map, source); !reason.empty())
  {
    if (why)
    {
      *why = std::move(reason);
    }
    return std::nullopt;
  }
  return map;
}

} // namespace gravida
