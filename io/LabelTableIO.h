// Label tables: the ITK-SNAP label description file and the 3D Slicer colour table (.ctbl/.txt).
#pragma once

#include "LabelTable.h"

#include <array>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

namespace gravida
{

enum class LabelTableFormat
{
  ItkSnap,
  Slicer
};

/// Reads either format (told apart by the quoted names of ITK-SNAP), or an FSL / MRIcron atlas's
/// names ("value name" a line, colours generated). Syntax errors name the line.
LabelTable readLabelTable(const std::filesystem::path& path);

/// The label table that goes with a label map file: labels.txt in its folder, else FILE.txt,
/// or FILE.nii.txt for FILE.nii.gz (MRIcron's atlases); none when there is none.
std::optional<std::filesystem::path> labelTableBeside(const std::filesystem::path& labelMap);

/// The names of a label map's labels and where they came from.
struct LabelMapTable
{
  LabelTable table;
  /// Empty when the map has a table of its own; else a sentence naming the file and saying how
  /// its labels are named: by Gravida's tissue table when every value present is one of
  /// Gravida's tissues (an atlas's label 6 then reads "fetal body"), else each "label N" (the
  /// table is empty: an atlas of 48 cortical areas is not numbered by Gravida's table).
  std::string missing;
  /// Where the names came from: the table file read (given or beside the map), the map itself
  /// (its own segments), or empty for Gravida's own.
  std::filesystem::path source;
};
/// The table for the label map `labelMap`, whose `histogram` (labelHistogram: value, voxels)
/// says which values it holds: `given` (a table file the user named), else the map's own
/// segments (`embedded`, a .seg.nrrd's), else labelTableBeside, else Gravida's own
/// (defaultLabelTable) when every value present names one of Gravida's tissues, else none (every
/// label "label N"); the last two said in `missing`. gravida reconstruct, snapshot and info and
/// the workstation all choose so.
LabelMapTable labelTableForMap(const std::filesystem::path& labelMap,
  const LabelTable& embedded,
  const std::vector<std::pair<LabelValue, std::size_t>>& histogram,
  const std::optional<std::filesystem::path>& given = std::nullopt);

/// The colour of a mesh file by its name (its stem, as gravida reconstruct writes it from the
/// label's name): from the labels.txt of its folder when that names it (gravida reconstruct and
/// phantom keep the table they named their meshes by), else from Gravida's table; none when
/// neither names it.
std::optional<std::array<int, 3>> meshColour(const std::filesystem::path& meshFile);

/// Parses text; `source` names it in errors.
LabelTable parseLabelTable(std::istream& in, const std::string& source);

/// .ctbl is written as a Slicer colour table; anything else as ITK-SNAP unless `format` says.
void writeLabelTable(const std::filesystem::path& path, const LabelTable& table);
void writeLabelTable(
  const std::filesystem::path& path, const LabelTable& table, LabelTableFormat format);

/// The project's tissue table, resources/gravida-labels.txt, compiled into the program.
const LabelTable& defaultLabelTable();

} // namespace gravida
