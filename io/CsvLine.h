// One line of a CSV file split into its fields: commas inside double quotes do not split, the
// quotes are removed, a carriage return (a file written on Windows) is dropped. Shared by the
// readers of Slicer's .fcsv, the tissue tables and a voxel model's tissues.csv.
#pragma once

#include <string>
#include <vector>

namespace gravida
{

inline std::vector<std::string> splitCsvLine(const std::string& line)
{
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line)
  {
    if (c == '"')
    {
      quoted = !quoted;
    }
    else if (c == ',' && !quoted)
    {
      out.emplace_back();
    }
    else if (c != '\r')
    {
      out.back() += c;
    }
  }
  return out;
}

} // namespace gravida
