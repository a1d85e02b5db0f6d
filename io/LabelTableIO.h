// Label tables: the ITK-SNAP label description file and the 3D Slicer colour table (.ctbl/.txt).
#pragma once

#include "LabelTable.h"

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

/// Parses text; `source` names it in errors.
LabelTable parseLabelTable(std::istream& in, const std::string& source);

/// .ctbl is written as a Slicer colour table; anything else as ITK-SNAP unless `format` says.
void writeLabelTable(const std::filesystem::path& path, const LabelTable& table);
void writeLabelTable(
  const std::filesystem::path& path, const LabelTable& table, LabelTableFormat format);

/// The project's tissue table, resources/gravida-labels.txt, compiled into the program.
const LabelTable& defaultLabelTable();

} // namespace gravida
