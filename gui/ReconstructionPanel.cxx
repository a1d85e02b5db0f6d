#include "ReconstructionPanel.h"

#include <cmath>

#include "DataLoader.h"
#include "LabelHistogram.h"
#include "MainWindow.h"
#include "Scene.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <limits>
#include <sstream>

namespace gravida
{

ReconstructionPanel::ReconstructionPanel(Scene* scene, MainWindow* window)
  : QWidget(window)
  , TheScene(scene)
  , Window(window)
{
  setObjectName("reconstructionPanel");
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  Method = new QComboBox(this);
  Method->setObjectName("reconstructionMethod");
  for (auto m : { ReconstructionMethod::MLS,
         ReconstructionMethod::Poisson,
         ReconstructionMethod::MarchingCubes,
         ReconstructionMethod::Slicer })
  {
    Method->addItem(QString::fromStdString(toString(m)));
  }
  Method->setToolTip(
    "mls: MLS point set surfaces (Poisson where the sampling has large holes); "
    "poisson: CGAL's, each tissue alone; mc: marching cubes of each label; slicer: "
    "3D Slicer's closed-surface chain");
  Fit = new QComboBox(this);
  Fit->addItems({ "sphere", "plane" });
  Adaptive = new QCheckBox("adaptive support", this);
  Resolution = new QDoubleSpinBox(this);
  Support = new QDoubleSpinBox(this);
  Hole = new QDoubleSpinBox(this);
  for (auto* s : { Resolution, Support, Hole })
  {
    s->setRange(0, 1000);
    s->setDecimals(2);
    s->setSuffix(" mm");
    s->setSpecialValueText("auto");
  }
  Neighbours = new QSpinBox(this);
  Neighbours->setRange(0, 1000);
  Neighbours->setSpecialValueText("auto");
  form->addRow("Method", Method);
  form->addRow("MLS fit", Fit);
  form->addRow("", Adaptive);
  form->addRow("Marching grid", Resolution);
  form->addRow("MLS support h", Support);
  form->addRow("Normals' k", Neighbours);
  form->addRow("Poisson on holes over", Hole);
  layout->addLayout(form);
  Labels = new QListWidget(this);
  Labels->setObjectName("reconstructionLabels");
  Labels->setToolTip("The tissues to reconstruct (all when none is ticked)");
  layout->addWidget(Labels, 1);
  Run = new QPushButton("Reconstruct", this);
  Run->setObjectName("reconstructButton");
  layout->addWidget(Run);
  Summary = new QPlainTextEdit(this);
  Summary->setReadOnly(true);
  Summary->setObjectName("reconstructionSummary");
  layout->addWidget(Summary, 1);

  connect(Run, &QPushButton::clicked, this, [this] { run(); });
  // The tissue list counts the voxels of the label map: made when the panel is shown, not at
  // every change of the scene.
  connect(scene,
    &Scene::objectsAdded,
    this,
    [this]
    {
      LabelsStale = true;
      if (isVisible())
        syncLabels();
    });
  connect(scene,
    &Scene::objectRemoved,
    this,
    [this]
    {
      LabelsStale = true;
      if (isVisible())
        syncLabels();
    });
  connect(Method,
    &QComboBox::currentTextChanged,
    this,
    [this](const QString& m)
    {
      const bool mls = m == "mls" || m == "poisson";
      Fit->setEnabled(mls);
      Support->setEnabled(mls);
      Neighbours->setEnabled(mls);
      Adaptive->setEnabled(m == "mls");
      Hole->setEnabled(m == "mls");
    });
}

ReconstructionOptions ReconstructionPanel::options() const
{
  ReconstructionOptions o;
  o.method = reconstructionMethod(Method->currentText().toStdString());
  o.fit = mlsFit(Fit->currentText().toStdString());
  o.adaptiveSupport = Adaptive->isChecked();
  o.resolution = Resolution->value();
  o.support = Support->value();
  o.neighbours = Neighbours->value();
  o.holeThreshold = Hole->value();
  return o;
}

void ReconstructionPanel::setMethod(const QString& method)
{
  Method->setCurrentText(method);
}

void ReconstructionPanel::setOptions(const ReconstructionOptions& o)
{
  Method->setCurrentText(QString::fromStdString(toString(o.method)));
  Fit->setCurrentText(o.fit == MlsFit::Plane ? "plane" : "sphere");
  Adaptive->setChecked(o.adaptiveSupport);
  Resolution->setValue(o.resolution);
  Support->setValue(o.support);
  Neighbours->setValue(o.neighbours);
  Hole->setValue(std::isfinite(o.holeThreshold) ? o.holeThreshold : Hole->maximum());
}

std::vector<LabelValue> ReconstructionPanel::selectedLabels() const
{
  if (LabelsStale)
  {
    const_cast<ReconstructionPanel*>(this)->syncLabels();
  }
  std::vector<LabelValue> out;
  for (int i = 0; i < Labels->count(); ++i)
  {
    if (Labels->item(i)->checkState() == Qt::Checked)
    {
      out.push_back(LabelValue(Labels->item(i)->data(Qt::UserRole).toInt()));
    }
  }
  return out;
}

void ReconstructionPanel::selectOnly(const std::vector<LabelValue>& labels)
{
  if (LabelsStale)
  {
    syncLabels();
  }
  for (int i = 0; i < Labels->count(); ++i)
  {
    const auto v = LabelValue(Labels->item(i)->data(Qt::UserRole).toInt());
    Labels->item(i)->setCheckState(
      std::find(labels.begin(), labels.end(), v) != labels.end() ? Qt::Checked : Qt::Unchecked);
  }
}

void ReconstructionPanel::showEvent(QShowEvent* e)
{
  QWidget::showEvent(e);
  if (LabelsStale)
  {
    syncLabels();
  }
}

void ReconstructionPanel::syncLabels()
{
  LabelsStale = false;
  Labels->clear();
  const auto map = TheScene->firstVisible(ObjectKind::Labels);
  if (!map)
  {
    return;
  }
  for (const auto& [value, count] : labelHistogram(*map->labels))
  {
    if (value == 0)
    {
      continue;
    }
    auto* item = new QListWidgetItem(QString("%1  %2 (%3 voxels)")
                                       .arg(value)
                                       .arg(QString::fromStdString(map->table.nameOf(value)))
                                       .arg(count),
      Labels);
    item->setData(Qt::UserRole, int(value));
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(Qt::Unchecked);
  }
}

bool ReconstructionPanel::run()
{
  const auto map = TheScene->firstVisible(ObjectKind::Labels);
  if (!map)
  {
    Window->reportError("no label map is shown: open a segmentation first");
    return false;
  }
  ReconstructionOptions o;
  try
  {
    o = resolvedOptions(options(), map->labels->geometry);
  }
  catch (const std::exception& e)
  {
    Window->reportError(e.what());
    return false;
  }
  const auto labels = map->labels;
  const LabelTable table = map->table;
  const auto which = selectedLabels();
  const std::string group =
    "reconstruction " + std::to_string(++Runs) + " (" + toString(o.method) + ")";
  auto objects = std::make_shared<std::vector<SceneObjectPtr>>();
  auto text = std::make_shared<std::string>();
  const bool started = Window->runJob(
    "reconstruction",
    [=](const ProgressCallback& progress)
    {
      const auto surfaces = reconstructTissues(*labels, which, o, progress);
      std::ostringstream s;
      s.setf(std::ios::fixed);
      s.precision(1);
      s << toString(o.method) << ", grid " << o.resolution << " mm";
      if (o.method == ReconstructionMethod::MLS || o.method == ReconstructionMethod::Poisson)
      {
        s << ", " << toString(o.fit) << " fit, support " << o.support << " mm, k " << o.neighbours;
      }
      s << "\n";
      for (const auto& t : surfaces)
      {
        const std::string name = table.nameOf(t.label);
        s << t.label << " " << name << ": " << t.mesh.triangles.size() << " triangles, "
          << t.meshVolume / 1000 << " mL (labels " << t.labelVolume / 1000 << " mL)"
          << (t.closed ? "" : ", NOT CLOSED");
        if (t.methodReason != "requested")
        {
          s << ", " << t.method << " (" << t.methodReason << ")";
        }
        s << "\n";
        for (const auto& w : t.warnings)
        {
          s << "   warning: " << w << "\n";
        }
        if (!t.mesh.empty())
        {
          objects->push_back(makeMeshObject(name, meshRoleForName(name), t.mesh, group, &table));
        }
      }
      *text = s.str();
    },
    [this, objects, text]
    {
      TheScene->add(*objects);
      Summary->setPlainText(QString::fromStdString(*text));
      emit finished(true);
    });
  if (started)
  {
    Summary->setPlainText("reconstructing ...");
    connect(Window->currentJob(),
      &BackgroundJob::finished,
      this,
      [this](bool ok, bool cancelled)
      {
        if (!ok)
        {
          Summary->setPlainText(cancelled ? "cancelled" : "failed");
          emit finished(false);
        }
      });
  }
  return started;
}

} // namespace gravida
