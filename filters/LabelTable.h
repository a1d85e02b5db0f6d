// Tissue labels: value, name, display colour. One table for the whole project lives in
// resources/gravida-labels.txt; files may carry their own (ITK-SNAP, Slicer, .seg.nrrd).
#pragma once

#include "ImageVolume.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace gravida
{

struct LabelEntry
{
  LabelValue value = 0;
  std::string name;
  std::array<int, 3> rgb{ { 0, 0, 0 } }; ///< 0..255
  double alpha = 1.0;                    ///< 0..1
  bool visible = true;
  bool meshVisible = true;
};

/// A colour (0..255) for a label no table names: hues a golden angle apart, so neighbouring
/// values differ, none dark.
std::array<int, 3> distinctColour(LabelValue value);

class LabelTable
{
public:
  LabelTable() = default;
  explicit LabelTable(std::vector<LabelEntry> entries);

  const std::vector<LabelEntry>& entries() const { return Entries; }
  /// Adds or replaces the entry with the same value.
  void set(const LabelEntry& entry);
  const LabelEntry* find(LabelValue value) const;
  /// Case-insensitive; spaces and underscores are treated alike.
  const LabelEntry* findByName(const std::string& name) const;
  /// The entries whose names hold every word of `words` (each the start of one of the name's
  /// words, case aside; a single letter a whole word), in value order: the candidates for a
  /// name a user spelt in part ("genu", "fornix R", "corona rad").
  std::vector<const LabelEntry*> findByWords(const std::string& words) const;
  std::string nameOf(LabelValue value) const; ///< "label N" when absent
  /// The entry's colour; distinctColour(value) when absent (as the workstation draws it).
  std::array<int, 3> colourOf(LabelValue value) const;
  /// The colour of a tissue or label by its name: the entry's; for "label N" (nameOf's name of a
  /// value no table names, "label_N" as gravida reconstruct's file stem), distinctColour(N), as
  /// the workstation draws it; none for other names.
  std::optional<std::array<int, 3>> colourForName(const std::string& name) const;
  bool empty() const { return Entries.empty(); }

private:
  std::vector<LabelEntry> Entries; // sorted by value
};

} // namespace gravida
