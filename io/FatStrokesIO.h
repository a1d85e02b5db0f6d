// The fat brush's files (docs/file-formats.md), JSON, LPS mm, versioned and validated on load:
//
//   strokes: {"version": 1, "strokes": [{"points": [[x, y, z], ...], "radius_mm": h,
//                                        "depth_mm": alpha}, ...]}
//   no-fat marks: {"version": 1, "points": [[x, y, z], ...], "lines": [[[x, y, z], ...], ...]}
//
// A stroke's depth may be negative (it removes fat); its radius is positive. Numbers are written in
// the shortest form that reads back to the same double, so a written file replays the same
// strokes bit for bit.
#pragma once

#include "FatBrush.h"

#include <filesystem>
#include <vector>

namespace gravida
{

/// Throws IOError naming the file and the key ("strokes[2].radius_mm must be ...").
std::vector<FatStroke> readFatStrokes(const std::filesystem::path& file);
void writeFatStrokes(const std::filesystem::path& file, const std::vector<FatStroke>& strokes);

NoFatMarks readNoFatMarks(const std::filesystem::path& file);
void writeNoFatMarks(const std::filesystem::path& file, const NoFatMarks& marks);

} // namespace gravida
