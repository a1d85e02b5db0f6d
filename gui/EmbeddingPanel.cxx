#include "EmbeddingPanel.h"

#include "DataLoader.h"
#include "MainWindow.h"
#include "ModelFolder.h"
#include "Scene.h"
#include "WomanBody.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QPushButton>
#include <QTextBrowser>
#include <QVBoxLayout>

#include <set>

namespace gravida
{
namespace
{
QString fixed(double v, int digits = 2)
{
  return QString::number(v, 'f', digits);
}

QString residualTable(const LandmarkRegistrationResult& r)
{
  QString html =
    "<table border=0 cellspacing=4><tr><th align=left>landmark</th><th>residual (mm)</th></tr>";
  for (const auto& x : r.residuals)
  {
    html += QString("<tr><td>%1</td><td align=right>%2</td></tr>")
              .arg(QString::fromStdString(x.label))
              .arg(fixed(x.distance));
  }
  html += QString("</table><p>%1 fit, RMS <b>%2 mm</b>, scale %3</p>")
            .arg(toString(r.mode))
            .arg(fixed(r.rms, 3))
            .arg(fixed(r.scale, 4));
  return html;
}
} // namespace

EmbeddingPanel::EmbeddingPanel(Scene* scene, MainWindow* window)
  : QWidget(window)
  , TheScene(scene)
  , Window(window)
{
  setObjectName("embeddingPanel");
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  Ufu = new QComboBox(this);
  Ufu->setObjectName("ufuGroup");
  UfuLandmarks = new QComboBox(this);
  UfuLandmarks->setObjectName("ufuLandmarks");
  Body = new QComboBox(this);
  Body->setObjectName("bodyChoice");
  BodyLandmarks = new QComboBox(this);
  Stature = new QDoubleSpinBox(this);
  Stature->setRange(1400, 2000);
  Stature->setValue(1670);
  Stature->setSuffix(" mm");
  Similarity = new QCheckBox("scale the UFU too (similarity)", this);
  form->addRow("UFU meshes", Ufu);
  form->addRow("UFU landmarks", UfuLandmarks);
  form->addRow("Body", Body);
  form->addRow("Body landmarks", BodyLandmarks);
  form->addRow("Stature", Stature);
  form->addRow("", Similarity);
  layout->addLayout(form);
  auto* buttons = new QHBoxLayout;
  Register = new QPushButton("Register", this);
  Embed = new QPushButton("Embed", this);
  Embed->setObjectName("embedButton");
  Save = new QPushButton("Save model...", this);
  Save->setEnabled(false);
  for (auto* b : { Register, Embed, Save })
  {
    buttons->addWidget(b);
  }
  layout->addLayout(buttons);
  Results = new QTextBrowser(this);
  Results->setObjectName("embeddingResults");
  layout->addWidget(Results, 1);

  connect(Register, &QPushButton::clicked, this, [this] { registerOnly(); });
  connect(Embed, &QPushButton::clicked, this, [this] { embed(); });
  connect(Save,
    &QPushButton::clicked,
    this,
    [this]
    {
      if (!Model)
      {
        return;
      }
      const QString dir = QFileDialog::getExistingDirectory(this, "Save the model into a folder");
      if (dir.isEmpty())
      {
        return;
      }
      try
      {
        writeModelFolder(dir.toStdString(), *Model);
      }
      catch (const std::exception& e)
      {
        Window->reportError(e.what());
      }
    });
  connect(Body,
    qOverload<int>(&QComboBox::currentIndexChanged),
    this,
    [this]
    {
      Stature->setEnabled(Body->currentData().toInt() == 0);
      BodyLandmarks->setEnabled(Body->currentData().toInt() != 0);
    });
  connect(scene, &Scene::objectsAdded, this, &EmbeddingPanel::syncChoices);
  connect(scene, &Scene::objectRemoved, this, &EmbeddingPanel::syncChoices);
  syncChoices();
}

void EmbeddingPanel::syncChoices()
{
  const QString ufu = Ufu->currentText();
  const int ufuLm = UfuLandmarks->currentData().toInt(), body = Body->currentData().toInt(),
            bodyLm = BodyLandmarks->currentData().toInt();
  Ufu->clear();
  UfuLandmarks->clear();
  Body->clear();
  BodyLandmarks->clear();
  std::set<std::string> groups;
  Body->addItem("built-in woman", 0);
  for (const auto& o : TheScene->objects())
  {
    if (o->kind == ObjectKind::Mesh && o->role == MeshRole::Tissue && !groups.count(o->group))
    {
      groups.insert(o->group);
      Ufu->addItem(QString::fromStdString(o->group));
    }
    if (o->kind == ObjectKind::Mesh && o->role == MeshRole::Body)
    {
      Body->addItem(QString::fromStdString(o->group + ": " + o->name), o->id);
    }
    if (o->kind == ObjectKind::Landmarks)
    {
      const QString name = QString::fromStdString(o->group + ": " + o->name);
      UfuLandmarks->addItem(name, o->id);
      BodyLandmarks->addItem(name, o->id);
    }
  }
  auto restore = [](QComboBox* c, int data)
  {
    const int i = c->findData(data);
    if (i >= 0)
    {
      c->setCurrentIndex(i);
    }
  };
  if (Ufu->findText(ufu) >= 0)
  {
    Ufu->setCurrentText(ufu);
  }
  restore(UfuLandmarks, ufuLm);
  restore(Body, body);
  restore(BodyLandmarks, bodyLm);
}

void EmbeddingPanel::selectUfu(const QString& group, int landmarkSet)
{
  Ufu->setCurrentText(group);
  const int i = UfuLandmarks->findData(landmarkSet);
  if (i >= 0)
  {
    UfuLandmarks->setCurrentIndex(i);
  }
}

EmbeddingPanel::Choice EmbeddingPanel::choice() const
{
  Choice c;
  const std::string group = Ufu->currentText().toStdString();
  for (const auto& o : TheScene->objects())
  {
    if (o->kind == ObjectKind::Mesh && o->group == group && o->role == MeshRole::Tissue)
    {
      c.ufu.emplace_back(o->name, o->mesh);
    }
  }
  if (c.ufu.empty())
  {
    throw std::invalid_argument(
      "choose the UFU's tissue meshes (open a phantom or reconstruct one)");
  }
  const auto ufuLm = TheScene->find(UfuLandmarks->currentData().toInt());
  if (!ufuLm)
  {
    throw std::invalid_argument(
      "choose the UFU's landmarks (the femoral heads and the L3/L4 disc)");
  }
  c.ufuLandmarks = ufuLm->landmarks;
  if (const int bodyId = Body->currentData().toInt())
  {
    const auto body = TheScene->find(bodyId);
    const auto lm = TheScene->find(BodyLandmarks->currentData().toInt());
    if (!body || !lm)
    {
      throw std::invalid_argument(
        "a body mesh needs its landmark set (femoral heads and L3/L4 disc)");
    }
    c.body = body->mesh;
    c.bodyName = body->name;
    c.bodyLandmarks = lm->landmarks;
  }
  return c;
}

UfuEmbeddingInput EmbeddingPanel::Choice::input() const
{
  UfuEmbeddingInput in;
  for (const auto& [name, mesh] : ufu)
  {
    in.ufu.push_back({ name, *mesh });
  }
  in.ufuLandmarks = ufuLandmarks;
  if (body)
  {
    in.body = *body;
    in.bodyLandmarks = bodyLandmarks;
    in.detectBodyFrame = true;
    in.bodyName = bodyName;
  }
  return in;
}

const LandmarkSet& EmbeddingPanel::builtInLandmarks(double stature)
{
  // The built-in woman's landmarks follow from her calibrated shape: made once per stature.
  auto it = BuiltInLandmarks.find(stature);
  if (it == BuiltInLandmarks.end())
  {
    it =
      BuiltInLandmarks.emplace(stature, WomanBody(BodyParameters::forStature(stature)).landmarks())
        .first;
  }
  return it->second;
}

std::optional<LandmarkRegistrationResult> EmbeddingPanel::registerOnly()
{
  try
  {
    const Choice c = choice();
    const LandmarkSet& fixed = c.body ? c.bodyLandmarks : builtInLandmarks(Stature->value());
    LandmarkRegistrationOptions o;
    o.mode = Similarity->isChecked() ? RegistrationMode::Similarity : RegistrationMode::Rigid;
    const auto r = registerLandmarks(fixed, c.ufuLandmarks, o);
    Results->setHtml("<h3>Registration</h3>" + residualTable(r) +
                     (c.body ? "<p>(the body's landmarks in its file's coordinates)</p>" : ""));
    return r;
  }
  catch (const std::exception& e)
  {
    Window->reportError(QString("registration: ") + e.what());
    return std::nullopt;
  }
}

bool EmbeddingPanel::embed()
{
  Choice chosen;
  try
  {
    chosen = choice();
  }
  catch (const std::exception& e)
  {
    Window->reportError(QString("embedding: ") + e.what());
    return false;
  }
  const bool builtIn = Body->currentData().toInt() == 0;
  const double stature = Stature->value();
  UfuEmbeddingOptions options;
  options.similarity = Similarity->isChecked();
  const std::string group = "embedding " + std::to_string(++Runs);
  auto model = std::make_shared<WomanModel>();
  auto report = std::make_shared<EmbeddingReport>();
  auto objects = std::make_shared<std::vector<SceneObjectPtr>>();
  const bool started = Window->runJob(
    "embedding",
    [=](const ProgressCallback& progress)
    {
      // The meshes are copied here, on the worker, not on the GUI thread.
      UfuEmbeddingInput in = chosen.input();
      if (builtIn)
      {
        const WomanBody body(BodyParameters::forStature(stature));
        setBuiltInBody(in,
          body,
          4.0,
          [&](double f, const std::string& s) { reportProgress(progress, 0.2 * f, "body: " + s); });
      }
      *model = embedUfu(in,
        options,
        report.get(),
        [&](double f, const std::string& s) { reportProgress(progress, 0.2 + 0.75 * f, s); });
      objects->push_back(makeMeshObject("body", MeshRole::Body, model->body, group));
      objects->back()->regions = model->bodyRegions;
      for (const auto& m : model->ufu)
      {
        objects->push_back(makeMeshObject(m.name, MeshRole::Tissue, m.mesh, group + "/ufu"));
      }
      for (const auto& m : model->skeleton)
      {
        objects->push_back(makeMeshObject(m.name, MeshRole::Skeleton, m.mesh, group + "/skeleton"));
      }
      if (!model->ufuCollision.empty())
      {
        objects->push_back(makeMeshObject(
          "ufu (collision)", MeshRole::Collision, model->ufuCollision, group + "/collision"));
      }
      if (!model->bodyCollision.empty())
      {
        objects->push_back(makeMeshObject(
          "body (collision)", MeshRole::Collision, model->bodyCollision, group + "/collision"));
      }
      auto lm = std::make_shared<SceneObject>();
      lm->kind = ObjectKind::Landmarks;
      lm->name = "body landmarks";
      lm->group = group;
      lm->landmarks = model->landmarks;
      lm->color = { 1.0, 0.5, 0.1 };
      objects->push_back(lm);
    },
    [this, model, report, objects]
    {
      Model = std::move(*model);
      Report = std::move(*report);
      // The placed unit goes into the body's frame: the crosshair follows it.
      TheScene->add(*objects);
      Save->setEnabled(true);
      showReport();
      emit finished(true);
    });
  if (started)
  {
    Results->setHtml("<p>embedding ...</p>");
  }
  return started;
}

void EmbeddingPanel::showReport()
{
  const EmbeddingChecks& c = Report.checks;
  auto mark = [](bool ok)
  {
    return ok ? QString("<font color=green>yes</font>")
              : QString("<font color=red><b>NO</b></font>");
  };
  QString html = "<h3>Registration</h3>" + residualTable(Report.registration);
  html += "<h3>Checks</h3><table cellspacing=4>";
  html += QString(
    "<tr><td>inside the body</td><td>%1 (%2 points outside; skin clearance %3 mm)</td></tr>")
            .arg(mark(c.insideBody))
            .arg(c.ufuPointsOutsideBody)
            .arg(fixed(c.skinClearance, 1));
  html += QString("<tr><td>in the pelvic region</td><td>%1 %</td></tr>")
            .arg(fixed(100 * c.pelvicRegionFraction, 1));
  html += QString("<tr><td>clear of the skeleton</td><td>%1 (clearance %2 mm)</td></tr>")
            .arg(mark(c.clearOfSkeleton))
            .arg(fixed(c.skeletonClearance, 1));
  html += "</table>";
  html += QString("<p>collision models: UFU %1, body %2, skeleton %3 triangles</p>")
            .arg(Report.ufu.collisionTriangles)
            .arg(Report.body.collisionTriangles)
            .arg(Report.skeleton.collisionTriangles);
  for (const auto& w : Report.warnings)
  {
    html +=
      "<p><font color=#c60>warning: " + QString::fromStdString(w).toHtmlEscaped() + "</font></p>";
  }
  for (const auto& n : Report.notes)
  {
    html += "<p>note: " + QString::fromStdString(n).toHtmlEscaped() + "</p>";
  }
  Results->setHtml(html);
}

double EmbeddingPanel::stature() const
{
  return Stature->value();
}

bool EmbeddingPanel::similarity() const
{
  return Similarity->isChecked();
}

void EmbeddingPanel::setBodyChoice(double statureMm, bool similarity)
{
  Stature->setValue(statureMm);
  Similarity->setChecked(similarity);
}

} // namespace gravida
