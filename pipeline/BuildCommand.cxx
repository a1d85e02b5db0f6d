#include "BuildCommand.h"

#include "BuildReport.h"
#include "CheckCommand.h"

#include "ContentHash.h"
#include "EmbedCommand.h"
#include "FatCommand.h"
#include "IOError.h"
#include "JsonReport.h"
#include "LabelTableIO.h"
#include "PhantomCommand.h"
#include "ReconstructCommand.h"
#include "SimulateCommand.h"
#include "VoxelizeCommand.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <cstdio>
#include <fcntl.h>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <streambuf>
#include <unistd.h>

namespace gravida
{
namespace fs = std::filesystem;

namespace
{
using StageRun = std::function<void(const fs::path& output,
  const std::vector<fs::path>& inputs,
  std::ostream& log,
  const ProgressCallback& progress)>;

struct StagePlan
{
  BuildStage stage;
  std::vector<int> inputs; ///< the stages whose folders it reads
  bool model = false;      ///< its folder is a model folder
  StageRun run;
};

/// The terminal's text, kept for log.txt as well.
class TeeBuffer : public std::streambuf
{
public:
  explicit TeeBuffer(std::streambuf* to)
    : To(to)
  {
  }
  std::string text;

protected:
  int overflow(int c) override
  {
    if (c != EOF)
    {
      text.push_back(char(c));
      To->sputc(char(c));
    }
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override
  {
    text.append(s, std::size_t(n));
    return To->sputn(s, n);
  }
  int sync() override { return To->pubsync(); }

private:
  std::streambuf* To;
};

std::string fixed(double v, int digits)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

const nlohmann::json& part(const nlohmann::json& doc, const char* key)
{
  static const nlohmann::json none;
  const auto it = doc.find(key);
  return it == doc.end() ? none : *it;
}

std::vector<StagePlan> planStages(const SceneDescription& d)
{
  std::vector<StagePlan> plan;
  const nlohmann::json& doc = d.document;
  // Pictures are drawn with a display only: what the stages will make is in their keys (a build
  // without X does not leave picture-less stages under the pictures' keys).
  const char* display = std::getenv("DISPLAY");
  const bool pictures = d.pictures && display && *display;
  auto add = [&](StagePlan p) -> int
  {
    plan.push_back(std::move(p));
    return int(plan.size()) - 1;
  };
  // Key material: the stage's options (its parts of the normalised scene) and the files it reads
  // beyond the stages' folders. Upstream keys and the program are added when the keys are made.
  std::vector<std::pair<nlohmann::json, std::vector<fs::path>>> material;
  auto keyed = [&](StagePlan p, nlohmann::json options, std::vector<fs::path> files) -> int
  {
    material.emplace_back(std::move(options), std::move(files));
    return add(std::move(p));
  };

  int unit = -1, ufu = -1;
  if (d.phantom)
  {
    const PhantomParameters pp = *d.phantom;
    StagePlan p;
    p.stage.name = "phantom";
    p.stage.what = "the " + fixed(pp.gestationalAgeWeeks, 1) + "-week " +
                   (pp.modality == Modality::Ultrasound ? "ultrasound" : "MRI") + " phantom, " +
                   toString(pp.presentation) + ", placenta " + part(part(part(doc, "unit"), "phantom"), "placenta").get<std::string>();
    p.run = [pp](const fs::path& out, const std::vector<fs::path>&, std::ostream& log,
              const ProgressCallback& progress)
    {
      PhantomJob job;
      job.parameters = pp;
      job.outputFolder = out;
      runPhantomJob(job, log, progress);
    };
    unit = keyed(std::move(p), part(doc, "unit"), {});
  }
  fs::path ufuLandmarks;
  if (d.reconstructionMethod == "truth")
  {
    ufu = unit; // embed takes the phantom folder's truth/ meshes
  }
  else
  {
    StagePlan p;
    p.stage.name = "reconstruct";
    std::vector<fs::path> files;
    std::optional<fs::path> labels, table;
    if (d.segmentation)
    {
      labels = d.segmentation->labels;
      table = d.segmentation->labelTable;
      files.push_back(*labels);
      // The table it names, else the one beside the label map that the reconstruction reads.
      if (const auto t = table ? table : labelTableBeside(*labels))
      {
        files.push_back(*t);
      }
    }
    else
    {
      p.inputs = { unit };
    }
    const ReconstructionOptions options = d.reconstruction;
    p.stage.what = d.reconstructionMethod + " surfaces of " +
                   (labels ? labels->filename().string() : std::string("the phantom's labels"));
    p.run = [options, labels, table](const fs::path& out, const std::vector<fs::path>& in,
              std::ostream& log, const ProgressCallback& progress)
    {
      ReconstructJob job;
      job.labels = labels ? *labels : in.at(0) / "labels.nii.gz";
      job.labelTable = table;
      job.options = options;
      job.outputFolder = out;
      runReconstructJob(job, log, progress);
    };
    // The label map by its contents (hashed with the files), not by how its path is spelled.
    ufu = keyed(std::move(p), { { "reconstruction", part(doc, "reconstruction") } }, files);
  }

  // embed
  {
    StagePlan p;
    p.stage.name = "embed";
    p.model = true;
    std::vector<fs::path> files;
    std::optional<fs::path> landmarks;
    if (d.segmentation)
    {
      landmarks = d.segmentation->landmarks;
      files.push_back(*landmarks);
    }
    p.inputs = { ufu };
    if (unit >= 0 && unit != ufu)
    {
      p.inputs.push_back(unit); // the phantom's landmarks
    }
    if (d.body != "builtin")
    {
      files.push_back(d.body);
      files.push_back(*d.bodyLandmarks);
    }
    p.stage.what = std::string("the unit into ") +
                   (d.body == "builtin" ? "the built-in body (" + fixed(d.bodyParameters.stature, 0) + " mm)"
                                        : fs::path(d.body).filename().string());
    const SceneDescription s = d;
    p.run = [s, landmarks, pictures](const fs::path& out, const std::vector<fs::path>& in,
              std::ostream& log, const ProgressCallback& progress)
    {
      EmbedJob job;
      job.ufuFolder = in.at(0);
      if (landmarks)
      {
        job.ufuLandmarks = *landmarks;
      }
      else if (in.size() > 1)
      {
        job.ufuLandmarks = in[1] / "landmarks.mrk.json";
      }
      job.body = s.body == "builtin" ? "default" : s.body;
      job.bodyLandmarks = s.bodyLandmarks;
      job.bodyParameters = s.bodyParameters;
      job.bodySpacing = s.bodySpacing;
      job.similarity = s.similarity;
      job.deform = s.deform;
      job.defaultWall = s.wall;
      job.inclination = s.inclination;
      job.render = pictures;
      job.outputFolder = out;
      runEmbedJob(job, log, progress);
    };
    (void)keyed(std::move(p),
      { { "body", part(doc, "body") }, { "embedding", part(doc, "embedding") },
        { "pictures", pictures } },
      files);
  }
  int model = int(plan.size()) - 1;

  if (d.posture.posture == Posture::Standing)
  {
    StagePlan p;
    p.stage.name = "simulate";
    p.model = true;
    p.inputs = { model };
    p.stage.what = "standing: the unit turned " + fixed(d.posture.angleDegrees, 0) +
                   " deg about the femoral heads, the abdomen deformed";
    const PostureOptions options = d.posture;
    p.run = [options, pictures](const fs::path& out, const std::vector<fs::path>& in,
              std::ostream& log, const ProgressCallback& progress)
    {
      SimulateJob job;
      job.modelFolder = in.at(0);
      job.options = options;
      job.render = pictures;
      job.outputFolder = out;
      runSimulateJob(job, log, progress);
    };
    model = keyed(std::move(p),
      { { "posture", part(doc, "posture") }, { "trunk", part(part(doc, "materials"), "trunk") },
        { "pictures", pictures } },
      {});
  }

  if (d.fat)
  {
    const SceneFat fat = *d.fat;
    StagePlan p;
    p.stage.name = "fat";
    p.model = true;
    p.inputs = { model };
    p.stage.what = "the fat layer of " + fat.strokes.filename().string() +
                   (fat.options.settle ? ", settled under gravity" : "");
    std::vector<fs::path> files{ fat.strokes };
    if (fat.noFat != "default" && fat.noFat != "none")
    {
      files.push_back(fat.noFat);
    }
    p.run = [fat, pictures](const fs::path& out, const std::vector<fs::path>& in, std::ostream& log,
              const ProgressCallback& progress)
    {
      FatJob job;
      job.modelFolder = in.at(0);
      job.strokes = fat.strokes;
      job.noFat = fat.noFat;
      job.strokesOnRestBody = fat.drawnOn == "rest";
      job.options = fat.options;
      job.render = pictures;
      job.outputFolder = out;
      runFatJob(job, log, progress);
    };
    model = keyed(std::move(p),
      { { "fat", part(doc, "fat") }, { "material", part(part(doc, "materials"), "fat") },
        { "pictures", pictures } },
      files);
  }

  if (d.checks)
  {
    // The last model's mesh checks and the unit close up, for the report.
    StagePlan p;
    p.stage.name = "check";
    p.inputs = { model };
    p.stage.what = "the meshes checked: closed, manifold, not crossing (CGAL), no tissue in another";
    p.run = [pictures](const fs::path& out, const std::vector<fs::path>& in, std::ostream& log,
              const ProgressCallback& progress)
    {
      CheckJob job;
      job.modelFolder = in.at(0);
      job.outputFolder = out;
      job.render = pictures;
      runCheckJob(job, log, progress);
    };
    (void)keyed(std::move(p), { { "pictures", pictures } }, {});
  }

  if (d.voxels)
  {
    const SceneVoxels v = *d.voxels;
    const std::vector<double> frequencies = d.frequencies;
    StagePlan p;
    p.stage.name = "voxelize";
    p.inputs = { model };
    std::ostringstream what;
    what << "the voxel model, " << v.spacing << " mm, tissue properties at";
    for (double f : frequencies)
    {
      what << " " << f / 1e6 << " MHz";
    }
    p.stage.what = what.str();
    p.run = [v, frequencies, pictures](const fs::path& out, const std::vector<fs::path>& in,
              std::ostream& log, const ProgressCallback& progress)
    {
      VoxelizeJob job;
      job.modelFolder = in.at(0);
      job.options.spacing = v.spacing;
      job.options.checkSelfIntersections = v.checkSelfIntersections;
      job.frequencies = frequencies;
      job.formats = v.formats;
      job.debye = v.debye;
      job.pictures = pictures;
      job.outputFolder = out;
      runVoxelizeJob(job, log, progress);
    };
    (void)keyed(std::move(p),
      { { "voxels", part(doc, "voxels") }, { "frequencies_hz", part(doc, "frequencies_hz") },
        { "pictures", pictures } },
      {});
  }

  // The keys, in order: each holds the keys of the stages it reads.
  for (std::size_t i = 0; i < plan.size(); ++i)
  {
    ContentHash h;
    h.add(programIdentity()).add("\n").add(plan[i].stage.name).add("\n").add(material[i].first.dump());
    for (int k : plan[i].inputs)
    {
      h.add("\n").add(plan[std::size_t(k)].stage.key);
    }
    for (const auto& f : material[i].second)
    {
      h.add("\n").add(f.filename().string()).add("\n");
      h.addFile(f);
    }
    plan[i].stage.key = h.hex();
  }
  return plan;
}

std::string hostName()
{
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0 || !*host)
  {
    return "host";
  }
  std::string h = host;
  for (char& c : h)
  {
    c = std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  }
  return h;
}

/// ".partial-HOST-PID": a build's temporary names; a shared cache's builds on other hosts (a
/// cluster) have other names and are never taken for stale.
std::string partialSuffix()
{
  return ".partial-" + hostName() + "-" + std::to_string(::getpid());
}

/// Folders left by builds of this host that were stopped: NAME.partial-HOST-PID whose process is
/// gone.
void removeStalePartials(const fs::path& dir, const std::string& prefix)
{
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
  {
    return;
  }
  for (const auto& e : fs::directory_iterator(dir, ec))
  {
    const std::string name = e.path().filename().string();
    const std::string mine = ".partial-" + hostName() + "-";
    const auto at = name.rfind(mine);
    if (at == std::string::npos || name.rfind(prefix, 0) != 0)
    {
      continue;
    }
    const long pid = std::strtol(name.c_str() + at + mine.size(), nullptr, 10);
    if (pid > 0 && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH)
    {
      fs::remove_all(e.path(), ec);
    }
  }
}

/// A copy of `from` at `to` made of hard links (a copy where the file system cannot link).
void linkTree(const fs::path& from, const fs::path& to)
{
  fs::create_directories(to);
  for (const auto& e : fs::recursive_directory_iterator(from))
  {
    const fs::path target = to / fs::relative(e.path(), from);
    if (e.is_symlink())
    {
      fs::copy_symlink(e.path(), target);
    }
    else if (e.is_directory())
    {
      fs::create_directories(target);
    }
    else
    {
      std::error_code ec;
      fs::create_hard_link(e.path(), target, ec);
      if (ec)
      {
        fs::copy_file(e.path(), target);
      }
    }
  }
}

/// A build's OUT: its marker (Snakemake removes a rule's outputs, build.json, before it reruns).
constexpr const char* BuildMarker = ".gravida-build";
} // namespace

BuildResult runBuildJob(const BuildJob& job, std::ostream& terminal)
{
  const auto start = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t)
  { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(); };

  BuildResult result;
  result.scene = readScene(job.scene, job.settings);
  fs::path out = fs::absolute(job.outputFolder).lexically_normal();
  if (out.filename().empty())
  {
    out = out.parent_path();
  }
  out = fs::weakly_canonical(out); // an OUT that is a link: the folder it names is replaced
  std::error_code ec;
  if (fs::exists(out, ec))
  {
    if (!fs::is_directory(out, ec))
    {
      throw IOError(out, "exists and is not a folder");
    }
    if (!fs::is_empty(out, ec) && !fs::exists(out / "build.json", ec) &&
        !fs::exists(out / BuildMarker, ec))
    {
      throw IOError(out, "exists and is not a gravida build folder (no build.json): give another "
                         "-o, or empty it");
    }
  }
  result.cache = job.cacheFolder ? fs::absolute(*job.cacheFolder).lexically_normal()
                                 : out.parent_path() / ".gravida-cache";
  if (const auto rel = result.cache.lexically_relative(out); !rel.empty() && *rel.begin() != "..")
  {
    throw IOError(result.cache, "is inside the output folder, which every build replaces: put the "
                                "cache elsewhere");
  }
  std::vector<StagePlan> plan = planStages(result.scene);
  for (auto& p : plan)
  {
    p.stage.cacheFolder = result.cache / (p.stage.name + "-" + p.stage.key);
    p.stage.status = fs::is_directory(p.stage.cacheFolder, ec) ? "cached" : "run";
  }

  TeeBuffer tee(terminal.rdbuf());
  std::ostream log(&tee);
  log << "gravida build " << result.scene.file.string() << " -> " << out.string() << "\n";
  for (const auto& s : job.settings)
  {
    log << "  --set " << s << "\n";
  }
  if (job.dryRun)
  {
    for (const auto& p : plan)
    {
      log << std::left << std::setw(12) << p.stage.name << std::setw(8) << p.stage.status
          << p.stage.key << "  " << p.stage.what << "\n";
      result.stages.push_back(p.stage);
    }
    log << "cache: " << result.cache.string() << "\n";
    return result;
  }

  fs::create_directories(result.cache);
  removeStalePartials(result.cache, "");
  removeStalePartials(out.parent_path(), "." + out.filename().string());
  for (std::size_t i = 0; i < plan.size(); ++i)
  {
    StagePlan& p = plan[i];
    log << "[" << std::setw(7) << std::right << fixed(since(start), 1) << " s] " << i + 1 << "/"
        << plan.size() << " " << p.stage.name << ": " << p.stage.what << std::left << "\n";
    if (p.stage.status == "cached" && fs::is_directory(p.stage.cacheFolder, ec))
    {
      p.stage.status = "cached";
      log << "          cached (" << p.stage.key << ")\n";
      continue;
    }
    std::vector<fs::path> inputs;
    for (int k : p.inputs)
    {
      inputs.push_back(plan[std::size_t(k)].stage.cacheFolder);
    }
    const fs::path partial = p.stage.cacheFolder.string() + partialSuffix();
    fs::remove_all(partial, ec);
    fs::create_directories(partial); // the stage's folder from its start (a stopped build shows it)
    const auto t = std::chrono::steady_clock::now();
    std::ios state(nullptr);
    state.copyfmt(log); // a stage's std::fixed does not reach the next one
    try
    {
      p.run(partial, inputs, log, job.progress ? job.progress(p.stage.name) : ProgressCallback{});
      log.copyfmt(state);
    }
    catch (const std::exception& e)
    {
      fs::remove_all(partial, ec);
      log.flush();
      if (job.rethrow && job.rethrow(e))
      {
        throw; // a cancellation, as the caller's progress callback threw it
      }
      throw std::runtime_error("build: the " + p.stage.name + " stage failed (" +
                               out.string() + " is unchanged): " + e.what());
    }
    p.stage.seconds = since(t);
    fs::rename(partial, p.stage.cacheFolder, ec);
    if (ec)
    {
      std::error_code exists;
      if (!fs::is_directory(p.stage.cacheFolder, exists))
      {
        fs::remove_all(partial, exists);
        throw IOError(p.stage.cacheFolder, "the " + p.stage.name + " stage's result cannot be kept (" +
                                             ec.message() + ")");
      }
      // Another build made the same stage meanwhile: the same key, the same result.
      fs::remove_all(partial, ec);
    }
    p.stage.status = "ran";
    log << "          ran in " << fixed(p.stage.seconds, 1) << " s (" << p.stage.key << ")\n";
  }

  // OUT, put together beside itself and swapped in.
  const fs::path next = out.parent_path() / ("." + out.filename().string() + partialSuffix());
  fs::remove_all(next, ec);
  fs::create_directories(next);
  struct RemoveUnlessDone // a failed assembly leaves no half OUT behind
  {
    fs::path folder;
    bool done = false;
    ~RemoveUnlessDone()
    {
      std::error_code e;
      if (!done)
      {
        fs::remove_all(folder, e);
      }
    }
  } guard{ next };
  std::ofstream(next / BuildMarker) << "a gravida build's folder (gravida build replaces it whole)\n";
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& p : plan)
  {
    linkTree(p.stage.cacheFolder, next / p.stage.name);
    if (p.model)
    {
      result.model = p.stage.name;
    }
    stages.push_back({ { "name", p.stage.name }, { "status", p.stage.status },
      { "seconds", p.stage.seconds }, { "key", p.stage.key }, { "what", p.stage.what } });
    result.stages.push_back(p.stage);
  }
  fs::create_directory_symlink(result.model, next / "model");
  // The stages' reports name the folders they read (the voxel model its model folder, the
  // reconstruction its label map, ...): OUT's, not the cache's, so that OUT stands on its own. A
  // report that names one is written anew (a file of its own, not the cache's linked one).
  for (const auto& p : plan)
  {
    for (const auto& e : fs::directory_iterator(next / p.stage.name))
    {
      if (e.path().extension() != ".json" || !e.is_regular_file())
      {
        continue;
      }
      std::ifstream in(e.path());
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      in.close();
      bool changed = false;
      for (const auto& q : plan)
      {
        const std::string from = q.stage.cacheFolder.string(), to = (out / q.stage.name).string();
        for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        {
          text.replace(at, from.size(), to);
          changed = true;
        }
      }
      if (changed)
      {
        fs::remove(e.path());
        std::ofstream rewritten(e.path());
        rewritten << text;
        if (!rewritten)
        {
          throw IOError(e.path(), "cannot be written");
        }
      }
    }
  }
  result.seconds = since(start);
  log << "[" << std::setw(7) << std::right << fixed(result.seconds, 1) << " s] built " << out.string()
      << " (the model: " << (out / "model").string() << " -> " << result.model << ")" << std::left
      << "\n";

  nlohmann::json doc;
  doc["generator"] = "gravida build";
  doc["program"] = programIdentity();
  doc["scene"] = result.scene.file.string();
  doc["settings"] = job.settings;
  doc["options"] = result.scene.document;
  doc["stages"] = stages;
  doc["model"] = result.model;
  doc["cache"] = result.cache.string();
  doc["seconds"] = result.seconds;
  writeJsonReport(next / "build.json", doc);
  writeBuildReport(next, doc, result.scene);
  {
    // The stages wrote into their temporary folders: the log names the folders they became.
    std::string text = tee.text;
    for (const auto& p : plan)
    {
      const std::string from = p.stage.cacheFolder.string() + partialSuffix();
      for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at))
      {
        text.replace(at, from.size(), p.stage.cacheFolder.string());
      }
    }
    std::ofstream l(next / "log.txt");
    l << text;
    if (!l)
    {
      throw IOError(next / "log.txt", "cannot be written");
    }
  }
  if (fs::exists(out, ec))
  {
    if (::renameat2(AT_FDCWD, next.c_str(), AT_FDCWD, out.c_str(), RENAME_EXCHANGE) != 0)
    {
      const int why = errno;
      if (why != EINVAL && why != ENOSYS && why != EOPNOTSUPP)
      {
        throw IOError(out, std::string("cannot be replaced (") + std::strerror(why) + ")");
      }
      // A file system without the exchange (NFS, Lustre): the old OUT aside, the new one in; a
      // stop between the two renames leaves the old one beside, removed by the next build.
      const fs::path old = out.parent_path() / ("." + out.filename().string() + ".old" + partialSuffix());
      fs::rename(out, old);
      fs::rename(next, out);
      guard.done = true;
      fs::remove_all(old, ec);
      return result;
    }
    guard.done = true;
    fs::remove_all(next, ec); // the previous build, now under the temporary name
  }
  else
  {
    fs::rename(next, out);
    guard.done = true;
  }
  return result;
}

} // namespace gravida
