#include "FatStrokesIO.h"

#include "AtomicFile.h"
#include "IOError.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <string>

namespace gravida
{
namespace
{
using Json = nlohmann::json;

Json readDocument(const std::filesystem::path& file, const char* what)
{
  std::ifstream in(file);
  if (!in)
  {
    throw IOError(file, std::string("cannot be read (") + what + " file)");
  }
  Json doc;
  try
  {
    in >> doc;
  }
  catch (const Json::exception& e)
  {
    throw IOError(file, std::string("is not valid JSON: ") + e.what());
  }
  if (!doc.is_object())
  {
    throw IOError(file, std::string("is not a ") + what + " file (not a JSON object)");
  }
  if (!doc.contains("version"))
  {
    throw IOError(file, "has no \"version\" (expected 1)");
  }
  if (!doc["version"].is_number_integer() || doc["version"].get<int>() != 1)
  {
    throw IOError(file, "has version " + doc["version"].dump() + " (this Gravida reads version 1)");
  }
  return doc;
}

Eigen::Vector3d point(const std::filesystem::path& file, const Json& j, const std::string& key)
{
  if (!j.is_array() || j.size() != 3)
  {
    throw IOError(file, key + " must be [x, y, z] (got " + j.dump() + ")");
  }
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k)
  {
    if (!j[std::size_t(k)].is_number() || !std::isfinite(j[std::size_t(k)].get<double>()))
    {
      throw IOError(file, key + " must hold three finite numbers (got " + j.dump() + ")");
    }
    p[k] = j[std::size_t(k)].get<double>();
  }
  return p;
}

std::vector<Eigen::Vector3d> points(const std::filesystem::path& file,
  const Json& j,
  const std::string& key,
  bool nonEmpty)
{
  if (!j.is_array())
  {
    throw IOError(file, key + " must be an array of [x, y, z]");
  }
  if (nonEmpty && j.empty())
  {
    throw IOError(file, key + " is empty");
  }
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < j.size(); ++i)
  {
    out.push_back(point(file, j[i], key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

Json toJson(const Eigen::Vector3d& p)
{
  return Json::array({ p.x(), p.y(), p.z() });
}

void writeDocument(const std::filesystem::path& file, const Json& doc)
{
  writeAtomically(file,
    [&](const std::filesystem::path& tmp)
    {
      std::ofstream out(tmp);
      out << doc.dump() << "\n";
      if (!out)
      {
        throw IOError(file, "could not be written");
      }
    });
}
} // namespace

std::vector<FatStroke> readFatStrokes(const std::filesystem::path& file)
{
  const Json doc = readDocument(file, "fat strokes");
  if (!doc.contains("strokes") || !doc["strokes"].is_array())
  {
    throw IOError(file, "has no \"strokes\" array");
  }
  std::vector<FatStroke> strokes;
  const Json& list = doc["strokes"];
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const std::string key = "strokes[" + std::to_string(i) + "]";
    const Json& s = list[i];
    if (!s.is_object())
    {
      throw IOError(file, key + " must be an object");
    }
    for (const char* k : { "points", "radius_mm", "depth_mm" })
    {
      if (!s.contains(k))
      {
        throw IOError(file, key + " has no \"" + k + "\"");
      }
    }
    FatStroke stroke;
    stroke.points = points(file, s["points"], key + ".points", true);
    if (!s["radius_mm"].is_number() || !(s["radius_mm"].get<double>() > 0) ||
        !std::isfinite(s["radius_mm"].get<double>()))
    {
      throw IOError(
        file, key + ".radius_mm must be a positive number (got " + s["radius_mm"].dump() + ")");
    }
    if (!s["depth_mm"].is_number() || !std::isfinite(s["depth_mm"].get<double>()))
    {
      throw IOError(
        file, key + ".depth_mm must be a finite number (got " + s["depth_mm"].dump() + ")");
    }
    stroke.radius = s["radius_mm"].get<double>();
    stroke.depth = s["depth_mm"].get<double>();
    strokes.push_back(std::move(stroke));
  }
  return strokes;
}

void writeFatStrokes(const std::filesystem::path& file, const std::vector<FatStroke>& strokes)
{
  Json list = Json::array();
  for (const auto& s : strokes)
  {
    Json pts = Json::array();
    for (const auto& p : s.points)
    {
      pts.push_back(toJson(p));
    }
    list.push_back({ { "points", pts }, { "radius_mm", s.radius }, { "depth_mm", s.depth } });
  }
  writeDocument(file, { { "version", 1 }, { "strokes", list } });
}

NoFatMarks readNoFatMarks(const std::filesystem::path& file)
{
  const Json doc = readDocument(file, "no-fat marks");
  if (!doc.contains("points") && !doc.contains("lines"))
  {
    throw IOError(file, "has neither \"points\" nor \"lines\"");
  }
  NoFatMarks marks;
  if (doc.contains("points"))
  {
    marks.points = points(file, doc["points"], "points", false);
  }
  if (doc.contains("lines"))
  {
    if (!doc["lines"].is_array())
    {
      throw IOError(file, "lines must be an array of polylines");
    }
    for (std::size_t i = 0; i < doc["lines"].size(); ++i)
    {
      marks.lines.push_back(
        points(file, doc["lines"][i], "lines[" + std::to_string(i) + "]", true));
    }
  }
  return marks;
}

void writeNoFatMarks(const std::filesystem::path& file, const NoFatMarks& marks)
{
  Json pts = Json::array(), lines = Json::array();
  for (const auto& p : marks.points)
  {
    pts.push_back(toJson(p));
  }
  for (const auto& l : marks.lines)
  {
    Json line = Json::array();
    for (const auto& p : l)
    {
      line.push_back(toJson(p));
    }
    lines.push_back(line);
  }
  writeDocument(file, { { "version", 1 }, { "points", pts }, { "lines", lines } });
}

} // namespace gravida
