#include "FatPanel.h"

#include <vtkPolyData.h>

#include "BackgroundJob.h"
#include "DataLoader.h"
#include "DefaultFatMarks.h"
#include "FatStrokesIO.h"
#include "MainWindow.h"
#include "Scene.h"
#include "SceneModel.h"
#include "VolumeView.h"
#include "WomanBody.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QTextBrowser>
#include <QTimer>
#include <QUndoCommand>
#include <QVBoxLayout>

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>
#include <set>

namespace gravida
{

namespace
{
/// One edit of the fat tool: its edits before and after. The first redo (at the push) does
/// nothing: the edit was made under the mouse.
class FatEditCommand : public QUndoCommand
{
public:
  FatEditCommand(FatPanel* panel, std::string group, FatPanel::Edits before, FatPanel::Edits after,
    const QString& text)
    : QUndoCommand("fat: " + text)
    , Panel(panel)
    , Group(std::move(group))
    , BeforeEdits(std::move(before))
    , AfterEdits(std::move(after))
  {
  }
  void undo() override { Panel->restore(Group, BeforeEdits); }
  void redo() override
  {
    if (Made)
    {
      Panel->restore(Group, AfterEdits);
    }
    Made = true;
  }

private:
  FatPanel* Panel;
  std::string Group;
  FatPanel::Edits BeforeEdits, AfterEdits;
  bool Made = false;
};

Eigen::Vector3d toolColour(FatPanel::Tool tool)
{
  switch (tool)
  {
    case FatPanel::Tool::AddFat:
      return { 1.0, 0.85, 0.2 };
    case FatPanel::Tool::RemoveFat:
      return { 0.3, 0.7, 1.0 };
    case FatPanel::Tool::PaintNoFat:
      return { 1.0, 0.25, 0.25 };
  }
  return Eigen::Vector3d::Ones();
}
} // namespace

FatPanel::FatPanel(Scene* scene, VolumeView* view, MainWindow* window)
  : QWidget(window)
  , TheScene(scene)
  , View(view)
  , Window(window)
{
  setObjectName("fatPanel");
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  Body = new QComboBox(this);
  Body->setObjectName("fatBody");
  NoFat = new QComboBox(this);
  NoFat->addItem("default lines (built-in body)", "default");
  NoFat->addItem("none", "none");
  NoFat->addItem("from a file...", "file");
  Radius = new QDoubleSpinBox(this);
  Radius->setRange(1, 200);
  Radius->setValue(30);
  Radius->setSuffix(" mm");
  Depth = new QDoubleSpinBox(this);
  Depth->setRange(0, 20);
  Depth->setDecimals(2);
  Depth->setSingleStep(0.25);
  Depth->setValue(1.0);
  Depth->setSuffix(" mm");
  ToolChoice = new QComboBox(this);
  ToolChoice->setObjectName("fatTool");
  ToolChoice->addItem("add fat (Shift: remove)", int(Tool::AddFat));
  ToolChoice->addItem("remove fat (Shift: add)", int(Tool::RemoveFat));
  ToolChoice->addItem("paint no-fat lines", int(Tool::PaintNoFat));
  Brush = new QCheckBox("brush on the body", this);
  Brush->setToolTip("a left drag on the body in the 3-D view sculpts; Shift swaps adding and "
                    "removing; the middle and right buttons still pan and zoom");
  Brush->setObjectName("fatBrush");
  PostureChoice = new QComboBox(this);
  PostureChoice->addItem("standing", int(Posture::Standing));
  PostureChoice->addItem("supine", int(Posture::Supine));
  Settle = new QCheckBox("settle under gravity", this);
  Settle->setChecked(true);
  ShowTetrahedra = new QCheckBox("show the tetrahedra in 3-D", this);
  ShowTetrahedra->setEnabled(false);
  for (auto* c : { Body, NoFat, ToolChoice, PostureChoice })
  {
    c->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    c->setMinimumContentsLength(12);
  }
  form->addRow("Body", Body);
  form->addRow("No-fat marks", NoFat);
  form->addRow("Tool", ToolChoice);
  form->addRow("Radius", Radius);
  form->addRow("Depth per point", Depth);
  form->addRow("", Brush);
  form->addRow("Gravity", PostureChoice);
  form->addRow("", Settle);
  form->addRow("", ShowTetrahedra);
  layout->addLayout(form);
  // Two buttons a row: the tool dock is narrow.
  auto* buttons = new QGridLayout;
  UndoButton = new QPushButton("Undo", this);
  RedoButton = new QPushButton("Redo", this);
  ClearButton = new QPushButton("Clear", this);
  LoadStrokesButton = new QPushButton("Load strokes...", this);
  SaveStrokesButton = new QPushButton("Save strokes...", this);
  SaveMarksButton = new QPushButton("Save marks...", this);
  int cell = 0;
  for (auto* b : { UndoButton, RedoButton, ClearButton, LoadStrokesButton, SaveStrokesButton,
         SaveMarksButton })
  {
    buttons->addWidget(b, cell / 2, cell % 2);
    ++cell;
  }
  layout->addLayout(buttons);
  BuildButton = new QPushButton("Build layer (TetGen, FEM)", this);
  BuildButton->setObjectName("fatBuild");
  layout->addWidget(BuildButton);
  Status = new QLabel("no strokes", this);
  Status->setObjectName("fatStatus");
  Status->setWordWrap(true);
  layout->addWidget(Status);
  Results = new QTextBrowser(this);
  Results->setObjectName("fatResults");
  layout->addWidget(Results, 1);
  Redraw = new QTimer(this);
  Redraw->setSingleShot(true);
  Redraw->setInterval(60);
  connect(Redraw, &QTimer::timeout, this, [this] { pushGeometry(); });

  connect(Brush, &QCheckBox::toggled, this, [this](bool on) { setBrushing(on); });
  connect(View,
    &VolumeView::picked,
    this,
    [this](int id, const Eigen::Vector3d& p, bool first, Qt::KeyboardModifiers modifiers)
    {
      if (id == bodyObjectId())
      {
        brushAt(p, first, modifiers);
      }
    });
  connect(View, &VolumeView::pickReleased, this, [this] { finishStroke(); });
  connect(View,
    &VolumeView::hovered,
    this,
    [this](int id, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
      Qt::KeyboardModifiers modifiers)
    {
      const bool on = Brush->isChecked() && id >= 0 && id == bodyObjectId();
      View->setBrushRing(on, p, n, Radius->value(), toolColour(toolFor(modifiers)));
    });
  connect(ToolChoice,
    QOverload<int>::of(&QComboBox::activated),
    this,
    [this](int) { setTool(Tool(ToolChoice->currentData().toInt())); });
  connect(UndoButton, &QPushButton::clicked, scene->undoStack(), &QUndoStack::undo);
  connect(RedoButton, &QPushButton::clicked, scene->undoStack(), &QUndoStack::redo);
  connect(ClearButton, &QPushButton::clicked, this, [this] { clearStrokes(); });
  connect(Body,
    &QComboBox::currentTextChanged,
    this,
    [this]
    {
      leaveBody();
      showStatus("no strokes");
    });
  connect(NoFat,
    QOverload<int>::of(&QComboBox::activated),
    this,
    [this](int)
    {
      if (NoFat->currentData().toString() == "file")
      {
        const QString file =
          QFileDialog::getOpenFileName(this, "No-fat marks", QString(), "JSON (*.json)");
        if (file.isEmpty())
        {
          NoFat->setCurrentIndex(0);
          return;
        }
        setNoFat(file);
      }
      else
      {
        setNoFat(NoFat->currentData().toString());
      }
    });
  // A file chosen, then written (errors in a dialog).
  auto saveAs = [this](const char* title, const char* name, std::function<void(const std::string&)> write)
  {
    const QString file = QFileDialog::getSaveFileName(this, title, name, "JSON (*.json)");
    if (file.isEmpty())
    {
      return;
    }
    try
    {
      write(file.toStdString());
    }
    catch (const std::exception& e)
    {
      Window->reportError(e.what());
    }
  };
  connect(SaveStrokesButton,
    &QPushButton::clicked,
    this,
    [this, saveAs]
    { saveAs("Save the strokes", "strokes.json", [this](const std::string& f) { writeFatStrokes(f, Strokes); }); });
  connect(SaveMarksButton,
    &QPushButton::clicked,
    this,
    [this, saveAs]
    {
      saveAs("Save the no-fat marks", "marks.json",
        [this](const std::string& f)
        {
          startSculpture();
          writeNoFatMarks(f, marks());
        });
    });
  connect(LoadStrokesButton,
    &QPushButton::clicked,
    this,
    [this]
    {
      const QString file =
        QFileDialog::getOpenFileName(this, "Load strokes", QString(), "JSON (*.json)");
      if (file.isEmpty())
      {
        return;
      }
      try
      {
        const auto loaded = readFatStrokes(file.toStdString());
        startSculpture();
        beginEdit();
        for (const auto& s : loaded)
        {
          Sculpture->apply(s);
          Strokes.push_back(s);
        }
        Dirty = true;
        pushGeometry();
        finishEdit("strokes loaded");
      }
      catch (const std::exception& e)
      {
        Window->reportError(e.what());
      }
    });
  connect(BuildButton, &QPushButton::clicked, this, [this] { buildLayer(Settle->isChecked()); });
  connect(ShowTetrahedra, &QCheckBox::toggled, this, [this](bool on) { showTetrahedra(on); });
  connect(scene, &Scene::objectsAdded, this, &FatPanel::syncChoices);
  connect(scene, &Scene::objectRemoved, this, &FatPanel::syncChoices);
  syncChoices();
}

FatPanel::~FatPanel() = default;

QStringList FatPanel::bodyGroups() const
{
  return sceneModelGroupList(*TheScene);
}

void FatPanel::syncChoices()
{
  if (refillChoices(Body, bodyGroups()))
  {
    leaveBody();
  }
}

void FatPanel::leaveBody()
{
  // The body left shows its skin again (if it is still there).
  if (Sculpture && OriginalId >= 0 && TheScene->find(OriginalId))
  {
    TheScene->setMeshGeometry(OriginalId, *makeMeshObject("body", MeshRole::Body, Original, Group));
  }
  Sculpture.reset();
  Strokes.clear();
  Painted.clear();
  Before.reset();
  OriginalId = -1;
}

int FatPanel::bodyObjectId() const
{
  const std::string group = Body->currentText().toStdString();
  for (const auto& o : TheScene->objects())
  {
    if (o->kind == ObjectKind::Mesh && o->role == MeshRole::Body && o->group == group && o->mesh)
    {
      return o->id;
    }
  }
  return -1;
}

void FatPanel::selectBody(const QString& group)
{
  Body->setCurrentText(group);
}

void FatPanel::setBrush(double radiusMm, double depthMm)
{
  Radius->setValue(radiusMm);
  Depth->setValue(std::abs(depthMm));
}

void FatPanel::setTool(Tool tool)
{
  ToolChoice->setCurrentIndex(ToolChoice->findData(int(tool)));
}

FatPanel::Tool FatPanel::toolFor(Qt::KeyboardModifiers modifiers) const
{
  const auto tool = Tool(ToolChoice->currentData().toInt());
  if (modifiers & Qt::ShiftModifier)
  {
    if (tool == Tool::AddFat)
    {
      return Tool::RemoveFat;
    }
    if (tool == Tool::RemoveFat)
    {
      return Tool::AddFat;
    }
  }
  return tool;
}

void FatPanel::setBrushing(bool on)
{
  if (Brush->isChecked() != on)
  {
    Brush->setChecked(on);
  }
  View->setPickMode(on);
  showStatus(on ? "brush: drag on the body in the 3-D view" : "brush off");
}

void FatPanel::setNoFat(const QString& source)
{
  NoFatMarks base;
  try
  {
    if (source == "default")
    {
      base = defaultNoFatMarks(WomanBody());
    }
    else if (source != "none")
    {
      base = readNoFatMarks(source.toStdString());
    }
  }
  catch (const std::exception& e)
  {
    Window->reportError(e.what());
    NoFat->setCurrentIndex(NoFat->findData(Source == "default" || Source == "none" ? Source : "file"));
    return;
  }
  Edits after = edits();
  after.source = source;
  after.base = std::move(base);
  if (bodyObjectId() < 0)
  {
    // Nothing to sculpt yet: the marks are set for the body to come.
    restore(Body->currentText().toStdString(), after);
    return;
  }
  if (!sculptureReady())
  {
    return;
  }
  beginEdit();
  restore(Group, after);
  finishEdit("no-fat marks: " +
    (source == "default" || source == "none" ? source : QFileInfo(source).fileName()));
}

NoFatMarks FatPanel::marks() const
{
  NoFatMarks m = BaseMarks;
  m.lines.insert(m.lines.end(), Painted.begin(), Painted.end());
  return m;
}

FatPanel::Edits FatPanel::edits() const
{
  return { Source, BaseMarks, Painted, Strokes };
}

void FatPanel::restore(const std::string& group, const Edits& e)
{
  if (!group.empty() && Body->findText(QString::fromStdString(group)) < 0)
  {
    showStatus(QString("the body of that edit (%1) is no longer open").arg(QString::fromStdString(group)));
    return; // its body was closed: nothing to put back (not on another body)
  }
  if (!group.empty() && Body->currentText().toStdString() != group)
  {
    selectBody(QString::fromStdString(group));
  }
  Source = e.source;
  BaseMarks = e.base;
  BaseReady = true;
  Painted = e.painted;
  Strokes = e.strokes;
  NoFat->setCurrentIndex(NoFat->findData(Source == "default" || Source == "none" ? Source : "file"));
  if (bodyObjectId() >= 0)
  {
    rebuild();
  }
}

void FatPanel::startSculpture()
{
  Group = Body->currentText().toStdString();
  BodyId = -1;
  for (const auto& o : TheScene->objects())
  {
    if (o->kind == ObjectKind::Mesh && o->role == MeshRole::Body && o->group == Group && o->mesh)
    {
      BodyId = o->id;
      // The skin as it was before any sculpting (the scene's body shows the sculpted one).
      if (OriginalId != BodyId)
      {
        Original = *o->mesh;
        OriginalId = BodyId;
        Sculpture.reset();
      }
      break;
    }
  }
  if (BodyId < 0)
  {
    throw std::invalid_argument("open a body (a model folder or the built-in body) first");
  }
  if (!BaseReady)
  {
    BaseMarks = Source == "default" ? defaultNoFatMarks(WomanBody()) : NoFatMarks{};
    BaseReady = true;
  }
  if (!Sculpture)
  {
    Sculpture = std::make_unique<FatSculpture>(Original);
    Sculpture->markNoFat(marks());
  }
}

bool FatPanel::sculptureReady()
{
  try
  {
    startSculpture();
    return true;
  }
  catch (const std::exception& e)
  {
    Window->reportError(QString("fat: ") + e.what());
    return false;
  }
}

void FatPanel::rebuild()
{
  // The marks first, then every stroke in order: what `gravida fat` does with the saved files.
  Sculpture.reset();
  startSculpture();
  for (const auto& s : Strokes)
  {
    Sculpture->apply(s);
  }
  Dirty = true;
  pushGeometry();
}

void FatPanel::beginEdit()
{
  if (!Before)
  {
    Before = edits();
  }
}

void FatPanel::finishEdit(const QString& text)
{
  if (!Before)
  {
    return;
  }
  Edits before = std::move(*Before);
  Before.reset();
  TheScene->undoStack()->push(new FatEditCommand(this, Group, std::move(before), edits(), text));
}

void FatPanel::finishStroke()
{
  if (!Before)
  {
    return;
  }
  if (StrokeTool == Tool::PaintNoFat)
  {
    // Painted live on the sculpture as it was; now as a replay gives it (marks, then strokes).
    rebuild();
    finishEdit("no-fat line");
  }
  else
  {
    pushGeometry();
    finishEdit(StrokeTool == Tool::AddFat ? "stroke" : "removing stroke");
  }
}

bool FatPanel::brushAt(const Eigen::Vector3d& point, bool first, Qt::KeyboardModifiers modifiers)
{
  if (!sculptureReady())
  {
    return false;
  }
  if (!(Sculpture->distanceToSkin(point) <= Radius->value()))
  {
    showStatus("that point is not on the body");
    return false;
  }
  if (first)
  {
    finishStroke(); // a drag whose release was not seen
    StrokeTool = toolFor(modifiers);
  }
  beginEdit();
  if (StrokeTool == Tool::PaintNoFat)
  {
    if (first || Painted.empty())
    {
      Painted.emplace_back();
    }
    auto& line = Painted.back();
    if (line.empty() || (line.back() - point).norm() > 0)
    {
      // Marked at once (one row of vertices along the segment), for the eye.
      if (line.empty())
      {
        Sculpture->markNoFat({ point }, {});
      }
      else
      {
        Sculpture->markNoFat({}, { { line.back(), point } });
      }
      line.push_back(point);
    }
    Dirty = true;
    if (!Redraw->isActive())
    {
      Redraw->start();
    }
    return true;
  }
  if (first || Strokes.empty())
  {
    const double depth = std::abs(Depth->value());
    Strokes.push_back({ {}, Radius->value(), StrokeTool == Tool::RemoveFat ? -depth : depth });
  }
  FatStroke& s = Strokes.back();
  // A drag gives a point per mouse event, however far the mouse went: the stroke is filled in
  // along the way, a point every quarter radius (applied at the skin vertex nearest to each).
  std::vector<Eigen::Vector3d> points{ point };
  if (!s.points.empty())
  {
    const Eigen::Vector3d from = s.points.back();
    const int steps = int(std::ceil((point - from).norm() / (0.25 * s.radius)));
    points.clear();
    for (int k = 1; k <= steps; ++k)
    {
      points.push_back(from + (point - from) * (double(k) / steps));
    }
  }
  for (const auto& q : points)
  {
    if (!(Sculpture->distanceToSkin(q) <= s.radius))
    {
      continue; // a chord through the body: gravida fat would refuse it
    }
    s.points.push_back(q);
    Sculpture->apply(q, s.radius, s.depth);
  }
  Dirty = true;
  if (!Redraw->isActive())
  {
    Redraw->start();
  }
  return true;
}

void FatPanel::clearStrokes()
{
  if (Strokes.empty() && Painted.empty())
  {
    return;
  }
  finishStroke();
  if (!sculptureReady())
  {
    return;
  }
  beginEdit();
  Strokes.clear();
  Painted.clear();
  rebuild();
  finishEdit("cleared");
}

void FatPanel::showTetrahedra(bool show)
{
  if (ShowTetrahedra->isChecked() != show)
  {
    ShowTetrahedra->setChecked(show); // comes back here
    return;
  }
  if (TetrahedraId >= 0)
  {
    TheScene->remove(TetrahedraId);
    TetrahedraId = -1;
  }
  if (!show || !Result || Result->volume.tetrahedra.empty())
  {
    return;
  }
  // Every face of every tetrahedron (shared faces twice: drawn as edges, that is the same).
  TriangleMesh faces;
  faces.points = Result->points;
  for (const auto& t : Result->volume.tetrahedra)
  {
    faces.triangles.push_back({ t[0], t[1], t[2] });
    faces.triangles.push_back({ t[0], t[1], t[3] });
    faces.triangles.push_back({ t[0], t[2], t[3] });
    faces.triangles.push_back({ t[1], t[2], t[3] });
  }
  auto o = makeMeshObject("fat tetrahedra", MeshRole::Other, std::move(faces), Group + "/fat");
  o->display = o->polyData; // every edge, not a clustering of them
  o->wireframe = true;
  o->outline = false;
  o->opacity = 0.6;
  o->color = { 0.85, 0.65, 0.1 };
  TheScene->add({ o });
  TetrahedraId = o->id;
}

const TriangleMesh* FatPanel::sculpted() const
{
  return Sculpture ? &Sculpture->sculpted() : nullptr;
}

void FatPanel::pushGeometry()
{
  if (!Dirty || !Sculpture || BodyId < 0)
  {
    return;
  }
  Dirty = false;
  const auto object = makeMeshObject("body", MeshRole::Body, Sculpture->sculpted(), Group);
  TheScene->setMeshGeometry(BodyId, *object);
  const auto t = Sculpture->thickness();
  std::size_t points = 0;
  for (const auto& s : Strokes)
  {
    points += s.points.size();
  }
  showStatus(QString("%1 strokes, %2 applications, %3 painted no-fat lines; fat up to %4 mm")
               .arg(Strokes.size())
               .arg(points)
               .arg(Painted.size())
               .arg(t.empty() ? 0.0 : *std::max_element(t.begin(), t.end()), 0, 'f', 1));
}

void FatPanel::showStatus(const QString& text)
{
  Status->setText(text);
}

bool FatPanel::buildLayer(bool settle)
{
  if (!sculptureReady())
  {
    return false;
  }
  if (Strokes.empty())
  {
    Window->reportError("fat: sculpt some fat first (Brush, or Load strokes)");
    return false;
  }
  auto skin = std::make_shared<const TriangleMesh>(Original);
  auto strokes = std::make_shared<const std::vector<FatStroke>>(Strokes);
  finishStroke();
  auto marks = std::make_shared<const NoFatMarks>(this->marks());
  FatLayerOptions options;
  options.settle = settle;
  options.settling.gravity = gravityInPosture(Posture(PostureChoice->currentData().toInt()));
  auto result = std::make_shared<std::optional<FatLayerResult>>();
  auto error = std::make_shared<std::string>();
  auto layer = std::make_shared<SceneObjectPtr>();
  const std::string group = Group;
  BuildButton->setEnabled(false);
  showStatus("building the layer ...");
  const bool started = Window->runJob(
    "fat layer",
    [=](const ProgressCallback& progress)
    {
      try
      {
        *result = buildFatLayer(*skin, *strokes, *marks, options, progress);
        // The layer as the voxel model takes it: the closed surface of its tetrahedra (outer
        // sheet, inner sheet, walls), cut by the slices into the fat's cross-sections.
        const auto& r = **result;
        if (!r.volume.tetrahedra.empty())
        {
          *layer = makeMeshObject(FatLayerObjectName, MeshRole::Tissue,
            tetrahedralBoundary(r.points, r.volume.tetrahedra), group + "/fat");
        }
      }
      catch (const JobCancelled&)
      {
        throw;
      }
      catch (const std::exception& e)
      {
        *error = e.what();
      }
    },
    [this, result, error, layer]
    {
      BuildButton->setEnabled(true);
      if (!error->empty())
      {
        showStatus(QString("the layer could not be built: ") + error->c_str());
        Window->reportError(QString("fat: ") + error->c_str());
        emit built(false);
        return;
      }
      Result = *result;
      const FatLayerResult& r = *Result;
      if (LayerId >= 0)
      {
        TheScene->remove(LayerId);
        LayerId = -1;
      }
      if (*layer)
      {
        (*layer)->color = { 230 / 255.0, 220 / 255.0, 150 / 255.0 };
        TheScene->add({ *layer });
        LayerId = (*layer)->id;
      }
      QString text = QString("<p><b>%1 ml</b> between the skins; %2 tetrahedra holding %3 ml "
                             "(min dihedral %4 deg, max radius-edge %5)</p>")
                       .arg(r.betweenVolume / 1000, 0, 'f', 2)
                       .arg(r.volume.tetrahedra.size())
                       .arg(r.volume.tetrahedraVolume / 1000, 0, 'f', 2)
                       .arg(r.volume.minDihedralDegrees, 0, 'f', 3)
                       .arg(r.volume.maxRadiusEdgeRatio, 0, 'f', 0);
      if (r.settled)
      {
        const auto& s = *r.settled;
        text += QString("<p>settled: %1 in %2 steps (%3 s); centroid moved (%4, %5, %6) mm, "
                        "largest motion %7 mm</p>")
                  .arg(s.settle.converged ? "converged" : "NOT converged")
                  .arg(s.settle.steps)
                  .arg(s.seconds, 0, 'f', 2)
                  .arg(s.centroidShift.x(), 0, 'f', 3)
                  .arg(s.centroidShift.y(), 0, 'f', 3)
                  .arg(s.centroidShift.z(), 0, 'f', 3)
                  .arg(s.maxDisplacement, 0, 'f', 2);
      }
      for (const auto& w : r.warnings)
      {
        text += QString("<p>warning: %1</p>").arg(QString::fromStdString(w).toHtmlEscaped());
      }
      Results->setHtml(text);
      ShowTetrahedra->setEnabled(true);
      showTetrahedra(ShowTetrahedra->isChecked()); // the new layer's
      showStatus("layer built");
      emit built(true);
    });
  if (!started)
  {
    BuildButton->setEnabled(true);
    showStatus("another job is running");
  }
  else if (BackgroundJob* job = Window->currentJob())
  {
    // Cancelled: neither done nor failed runs.
    connect(job,
      &BackgroundJob::finished,
      this,
      [this](bool, bool cancelled)
      {
        if (cancelled)
        {
          BuildButton->setEnabled(true);
          showStatus("cancelled");
        }
      });
  }
  return started;
}

} // namespace gravida
