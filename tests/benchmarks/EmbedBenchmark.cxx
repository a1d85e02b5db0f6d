// The third-trimester insertion's speed (issue 16: the 32-week insertion in at most 60 s on this
// machine). Writes the MRI phantom of the given week into a temporary folder, then embeds it into
// the built-in body twice in the same run: rigidly (`--deform never`: the body, the skeleton, the
// collision models, the checks and the files, the baseline) and as `gravida embed` does by default
// (the body deformed to host the uterus). Prints both, the deformation's own seconds (embed.json)
// and the ratio; exits 2 when the insertion takes longer than the bound.
//
//   gravida_embed_benchmark [--ga WEEKS] [--repeat N] [--bound SECONDS]
//
// Defaults: 32 weeks, 1 repeat (the best of N is quoted), 60 s. An untimed rigid embed runs
// first (the phantom read cold). No picture is rendered (no display needed).
#include "EmbedCommand.h"
#include "PhantomCommand.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace gravida;

int main(int argc, char** argv)
{
  double ga = 32;
  int repeat = 1;
  double bound = 60;
  try
  {
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (a == "--ga" && i + 1 < argc)
      {
        ga = std::stod(argv[++i]);
      }
      else if (a == "--repeat" && i + 1 < argc)
      {
        repeat = std::max(1, std::stoi(argv[++i]));
      }
      else if (a == "--bound" && i + 1 < argc)
      {
        bound = std::stod(argv[++i]);
      }
      else
      {
        throw std::invalid_argument(a);
      }
    }
  }
  catch (const std::exception&)
  {
    std::fprintf(stderr,
      "usage: gravida_embed_benchmark [--ga WEEKS] [--repeat N] [--bound SECONDS]\n");
    return 1;
  }
  const fs::path dir =
    fs::temp_directory_path() / ("gravida-embed-benchmark-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  try
  {
    PhantomJob phantom;
    phantom.parameters.gestationalAgeWeeks = ga;
    phantom.parameters.modality = Modality::MRI;
    phantom.outputFolder = dir / "phantom";
    std::ostringstream phantomLog;
    runPhantomJob(phantom, phantomLog);

    struct Run
    {
      double seconds = 1e300;
      double deformation = 0;
      std::string mode;
    };
    auto embed = [&](HostingMode mode)
    {
      Run best;
      for (int r = 0; r < repeat; ++r)
      {
        EmbedJob job;
        job.ufuFolder = dir / "phantom";
        job.render = false;
        job.deform = mode;
        job.outputFolder = dir / (mode == HostingMode::Never ? "rigid" : "hosted");
        fs::remove_all(job.outputFolder);
        std::ostringstream log;
        const auto t = std::chrono::steady_clock::now();
        runEmbedJob(job, log);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        if (s < best.seconds)
        {
          std::ifstream in(job.outputFolder / "embed.json");
          const auto report = nlohmann::json::parse(in);
          const auto& d = report.at("deformation");
          best.seconds = s;
          best.mode = d.value("mode", std::string());
          best.deformation = d.value("seconds", 0.0);
        }
      }
      return best;
    };
    // One untimed embed first: the first run reads the phantom and loads the libraries cold.
    {
      EmbedJob warm;
      warm.ufuFolder = dir / "phantom";
      warm.render = false;
      warm.deform = HostingMode::Never;
      warm.outputFolder = dir / "warm-up";
      std::ostringstream log;
      runEmbedJob(warm, log);
    }
    const Run rigid = embed(HostingMode::Never);
    const Run hosted = embed(HostingMode::Auto);
    if (hosted.mode == "none")
    {
      std::printf("warning: the unit fits without deforming the body: the two runs are alike\n");
    }
    std::printf("MRI phantom, %.1f weeks; best of %d; no picture\n", ga, repeat);
    std::printf("%-32s %9s %14s\n", "embed", "seconds", "deformation s");
    std::printf("%-32s %9.1f %14.1f\n", "rigid (--deform never)", rigid.seconds, rigid.deformation);
    std::printf(
      "%-32s %9.1f %14.1f\n", ("hosted (" + hosted.mode + ")").c_str(), hosted.seconds, hosted.deformation);
    std::printf("the insertion costs %.2f x the rigid embed (+%.1f s); the bound: %.0f s\n",
      hosted.seconds / rigid.seconds,
      hosted.seconds - rigid.seconds,
      bound);
    fs::remove_all(dir);
    return hosted.seconds <= bound ? 0 : 2;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "gravida_embed_benchmark: %s\n", e.what());
    std::error_code ec;
    fs::remove_all(dir, ec);
    return 1;
  }
}
