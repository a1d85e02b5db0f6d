// Which labels a label map holds, and how many voxels each; and whether it is a label map at all.
#pragma once

#include "ImageVolume.h"

#include <optional>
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

/// `image` as a label map when it is one, whatever its voxel type (tools write segmentations as
/// float too): every value a whole number 0..65535 and no intensityImageReason. Otherwise none;
/// `why`, when given, gets intensityImageReason's sentence (empty when some value is not a whole
/// number in range). gravida info and the workstation tell a label map from an image so.
std::optional<LabelMap> asLabelMap(const IntensityImage& image, const std::string& source, std::string* why = nullptr);

} // namespace gravida
