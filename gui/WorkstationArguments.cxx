#include "WorkstationArguments.h"

#include "SceneSession.h"

#include "FileFormat.h"
#include "IOError.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <regex>

#include <unistd.h>

namespace gravida
{
namespace
{
// Set while the program's statics are made: before main, about when the process started.
const auto ProgramStart = std::chrono::steady_clock::now();
} // namespace

double secondsSinceStart()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - ProgramStart).count();
}

std::string toString(ViewLayout layout)
{
  switch (layout)
  {
  case ViewLayout::Four:
    return "four";
  case ViewLayout::Three:
    return "three";
  case ViewLayout::One:
    return "one";
  }
  return "four";
}

ViewLayout viewLayout(const std::string& name)
{
  for (ViewLayout l : { ViewLayout::Four, ViewLayout::Three, ViewLayout::One })
  {
    if (toString(l) == name)
    {
      return l;
    }
  }
  throw std::invalid_argument("layout '" + name + "' is not four, three or one");
}

void requireOpenablePath(const std::filesystem::path& path)
{
  requireReadableFile(path, /*allowFolder=*/true);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec) && ::access(path.c_str(), R_OK | X_OK) != 0)
  {
    throw IOError(path, "is a folder that cannot be read (check the permissions)");
  }
  const std::string ext = compoundExtension(path);
  if (ext == ".json")
  {
    if (!isSceneFile(path))
    {
      throw IOError(path, "is neither a scene file (no \"gravida_scene\") nor a landmark file "
                          "(.mrk.json)");
    }
    readScene(path); // checked key by key: the sentence names the key
  }
}

WorkstationArguments parseWorkstationArguments(int argc, const char* const* argv)
{
  WorkstationArguments a;
  CLI::App app{ "gravida-workstation: slice views of MRI and ultrasound segmentations next to "
                "the 3-D model, with the interactive tools of Gravida" };
  std::vector<std::string> paths;
  std::string layout = "four", screenshot, size;
  app.add_option("PATH",
    paths,
    "Phantom or model folders (gravida phantom, embed), reconstruct output folders, images, "
    "label maps, DICOM folders, meshes, landmark files");
  app.add_option("--layout", layout, "four (default), three or one pane")
    ->check(CLI::IsMember({ "four", "three", "one" }));
  app.add_option("--screenshot",
    screenshot,
    "Render the default layout of what was opened into this PNG and exit");
  app.add_option("--size", size, "Window size WxH (default 1600x1000)");
  app
    .add_option("--benchmark-slices",
      a.benchmarkSlices,
      "Scroll the axial view through N slices with overlay and mesh outlines; the last line "
      "printed is frames_per_second F")
    ->check(CLI::Range(1, 100000));
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::CallForHelp&)
  {
    a.help = true;
    a.helpText = app.help();
    return a;
  }
  catch (const CLI::ParseError& e)
  {
    throw ArgumentError(e.what());
  }
  a.layout = viewLayout(layout);
  if (!size.empty())
  {
    std::smatch m;
    if (!std::regex_match(size, m, std::regex("([0-9]{2,4})x([0-9]{2,4})")))
    {
      throw ArgumentError("--size '" + size + "' is not WIDTHxHEIGHT in pixels (1600x1000)");
    }
    a.width = std::stoi(m[1]);
    a.height = std::stoi(m[2]);
    if (a.width < 64 || a.height < 64 || a.width > 8192 || a.height > 8192)
    {
      throw ArgumentError("--size '" + size + "' is outside 64x64..8192x8192");
    }
  }
  if (!screenshot.empty())
  {
    a.screenshot = std::filesystem::path(screenshot);
    if (compoundExtension(*a.screenshot) != ".png")
    {
      throw ArgumentError("--screenshot '" + screenshot + "' does not end in .png");
    }
    const auto parent = a.screenshot->parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    {
      throw IOError(*a.screenshot, "cannot be written: its folder does not exist");
    }
  }
  for (const auto& p : paths)
  {
    requireOpenablePath(p);
    a.paths.emplace_back(p);
  }
  return a;
}

} // namespace gravida
