// A thick-slice acquisition simulated from a fine label map: every n-th slice along the third
// index axis kept, the others dropped (1 x 1 x 1 mm -> 1 x 1 x 4 mm for n = 4, as MRI slices of a
// real anatomy). The geometry is kept: the third spacing grows n times, the direction matrix
// stays, and the origin is the world position of the first kept slice's first voxel, so every
// kept voxel sits exactly where it sat in the fine map.
#pragma once

#include "ImageVolume.h"

namespace gravida
{

/// Slices first, first + n, first + 2n, ... of `labels` along its third index axis. Throws
/// std::invalid_argument for n < 1 or a first slice outside the map.
LabelMap keepEveryNthSlice(const LabelMap& labels, int n, int first = 0);

} // namespace gravida
