// The build's speed (issue 18): a model built from an empty cache, then rebuilt after changing only
// the voxel size, which must cost no more than the voxelisation itself plus one second (the rest is
// the cache's bookkeeping: keys, hard links, the report).
//
//   gravida_build_benchmark [SCENE] [--set KEY=VALUE ...]
//
// Default: the seeds' 32-week model (examples/models/32wa-mri-cephalic.json) standing with the fat
// layer of examples/fat/belly.strokes.json. Run under xvfb-run for the stages' pictures.
#include "BuildCommand.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using namespace gravida;

int main(int argc, char** argv)
{
  fs::path scene = fs::path(GRAVIDA_SOURCE_DIR) / "examples/models/32wa-mri-cephalic.json";
  std::vector<std::string> settings;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc)
    {
      settings.push_back(argv[++i]);
    }
    else
    {
      scene = a;
    }
  }
  if (argc == 1)
  {
    settings = { "posture.name=standing", "fat.strokes=../fat/belly.strokes.json" };
  }
  const fs::path dir = fs::temp_directory_path() / ("gravida-build-benchmark-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto build = [&](const std::vector<std::string>& extra)
  {
    BuildJob job;
    job.scene = scene;
    job.settings = settings;
    job.settings.insert(job.settings.end(), extra.begin(), extra.end());
    job.outputFolder = dir / "model";
    std::ostringstream log;
    const auto t = std::chrono::steady_clock::now();
    BuildResult r = runBuildJob(job, log);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    return std::make_pair(r, s);
  };
  try
  {
    std::printf("scene %s", scene.string().c_str());
    for (const auto& s : settings)
    {
      std::printf(" --set %s", s.c_str());
    }
    std::printf("\n");
    const auto [full, fullSeconds] = build({});
    std::printf("%-12s %-7s %9s\n", "stage", "status", "seconds");
    for (const auto& s : full.stages)
    {
      std::printf("%-12s %-7s %9.1f\n", s.name.c_str(), s.status.c_str(), s.seconds);
    }
    std::printf("full build from an empty cache: %.1f s\n", fullSeconds);
    const auto [re, reSeconds] = build({ "voxels.spacing_mm=3" });
    double voxelize = 0;
    for (const auto& s : re.stages)
    {
      if (s.status == "ran")
      {
        voxelize += s.seconds;
      }
      std::printf("  rebuild: %-12s %s\n", s.name.c_str(), s.status.c_str());
    }
    std::printf("rebuild after voxels.spacing_mm=3: %.2f s; its voxelisation %.2f s; overhead %.2f s "
                "(ratio %.3f; the bound: voxelisation + 1 s)\n",
      reSeconds, voxelize, reSeconds - voxelize, reSeconds / voxelize);
    fs::remove_all(dir);
    return reSeconds <= voxelize + 1 ? 0 : 2;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "gravida_build_benchmark: %s\n", e.what());
    std::error_code ec;
    fs::remove_all(dir, ec);
    return 1;
  }
}
