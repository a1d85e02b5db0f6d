// Which labels a label map holds, and how many voxels each; and whether it is a label map at all.
#pragma once

#include "ImageVolume.h"

#include <string>
#include <utility>
#include <vector>

namespace gravida
{

/// The distinct values present in a label map with their voxel counts, ascending.
std::vector<std::pair<LabelValue, std::size_t>> labelHistogram(const LabelMap& labels);

/// The share of neighbouring voxel pairs (6-neighbours, at least one of the two non-zero) whose
/// values differ. A segmentation's labels hold over most neighbours (9 % differ on Harvard-
/// Oxford's 1 mm cortical atlas, 20 % on JHU's thin white-matter tracts); an intensity image's
/// values change between most (91 % on the ch2 T1 of mricron-data, whole numbers 0-255). 0 for
/// a map of background only.
double neighbourDisagreement(const LabelMap& labels);

/// Above this share an integer image is taken for an intensity image, not a label map.
constexpr double IntensityImageDisagreement = 0.6;

/// The sentence that says why `labels` (read from `source`) is no label map, or empty when it
/// may be one: more than 16 values and more than IntensityImageDisagreement of its neighbours
/// differing.
std::string intensityImageReason(const LabelMap& labels, const std::string& source);

} // namespace gravida
