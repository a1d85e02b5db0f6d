// The reconstruction tool: the shown label map's tissues reconstructed as closed meshes by
// reconstructTissues (TissueReconstruction.h) with its methods and options, on a worker thread
// with the status bar's progress and cancel; the meshes join the scene (their outlines on the
// slices are the check against the segmentation) and a summary per tissue is shown.
#pragma once

#include "TissueReconstruction.h"

#include <QWidget>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QListWidget;
class QPlainTextEdit;
class QPushButton;
class QSpinBox;

namespace gravida
{
class MainWindow;
class Scene;

class ReconstructionPanel : public QWidget
{
  Q_OBJECT

public:
  ReconstructionPanel(Scene* scene, MainWindow* window);

  /// The options as the controls set them (zeros: automatic).
  ReconstructionOptions options() const;
  void setMethod(const QString& method);
  /// The controls set to these options (a scene opened).
  void setOptions(const ReconstructionOptions& options);
  /// Tissues ticked (all when none is).
  std::vector<LabelValue> selectedLabels() const;
  void selectOnly(const std::vector<LabelValue>& labels);
  /// Starts the reconstruction in the background; false when it could not start.
  bool run();
  QPlainTextEdit* summary() const { return Summary; }

signals:
  void finished(bool ok);

protected:
  void showEvent(QShowEvent* e) override;

private:
  void syncLabels();

  Scene* TheScene;
  MainWindow* Window;
  QComboBox *Method, *Fit;
  QCheckBox* Adaptive;
  QDoubleSpinBox *Resolution, *Support, *Hole;
  QSpinBox* Neighbours;
  QListWidget* Labels;
  QPushButton* Run;
  QPlainTextEdit* Summary;
  int Runs = 0;
  bool LabelsStale = true;
};

} // namespace gravida
