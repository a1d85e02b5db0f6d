#include "VoxelPanel.h"

#include "DataLoader.h"
#include "LabelTableIO.h"
#include "MainWindow.h"
#include "Scene.h"
#include "SceneModel.h"
#include "TissuePropertiesIO.h"
#include "VoxelizeCommand.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <sstream>

namespace gravida
{

VoxelPanel::VoxelPanel(Scene* scene, MainWindow* window)
  : QWidget(window)
  , TheScene(scene)
  , Window(window)
{
  setObjectName("voxelPanel");
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  Model = new QComboBox(this);
  Model->setObjectName("voxelModel");
  Model->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  Model->setMinimumContentsLength(12);
  Spacing = new QDoubleSpinBox(this);
  Spacing->setRange(0.5, 20);
  Spacing->setDecimals(2);
  Spacing->setSingleStep(0.5);
  Spacing->setValue(2);
  Spacing->setSuffix(" mm");
  FrequencyMhz = new QDoubleSpinBox(this);
  FrequencyMhz->setRange(1e-5, 1e4); // 10 Hz - 10 GHz, Gabriel's range
  FrequencyMhz->setDecimals(6); // 10 Hz is 0.00001 MHz
  FrequencyMhz->setValue(64);
  FrequencyMhz->setSuffix(" MHz");
  SelfCheck = new QCheckBox("check self-crossings", this);
  SelfCheck->setToolTip("refuse a mesh that crosses itself (CGAL), as gravida voxelize does");
  SelfCheck->setChecked(true);
  form->addRow("Model", Model);
  form->addRow("Voxel size", Spacing);
  form->addRow("Frequency", FrequencyMhz);
  form->addRow("", SelfCheck);
  layout->addLayout(form);
  Estimate = new QLabel(this);
  Estimate->setWordWrap(true);
  layout->addWidget(Estimate);
  auto* buttons = new QGridLayout;
  Run = new QPushButton("Voxelize", this);
  Run->setObjectName("voxelRun");
  Save = new QPushButton("Save...", this);
  Save->setToolTip("write the voxel model folder gravida voxelize writes");
  Save->setEnabled(false);
  buttons->addWidget(Run, 0, 0);
  buttons->addWidget(Save, 0, 1);
  layout->addLayout(buttons);
  Status = new QLabel("no voxel model", this);
  Status->setObjectName("voxelStatus");
  Status->setWordWrap(true);
  layout->addWidget(Status);
  Table = new QTableWidget(0, 7, this);
  Table->setObjectName("voxelTable");
  Table->setHorizontalHeaderLabels(
    { "label", "tissue", "voxels", "volume (ml)", "mass (g)", "σ (S/m)", "εr" });
  Table->verticalHeader()->hide();
  Table->setEditTriggers(QAbstractItemView::NoEditTriggers);
  Table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  Table->setMinimumWidth(120); // scrolls sideways in a narrow dock
  layout->addWidget(Table, 1);

  connect(Run, &QPushButton::clicked, this, [this] { voxelize(); });
  connect(Save,
    &QPushButton::clicked,
    this,
    [this]
    {
      const QString dir = QFileDialog::getExistingDirectory(this, "Save the voxel model in");
      if (dir.isEmpty())
      {
        return;
      }
      try
      {
        save(dir.toStdString());
        Status->setText("saved in " + dir);
      }
      catch (const std::exception& e)
      {
        Window->reportError(QString("voxelize: ") + e.what());
      }
    });
  connect(Spacing, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
    [this] { updateEstimate(); });
  connect(Model, &QComboBox::currentTextChanged, this, [this] { updateEstimate(); });
  connect(FrequencyMhz, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
    [this] { showTable(); });
  connect(scene, &Scene::objectsAdded, this, &VoxelPanel::syncChoices);
  connect(scene, &Scene::objectRemoved, this, &VoxelPanel::syncChoices);
  syncChoices();
}

VoxelPanel::~VoxelPanel() = default;

QStringList VoxelPanel::modelGroups() const
{
  return sceneModelGroupList(*TheScene);
}

void VoxelPanel::syncChoices()
{
  refillChoices(Model, modelGroups());
  updateEstimate();
}

void VoxelPanel::selectModel(const QString& group)
{
  Model->setCurrentText(group);
}

void VoxelPanel::setSpacing(double mm)
{
  Spacing->setValue(mm);
}

void VoxelPanel::setFrequency(double hz)
{
  FrequencyMhz->setValue(hz / 1e6);
}

double VoxelPanel::spacing() const
{
  return Spacing->value();
}

double VoxelPanel::frequency() const
{
  return FrequencyMhz->value() * 1e6;
}

bool VoxelPanel::selfIntersectionCheck() const
{
  return SelfCheck->isChecked();
}

void VoxelPanel::setSelfIntersectionCheck(bool on)
{
  SelfCheck->setChecked(on);
}

void VoxelPanel::updateEstimate()
{
  if (Model->currentText().isEmpty())
  {
    Estimate->setText("open a model folder (or embed a unit) first");
    Run->setEnabled(false);
    return;
  }
  const WomanModel m = sceneModel(*TheScene, Model->currentText().toStdString());
  const std::size_t bytes = voxelModelBytes(m, Spacing->value());
  std::size_t tissues = 1 + m.ufu.size() + (m.skeleton.empty() ? 0 : 1) + (m.fatOuter.empty() ? 0 : 1);
  Estimate->setText(QString("%1 tissues (%2); about %3 MB at its peak")
                      .arg(tissues)
                      .arg(m.fatOuter.empty() ? "no fat layer" : "with the fat layer")
                      .arg(double(bytes) / (1 << 20), 0, 'f', 1));
  Run->setEnabled(true);
}

bool VoxelPanel::voxelize()
{
  const std::string group = Model->currentText().toStdString();
  if (group.empty())
  {
    Window->reportError("voxelize: open a model folder (or embed a unit) first");
    return false;
  }
  auto model = std::make_shared<const WomanModel>(sceneModel(*TheScene, group));
  ModelVoxelizationOptions options;
  options.spacing = Spacing->value();
  options.checkSelfIntersections = SelfCheck->isChecked();
  auto result = std::make_shared<std::optional<VoxelModel>>();
  auto error = std::make_shared<std::string>();
  Run->setEnabled(false);
  Status->setText("voxelising ...");
  const bool started = Window->runJob(
    "voxel model",
    [=](const ProgressCallback& progress)
    {
      try
      {
        *result = voxelizeModel(*model, defaultTissueProperties(), options, progress);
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
    [this, result, error, model, group, options]
    {
      Run->setEnabled(true);
      if (!error->empty())
      {
        Status->setText(QString("no voxel model: ") + error->c_str());
        Window->reportError(QString("voxelize: ") + error->c_str());
        emit voxelized(false);
        return;
      }
      Result = std::move(**result);
      Source = model;
      SourceGroup = group;
      SourceSpacing = options.spacing;
      // The grid as a label map of the scene, shown instead of the others: the slices follow
      // its voxels.
      auto o = std::make_shared<SceneObject>();
      o->kind = ObjectKind::Labels;
      std::ostringstream name;
      name << "voxel model (" << options.spacing << " mm)";
      o->name = name.str();
      o->group = group + "/voxels";
      auto labels = std::make_shared<LabelMap>(Result->labels.geometry);
      std::copy(Result->labels.data.begin(), Result->labels.data.end(), labels->data.begin());
      o->labels = labels;
      for (const auto* t : Result->tissues)
      {
        if (const LabelEntry* e = defaultLabelTable().find(t->label))
        {
          o->table.set(*e);
        }
      }
      if (const LabelEntry* clear = defaultLabelTable().find(0))
      {
        o->table.set(*clear);
      }
      o->opacity = 0.6;
      if (VoxelId >= 0 && TheScene->find(VoxelId))
      {
        TheScene->remove(VoxelId);
      }
      for (const auto& other : TheScene->objects())
      {
        if (other->kind == ObjectKind::Labels && other->visible)
        {
          TheScene->setVisible(other->id, false);
        }
      }
      TheScene->add({ o });
      VoxelId = o->id;
      showTable();
      const auto& g = Result->labels.geometry;
      Status->setText(QString("%1 x %2 x %3 voxels of %4 mm, %5 tissues, %6 s; scroll the slices "
                              "to page through it")
                        .arg(g.size[0])
                        .arg(g.size[1])
                        .arg(g.size[2])
                        .arg(options.spacing)
                        .arg(Result->tissues.size())
                        .arg(Result->seconds, 0, 'f', 2));
      Save->setEnabled(true);
      emit voxelized(true);
    });
  if (!started)
  {
    Run->setEnabled(true);
    Status->setText("another job is running");
  }
  return started;
}

void VoxelPanel::showTable()
{
  if (!Result)
  {
    return;
  }
  const double frequency = FrequencyMhz->value() * 1e6;
  const double voxelMl = Result->labels.geometry.voxelVolume() / 1000.0;
  Table->setRowCount(int(Result->tissues.size()));
  std::map<LabelValue, std::string> details;
  for (std::size_t i = 0; i < Result->tissues.size(); ++i)
  {
    const TissueProperty& t = *Result->tissues[i];
    const Dielectric d = t.dielectricAt(frequency);
    const double ml = double(Result->figures[i].voxels) * voxelMl;
    const QStringList cells{ QString::number(t.label),
      QString::fromStdString(t.name),
      QString::number(Result->figures[i].voxels),
      QString::number(ml, 'f', 1),
      QString::number(ml * t.density * 1e-3 * 1000, 'f', 0),
      QString::number(d.conductivity, 'g', 3),
      QString::number(d.relativePermittivity, 'g', 3) };
    for (int c = 0; c < cells.size(); ++c)
    {
      auto* item = new QTableWidgetItem(cells[c]);
      if (c != 1)
      {
        item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      }
      Table->setItem(int(i), c, item);
    }
    details[t.label] =
      tissuePropertyDetail(t.gabriel, d.conductivity, d.relativePermittivity, frequency, t.density);
  }
  if (auto o = TheScene->find(VoxelId))
  {
    o->labelDetails = details; // read by the status bar under the pointer
  }
}

void VoxelPanel::save(const std::filesystem::path& folder)
{
  if (!Result || !Source)
  {
    throw std::invalid_argument("voxelise a model first");
  }
  VoxelizeJob job;
  job.options.spacing = SourceSpacing;
  job.frequencies = { FrequencyMhz->value() * 1e6 };
  job.outputFolder = folder;
  std::ostringstream log;
  writeVoxelModelFolder(job, *Source, *Result, log);
}

} // namespace gravida
