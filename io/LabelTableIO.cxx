#include "LabelTableIO.h"

#include "AtomicFile.h"
#include "EmbeddedResources.h"
#include "FileFormat.h"
#include "IOError.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <vector>
#include <sstream>

namespace gravida
{
namespace
{
[[noreturn]] void syntaxError(const std::string& source, int line, const std::string& what)
{
  throw IOError(source, "line " + std::to_string(line) + ": " + what);
}

int parseChannel(const std::string& source, int line, const std::string& token, const char* what)
{
  std::size_t used = 0;
  long v = 0;
  try
  {
    v = std::stol(token, &used);
  }
  catch (...)
  {
    syntaxError(source, line, std::string("the ") + what + " '" + token + "' is not a whole number");
  }
  if (used != token.size() || v < 0 || v > 255)
  {
    syntaxError(source, line, std::string("the ") + what + " '" + token + "' is not in 0..255");
  }
  return static_cast<int>(v);
}

LabelValue parseValue(const std::string& source, int line, const std::string& token)
{
  std::size_t used = 0;
  long v = -1;
  try
  {
    v = std::stol(token, &used);
  }
  catch (...)
  {
    syntaxError(source, line, "the label value '" + token + "' is not a whole number");
  }
  if (used != token.size() || v < 0 || v > 65535)
  {
    syntaxError(source, line, "the label value '" + token + "' is not in 0..65535");
  }
  return static_cast<LabelValue>(v);
}
} // namespace

LabelTable parseLabelTable(std::istream& in, const std::string& source)
{
  LabelTable table;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line))
  {
    ++lineNo;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#')
    {
      continue;
    }
    LabelEntry e;
    const auto quote = line.find('"');
    std::istringstream s(line);
    std::vector<std::string> tokens;
    if (quote != std::string::npos)
    {
      // ITK-SNAP: IDX R G B A VIS MSH "LABEL"
      const auto end = line.find('"', quote + 1);
      if (end == std::string::npos)
      {
        syntaxError(source, lineNo, "the label name's closing quote is missing");
      }
      e.name = line.substr(quote + 1, end - quote - 1);
      std::istringstream head(line.substr(0, quote));
      std::string t;
      while (head >> t)
      {
        tokens.push_back(t);
      }
      if (tokens.size() != 7)
      {
        syntaxError(source, lineNo, "expected 7 numbers before the quoted name (IDX R G B A VIS MSH), found " +
            std::to_string(tokens.size()));
      }
      e.value = parseValue(source, lineNo, tokens[0]);
      for (int c = 0; c < 3; ++c)
      {
        e.rgb[c] = parseChannel(source, lineNo, tokens[1 + c], "colour component");
      }
      try
      {
        e.alpha = std::stod(tokens[4]);
      }
      catch (...)
      {
        syntaxError(source, lineNo, "the opacity '" + tokens[4] + "' is not a number");
      }
      if (!(e.alpha >= 0.0 && e.alpha <= 1.0))
      {
        syntaxError(source, lineNo, "the opacity '" + tokens[4] + "' is not in 0..1");
      }
      e.visible = tokens[5] != "0";
      e.meshVisible = tokens[6] != "0";
    }
    else
    {
      // Slicer colour table: index name R G B A
      std::string t;
      while (s >> t)
      {
        tokens.push_back(t);
      }
      if (tokens.size() != 6 && tokens.size() != 5 && tokens.size() != 2)
      {
        syntaxError(source, lineNo, "expected 'index name R G B A' (6 fields) or 'index name', found " +
            std::to_string(tokens.size()) + " fields");
      }
      e.value = parseValue(source, lineNo, tokens[0]);
      e.name = tokens[1];
      for (char& c : e.name)
      {
        if (c == '_')
        {
          c = ' ';
        }
      }
      if (tokens.size() == 2)
      {
        // FSL / MRIcron atlas names ("value<TAB>name", no colour): golden-angle hues.
        const double h = std::fmod(e.value * 137.508, 360.0) / 60.0;
        const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
        const double rgb[6][3] = { { 1, x, 0 }, { x, 1, 0 }, { 0, 1, x }, { 0, x, 1 }, { x, 0, 1 }, { 1, 0, x } };
        for (int c = 0; c < 3; ++c)
        {
          e.rgb[c] = int(std::lround(55 + 200 * rgb[std::min(5, int(h))][c]));
        }
        e.alpha = 1.0;
      }
      else
      {
        for (int c = 0; c < 3; ++c)
        {
          e.rgb[c] = parseChannel(source, lineNo, tokens[2 + c], "colour component");
        }
        e.alpha = tokens.size() == 6 ? parseChannel(source, lineNo, tokens[5], "opacity") / 255.0 : 1.0;
      }
    }
    if (table.find(e.value))
    {
      syntaxError(source, lineNo, "label value " + std::to_string(e.value) + " is defined twice");
    }
    table.set(e);
  }
  if (table.empty())
  {
    throw IOError(source, "holds no labels");
  }
  return table;
}

std::optional<std::filesystem::path> labelTableBeside(const std::filesystem::path& image)
{
  std::error_code ec;
  const auto dir = image.parent_path();
  std::string name = image.filename().string();
  std::vector<std::filesystem::path> candidates{ dir / "labels.txt", dir / (name + ".txt") };
  if (name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0)
  {
    name.resize(name.size() - 3);
    candidates.push_back(dir / (name + ".txt")); // atlas.nii.gz: atlas.nii.txt
  }
  for (const auto& c : candidates)
  {
    if (c != image && std::filesystem::is_regular_file(c, ec))
    {
      return c;
    }
  }
  return std::nullopt;
}

LabelMapTable labelTableForMap(const std::filesystem::path& labelMap,
  const LabelTable& embedded,
  const std::vector<std::pair<LabelValue, std::size_t>>& histogram,
  const std::optional<std::filesystem::path>& given)
{
  if (given)
  {
    return { readLabelTable(*given), {}, *given };
  }
  if (!embedded.empty())
  {
    return { embedded, {}, labelMap };
  }
  if (const auto beside = labelTableBeside(labelMap))
  {
    return { readLabelTable(*beside), {}, *beside };
  }
  const LabelTable& own = defaultLabelTable();
  const std::string none = "no label table for " + labelMap.filename().string() +
    " (none given, none in its header, no labels.txt or " + labelMap.filename().string() +
    ".txt beside it)";
  // A map numbered otherwise (an atlas's 48 cortical areas) would get fetal names for its first
  // values and "label N" for the rest: then none of Gravida's names.
  const auto foreign = std::find_if(histogram.begin(),
    histogram.end(),
    [&own](const auto& vc) { return vc.first != 0 && vc.second > 0 && !own.find(vc.first); });
  if (foreign != histogram.end())
  {
    return { LabelTable{},
      none + ": its label " + std::to_string(foreign->first) +
        " is none of Gravida's tissues, so the map is not numbered by Gravida's tissue table and "
        "each label is named 'label N'",
      {} };
  }
  return { own,
    none + ": its labels are named by Gravida's tissue table (1 " + own.nameOf(1) + ", 6 " +
      own.nameOf(6) + ", ...)",
    {} };
}

std::optional<std::array<int, 3>> meshColour(const std::filesystem::path& meshFile)
{
  const std::string stem = meshFile.stem().string();
  std::error_code ec;
  const auto beside = meshFile.parent_path() / "labels.txt";
  if (std::filesystem::is_regular_file(beside, ec))
  {
    if (const auto rgb = readLabelTable(beside).colourForName(stem))
    {
      return rgb;
    }
  }
  return defaultLabelTable().colourForName(stem);
}

LabelTable readLabelTable(const std::filesystem::path& path)
{
  requireReadableFile(path);
  std::ifstream in(path);
  return parseLabelTable(in, path.string());
}

void writeLabelTable(
  const std::filesystem::path& path, const LabelTable& table, LabelTableFormat format)
{
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    if (format == LabelTableFormat::ItkSnap)
    {
      out << "################################################\n"
             "# ITK-SnAP Label Description File\n"
             "# Written by Gravida\n"
             "# File format:\n"
             "# IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
             "################################################\n";
      for (const auto& e : table.entries())
      {
        out << std::setw(5) << e.value << " " << std::setw(5) << e.rgb[0] << " " << std::setw(4)
            << e.rgb[1] << " " << std::setw(4) << e.rgb[2] << " " << std::setw(8)
            << std::setprecision(4) << e.alpha << "  " << (e.visible ? 1 : 0) << "  "
            << (e.meshVisible ? 1 : 0) << "    \"" << e.name << "\"\n";
      }
    }
    else
    {
      out << "# Color table file written by Gravida\n# " << table.entries().size()
          << " values\n";
      for (const auto& e : table.entries())
      {
        std::string name = e.name;
        for (char& c : name)
        {
          if (c == ' ')
          {
            c = '_';
          }
        }
        out << e.value << " " << name << " " << e.rgb[0] << " " << e.rgb[1] << " " << e.rgb[2]
            << " " << static_cast<int>(std::lround(e.alpha * 255)) << "\n";
      }
    }
    if (!out)
    {
      throw IOError(path, "cannot be written (disk full?)");
    }
  });
}

void writeLabelTable(const std::filesystem::path& path, const LabelTable& table)
{
  writeLabelTable(path, table,
    compoundExtension(path) == ".ctbl" ? LabelTableFormat::Slicer : LabelTableFormat::ItkSnap);
}

const LabelTable& defaultLabelTable()
{
  static const LabelTable table = [] {
    std::istringstream in(resources::labelTableText());
    return parseLabelTable(in, "resources/gravida-labels.txt");
  }();
  return table;
}

} // namespace gravida
