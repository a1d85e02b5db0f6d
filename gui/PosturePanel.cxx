#include "PosturePanel.h"

#include "SceneModel.h"

#include "BackgroundJob.h"
#include "DataLoader.h"
#include "MainWindow.h"
#include "ModelFolder.h"
#include "Scene.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMetaObject>
#include <QPointer>
#include <QPushButton>
#include <QTextBrowser>
#include <QVBoxLayout>

#include <vtkPolyData.h>

#include <chrono>
#include <set>

namespace gravida
{
namespace
{
QString fixed(double v, int digits = 2)
{
  return QString::number(v, 'f', digits);
}

TriangleMesh moved(TriangleMesh m, const Eigen::Isometry3d& motion)
{
  for (auto& p : m.points)
  {
    p = motion * p;
  }
  return m;
}

QString statusOf(const PostureSimulator& sim)
{
  const PostureReport& r = sim.report();
  switch (sim.stage())
  {
  case PostureSimulator::Stage::Motion:
    return QString("motion: t = %1 of %2 s, %3 steps, %4 CG iterations")
      .arg(fixed(sim.time()))
      .arg(fixed(sim.duration()))
      .arg(r.steps)
      .arg(r.cgIterations);
  case PostureSimulator::Stage::Equilibrium:
    return QString("equilibrium: round %1, %2 steps, force residual %3")
      .arg(r.augmentRounds + 1)
      .arg(r.steps)
      .arg(QString::number(r.forceResidual, 'g', 3));
  case PostureSimulator::Stage::Done:
    return QString("done: %1 in %2 steps")
      .arg(r.converged ? "converged" : "NOT converged")
      .arg(r.steps);
  }
  return {};
}
} // namespace

// What the worker hands to the GUI thread: geometry prepared off the GUI thread.
struct PosturePanel::Live
{
  SceneObjectPtr body, lattice, bodyCollision;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  std::vector<std::pair<int, SceneObjectPtr>> baked; ///< the unit's meshes with the motion in them
  QString status;
};

PosturePanel::PosturePanel(Scene* scene, MainWindow* window)
  : QWidget(window)
  , TheScene(scene)
  , Window(window)
  , PauseFlag(std::make_shared<std::atomic<bool>>(false))
{
  setObjectName("posturePanel");
  const PostureOptions defaults;
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  Model = new QComboBox(this);
  Model->setObjectName("postureModel");
  PostureChoice = new QComboBox(this);
  PostureChoice->addItem("standing", int(Posture::Standing));
  PostureChoice->addItem("supine", int(Posture::Supine));
  auto spin = [this](double lo, double hi, double value, int decimals, const QString& suffix)
  {
    auto* s = new QDoubleSpinBox(this);
    s->setRange(lo, hi);
    s->setDecimals(decimals);
    s->setValue(value);
    s->setSuffix(suffix);
    return s;
  };
  Angle = spin(-90, 90, defaults.angleDegrees, 1, " deg");
  Angle->setObjectName("postureAngle");
  Young = spin(0.1, 10000, defaults.material.youngModulus, 1, " kPa");
  Poisson = spin(0, 0.499, defaults.material.poissonRatio, 3, "");
  Poisson->setSingleStep(0.01);
  Cell = spin(5, 60, defaults.cellSize, 1, " mm");
  Cell->setObjectName("postureCell");
  Wall = spin(0, 50, defaults.wallThickness, 1, " mm");
  ShowLattice = new QCheckBox("show the lattice in 3-D", this);
  form->addRow("Model", Model);
  form->addRow("Posture", PostureChoice);
  form->addRow("Angle (fundus forward)", Angle);
  form->addRow("Young's modulus", Young);
  form->addRow("Poisson ratio", Poisson);
  form->addRow("Lattice cell", Cell);
  form->addRow("Abdominal wall", Wall);
  form->addRow("", ShowLattice);
  layout->addLayout(form);
  auto* buttons = new QHBoxLayout;
  RunButton = new QPushButton("Run", this);
  RunButton->setObjectName("postureRun");
  PauseButton = new QPushButton("Pause", this);
  StepButton = new QPushButton("Step", this);
  ResetButton = new QPushButton("Reset", this);
  SaveButton = new QPushButton("Save model...", this);
  for (auto* b : { RunButton, PauseButton, StepButton, ResetButton, SaveButton })
  {
    buttons->addWidget(b);
  }
  PauseButton->setEnabled(false);
  SaveButton->setEnabled(false);
  layout->addLayout(buttons);
  Status = new QLabel("no simulation", this);
  Status->setObjectName("postureStatus");
  Status->setWordWrap(true);
  layout->addWidget(Status);
  Results = new QTextBrowser(this);
  Results->setObjectName("postureResults");
  layout->addWidget(Results, 1);

  connect(RunButton, &QPushButton::clicked, this, [this] { run(); });
  connect(PauseButton, &QPushButton::clicked, this, [this] { pause(); });
  connect(StepButton, &QPushButton::clicked, this, [this] { step(); });
  connect(ResetButton, &QPushButton::clicked, this, [this] { reset(); });
  connect(SaveButton,
    &QPushButton::clicked,
    this,
    [this]
    {
      if (!Result)
      {
        return;
      }
      const QString dir =
        QFileDialog::getExistingDirectory(this, "Save the standing model into a folder");
      if (dir.isEmpty())
      {
        return;
      }
      try
      {
        writeModelFolder(dir.toStdString(), Result->model);
      }
      catch (const std::exception& e)
      {
        Window->reportError(e.what());
      }
    });
  connect(ShowLattice,
    &QCheckBox::toggled,
    this,
    [this](bool on)
    {
      if (LatticeId >= 0)
      {
        TheScene->setVisible(LatticeId, on);
      }
    });
  connect(scene, &Scene::objectsAdded, this, &PosturePanel::syncChoices);
  connect(scene, &Scene::objectRemoved, this, &PosturePanel::syncChoices);
  syncChoices();
}

PosturePanel::~PosturePanel()
{
  *PauseFlag = true;
}

QStringList PosturePanel::modelGroups() const
{
  std::set<std::string> bodies, collisions, landmarks, tissues;
  for (const auto& o : TheScene->objects())
  {
    if (o->kind == ObjectKind::Mesh && o->role == MeshRole::Body)
    {
      bodies.insert(o->group);
    }
    if (o->kind == ObjectKind::Mesh && o->name == "ufu (collision)")
    {
      collisions.insert(o->group);
    }
    if (o->kind == ObjectKind::Mesh && o->role == MeshRole::Tissue)
    {
      tissues.insert(o->group);
    }
    if (o->kind == ObjectKind::Landmarks && hasLandmarks(o->landmarks))
    {
      landmarks.insert(o->group);
    }
  }
  QStringList out;
  for (const auto& g : bodies)
  {
    if (collisions.count(g + "/collision") && tissues.count(g + "/ufu") && landmarks.count(g))
    {
      out << QString::fromStdString(g);
    }
  }
  return out;
}

void PosturePanel::syncChoices()
{
  const QString current = Model->currentText();
  Model->clear();
  Model->addItems(modelGroups());
  if (Model->findText(current) >= 0)
  {
    Model->setCurrentText(current);
  }
  else if (Model->count() > 0)
  {
    Model->setCurrentIndex(Model->count() - 1); // the newest model
  }
}

void PosturePanel::selectModel(const QString& group)
{
  Model->setCurrentText(group);
}

void PosturePanel::setAngle(double degrees)
{
  Angle->setValue(degrees);
}

void PosturePanel::setMaterial(double youngKpa, double poisson)
{
  Young->setValue(youngKpa);
  Poisson->setValue(poisson);
}

void PosturePanel::setCellSize(double mm)
{
  Cell->setValue(mm);
}

void PosturePanel::remember(int id)
{
  if (Originals.count(id))
  {
    return;
  }
  if (const auto o = TheScene->find(id))
  {
    SceneObject copy;
    copy.mesh = o->mesh;
    copy.polyData = o->polyData;
    copy.display = o->display;
    Originals.emplace(id, std::move(copy));
  }
}

WomanModel PosturePanel::assemble(const std::string& group)
{
  SceneModelIds ids;
  WomanModel m = sceneModel(*TheScene, group, &ids);
  BodyId = ids.body;
  UfuIds = ids.ufu;
  BodyCollisionIds = ids.bodyCollision;
  if (BodyId < 0 || m.ufu.empty() || m.ufuCollision.empty() || m.landmarks.empty())
  {
    throw std::invalid_argument(
      "the model '" + group +
      "' needs a body, the unit's tissues, its collision model and the three landmarks (open a "
      "model folder or embed a unit first)");
  }
  return m;
}

void PosturePanel::setControlsEnabled(bool enabled)
{
  for (QWidget* w :
    std::initializer_list<QWidget*>{ Model, PostureChoice, Angle, Young, Poisson, Cell, Wall })
  {
    w->setEnabled(enabled);
  }
}

void PosturePanel::showStatus(const QString& text)
{
  Status->setText(text);
}

bool PosturePanel::run()
{
  return start(-1);
}

bool PosturePanel::step()
{
  return start(1);
}

void PosturePanel::pause()
{
  *PauseFlag = true;
}

bool PosturePanel::start(int maxSteps)
{
  if (Running)
  {
    return false;
  }
  if (Sim && Sim->stage() == PostureSimulator::Stage::Done)
  {
    showStatus("the simulation is finished: Reset to run it again");
    return false;
  }
  std::shared_ptr<WomanModel> model;
  PostureOptions options;
  if (!Sim)
  {
    try
    {
      Group = Model->currentText().toStdString();
      model = std::make_shared<WomanModel>(assemble(Group));
      options.posture = Posture(PostureChoice->currentData().toInt());
      options.angleDegrees = Angle->value();
      options.material = { Young->value(), Poisson->value() };
      options.cellSize = Cell->value();
      options.wallThickness = Wall->value();
      options.validate();
    }
    catch (const std::exception& e)
    {
      Window->reportError(QString("posture: ") + e.what());
      return false;
    }
    remember(BodyId);
    for (int id : UfuIds)
    {
      remember(id);
    }
    for (int id : BodyCollisionIds)
    {
      remember(id);
    }
  }
  *PauseFlag = false;
  auto simulator = std::make_shared<std::shared_ptr<PostureSimulator>>(Sim);
  auto result = std::make_shared<std::optional<PostureResult>>();
  auto last = std::make_shared<Live>();
  const std::string group = Group;
  const bool lattice = ShowLattice->isChecked() || LatticeId >= 0;
  const std::vector<int> ufuIds = UfuIds;
  std::map<int, std::shared_ptr<const TriangleMesh>> originalUfu;
  for (int id : UfuIds)
  {
    originalUfu[id] = Originals.at(id).mesh;
  }
  const std::shared_ptr<const TriangleMesh> bodyTemplate = Originals.at(BodyId).mesh;
  QPointer<PosturePanel> self(this);
  const auto pause = PauseFlag;
  // A live frame: the body's and the lattice's new shapes and the unit's motion.
  auto frame = [=](const PostureSimulator& sim)
  {
    auto live = std::make_shared<Live>();
    TriangleMesh body = *bodyTemplate;
    body.points = sim.body();
    live->body = makeMeshObject("body", MeshRole::Body, std::move(body), group);
    if (lattice)
    {
      live->lattice = makeMeshObject(
        "lattice", MeshRole::Other, latticeBoundary(sim.lattice(), sim.latticeNodes()), group);
    }
    live->motion = sim.ufuMotion();
    live->status = statusOf(sim);
    return live;
  };
  Running = true;
  setControlsEnabled(false);
  RunButton->setEnabled(false);
  StepButton->setEnabled(false);
  ResetButton->setEnabled(false);
  PauseButton->setEnabled(true);
  showStatus(Sim ? "running" : "building the lattice ...");
  const bool started = Window->runJob(
    "posture",
    [=](const ProgressCallback& progress)
    {
      if (!*simulator)
      {
        *simulator = std::make_shared<PostureSimulator>(*model,
          options,
          [&](double f, const std::string& s) { reportProgress(progress, 0.1 * f, s); });
      }
      PostureSimulator& sim = **simulator;
      // The steps report below; the simulator must not keep this job's callback.
      sim.setProgress({});
      auto lastFrame = std::chrono::steady_clock::now();
      int steps = 0;
      while (sim.stage() != PostureSimulator::Stage::Done && !*pause &&
             (maxSteps < 0 || steps < maxSteps))
      {
        sim.step();
        ++steps;
        const double f = sim.stage() == PostureSimulator::Stage::Motion
                           ? 0.1 + 0.6 * sim.time() / std::max(sim.duration(), 1e-9)
                           : 0.7 + 0.3 * std::min(1.0,
                                                 double(sim.report().augmentRounds) /
                                                   std::max(1, options.maxAugmentRounds));
        reportProgress(
          progress, f, sim.stage() == PostureSimulator::Stage::Motion ? "motion" : "equilibrium");
        const auto now = std::chrono::steady_clock::now();
        if (now - lastFrame > std::chrono::milliseconds(300))
        {
          lastFrame = now;
          const auto live = frame(sim);
          QMetaObject::invokeMethod(
            self.data(),
            [self, live]
            {
              if (self)
                self->apply(*live);
            },
            Qt::QueuedConnection);
        }
      }
      // The state at the stop, with the unit's motion baked into its meshes.
      *last = *frame(sim);
      for (const auto& [id, mesh] : originalUfu)
      {
        last->baked.emplace_back(
          id, makeMeshObject("", MeshRole::Other, moved(*mesh, last->motion), group));
      }
      if (sim.stage() == PostureSimulator::Stage::Done)
      {
        *result = sim.result();
        if (!(*result)->model.bodyCollision.empty())
        {
          last->bodyCollision =
            makeMeshObject("", MeshRole::Collision, (*result)->model.bodyCollision, group);
        }
      }
    },
    [this, simulator, result, last]
    {
      Sim = *simulator;
      apply(*last);
      for (const auto& [id, geometry] : last->baked)
      {
        TheScene->setMeshGeometry(id, *geometry);
        TheScene->setMotion(id, Eigen::Isometry3d::Identity());
      }
      if (last->bodyCollision)
      {
        for (int id : BodyCollisionIds)
        {
          TheScene->setMeshGeometry(id, *last->bodyCollision);
        }
      }
      if (*result)
      {
        Result = std::move(*result);
        showReport();
        SaveButton->setEnabled(true);
      }
    });
  if (!started)
  {
    Running = false;
    setControlsEnabled(!Sim);
    RunButton->setEnabled(true);
    StepButton->setEnabled(true);
    ResetButton->setEnabled(true);
    PauseButton->setEnabled(false);
    return false;
  }
  connect(Window->currentJob(),
    &BackgroundJob::finished,
    this,
    [this, simulator](bool ok, bool)
    {
      Running = false;
      if (!Sim)
      {
        Sim = *simulator; // cancelled or failed after the lattice was built
      }
      PauseButton->setEnabled(false);
      ResetButton->setEnabled(true);
      const bool done = Sim && Sim->stage() == PostureSimulator::Stage::Done;
      RunButton->setEnabled(!done);
      StepButton->setEnabled(!done);
      setControlsEnabled(!Sim);
      if (Sim)
      {
        showStatus(statusOf(*Sim) + (ok ? "" : " (stopped)"));
      }
      emit stopped(ok && done);
    });
  return true;
}

void PosturePanel::apply(const Live& live)
{
  if (BodyId >= 0 && live.body)
  {
    TheScene->setMeshGeometry(BodyId, *live.body);
  }
  for (int id : UfuIds)
  {
    TheScene->setMotion(id, live.motion);
  }
  if (live.lattice)
  {
    if (LatticeId < 0 || !TheScene->find(LatticeId))
    {
      auto o = std::make_shared<SceneObject>(*live.lattice);
      o->name = "lattice";
      o->group = Group + "/simulation";
      o->color = { 0.3, 0.6, 1.0 };
      o->opacity = 0.2;
      o->outline = false;
      o->visible = ShowLattice->isChecked();
      TheScene->add({ o });
      LatticeId = o->id;
    }
    else
    {
      TheScene->setMeshGeometry(LatticeId, *live.lattice);
    }
  }
  showStatus(live.status);
  emit updated();
}

void PosturePanel::reset()
{
  if (Running)
  {
    return;
  }
  for (const auto& [id, geometry] : Originals)
  {
    TheScene->setMeshGeometry(id, geometry);
    TheScene->setMotion(id, Eigen::Isometry3d::Identity());
  }
  Originals.clear();
  if (LatticeId >= 0)
  {
    TheScene->remove(LatticeId);
    LatticeId = -1;
  }
  Sim.reset();
  Result.reset();
  SaveButton->setEnabled(false);
  RunButton->setEnabled(true);
  StepButton->setEnabled(true);
  setControlsEnabled(true);
  showStatus("no simulation");
  Results->clear();
}

void PosturePanel::showReport()
{
  const PostureReport& r = Result->report;
  auto stats = [](const DistanceStatistics& d)
  {
    return QString("min %1, p5 %2, median %3 mm")
      .arg(fixed(d.min, 1))
      .arg(fixed(d.p5, 1))
      .arg(fixed(d.median, 1));
  };
  QString html =
    QString("<h3>%1</h3>").arg(r.converged ? "Converged" : "<font color=red>Not converged</font>");
  html += "<table cellspacing=4>";
  html +=
    QString("<tr><td>unit turned</td><td>%1 degrees</td></tr>").arg(fixed(r.ufuRotationDegrees, 1));
  html += QString("<tr><td>steps</td><td>%1 (%2 of the motion), %3 CG iterations, %4 s</td></tr>")
            .arg(r.steps)
            .arg(r.dynamicSteps)
            .arg(r.cgIterations)
            .arg(fixed(r.seconds, 1));
  html += QString("<tr><td>residuals</td><td>force %1, last solve %2</td></tr>")
            .arg(QString::number(r.forceResidual, 'g', 3))
            .arg(QString::number(r.relativeResidual, 'g', 3));
  html += QString("<tr><td>lattice</td><td>%1 cells of %2 mm, %3 nodes (%4 fixed)</td></tr>")
            .arg(r.cells)
            .arg(fixed(r.cellSize, 1))
            .arg(r.nodes)
            .arg(r.fixedNodes);
  html += QString("<tr><td>largest displacement</td><td>%1 mm</td></tr>")
            .arg(fixed(r.maxDisplacement, 1));
  html +=
    QString("<tr><td>deepest penetration</td><td>%1 mm</td></tr>").arg(fixed(r.maxPenetration, 2));
  html += QString("<tr><td>skin to %1, before</td><td>%2</td></tr>")
            .arg(QString::fromStdString(r.uterusTissue))
            .arg(stats(r.skinToUterusBefore));
  html += QString("<tr><td>after</td><td>%1</td></tr>").arg(stats(r.skinToUterusAfter));
  html += "</table>";
  for (const auto& w : r.warnings)
  {
    html +=
      "<p><font color=#c60>warning: " + QString::fromStdString(w).toHtmlEscaped() + "</font></p>";
  }
  for (const auto& n : r.notes)
  {
    html += "<p>note: " + QString::fromStdString(n).toHtmlEscaped() + "</p>";
  }
  Results->setHtml(html);
}

PostureOptions PosturePanel::controls() const
{
  PostureOptions o;
  o.posture = Posture(PostureChoice->currentData().toInt());
  o.angleDegrees = Angle->value();
  o.material.youngModulus = Young->value();
  o.material.poissonRatio = Poisson->value();
  o.cellSize = Cell->value();
  return o;
}

void PosturePanel::setControls(const PostureOptions& o)
{
  PostureChoice->setCurrentIndex(PostureChoice->findData(int(o.posture)));
  setAngle(o.angleDegrees);
  setMaterial(o.material.youngModulus, o.material.poissonRatio);
  setCellSize(o.cellSize);
}

} // namespace gravida
