#include "CohortCommand.h"

#include "AtomicFile.h"
#include "IOError.h"
#include "SceneFile.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

namespace gravida
{
namespace fs = std::filesystem;

namespace
{
nlohmann::ordered_json readJson(const fs::path& file)
{
  std::ifstream in(file);
  if (!in)
  {
    std::error_code ec;
    throw SceneError(file, "", fs::exists(file, ec) ? "cannot be read" : "does not exist");
  }
  try
  {
    return nlohmann::ordered_json::parse(in); // the grid's keys in the spec's order
  }
  catch (const nlohmann::json::parse_error& e)
  {
    throw SceneError(file, "", std::string("is not JSON (") + e.what() + ")");
  }
}

/// A grid value in a variant's name: 30, breech, standing, no-fat, fat.
std::string token(const std::string& key, const nlohmann::json& v)
{
  const std::string last = key.substr(key.rfind('.') + 1);
  std::string t;
  if (v.is_null())
  {
    t = "no-" + last;
  }
  else if (v.is_object() || v.is_array())
  {
    t = last;
  }
  else if (v.is_string())
  {
    t = v.get<std::string>();
  }
  else
  {
    t = v.dump() + (last == "ga_weeks" ? "wa" : "");
  }
  std::string clean;
  for (char c : t)
  {
    clean += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '-';
  }
  return clean;
}

void writeText(const fs::path& file, const std::string& text)
{
  writeAtomically(file,
    [&](const fs::path& tmp)
    {
      std::ofstream out(tmp);
      out << text;
      if (!out)
      {
        throw IOError(file, "cannot be written");
      }
    });
}

std::string yamlQuoted(const std::string& s)
{
  std::string q = "\"";
  for (char c : s)
  {
    q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  }
  return q + "\"";
}
} // namespace

std::vector<CohortVariant> runCohortJob(const CohortJob& job, std::ostream& log)
{
  const fs::path specFile = fs::absolute(job.spec).lexically_normal();
  const nlohmann::ordered_json spec = readJson(specFile);
  if (!spec.is_object())
  {
    throw SceneError(specFile, "", "a cohort is a JSON object");
  }
  for (const auto& [key, value] : spec.items())
  {
    if (key != "gravida_cohort" && key != "name" && key != "base" && key != "grid" && key != "set")
    {
      throw SceneError(specFile, key, "is not a key of a cohort (known: base, grid, gravida_cohort, name, set)");
    }
  }
  if (!spec.contains("gravida_cohort") || spec["gravida_cohort"] != 1)
  {
    throw SceneError(specFile, "gravida_cohort", "must be the format version: 1");
  }
  if (!spec.contains("base") || !spec["base"].is_string())
  {
    throw SceneError(specFile, "base", "is required: the scene file every variant starts from");
  }
  const fs::path baseFile = (specFile.parent_path() / spec["base"].get<std::string>()).lexically_normal();
  nlohmann::json base = nlohmann::json::parse(readJson(baseFile).dump());
  rebaseScenePaths(base, baseFile.parent_path(), {});
  // Fixed settings, then the grid (its keys in the spec's order).
  std::vector<std::string> fixedSettings;
  if (spec.contains("set"))
  {
    if (!spec["set"].is_object())
    {
      throw SceneError(specFile, "set", "must be an object of dotted keys and values");
    }
    for (const auto& [key, value] : spec["set"].items())
    {
      fixedSettings.push_back(key + "=" + value.dump());
    }
  }
  if (!spec.contains("grid") || !spec["grid"].is_object() || spec["grid"].empty())
  {
    throw SceneError(specFile, "grid", "is required: dotted keys of the scene, each with a list of values");
  }
  std::vector<std::pair<std::string, nlohmann::json>> grid;
  for (const auto& [key, values] : spec["grid"].items())
  {
    if (!values.is_array() || values.empty())
    {
      throw SceneError(specFile, "grid." + key, "must be a list of values");
    }
    grid.emplace_back(key, nlohmann::json::parse(values.dump()));
  }

  // The product of the grid, first key slowest.
  std::vector<CohortVariant> variants;
  std::vector<std::size_t> index(grid.size(), 0);
  if (spec.contains("name") && !spec["name"].is_string())
  {
    throw SceneError(specFile, "name", "must be a string (the variants' names start with it)");
  }
  const std::string prefix = token("name", nlohmann::json(spec.value("name", baseFile.stem().string())));
  std::set<std::string> names;
  for (;;)
  {
    CohortVariant v;
    v.name = prefix;
    for (std::size_t k = 0; k < grid.size(); ++k)
    {
      const nlohmann::json& value = grid[k].second[index[k]];
      v.settings.push_back(grid[k].first + "=" + value.dump());
      v.name += "-" + token(grid[k].first, value);
    }
    for (int n = 2; names.count(v.name); ++n)
    {
      v.name += "-" + std::to_string(n);
    }
    names.insert(v.name);
    variants.push_back(v);
    std::size_t k = grid.size();
    while (k > 0 && ++index[k - 1] == grid[k - 1].second.size())
    {
      index[--k] = 0;
    }
    if (k == 0)
    {
      break;
    }
  }

  // Every variant a valid scene before anything is written.
  const fs::path dir = fs::absolute(job.outputFolder).lexically_normal();
  const fs::path scenes = dir / "scenes";
  std::vector<std::pair<fs::path, nlohmann::json>> documents;
  for (const auto& v : variants)
  {
    nlohmann::json doc = base;
    for (const auto& s : fixedSettings)
    {
      applySceneSetting(doc, s, specFile);
    }
    for (const auto& s : v.settings)
    {
      applySceneSetting(doc, s, specFile);
    }
    // Paths the spec gave are relative to it: every path absolute (the base's already are), so
    // that the cohort's folder can be run from anywhere on a shared file system.
    rebaseScenePaths(doc, specFile.parent_path(), {});
    doc["name"] = v.name;
    const fs::path file = scenes / (v.name + ".json");
    try
    {
      parseScene(doc, file);
    }
    catch (const SceneError& e)
    {
      throw SceneError(specFile, "", "the variant " + v.name + " is not a valid scene: " + e.what());
    }
    documents.emplace_back(file, doc);
  }

  requireOutputFolder(dir);
  fs::create_directories(scenes);
  for (const auto& [file, doc] : documents)
  {
    const std::string text = doc.dump(2) + "\n";
    std::ifstream old(file);
    const std::string before((std::istreambuf_iterator<char>(old)), std::istreambuf_iterator<char>());
    if (before != text) // an unchanged variant keeps its time: Snakemake does not rebuild it
    {
      writeText(file, text);
    }
  }
  fs::path program = job.program;
  if (program.empty())
  {
    std::error_code ec;
    program = fs::read_symlink("/proc/self/exe", ec);
  }
  std::ostringstream config;
  config << "# gravida cohort " << specFile.string() << "\n"
         << "gravida: " << yamlQuoted(fs::absolute(program).string()) << "\n"
         << "threads: 2  # per build: the stages use the cores they are given\n"
         << "mem_mb: 8000\n"
         << "models:\n";
  for (const auto& v : variants)
  {
    config << "  - " << yamlQuoted(v.name) << "\n";
  }
  writeText(dir / "config.yaml", config.str());
  writeText(dir / "Snakefile",
    "# Written by gravida cohort: one `gravida build` per variant (scenes/*.json). Run it here with\n"
    "#   snakemake --cores 2\n"
    "# or on a cluster with an executor profile (docs/cohort.md), e.g.\n"
    "#   snakemake --profile slurm --jobs 50\n"
    "# The builds share models/.gravida-cache: variants that differ late share their early stages.\n"
    "configfile: \"config.yaml\"\n"
    "\n"
    "rule all:\n"
    "    input: expand(\"models/{model}/build.json\", model=config[\"models\"])\n"
    "\n"
    "rule build:\n"
    "    input: \"scenes/{model}.json\"\n"
    "    output: \"models/{model}/build.json\"\n"
    "    log: \"logs/{model}.log\"\n"
    "    threads: config.get(\"threads\", 2)\n"
    "    resources: mem_mb=config.get(\"mem_mb\", 8000)\n"
    "    shell: \"OMP_NUM_THREADS={threads} {config[gravida]:q} -q build {input:q} -o models/{wildcards.model} > {log:q} 2>&1\"\n");
  log << "cohort: " << variants.size() << " variants of " << baseFile.filename().string() << " in "
      << scenes.string() << "\n";
  for (const auto& v : variants)
  {
    log << "  " << v.name << ":";
    for (const auto& s : v.settings)
    {
      log << " " << s;
    }
    log << "\n";
  }
  log << "  run: cd " << dir.string() << " && snakemake --cores 2\n";
  return variants;
}

} // namespace gravida
