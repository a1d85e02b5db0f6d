// The JSON reports the commands write beside their outputs (phantom.json, report.json, body.json,
// embed.json), written atomically.
#pragma once

#include "AtomicFile.h"
#include "IOError.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>

namespace gravida
{

/// A stage's json in a folder, or null when it is missing or not a JSON object.
inline nlohmann::json readJsonReport(const std::filesystem::path& file)
{
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
  {
    return nullptr;
  }
  std::ifstream in(file);
  nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
  return doc.is_discarded() || !doc.is_object() ? nlohmann::json(nullptr) : doc;
}

/// Where a model folder's body came from, as the stage that made it wrote it ("body": {"source",
/// "stature_mm"} of embed.json, passed on by simulate.json and fat.json), or null.
inline nlohmann::json modelBodySource(const std::filesystem::path& folder)
{
  for (const char* name : { "fat.json", "simulate.json", "embed.json" })
  {
    const nlohmann::json doc = readJsonReport(folder / name);
    if (doc.is_object() && doc.contains("body") && doc["body"].is_object())
    {
      return doc["body"];
    }
  }
  return nullptr;
}

inline void writeJsonReport(const std::filesystem::path& file, const nlohmann::json& doc)
{
  writeAtomically(file,
    [&](const std::filesystem::path& tmp)
    {
      std::ofstream out(tmp);
      out << std::setw(2) << doc << "\n";
      if (!out)
      {
        throw IOError(file, "cannot be written");
      }
    });
}

} // namespace gravida
