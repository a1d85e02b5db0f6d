// The fat tool (issue 17 under the mouse): with "Brush" on, a left drag on the body in the 3-D
// view sculpts fat with the Wendland brush (filters/fat/FatBrush.h), one application per picked
// point at the radius and depth set here, the body redrawn as it grows; the no-fat marks are the
// built-in body's default lines, none, or a marks file. Strokes can be undone (replayed without
// the last one: a replay gives the same bits), saved and loaded as strokes files. "Build layer"
// runs the fat stage (filters/fat/FatLayer.h: TetGen and, on request, settling under the chosen
// posture's gravity) in the background and shows the layer and its figures (the command line's
// `gravida fat MODEL --strokes S.json` makes the model folder from the saved strokes).
#pragma once

#include "FatLayer.h"
#include "WomanModel.h"

#include <QWidget>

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
class QTimer;

namespace gravida
{
class MainWindow;
class Scene;
class VolumeView;

class FatPanel : public QWidget
{
  Q_OBJECT

public:
  FatPanel(Scene* scene, VolumeView* view, MainWindow* window);
  ~FatPanel() override;

  /// The groups holding a body mesh.
  QStringList bodyGroups() const;
  void selectBody(const QString& group);
  void setBrush(double radiusMm, double depthMm);
  /// The brush under the mouse (what "Brush" switches on in the 3-D view).
  void setBrushing(bool on);
  /// "default", "none" or a marks file's path.
  void setNoFat(const QString& source);

  /// What a pick on the body does: one application at `point` (and, in a drag, at points every
  /// quarter radius from the last one); `first` starts a new stroke.
  /// False when no body is chosen or the point is not near it (reported).
  bool brushAt(const Eigen::Vector3d& point, bool first);
  /// The strokes so far (each pick of a drag is a point of its stroke).
  const std::vector<FatStroke>& strokes() const { return Strokes; }
  void undoStroke();
  void clearStrokes();
  /// The sculpted skin now (the chosen body when nothing was sculpted).
  const TriangleMesh* sculpted() const;

  /// Runs the fat stage in the background (false when it cannot start; the reason is reported).
  bool buildLayer(bool settle);
  const std::optional<FatLayerResult>& result() const { return Result; }
  QTextBrowser* results() const { return Results; }

signals:
  /// The layer was built (`ok`) or failed.
  void built(bool ok);

private:
  void startSculpture();
  void leaveBody();
  void pushGeometry();
  void showStatus(const QString& text);
  void syncChoices();

  Scene* TheScene;
  VolumeView* View;
  MainWindow* Window;
  QComboBox *Body, *NoFat, *PostureChoice;
  QDoubleSpinBox *Radius, *Depth;
  QCheckBox *Brush, *Settle;
  QPushButton *UndoButton, *ClearButton, *SaveStrokesButton, *LoadStrokesButton, *BuildButton;
  QLabel* Status;
  QTextBrowser* Results;
  QTimer* Redraw;

  std::string Group;
  int BodyId = -1, LayerId = -1, OriginalId = -1;
  TriangleMesh Original;
  std::unique_ptr<FatSculpture> Sculpture;
  NoFatMarks Marks;
  std::vector<FatStroke> Strokes;
  std::optional<FatLayerResult> Result;
  bool Dirty = false;
};

} // namespace gravida
