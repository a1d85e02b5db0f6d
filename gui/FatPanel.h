// The fat tool (issue 17 under the mouse): with "Brush" on, a circle of the brush's radius follows
// the mouse on the body in the 3-D view and a left drag sculpts fat with the Wendland brush
// (filters/fat/FatBrush.h), one application per picked point at the radius and depth set here,
// the body redrawn as it grows; Shift while dragging removes fat instead (or adds, in the remove
// tool); the paint tool draws no-fat lines on the skin. The no-fat marks are the built-in body's
// default lines, none, or a marks file, plus the painted lines. Every edit (a stroke, a painted
// line, the marks' source, clearing, loading strokes) is a command of the scene's undo stack
// (Ctrl+Z, Ctrl+Shift+Z): undo and redo replay the strokes on the marks, which gives the same bits
// as `gravida fat` with the saved strokes and marks files. "Build layer"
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
  /// Radius and depth per point (mm, the depth's size: the tool gives its sign).
  void setBrush(double radiusMm, double depthMm);
  enum class Tool
  {
    AddFat,
    RemoveFat,
    PaintNoFat
  };
  void setTool(Tool tool);
  /// The tool a drag with these modifiers uses (Shift swaps adding and removing).
  Tool toolFor(Qt::KeyboardModifiers modifiers) const;
  /// The brush under the mouse (what "Brush" switches on in the 3-D view).
  void setBrushing(bool on);
  /// "default", "none" or a marks file's path.
  void setNoFat(const QString& source);

  /// What a pick on the body does: one application at `point` (and, in a drag, at points every
  /// quarter radius from the last one), or a point of a painted no-fat line; `first` starts a new
  /// stroke (or line). False when no body is chosen or the point is not near it (reported).
  bool brushAt(const Eigen::Vector3d& point, bool first,
    Qt::KeyboardModifiers modifiers = Qt::NoModifier);
  /// The end of a drag: the stroke (or line) becomes one command of the undo stack.
  void finishStroke();
  /// The strokes so far (each pick of a drag is a point of its stroke).
  const std::vector<FatStroke>& strokes() const { return Strokes; }
  /// The no-fat lines painted so far, and the marks the sculpture uses (source + painted).
  const std::vector<std::vector<Eigen::Vector3d>>& paintedLines() const { return Painted; }
  NoFatMarks marks() const;
  void clearStrokes();

  /// Everything the edits change: what undo and redo put back.
  struct Edits
  {
    QString source; ///< "default", "none" or a marks file
    NoFatMarks base; ///< the source's marks
    std::vector<std::vector<Eigen::Vector3d>> painted;
    std::vector<FatStroke> strokes;
  };
  Edits edits() const;
  /// Puts a body's edits back (the body chosen again when another is chosen).
  void restore(const std::string& group, const Edits& edits);
  /// The sculpted skin now (the chosen body when nothing was sculpted).
  const TriangleMesh* sculpted() const;

  /// Runs the fat stage in the background (false when it cannot start; the reason is reported).
  bool buildLayer(bool settle);
  const std::optional<FatLayerResult>& result() const { return Result; }
  /// The built layer's tetrahedra in the 3-D view, as their edges (object "fat tetrahedra" in
  /// group/fat; no outlines on the slices).
  void showTetrahedra(bool show);
  int tetrahedraObjectId() const { return TetrahedraId; }
  QTextBrowser* results() const { return Results; }

signals:
  /// The layer was built (`ok`) or failed.
  void built(bool ok);

private:
  void startSculpture();
  /// startSculpture(), its error reported: false when there is no body to sculpt.
  bool sculptureReady();
  void rebuild();
  void beginEdit();
  void finishEdit(const QString& text);
  int bodyObjectId() const;
  void leaveBody();
  void pushGeometry();
  void showStatus(const QString& text);
  void syncChoices();

  Scene* TheScene;
  VolumeView* View;
  MainWindow* Window;
  QComboBox *Body, *NoFat, *PostureChoice, *ToolChoice;
  QDoubleSpinBox *Radius, *Depth;
  QCheckBox *Brush, *Settle, *ShowTetrahedra;
  QPushButton *UndoButton, *RedoButton, *ClearButton, *SaveStrokesButton, *LoadStrokesButton,
    *SaveMarksButton, *BuildButton;
  QLabel* Status;
  QTextBrowser* Results;
  QTimer* Redraw;

  std::string Group;
  int BodyId = -1, LayerId = -1, OriginalId = -1, TetrahedraId = -1;
  TriangleMesh Original;
  std::unique_ptr<FatSculpture> Sculpture;
  QString Source = "default";
  NoFatMarks BaseMarks;
  bool BaseReady = false;
  std::vector<std::vector<Eigen::Vector3d>> Painted;
  std::vector<FatStroke> Strokes;
  std::optional<Edits> Before; ///< the edits when the pending one began
  Tool StrokeTool = Tool::AddFat; ///< the tool of the drag going on
  std::optional<FatLayerResult> Result;
  bool Dirty = false;
};

} // namespace gravida
