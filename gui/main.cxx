// gravida-workstation: the arguments are checked before Qt starts; with --screenshot or
// --benchmark-slices the data are read before the window opens, so a file that cannot be read
// ends the program with one sentence and exit code 1 and no window.
#include "SceneSession.h"
#include "DataLoader.h"
#include "IOError.h"
#include "MainWindow.h"
#include "Scene.h"
#include "SliceView.h"
#include "ViewGrid.h"
#include "WorkstationArguments.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>

#include <QApplication>
#include <QSurfaceFormat>
#include <QTimer>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace
{
// VTK's own messages (reader warnings, OpenGL notes) stay off the terminal unless asked for.
class QuietOutputWindow : public vtkOutputWindow
{
public:
  static QuietOutputWindow* New();
  vtkTypeMacro(QuietOutputWindow, vtkOutputWindow)
  void DisplayText(const char* text) override
  {
    if (std::getenv("GRAVIDA_VTK_MESSAGES"))
    {
      std::cerr << text;
    }
  }
};
vtkStandardNewMacro(QuietOutputWindow)
} // namespace

int main(int argc, char** argv)
{
  using namespace gravida;
  vtkNew<QuietOutputWindow> quiet;
  vtkOutputWindow::SetInstance(quiet);
  if (!std::getenv("GRAVIDA_VTK_MESSAGES"))
  {
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  WorkstationArguments args;
  try
  {
    args = parseWorkstationArguments(argc, argv);
  }
  catch (const std::exception& e)
  {
    std::cerr << "gravida-workstation: error: " << e.what() << "\n";
    return 1;
  }
  if (args.help)
  {
    std::cout << args.helpText;
    return 0;
  }
  const bool batch = args.screenshot || args.benchmarkSlices > 0;
  LoadedData preloaded;
  std::vector<gravida::SceneDescription> scenes;
  if (batch)
  {
    try
    {
      // A scene is built first (its stages cached; the stages' reports go to stderr).
      std::vector<std::filesystem::path> open;
      for (const auto& p : args.paths)
      {
        if (isSceneFile(p))
        {
          const auto made = buildSceneForViewing(p, std::cerr);
          scenes.push_back(readScene(p));
          open.insert(open.end(), made.begin(), made.end());
        }
        else
        {
          open.push_back(p);
        }
      }
      preloaded = loadPaths(open);
    }
    catch (const std::exception& e)
    {
      std::cerr << "gravida-workstation: error: " << e.what() << "\n";
      return 1;
    }
  }
  const double loadSeconds = secondsSinceStart();
  const bool profile = std::getenv("GRAVIDA_PROFILE") != nullptr;

  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication::setApplicationName("gravida-workstation");
  QApplication::setOrganizationName("Gravida");
  QApplication app(argc, argv);
  MainWindow window;
  window.setQuiet(batch);
  window.resize(args.width, args.height);
  window.views()->setViewLayout(args.layout);
  for (const auto& s : scenes)
  {
    applySceneToTools(window, s);
    window.setOpenedScene(s);
  }
  window.show();
  if (!batch)
  {
    window.fitToSize(args.width, args.height);
  }
  if (profile)
  {
    std::fprintf(stderr, "read %.3f s, window %.3f s\n", loadSeconds, secondsSinceStart());
  }

  if (!batch)
  {
    if (!args.paths.empty())
    {
      // Read after the window is up: it stays responsive and shows the progress.
      QTimer::singleShot(0, &window, [&] { window.openPaths(args.paths); });
    }
    return app.exec();
  }

  // Laid out without drawing; then every view draws once.
  SliceView::setRenderingSuspended(true);
  window.addLoaded(std::move(preloaded));
  if (profile)
  {
    std::fprintf(stderr, "added %.3f s\n", secondsSinceStart());
  }
  window.fitToSize(args.width, args.height);
  SliceView::setRenderingSuspended(false);
  if (profile)
  {
    std::fprintf(stderr, "added and laid out %.3f s\n", secondsSinceStart());
  }
  window.renderAll();
  const double firstFrame = secondsSinceStart();
  if (args.screenshot)
  {
    try
    {
      MainWindow::savePng(window.grabWindowImage(), *args.screenshot);
    }
    catch (const std::exception& e)
    {
      std::cerr << "gravida-workstation: error: " << e.what() << "\n";
      return 1;
    }
  }
  if (args.benchmarkSlices > 0)
  {
    SliceView* axial = window.sliceView(0);
    if (axial->sliceCount() < 2)
    {
      std::cerr << "gravida-workstation: error: --benchmark-slices needs an image or label map "
                   "with at least two axial slices\n";
      return 1;
    }
    const double fps = window.benchmarkSlices(args.benchmarkSlices);
    std::printf("read_seconds %.3f\n", loadSeconds);
    std::printf("first_frame_seconds %.3f\n", firstFrame);
    std::printf("axial_slices %d\n", axial->sliceCount());
    std::printf("last_update_ms %.2f\n", axial->lastUpdateMilliseconds());
    std::printf("outline_segments %zu\n", axial->outlineSegments());
    std::printf("frames_per_second %.1f\n", fps);
  }
  return 0;
}
