// The physics tool: stands a model up (filters/deformation/PostureSimulation.h) with the posture,
// angle, material, lattice cell and wall as controls, and Run, Pause, Step and Reset. The
// simulation steps on a worker thread; a few times a second the body's new shape (and the
// lattice's) and the unit's motion reach the views, so the 3-D view follows it live. On pause and
// at the end the unit's motion is baked into its meshes, so the slices' outlines follow too. The
// figures of the report are shown, and the standing model can be saved as a model folder.
//
// A model is a group of the scene with a body mesh, the unit's tissue meshes (group/ufu), its
// collision model (group/collision "ufu (collision)") and the three landmarks: what a model
// folder or the embedding tool gives.
#pragma once

#include "PostureSimulation.h"
#include "SceneObject.h"

#include <QWidget>

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTextBrowser;

namespace gravida
{
class MainWindow;
class Scene;

class PosturePanel : public QWidget
{
  Q_OBJECT

public:
  PosturePanel(Scene* scene, MainWindow* window);
  ~PosturePanel() override;

  /// The model groups the scene holds.
  QStringList modelGroups() const;
  void selectModel(const QString& group);
  void setAngle(double degrees);
  void setMaterial(double youngKpa, double poisson);
  void setCellSize(double mm);
  /// The controls (posture, angle, trunk material, lattice cell) as options, and back.
  PostureOptions controls() const;
  void setControls(const PostureOptions& options);

  /// Runs (or resumes) in the background until the end or pause(); false when it cannot start
  /// (the reason is reported).
  bool run();
  /// Asks the running simulation to stop after its current step.
  void pause();
  /// One step (the first one also builds the lattice) in the background.
  bool step();
  /// Back to the model as it was; the controls can be changed again.
  void reset();

  bool isRunning() const { return Running; }
  /// The simulation under way (null before the first step and after a reset).
  const PostureSimulator* simulator() const { return Sim.get(); }
  /// The finished simulation's result.
  const std::optional<PostureResult>& result() const { return Result; }
  QTextBrowser* results() const { return Results; }
  QLabel* status() const { return Status; }

signals:
  /// The views received a new state of the running simulation.
  void updated();
  /// A run or step ended: paused, stepped, finished (`done`) or failed.
  void stopped(bool done);

private:
  struct Live;
  bool start(int maxSteps);
  WomanModel assemble(const std::string& group);
  void apply(const Live& live);
  void remember(int id);
  void setControlsEnabled(bool enabled);
  void showStatus(const QString& text);
  void showReport();
  void syncChoices();

  Scene* TheScene;
  MainWindow* Window;
  QComboBox *Model, *PostureChoice;
  QDoubleSpinBox *Angle, *Young, *Poisson, *Cell, *Wall;
  QCheckBox* ShowLattice;
  QPushButton *RunButton, *PauseButton, *StepButton, *ResetButton, *SaveButton;
  QLabel* Status;
  QTextBrowser* Results;

  std::shared_ptr<PostureSimulator> Sim;
  std::shared_ptr<std::atomic<bool>> PauseFlag;
  std::optional<PostureResult> Result;
  bool Running = false;
  std::string Group;
  int BodyId = -1, LatticeId = -1;
  std::vector<int> UfuIds; ///< tissues and the unit's collision model, moved rigidly
  std::vector<int> BodyCollisionIds;
  /// The objects' geometry before the simulation, for reset().
  std::map<int, SceneObject> Originals;
};

} // namespace gravida
