// The real program on a phantom written by `gravida phantom`, under the X display of xvfb-run:
// its window found by title, the screen grabbed (ImageMagick's import) and not blank, a click
// through the X server (xdotool) changing what it shows; --screenshot and --benchmark-slices.
#include "ProgramRun.h"
#include "TestSupport.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

namespace fs = std::filesystem;
using gravida::testing::runCommand;
using gravida::testing::workstation;

namespace
{
fs::path scratch(const std::string& name)
{
  return gravida::testing::scratchPath("workstation-program", name);
}

// The 12-week MRI phantom (1 x 1 x 4 mm), written once for the tests of this program.
const fs::path& phantom12()
{
  static const fs::path dir = []
  {
    const fs::path d = scratch("mri12");
    const auto r =
      runCommand(std::string(GRAVIDA_EXE) + " -q phantom --ga 12 --modality mri -o " + d.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return d;
  }();
  return dir;
}

struct Picture
{
  int width = 0, height = 0;
  std::size_t colours = 0;      ///< distinct colours
  double dominantFraction = 1;  ///< share of the most frequent colour
  std::vector<unsigned> pixels; ///< 0xRRGGBB
};

Picture readPng(const fs::path& file)
{
  Picture p;
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(file.string().c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  int d[3];
  img->GetDimensions(d);
  p.width = d[0];
  p.height = d[1];
  const int c = img->GetNumberOfScalarComponents();
  const auto* s = static_cast<const unsigned char*>(img->GetScalarPointer());
  std::map<unsigned, std::size_t> count;
  for (std::size_t i = 0; s && i < std::size_t(d[0]) * std::size_t(d[1]); ++i)
  {
    const unsigned v =
      c >= 3 ? (unsigned(s[i * c]) << 16 | unsigned(s[i * c + 1]) << 8 | s[i * c + 2]) : s[i * c];
    p.pixels.push_back(v);
    ++count[v];
  }
  p.colours = count.size();
  std::size_t top = 0;
  for (const auto& [v, n] : count)
  {
    top = std::max(top, n);
    (void)v;
  }
  p.dominantFraction = p.pixels.empty() ? 1 : double(top) / double(p.pixels.size());
  return p;
}

bool haveDisplay()
{
  return std::getenv("DISPLAY") != nullptr;
}
} // namespace

TEST(WorkstationProgram, ItsWindowOpensOnAPhantomAndShowsIt)
{
  if (!haveDisplay())
  {
    GTEST_SKIP() << "needs an X display (xvfb-run)";
  }
  const fs::path dir = phantom12();
  const pid_t pid = gravida::testing::startInBackground(
    std::string(GRAVIDA_WORKSTATION) + " " + dir.string() + " --size 1200x800");
  ASSERT_GT(pid, 0);
  // Stopped whatever happens below (a failed assertion returns early; a program left running
  // holds ctest's output open until its time-out).
  struct Stop
  {
    pid_t pid;
    bool done = false;
    ~Stop()
    {
      if (!done)
      {
        gravida::testing::stopProcess(pid);
      }
    }
  } stop{ pid };
  // The window, by its title and its process (other GUI tests' windows share the X server when
  // ctest runs them side by side; xdotool waits for it to be mapped).
  const auto found = runCommand("timeout 60 xdotool search --all --sync --onlyvisible --pid " +
                                std::to_string(pid) + " --name Gravida");
  ASSERT_EQ(found.code, 0) << found.err;
  std::string id = found.out.substr(0, found.out.find('\n'));
  ASSERT_FALSE(id.empty());
  // Give it the time to read the phantom and draw it: the picture changes until then (the window's
  // own widgets already have hundreds of colours; the slices fill the black panes).
  const fs::path first = scratch("screen1.png"), second = scratch("screen2.png");
  Picture a;
  for (int attempt = 0; attempt < 120; ++attempt)
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ASSERT_EQ(runCommand("import -window root " + first.string()).code, 0);
    a = readPng(first);
    if (a.colours > 500 && a.dominantFraction < 0.6)
    {
      break;
    }
  }
  EXPECT_GT(a.colours, 500u) << "look at " << first;
  EXPECT_LT(a.dominantFraction, 0.6) << "look at " << first;
  // A click in the axial pane (top left of the views) moves the crosshair: the screen changes.
  const auto geometry = runCommand("xdotool getwindowgeometry --shell " + id);
  ASSERT_EQ(geometry.code, 0);
  auto field = [&](const std::string& key)
  {
    const auto at = geometry.out.find(key + "=");
    return std::stoi(geometry.out.substr(at + key.size() + 1));
  };
  const int x = field("X"), y = field("Y"), w = field("WIDTH"), h = field("HEIGHT");
  EXPECT_EQ(w, 1200);
  EXPECT_EQ(h, 800);
  ASSERT_EQ(runCommand("xdotool mousemove " + std::to_string(x + int(0.35 * w)) + " " +
                       std::to_string(y + int(0.22 * h)) + " click 1")
              .code,
    0);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ASSERT_EQ(runCommand("import -window root " + second.string()).code, 0);
  const Picture b = readPng(second);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  std::size_t changed = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
  {
    changed += a.pixels[i] != b.pixels[i];
  }
  EXPECT_GT(changed, 1000u) << "compare " << first << " with " << second;
  EXPECT_EQ(::waitpid(pid, nullptr, WNOHANG), 0) << "the program is still running";
  stop.done = true;
  gravida::testing::stopProcess(pid);
}

TEST(WorkstationProgram, ScreenshotAndBenchmark)
{
  if (!haveDisplay())
  {
    GTEST_SKIP() << "needs an X display (xvfb-run)";
  }
  const fs::path png = scratch("shot.png");
  auto r = workstation(phantom12().string() + " --screenshot " + png.string() + " --size 900x600");
  ASSERT_EQ(r.code, 0) << r.err;
  const Picture p = readPng(png);
  EXPECT_EQ(p.width, 900);
  EXPECT_EQ(p.height, 600);
  EXPECT_GT(p.colours, 500u);
  EXPECT_LT(p.dominantFraction, 0.6);
  r = workstation(phantom12().string() + " --layout one --benchmark-slices 12 --size 700x500");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string last = r.out.substr(r.out.rfind("frames_per_second"));
  EXPECT_EQ(last.rfind("frames_per_second ", 0), 0u) << r.out;
  EXPECT_GT(std::stod(last.substr(18)), 0.0) << r.out;
  EXPECT_EQ(r.out.back(), '\n');
  EXPECT_EQ(std::count(last.begin(), last.end(), '\n'), 1) << "the last line";
}
