// The workstation's window: the view grid in the middle, the data panel on the left, the tool
// panels on the right (display, landmarks, reconstruction, embedding, posture; later stages add
// theirs),
// the status bar with the cursor's LPS and RAS position, voxel value and tissue, and a progress
// bar with a cancel button for the job that runs in the background.
#pragma once

#include "SceneFile.h"

#include <optional>
#include "BackgroundJob.h"
#include "DataLoader.h"
#include "WorkstationArguments.h"

#include <QMainWindow>
#include <QPointer>

#include <Eigen/Core>

#include <filesystem>
#include <functional>
#include <vector>

class QLabel;
class QMenu;
class QProgressBar;
class QPushButton;
class QTabWidget;

namespace gravida
{
class DataPanel;
class DisplayPanel;
class EmbeddingPanel;
class FatPanel;
class LandmarkPanel;
class PosturePanel;
class ReconstructionPanel;
class VoxelPanel;
class Scene;
class SliceView;
class ViewGrid;
class VolumeView;

class MainWindow : public QMainWindow
{
  Q_OBJECT

public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  Scene* scene() const { return TheScene; }
  ViewGrid* views() const { return Views; }
  SliceView* sliceView(int k) const; ///< 0 axial, 1 sagittal, 2 coronal
  VolumeView* volumeView() const;
  DataPanel* dataPanel() const { return Data; }
  QTabWidget* tools() const { return Tools; }
  DisplayPanel* displayPanel() const { return Display; }
  LandmarkPanel* landmarkPanel() const { return Landmarks; }
  ReconstructionPanel* reconstructionPanel() const { return Reconstruction; }
  EmbeddingPanel* embeddingPanel() const { return Embedding; }
  PosturePanel* posturePanel() const { return Posture; }
  FatPanel* fatPanel() const { return Fat; }
  VoxelPanel* voxelPanel() const { return Voxels; }
  /// Brings a tool panel's tab to the front.
  void showTool(QWidget* panel);
  /// File > Generate a phantom: the dialog, then runPhantomJob in the background, then opening.
  void generatePhantom();

  /// Reads the paths on a worker thread and adds what they hold; an unreadable one is reported
  /// in a dialog (and nothing of that call is added).
  void openPaths(const std::vector<std::filesystem::path>& paths);
  /// Adds objects read or computed elsewhere.
  void addLoaded(LoadedData data);
  /// The scene the session was opened from (File > Open scene, or a scene path), what Save scene
  /// starts from.
  const std::optional<SceneDescription>& openedScene() const { return OpenedScene; }
  void setOpenedScene(std::optional<SceneDescription> scene) { OpenedScene = std::move(scene); }
  /// File > Save scene: the session as a scene file (SceneSession.h); errors in a dialog.
  bool saveScene(const std::filesystem::path& file);

  /// Runs a library call in the background with the status bar's progress bar and cancel button;
  /// one job at a time (false when one is running). `done` runs on the GUI thread.
  bool runJob(const QString& title,
    std::function<void(const ProgressCallback&)> work,
    std::function<void()> done);
  BackgroundJob* currentJob() const { return Job; }

  /// Resizes the window to exactly this size, hiding the tool and data panels if it cannot hold
  /// them.
  void fitToSize(int width, int height);
  /// Brings every view up to date and draws it now.
  void renderAll();
  /// The whole window as it is on screen, or one pane (0..3).
  QImage grabWindowImage();
  QImage grabPane(int pane);
  /// Writes a PNG atomically; throws IOError.
  static void savePng(const QImage& image, const std::filesystem::path& file);

  /// Scrolls the axial view through n slices (back and forth through the stack), each drawn;
  /// frames per second.
  double benchmarkSlices(int n);

  /// The status bar's texts (for tests): LPS, RAS, value, tissue.
  QString statusText() const;
  void showCursorInfo(const Eigen::Vector3d& lps);

  /// Messages go to a dialog unless quiet (screenshots, benchmarks, tests), then to stderr.
  void setQuiet(bool quiet) { Quiet = quiet; }
  void reportError(const QString& message);

protected:
  void closeEvent(QCloseEvent* e) override;

private:
  void buildMenus();
  void addRecent(const std::filesystem::path& p);
  void rebuildRecentMenu();
  void savePanePicture(int pane);

  Scene* TheScene = nullptr;
  ViewGrid* Views = nullptr;
  DataPanel* Data = nullptr;
  QTabWidget* Tools = nullptr;
  DisplayPanel* Display = nullptr;
  LandmarkPanel* Landmarks = nullptr;
  ReconstructionPanel* Reconstruction = nullptr;
  EmbeddingPanel* Embedding = nullptr;
  PosturePanel* Posture = nullptr;
  FatPanel* Fat = nullptr;
  VoxelPanel* Voxels = nullptr;
  std::optional<SceneDescription> OpenedScene;
  QLabel *LpsLabel = nullptr, *RasLabel = nullptr, *ValueLabel = nullptr, *TissueLabel = nullptr;
  QProgressBar* Progress = nullptr;
  QPushButton* CancelButton = nullptr;
  QMenu* RecentMenu = nullptr;
  QPointer<BackgroundJob> Job;
  bool Quiet = false;
};

} // namespace gravida
