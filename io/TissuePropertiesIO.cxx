#include "TissuePropertiesIO.h"

#include "CsvLine.h"
#include "EmbeddedResources.h"
#include "IOError.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace gravida
{
namespace
{
std::vector<std::string> splitCsv(const std::string& line)
{
  std::vector<std::string> out;
  for (const std::string& cell : splitCsvLine(line))
  {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return out;
}

double number(const std::string& s, const std::filesystem::path& source, int line, const char* what)
{
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
  {
    throw IOError(
      source, "line " + std::to_string(line) + ": " + what + " is not a number ('" + s + "')");
  }
  return v;
}

// The data lines after the header: (line number, cells).
std::vector<std::pair<int, std::vector<std::string>>> rows(const std::string& text,
  const std::filesystem::path& source,
  std::size_t columns)
{
  std::vector<std::pair<int, std::vector<std::string>>> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  bool header = false;
  while (std::getline(in, line))
  {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#')
    {
      continue;
    }
    if (!header)
    {
      header = true;
      continue;
    }
    auto cells = splitCsv(line);
    if (cells.size() != columns)
    {
      throw IOError(source,
        "line " + std::to_string(n) + ": " + std::to_string(cells.size()) + " columns, not " +
          std::to_string(columns));
    }
    out.emplace_back(n, std::move(cells));
  }
  return out;
}
} // namespace

GabrielTable parseGabrielTable(const std::string& text, const std::filesystem::path& source)
{
  std::vector<ColeColeParameters> tissues;
  for (const auto& [line, c] : rows(text, source, 15))
  {
    ColeColeParameters p;
    p.name = c[0];
    p.ef = number(c[1], source, line, "ef");
    const double unit[4] = { 1e-12, 1e-9, 1e-6, 1e-3 };
    const int del[4] = { 2, 5, 9, 12 };
    for (int k = 0; k < 4; ++k)
    {
      p.delta[std::size_t(k)] =
        number(c[std::size_t(del[k])], source, line, "a dispersion magnitude");
      p.tau[std::size_t(k)] =
        unit[k] * number(c[std::size_t(del[k] + 1)], source, line, "a relaxation time");
      p.alpha[std::size_t(k)] = number(c[std::size_t(del[k] + 2)], source, line, "an alpha");
      if (p.alpha[std::size_t(k)] < 0 || p.alpha[std::size_t(k)] >= 1 || p.tau[std::size_t(k)] <= 0)
      {
        throw IOError(source,
          "line " + std::to_string(line) + ": alpha must lie in [0, 1) and tau be positive");
      }
    }
    p.ionicConductivity = number(c[8], source, line, "sig");
    tissues.push_back(p);
  }
  if (tissues.empty())
  {
    throw IOError(source, "holds no tissue");
  }
  return GabrielTable(std::move(tissues));
}

TissuePropertyTable parseTissueProperties(const std::string& text,
  const GabrielTable& gabriel,
  const std::filesystem::path& source)
{
  std::vector<TissueProperty> tissues;
  for (const auto& [line, c] : rows(text, source, 5))
  {
    TissueProperty t;
    const double label = number(c[0], source, line, "the label");
    if (label < 0 || label > 65535 || label != std::floor(label))
    {
      throw IOError(source, "line " + std::to_string(line) + ": a label is a whole number 0-65535");
    }
    t.label = LabelValue(label);
    t.name = c[1];
    t.gabriel = c[2];
    double total = 0;
    std::istringstream parts(c[2]);
    std::string part;
    while (std::getline(parts, part, '+'))
    {
      const auto colon = part.rfind(':');
      const std::string name = colon == std::string::npos ? part : part.substr(0, colon);
      const double w = colon == std::string::npos
                         ? 1.0
                         : number(part.substr(colon + 1), source, line, "a fraction");
      const ColeColeParameters* g = gabriel.find(name);
      if (!g)
      {
        throw IOError(
          source, "line " + std::to_string(line) + ": unknown Gabriel tissue '" + name + "'");
      }
      t.mixture.emplace_back(*g, w);
      total += w;
    }
    if (std::abs(total - 1) > 1e-9)
    {
      throw IOError(source,
        "line " + std::to_string(line) + ": the fractions of '" + c[2] + "' sum to " +
          std::to_string(total) + ", not 1");
    }
    t.density = number(c[3], source, line, "the density");
    if (!(t.density > 0))
    {
      throw IOError(source, "line " + std::to_string(line) + ": the density must be positive");
    }
    t.priority = int(number(c[4], source, line, "the priority"));
    tissues.push_back(std::move(t));
  }
  return TissuePropertyTable(std::move(tissues));
}

const GabrielTable& defaultGabrielTable()
{
  static const GabrielTable t =
    parseGabrielTable(resources::gabrielTableText(), "resources/gabriel-1996-cole-cole.csv");
  return t;
}

const TissuePropertyTable& defaultTissueProperties()
{
  static const TissuePropertyTable t = parseTissueProperties(resources::tissuePropertiesText(),
    defaultGabrielTable(),
    "resources/gravida-tissue-properties.csv");
  return t;
}

} // namespace gravida
