#include "MainWindow.h"

#include "AtomicFile.h"
#include "BackgroundJob.h"
#include "DataPanel.h"
#include "DisplayPanel.h"
#include "EmbeddingPanel.h"
#include "IOError.h"
#include "LandmarkPanel.h"
#include "PhantomDialog.h"
#include "PosturePanel.h"
#include "FatPanel.h"
#include "ReconstructionPanel.h"
#include "VoxelPanel.h"
#include "SceneSession.h"
#include "BackgroundJob.h"
#include "Scene.h"
#include "SliceView.h"
#include "ViewGrid.h"
#include "ViewWidget.h"
#include "VolumeView.h"

#include <vtkOpenGLRenderWindow.h>

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QImage>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace gravida
{

MainWindow::MainWindow(QWidget* parent)
  : QMainWindow(parent)
{
  setWindowTitle("Gravida workstation");
  setObjectName("mainWindow");
  TheScene = new Scene(this);
  Views = new ViewGrid(TheScene, this);
  setCentralWidget(Views);
  connect(Views, &ViewGrid::screenshotRequested, this, &MainWindow::savePanePicture);
  for (int k = 0; k < 3; ++k)
  {
    connect(Views->slice(k), &SliceView::hovered, this, &MainWindow::showCursorInfo);
  }
  connect(
    TheScene, &Scene::crosshairChanged, this, [this] { showCursorInfo(TheScene->crosshair()); });

  Data = new DataPanel(TheScene, this);
  auto* dataDock = new QDockWidget("Data", this);
  dataDock->setObjectName("dataDock");
  dataDock->setWidget(Data);
  addDockWidget(Qt::LeftDockWidgetArea, dataDock);

  Tools = new QTabWidget(this);
  Tools->setObjectName("tools");
  auto* toolDock = new QDockWidget("Tools", this);
  toolDock->setObjectName("toolDock");
  toolDock->setWidget(Tools);
  addDockWidget(Qt::RightDockWidgetArea, toolDock);
  // One tab per tool, down the dock's side so that all of them show.
  Tools->setTabPosition(QTabWidget::West);
  Display = new DisplayPanel(TheScene, Views->volume(), this);
  Landmarks =
    new LandmarkPanel(TheScene, { Views->slice(0), Views->slice(1), Views->slice(2) }, this);
  Reconstruction = new ReconstructionPanel(TheScene, this);
  Embedding = new EmbeddingPanel(TheScene, this);
  Posture = new PosturePanel(TheScene, this);
  Fat = new FatPanel(TheScene, Views->volume(), this);
  Voxels = new VoxelPanel(TheScene, this);
  // Each in a scroll area, so that the panel may be narrower than its forms.
  for (const auto& [panel, name] : { std::pair<QWidget*, const char*>{ Display, "Display" },
         { Landmarks, "Landmarks" },
         { Reconstruction, "Reconstruct" },
         { Embedding, "Embed" },
         { Posture, "Posture" },
         { Fat, "Fat" },
         { Voxels, "Voxels" } })
  {
    auto* scroll = new QScrollArea(Tools);
    scroll->setWidget(panel);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    Tools->addTab(scroll, name);
  }

  auto* bar = statusBar();
  LpsLabel = new QLabel(this);
  RasLabel = new QLabel(this);
  ValueLabel = new QLabel(this);
  TissueLabel = new QLabel(this);
  for (auto* l : { LpsLabel, RasLabel, ValueLabel, TissueLabel })
  {
    l->setMinimumWidth(90);
    bar->addPermanentWidget(l);
  }
  Progress = new QProgressBar(this);
  Progress->setRange(0, 1000);
  Progress->setMaximumWidth(220);
  Progress->hide();
  CancelButton = new QPushButton("Cancel", this);
  CancelButton->hide();
  bar->addPermanentWidget(Progress);
  bar->addPermanentWidget(CancelButton);
  connect(CancelButton,
    &QPushButton::clicked,
    this,
    [this]
    {
      if (Job)
      {
        Job->cancel();
        statusBar()->showMessage("Cancelling " + Job->title() + " ...");
      }
    });
  buildMenus();
}

MainWindow::~MainWindow() = default;

void MainWindow::fitToSize(int width, int height)
{
  resize(width, height);
  QApplication::processEvents();
  // The views get most of the width: the panels a fifth each at most.
  auto* data = findChild<QDockWidget*>("dataDock");
  auto* tools = findChild<QDockWidget*>("toolDock");
  resizeDocks(
    { data, tools }, { std::min(260, width / 5), std::min(320, width / 5) }, Qt::Horizontal);
  QApplication::processEvents();
  // The docks give way when the size asked for cannot hold them (small screenshots).
  for (const char* dock : { "toolDock", "dataDock" })
  {
    if (size() == QSize(width, height))
    {
      break;
    }
    if (auto* d = findChild<QDockWidget*>(dock))
    {
      d->hide();
    }
    resize(width, height);
    QApplication::processEvents();
  }
}

SliceView* MainWindow::sliceView(int k) const
{
  return Views->slice(k);
}

VolumeView* MainWindow::volumeView() const
{
  return Views->volume();
}

void MainWindow::buildMenus()
{
  QMenu* file = menuBar()->addMenu("&File");
  QAction* open = file->addAction("&Open files...",
    this,
    [this]
    {
      const QStringList files = QFileDialog::getOpenFileNames(this,
        "Open images, label maps, meshes, landmarks",
        QString(),
        "Gravida data (*.nii *.nii.gz *.nrrd *.nhdr *.mha *.mhd *.vtp *.stl *.ply *.obj *.mrk.json "
        "*.fcsv);;All files (*)");
      std::vector<std::filesystem::path> paths;
      for (const auto& f : files)
      {
        paths.emplace_back(f.toStdString());
      }
      if (!paths.empty())
      {
        openPaths(paths);
      }
    });
  open->setShortcut(QKeySequence::Open);
  QAction* openFolder = file->addAction("Open &folder...",
    this,
    [this]
    {
      const QString dir = QFileDialog::getExistingDirectory(
        this, "Open a phantom, model or reconstruct folder, or a DICOM series");
      if (!dir.isEmpty())
      {
        openPaths({ dir.toStdString() });
      }
    });
  openFolder->setShortcut(QKeySequence("Ctrl+Shift+O"));
  QAction* openScene = file->addAction("Open &scene...",
    this,
    [this]
    {
      const QString f = QFileDialog::getOpenFileName(
        this, "Open a scene (it is built first; its stages are cached)", QString(), "Scene (*.json)");
      if (!f.isEmpty())
      {
        openPaths({ f.toStdString() });
      }
    });
  openScene->setShortcut(QKeySequence("Ctrl+Alt+O"));
  QAction* saveSceneAction = file->addAction("Sa&ve scene...",
    this,
    [this]
    {
      const QString f =
        QFileDialog::getSaveFileName(this, "Save the session as a scene", "scene.json", "Scene (*.json)");
      if (!f.isEmpty())
      {
        saveScene(f.toStdString());
      }
    });
  saveSceneAction->setShortcut(QKeySequence::Save);
  QAction* phantom = file->addAction("&Generate a phantom...", this, [this] { generatePhantom(); });
  phantom->setShortcut(QKeySequence("Ctrl+G"));
  RecentMenu = file->addMenu("Open &recent");
  rebuildRecentMenu();
  file->addSeparator();
  QAction* shotPane = file->addAction(
    "Save picture of the active &pane...", this, [this] { savePanePicture(Views->activePane()); });
  shotPane->setShortcut(QKeySequence("Ctrl+P"));
  QAction* shotWindow = file->addAction("Save picture of the &window...",
    this,
    [this]
    {
      const QString f =
        QFileDialog::getSaveFileName(this, "Save picture", "workstation.png", "PNG (*.png)");
      if (!f.isEmpty())
      {
        try
        {
          savePng(grabWindowImage(), f.toStdString());
        }
        catch (const std::exception& e)
        {
          reportError(e.what());
        }
      }
    });
  shotWindow->setShortcut(QKeySequence("Ctrl+Shift+P"));
  file->addSeparator();
  QAction* quit = file->addAction("&Quit", this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = TheScene->undoStack()->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = TheScene->undoStack()->createRedoAction(this, "&Redo");
  redo->setShortcuts({ QKeySequence::Redo, QKeySequence("Ctrl+Y") });
  edit->addAction(undo);
  edit->addAction(redo);

  QMenu* view = menuBar()->addMenu("&View");
  const std::pair<const char*, ViewLayout> layouts[] = { { "&Four panes", ViewLayout::Four },
    { "&Three slices", ViewLayout::Three },
    { "&One pane", ViewLayout::One } };
  int n = 1;
  for (const auto& [name, layout] : layouts)
  {
    const ViewLayout l = layout;
    QAction* a = view->addAction(name, this, [this, l] { Views->setViewLayout(l); });
    a->setShortcut(QKeySequence(QString("Ctrl+%1").arg(n++)));
  }
  QAction* reset = view->addAction("&Reset views",
    this,
    [this]
    {
      for (int k = 0; k < 3; ++k)
      {
        Views->slice(k)->resetCamera();
      }
      Views->volume()->resetCamera();
      renderAll();
    });
  reset->setShortcut(QKeySequence("Ctrl+R"));
  QAction* planes = view->addAction("Slice &planes in 3-D");
  planes->setCheckable(true);
  planes->setChecked(true);
  planes->setShortcut(QKeySequence("Ctrl+T"));
  connect(
    planes, &QAction::toggled, this, [this](bool on) { Views->volume()->setShowSlicePlanes(on); });
  view->addSeparator();
  for (auto* dock : findChildren<QDockWidget*>())
  {
    view->addAction(dock->toggleViewAction());
  }

  // The tools; later stages (physics, fat brush, voxel model) add theirs here and as tabs.
  QMenu* tools = menuBar()->addMenu("&Tools");
  QAction* navigate = tools->addAction("&Navigate", this, [this] { Landmarks->setPlacing(false); });
  navigate->setShortcut(QKeySequence("N"));
  QAction* place = tools->addAction("Place &landmarks",
    this,
    [this]
    {
      Landmarks->setPlacing(true);
      showTool(Landmarks);
    });
  place->setShortcut(QKeySequence("L"));
  tools->addSeparator();
  tools->addAction("&Display", this, [this] { showTool(Display); });
  tools->addAction("&Reconstruct surfaces", this, [this] { showTool(Reconstruction); });
  tools->addAction("Register and &embed", this, [this] { showTool(Embedding); });

  QMenu* help = menuBar()->addMenu("&Help");
  QAction* keys = help->addAction("&Keyboard and mouse",
    this,
    [this]
    {
      QMessageBox::information(this,
        "Keyboard and mouse",
        "<b>Slice views</b><br>"
        "Left click or drag: move the crosshair (all views follow)<br>"
        "Wheel, Up/Down, Page Up/Down: next slice (towards S, A, R)<br>"
        "Right drag (or Shift + left drag): window (horizontal) and level (vertical)<br>"
        "Middle drag: pan; Ctrl + wheel: zoom; R: fit the slice<br>"
        "With the landmark tool (L): left click places the chosen landmark, drag moves one<br>"
        "<b>3-D view</b><br>Left drag: rotate; middle drag: pan; right drag, wheel: zoom<br>"
        "<b>Window</b><br>Ctrl+O open files, Ctrl+Shift+O open a folder, Ctrl+G new phantom<br>"
        "Ctrl+1 / 2 / 3: four panes, three slices, one pane; Ctrl+R reset views<br>"
        "Ctrl+T slice planes in 3-D; Ctrl+P picture of the active pane, Ctrl+Shift+P of the "
        "window<br>"
        "Ctrl+Z undo, Ctrl+Shift+Z redo; N navigate, L place landmarks; F1 this help");
    });
  keys->setShortcut(QKeySequence::HelpContents);
}

void MainWindow::showTool(QWidget* panel)
{
  for (int i = 0; i < Tools->count(); ++i)
  {
    if (auto* scroll = qobject_cast<QScrollArea*>(Tools->widget(i));
        scroll && scroll->widget() == panel)
    {
      Tools->setCurrentIndex(i);
    }
  }
}

void MainWindow::generatePhantom()
{
  PhantomDialog dialog(this);
  if (dialog.exec() != QDialog::Accepted)
  {
    return;
  }
  PhantomJob job;
  try
  {
    job = dialog.job();
    requireOutputFolder(job.outputFolder);
  }
  catch (const std::exception& e)
  {
    reportError(e.what());
    return;
  }
  runJob(
    "phantom",
    [job](const ProgressCallback& progress)
    {
      std::ostringstream log;
      runPhantomJob(job, log, progress);
    },
    [this, job] { openPaths({ job.outputFolder }); });
}

void MainWindow::addRecent(const std::filesystem::path& p)
{
  QSettings settings("Gravida", "workstation");
  QStringList recent = settings.value("recent").toStringList();
  const QString s =
    QString::fromStdString(std::filesystem::absolute(p).lexically_normal().string());
  recent.removeAll(s);
  recent.prepend(s);
  while (recent.size() > 10)
  {
    recent.removeLast();
  }
  settings.setValue("recent", recent);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu()
{
  RecentMenu->clear();
  QSettings settings("Gravida", "workstation");
  const QStringList recent = settings.value("recent").toStringList();
  for (const auto& r : recent)
  {
    RecentMenu->addAction(r, this, [this, r] { openPaths({ r.toStdString() }); });
  }
  RecentMenu->setEnabled(!recent.isEmpty());
}

void MainWindow::openPaths(const std::vector<std::filesystem::path>& paths)
{
  try
  {
    for (const auto& p : paths)
    {
      requireOpenablePath(p);
    }
  }
  catch (const std::exception& e)
  {
    reportError(e.what());
    return;
  }
  auto result = std::make_shared<LoadedData>();
  auto scenes = std::make_shared<std::vector<SceneDescription>>();
  const QString title = paths.size() == 1 ? QString::fromStdString(paths[0].filename().string())
                                          : QString("%1 paths").arg(paths.size());
  runJob(
    "opening " + title,
    [paths, result, scenes](const ProgressCallback& progress)
    {
      // A scene is built first (its stages cached), then what it made is opened.
      std::vector<std::filesystem::path> open;
      for (const auto& p : paths)
      {
        if (isSceneFile(p))
        {
          std::ostringstream log;
          const auto made = buildSceneForViewing(p, log, progress,
            [](const std::exception& e) { return dynamic_cast<const JobCancelled*>(&e) != nullptr; });
          scenes->push_back(readScene(p));
          open.insert(open.end(), made.begin(), made.end());
        }
        else
        {
          open.push_back(p);
        }
      }
      *result = loadPaths(open, progress);
    },
    [this, paths, result, scenes]
    {
      addLoaded(std::move(*result));
      for (const auto& s : *scenes)
      {
        applySceneToTools(*this, s);
        OpenedScene = s;
      }
      renderAll();
      if (std::getenv("GRAVIDA_PROFILE"))
      {
        std::fprintf(stderr, "opened and drawn %.3f s after the start\n", secondsSinceStart());
      }
      for (const auto& p : paths)
      {
        addRecent(p);
      }
    });
}

bool MainWindow::saveScene(const std::filesystem::path& file)
{
  try
  {
    saveSessionScene(*this, OpenedScene, file);
    statusBar()->showMessage(QString("saved the scene %1").arg(QString::fromStdString(file.string())), 5000);
    return true;
  }
  catch (const std::exception& e)
  {
    reportError(e.what());
    return false;
  }
}

void MainWindow::addLoaded(LoadedData data)
{
  TheScene->add(data.objects);
  if (!data.notes.empty())
  {
    // The first note in the bar, every note in its tooltip (a long one is cut by the bar).
    QStringList all;
    for (const auto& n : data.notes)
    {
      all << QString::fromStdString(n);
    }
    const QString count = all.size() > 1 ? QString("%1 notes (all in the tooltip): ").arg(all.size()) : QString();
    statusBar()->showMessage(count + all.front(), 10000);
    statusBar()->setToolTip(all.join("\n"));
  }
}

bool MainWindow::runJob(const QString& title,
  std::function<void(const ProgressCallback&)> work,
  std::function<void()> done)
{
  if (Job)
  {
    reportError(Job->title() + " is still running: wait for it or cancel it first");
    return false;
  }
  Progress->setValue(0);
  Progress->setFormat(title + " %p %");
  Progress->show();
  CancelButton->show();
  Job = BackgroundJob::start(this,
    title,
    std::move(work),
    std::move(done),
    [this, title](const QString& error) { reportError(title + ": " + error); });
  connect(Job,
    &BackgroundJob::progress,
    this,
    [this, title](double f, const QString& step)
    {
      Progress->setValue(int(1000 * f));
      Progress->setFormat(title + ": " + step + " %p %");
    });
  connect(Job,
    &BackgroundJob::finished,
    this,
    [this, title](bool ok, bool cancelled)
    {
      Job = nullptr; // the next job may start now (this one deletes itself later)
      Progress->hide();
      CancelButton->hide();
      statusBar()->showMessage(title + (ok           ? ": done"
                                         : cancelled ? ": cancelled"
                                                     : ": failed"),
        5000);
    });
  return true;
}

void MainWindow::reportError(const QString& message)
{
  std::cerr << "gravida-workstation: " << message.toStdString() << "\n";
  if (!Quiet)
  {
    QMessageBox::warning(this, "Gravida workstation", message);
  }
}

void MainWindow::renderAll()
{
  QApplication::processEvents();
  for (int k = 0; k < 3; ++k)
  {
    Views->slice(k)->renderNow();
  }
  Views->volume()->renderNow();
  QApplication::processEvents();
}

QImage MainWindow::grabWindowImage()
{
  renderAll();
  // The panes are native windows the widget grab does not see: their pictures go where they are.
  QImage image = grab().toImage();
  QPainter painter(&image);
  for (int k = 0; k < 4; ++k)
  {
    QWidget* pane = Views->pane(k);
    if (pane->isVisible())
    {
      const QImage picture = static_cast<ViewWidget*>(pane)->grabFramebuffer();
      painter.drawImage(QRect(pane->mapTo(this, QPoint(0, 0)), pane->size()), picture);
    }
  }
  return image;
}

QImage MainWindow::grabPane(int pane)
{
  renderAll();
  auto* gl = static_cast<ViewWidget*>(Views->pane(pane));
  return gl->grabFramebuffer();
}

void MainWindow::savePng(const QImage& image, const std::filesystem::path& file)
{
  writeAtomically(file,
    [&](const std::filesystem::path& tmp)
    {
      if (!image.save(QString::fromStdString(tmp.string()), "PNG"))
      {
        throw IOError(file, "cannot be written");
      }
    });
}

void MainWindow::savePanePicture(int pane)
{
  const char* names[4] = { "axial", "sagittal", "coronal", "3d" };
  const QString f = QFileDialog::getSaveFileName(
    this, "Save picture of the pane", QString("%1.png").arg(names[pane]), "PNG (*.png)");
  if (f.isEmpty())
  {
    return;
  }
  try
  {
    savePng(grabPane(pane), f.toStdString());
    statusBar()->showMessage("Wrote " + f, 5000);
  }
  catch (const std::exception& e)
  {
    reportError(e.what());
  }
}

double MainWindow::benchmarkSlices(int n)
{
  SliceView* axial = Views->slice(0);
  renderAll();
  const int count = axial->sliceCount();
  if (count < 2)
  {
    return 0;
  }
  // Back and forth through the stack, one slice per frame; every view that shows the crosshair
  // is redrawn as the program would (the 3-D view at its throttled pace).
  int index = 0, direction = 1;
  QElapsedTimer timer;
  timer.start();
  for (int i = 0; i < n; ++i)
  {
    if (index + direction < 0 || index + direction >= count)
    {
      direction = -direction;
    }
    index += direction;
    Eigen::Vector3d c = TheScene->crosshair();
    c.z() = sliceStack(SliceOrientation::Axial, *TheScene->referenceGeometry()).positionOf(index);
    QElapsedTimer step;
    step.start();
    TheScene->setCrosshair(c);
    axial->renderNow();
    vtkOpenGLRenderWindow::SafeDownCast(axial->renderWindow())->WaitForCompletion();
    const qint64 rendered = step.nsecsElapsed();
    QApplication::processEvents();
    if (std::getenv("GRAVIDA_PROFILE"))
    {
      std::fprintf(stderr,
        "frame axial %.2f ms, events %.2f ms\n",
        rendered / 1e6,
        (step.nsecsElapsed() - rendered) / 1e6);
    }
  }
  const double seconds = timer.elapsed() / 1000.0;
  return n / std::max(seconds, 1e-9);
}

QString MainWindow::statusText() const
{
  return LpsLabel->text() + " | " + RasLabel->text() + " | " + ValueLabel->text() + " | " +
         TissueLabel->text();
}

void MainWindow::showCursorInfo(const Eigen::Vector3d& lps)
{
  const Eigen::Vector3d ras = lpsToRas(lps);
  LpsLabel->setText(QString::asprintf("LPS %.1f, %.1f, %.1f mm", lps.x(), lps.y(), lps.z()));
  RasLabel->setText(QString::asprintf("RAS %.1f, %.1f, %.1f mm", ras.x(), ras.y(), ras.z()));
  auto voxel = [&](const ImageGeometry& g, std::size_t& index)
  {
    const Eigen::Vector3d x = g.worldToIndex(lps);
    int q[3];
    for (int k = 0; k < 3; ++k)
    {
      q[k] = int(std::floor(x[k] + 0.5));
      if (q[k] < 0 || q[k] >= g.size[std::size_t(k)])
      {
        return false;
      }
    }
    index = g.linearIndex(q[0], q[1], q[2]);
    return true;
  };
  QString value = "value -", tissue = "tissue -";
  std::size_t index = 0;
  if (const auto image = TheScene->firstVisible(ObjectKind::Image);
      image && voxel(image->image->geometry, index))
  {
    value = QString::asprintf("value %.4g", double(image->image->data[index]));
  }
  if (const auto labels = TheScene->firstVisible(ObjectKind::Labels);
      labels && voxel(labels->labels->geometry, index))
  {
    const LabelValue v = labels->labels->data[index];
    tissue = v == 0
               ? QString("label 0 (background)")
               : QString("label %1 %2").arg(v).arg(QString::fromStdString(labels->table.nameOf(v)));
    if (const auto d = labels->labelDetails.find(v); d != labels->labelDetails.end())
    {
      tissue += " " + QString::fromStdString(d->second);
    }
  }
  ValueLabel->setText(value);
  TissueLabel->setText(tissue);
}

void MainWindow::closeEvent(QCloseEvent* e)
{
  if (Job)
  {
    Job->cancel();
    Job->wait();
  }
  QMainWindow::closeEvent(e);
}

} // namespace gravida
