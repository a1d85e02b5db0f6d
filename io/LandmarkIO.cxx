#include "LandmarkIO.h"

#include "CsvLine.h"
#include "AtomicFile.h"
#include "FileFormat.h"
#include "IOError.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

namespace gravida
{
namespace
{
// RAS <-> LPS: negate the first two axes.
Eigen::Vector3d flipRasLps(const Eigen::Vector3d& p) { return { -p[0], -p[1], p[2] }; }

void validate(const std::filesystem::path& path, const LandmarkSet& set)
{
  if (set.empty())
  {
    throw IOError(path, "holds no landmarks");
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < set.size(); ++i)
  {
    const auto& l = set[i];
    const std::string who = "landmark " + std::to_string(i + 1) + (l.label.empty() ? "" : " '" + l.label + "'");
    if (l.label.empty())
    {
      throw IOError(path, who + " has no label");
    }
    if (!l.position.allFinite())
    {
      throw IOError(path, who + " has a non-finite coordinate");
    }
    if (!seen.insert(l.label).second)
    {
      throw IOError(path, "the label '" + l.label + "' is used by more than one landmark");
    }
  }
}

LandmarkSet readMrkJson(const std::filesystem::path& path)
{
  std::ifstream in(path);
  nlohmann::json doc;
  try
  {
    in >> doc;
  }
  catch (const nlohmann::json::exception& e)
  {
    throw IOError(path, std::string("is not valid JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("markups") || !doc["markups"].is_array())
  {
    throw IOError(path, "is not a 3D Slicer markups file (no \"markups\" array)");
  }
  LandmarkSet out;
  for (const auto& markup : doc["markups"])
  {
    std::string system = markup.value("coordinateSystem", "LPS");
    if (system != "LPS" && system != "RAS")
    {
      throw IOError(path, "has an unknown coordinateSystem '" + system + "' (LPS or RAS)");
    }
    const std::string units = markup.value("coordinateUnits", "mm");
    double scale = 1.0;
    if (units == "m")
    {
      scale = 1000.0;
    }
    else if (units == "um")
    {
      scale = 0.001;
    }
    else if (units != "mm")
    {
      throw IOError(path, "has unknown coordinateUnits '" + units + "'");
    }
    if (!markup.contains("controlPoints"))
    {
      continue;
    }
    int index = 0;
    for (const auto& cp : markup["controlPoints"])
    {
      ++index;
      Landmark l;
      l.label = cp.value("label", "");
      l.description = cp.value("description", "");
      const std::string status = cp.value("positionStatus", "defined");
      const std::string who = "control point " + std::to_string(index) +
        (l.label.empty() ? "" : " '" + l.label + "'");
      if (status != "defined" && status != "preview")
      {
        throw IOError(path, who + " has no position (positionStatus '" + status + "')");
      }
      if (!cp.contains("position") || !cp["position"].is_array() || cp["position"].size() != 3)
      {
        throw IOError(path, who + " has no 3-component position");
      }
      for (int k = 0; k < 3; ++k)
      {
        const auto& v = cp["position"][k];
        if (!v.is_number())
        {
          throw IOError(path, who + " has a non-numeric or non-finite coordinate");
        }
        l.position[k] = v.get<double>() * scale;
      }
      if (system == "RAS")
      {
        l.position = flipRasLps(l.position);
      }
      out.push_back(l);
    }
  }
  validate(path, out);
  return out;
}

std::vector<std::string> splitCsv(const std::string& line)
{
  return splitCsvLine(line);
}

LandmarkSet readFcsv(const std::filesystem::path& path)
{
  std::ifstream in(path);
  std::string line;
  bool ras = true; // Slicer's default before CoordinateSystem appeared
  std::vector<std::string> columns = { "id", "x", "y", "z", "ow", "ox", "oy", "oz", "vis", "sel",
    "lock", "label", "desc", "associatedNodeID" };
  LandmarkSet out;
  int lineNo = 0;
  while (std::getline(in, line))
  {
    ++lineNo;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    if (line.empty())
    {
      continue;
    }
    if (line[0] == '#')
    {
      const auto eq = line.find('=');
      if (eq == std::string::npos)
      {
        continue;
      }
      std::string key = line.substr(1, eq - 1);
      std::string value = line.substr(eq + 1);
      auto trim = [](std::string& s) {
        s.erase(0, s.find_first_not_of(" \t"));
        s.erase(s.find_last_not_of(" \t") + 1);
      };
      trim(key);
      trim(value);
      if (key == "CoordinateSystem")
      {
        if (value == "LPS" || value == "1")
        {
          ras = false;
        }
        else if (value == "RAS" || value == "0")
        {
          ras = true;
        }
        else
        {
          throw IOError(path, "line " + std::to_string(lineNo) + ": unknown CoordinateSystem '" +
              value + "'");
        }
      }
      else if (key == "columns")
      {
        columns.clear();
        std::istringstream s(value);
        std::string c;
        while (std::getline(s, c, ','))
        {
          columns.push_back(c);
        }
      }
      continue;
    }
    const auto fields = splitCsv(line);
    auto column = [&](const std::string& name) -> int {
      for (std::size_t i = 0; i < columns.size(); ++i)
      {
        if (columns[i] == name)
        {
          return static_cast<int>(i);
        }
      }
      return -1;
    };
    const int cx = column("x"), cy = column("y"), cz = column("z"), cl = column("label"),
              cd = column("desc");
    if (cx < 0 || cy < 0 || cz < 0)
    {
      throw IOError(path, "has no x, y, z columns");
    }
    const int needed = std::max({ cx, cy, cz, cl });
    if (static_cast<int>(fields.size()) <= needed)
    {
      throw IOError(path, "line " + std::to_string(lineNo) + ": expected at least " +
          std::to_string(needed + 1) + " comma-separated fields, found " +
          std::to_string(fields.size()));
    }
    Landmark l;
    const int cs[3] = { cx, cy, cz };
    for (int k = 0; k < 3; ++k)
    {
      const std::string& f = fields[cs[k]];
      char* end = nullptr;
      l.position[k] = std::strtod(f.c_str(), &end);
      if (f.empty() || (end && *end != '\0' && *end != ' '))
      {
        throw IOError(path, "line " + std::to_string(lineNo) + ": '" + f + "' is not a number");
      }
      if (!std::isfinite(l.position[k]))
      {
        throw IOError(path, "line " + std::to_string(lineNo) + ": non-finite coordinate '" + f + "'");
      }
    }
    if (ras)
    {
      l.position = flipRasLps(l.position);
    }
    l.label = cl >= 0 ? fields[cl] : std::string();
    l.description = cd >= 0 && cd < static_cast<int>(fields.size()) ? fields[cd] : std::string();
    out.push_back(l);
  }
  validate(path, out);
  return out;
}
} // namespace

LandmarkSet readLandmarks(const std::filesystem::path& path)
{
  requireReadableFile(path);
  const std::string ext = compoundExtension(path);
  if (ext == ".mrk.json" || ext == ".json")
  {
    return readMrkJson(path);
  }
  if (ext == ".fcsv")
  {
    return readFcsv(path);
  }
  throw IOError(path, "is not a landmark format Gravida reads (expected .mrk.json or .fcsv)");
}

void writeLandmarks(const std::filesystem::path& path, const LandmarkSet& landmarks)
{
  validate(path, landmarks);
  const std::string ext = compoundExtension(path);
  if (ext != ".mrk.json" && ext != ".fcsv")
  {
    throw IOError(path, "is not a landmark format Gravida writes (use .mrk.json or .fcsv)");
  }
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << std::setprecision(17);
    if (ext == ".mrk.json")
    {
      nlohmann::json points = nlohmann::json::array();
      int id = 1;
      for (const auto& l : landmarks)
      {
        points.push_back({ { "id", std::to_string(id++) }, { "label", l.label },
          { "description", l.description }, { "associatedNodeID", "" },
          { "position", { l.position[0], l.position[1], l.position[2] } },
          { "orientation", { -1.0, -0.0, -0.0, -0.0, -1.0, -0.0, 0.0, 0.0, 1.0 } },
          { "selected", true }, { "locked", false }, { "visibility", true },
          { "positionStatus", "defined" } });
      }
      nlohmann::json doc = { { "@schema",
                               "https://raw.githubusercontent.com/slicer/slicer/master/Modules/"
                               "Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#" },
        { "markups", { { { "type", "Fiducial" }, { "coordinateSystem", "LPS" },
                         { "coordinateUnits", "mm" }, { "locked", false },
                         { "labelFormat", "%N-%d" }, { "controlPoints", points } } } } };
      out << doc.dump(4) << "\n";
    }
    else
    {
      out << "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
          << "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
      int id = 1;
      for (const auto& l : landmarks)
      {
        out << "vtkMRMLMarkupsFiducialNode_" << id++ << "," << l.position[0] << "," << l.position[1]
            << "," << l.position[2] << ",0,0,0,1,1,1,0," << l.label << "," << l.description << ",\n";
      }
    }
    if (!out)
    {
      throw IOError(path, "cannot be written (disk full?)");
    }
  });
}

const Landmark& requireLandmark(
  const LandmarkSet& set, const std::string& label, const std::filesystem::path& source)
{
  for (const auto& l : set)
  {
    if (l.label == label)
    {
      return l;
    }
  }
  throw IOError(source, "has no landmark labelled '" + label + "'");
}

} // namespace gravida
