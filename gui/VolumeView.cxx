#include "VolumeView.h"

#include "Scene.h"
#include "SliceView.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGlyph3D.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegularPolygonSource.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>

#include <QEvent>
#include <QMouseEvent>
#include <QTimer>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace gravida
{

VolumeView::VolumeView(Scene* scene, QWidget* parent)
  : ViewWidget(parent)
  , TheScene(scene)
{
  setObjectName("volumeView");
  setMinimumSize(120, 120);
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  // No multisampling: Mesa llvmpipe pays for every sample, and depth peeling needs it off.
  window->SetMultiSamples(0);
  setRenderWindow(window);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor()->SetInteractorStyle(style);
  embeddedOpenGLWindow()->installEventFilter(this);
  Renderer = vtkSmartPointer<vtkRenderer>::New();
  Renderer->SetBackground(0.10, 0.11, 0.14);
  Renderer->SetBackground2(0.28, 0.30, 0.36);
  Renderer->GradientBackgroundOn();
  // Translucent shells (body, uterine wall) over opaque tissues: depth peeling.
  Renderer->SetUseDepthPeeling(true);
  Renderer->SetMaximumNumberOfPeels(4);
  Renderer->SetOcclusionRatio(0.05);
  renderWindow()->AddRenderer(Renderer);
  renderWindow()->SetAlphaBitPlanes(1);

  DistanceColours = vtkSmartPointer<vtkLookupTable>::New();
  DistanceColours->SetNumberOfTableValues(256);
  for (int i = 0; i < 256; ++i)
  {
    // Blue inside the segmentation, white on its boundary, red outside.
    const double t = i / 255.0;
    const double r = t < 0.5 ? 2 * t : 1.0, b = t < 0.5 ? 1.0 : 2 * (1 - t), g = std::min(r, b);
    DistanceColours->SetTableValue(i, 0.15 + 0.85 * r, 0.15 + 0.85 * g, 0.15 + 0.85 * b, 1);
  }
  DistanceColours->SetTableRange(-distanceRange, distanceRange);
  ColourBar = vtkSmartPointer<vtkScalarBarActor>::New();
  ColourBar->SetLookupTable(DistanceColours);
  ColourBar->SetTitle("mm to the\nsegmentation");
  ColourBar->SetNumberOfLabels(5);
  ColourBar->SetWidth(0.08);
  ColourBar->SetHeight(0.45);
  ColourBar->SetPosition(0.9, 0.05);
  ColourBar->GetTitleTextProperty()->SetFontSize(12);
  ColourBar->GetLabelTextProperty()->SetFontSize(11);
  ColourBar->SetUnconstrainedFontSize(true);
  ColourBar->VisibilityOff();
  Renderer->AddViewProp(ColourBar);

  Timer = new QTimer(this);
  Timer->setSingleShot(true);
  connect(Timer, &QTimer::timeout, this, [this] { renderNow(); });
  SinceRender.start();

  connect(scene,
    &Scene::objectsAdded,
    this,
    [this]
    {
      syncActors();
      scheduleRender();
    });
  connect(scene,
    &Scene::objectRemoved,
    this,
    [this]
    {
      syncActors();
      scheduleRender();
    });
  connect(scene,
    &Scene::objectChanged,
    this,
    [this](int id)
    {
      syncActor(id);
      scheduleRender();
    });
  connect(scene,
    &Scene::landmarksChanged,
    this,
    [this](int id)
    {
      syncActor(id);
      scheduleRender();
    });
  syncActors(); // what the scene holds already
}

VolumeView::~VolumeView() = default;

void VolumeView::setSliceViews(const std::array<SliceView*, 3>& views)
{
  Slices = views;
  for (std::size_t k = 0; k < 3; ++k)
  {
    Planes[k] = vtkSmartPointer<vtkImageActor>::New();
    Planes[k]->GetMapper()->SetInputData(views[k]->sliceImage());
    Planes[k]->GetProperty()->SetInterpolationTypeToNearest();
    Planes[k]->GetProperty()->SetOpacity(1.0);
    Renderer->AddViewProp(Planes[k]);
    // A frame around each plane in its view's colour.
    PlaneFrames[k] = vtkSmartPointer<vtkActor>::New();
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(vtkNew<vtkPolyData>().Get());
    PlaneFrames[k]->SetMapper(mapper);
    const auto c = SliceView::viewColor(views[k]->orientation());
    PlaneFrames[k]->GetProperty()->SetColor(c[0], c[1], c[2]);
    PlaneFrames[k]->GetProperty()->SetLineWidth(2);
    PlaneFrames[k]->GetProperty()->SetLighting(false);
    Renderer->AddActor(PlaneFrames[k]);
    connect(views[k], &SliceView::sliceChanged, this, [this] { scheduleRender(); });
  }
  connect(TheScene, &Scene::crosshairChanged, this, [this] { scheduleRender(); });
}

void VolumeView::setShowSlicePlanes(bool show)
{
  ShowPlanes = show;
  scheduleRender();
}

void VolumeView::setShowSlicePictures(bool show)
{
  ShowPictures = show;
  scheduleRender();
}

void VolumeView::syncActors()
{
  // Drop the actors of removed objects, make those of new ones.
  for (auto it = Actors.begin(); it != Actors.end();)
  {
    if (!TheScene->find(it->first))
    {
      Renderer->RemoveActor(it->second);
      it = Actors.erase(it);
    }
    else
    {
      ++it;
    }
  }
  for (const auto& o : TheScene->objects())
  {
    if ((o->kind == ObjectKind::Mesh || o->kind == ObjectKind::Landmarks) && !Actors.count(o->id))
    {
      syncActor(o->id);
    }
  }
  if (!CameraFitted && !Actors.empty())
  {
    resetCamera();
  }
}

void VolumeView::syncActor(int id)
{
  const auto o = TheScene->find(id);
  if (!o || (o->kind != ObjectKind::Mesh && o->kind != ObjectKind::Landmarks))
  {
    return;
  }
  auto& actor = Actors[id];
  const bool created = !actor;
  if (created)
  {
    actor = vtkSmartPointer<vtkActor>::New();
    vtkNew<vtkPolyDataMapper> mapper;
    actor->SetMapper(mapper);
    Renderer->AddActor(actor);
  }
  auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper());
  if (o->kind == ObjectKind::Mesh)
  {
    vtkPolyData* shown = o->display ? o->display.Get() : o->polyData.Get();
    if (o->showBoundaryDistance &&
        o->boundaryDistance.size() == std::size_t(shown->GetNumberOfPoints()))
    {
      // A shallow copy with the distances as point scalars.
      vtkNew<vtkPolyData> copy;
      copy->ShallowCopy(shown);
      vtkNew<vtkDoubleArray> d;
      d->SetName("boundary_distance_mm");
      d->SetNumberOfValues(vtkIdType(o->boundaryDistance.size()));
      std::copy(o->boundaryDistance.begin(), o->boundaryDistance.end(), d->GetPointer(0));
      copy->GetPointData()->SetScalars(d);
      mapper->SetInputData(copy);
      mapper->SetLookupTable(DistanceColours);
      mapper->SetScalarRange(-distanceRange, distanceRange);
      mapper->UseLookupTableScalarRangeOn();
      mapper->ScalarVisibilityOn();
    }
    else
    {
      mapper->SetInputData(shown);
      mapper->ScalarVisibilityOff();
    }
    vtkNew<vtkMatrix4x4> motion;
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        motion->SetElement(r, c, o->motion.matrix()(r, c));
      }
    }
    actor->SetUserMatrix(motion);
    actor->GetProperty()->SetColor(o->color.data());
    actor->GetProperty()->SetOpacity(o->opacity);
    actor->GetProperty()->SetSpecular(0.15);
    actor->GetProperty()->SetSpecularPower(20);
    actor->GetProperty()->SetBackfaceCulling(o->opacity < 1 && !o->wireframe);
    actor->GetProperty()->SetRepresentation(o->wireframe ? VTK_WIREFRAME : VTK_SURFACE);
    actor->GetProperty()->SetLighting(!o->wireframe);
  }
  else
  {
    // Landmarks: spheres of 4 mm.
    vtkNew<vtkPoints> points;
    for (const auto& l : o->landmarks)
    {
      points->InsertNextPoint(l.position.data());
    }
    vtkNew<vtkPolyData> centres;
    centres->SetPoints(points);
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(4);
    sphere->SetThetaResolution(16);
    sphere->SetPhiResolution(12);
    vtkNew<vtkGlyph3D> glyphs;
    glyphs->SetInputData(centres);
    glyphs->SetSourceConnection(sphere->GetOutputPort());
    glyphs->ScalingOff();
    glyphs->Update();
    vtkNew<vtkPolyData> out;
    out->ShallowCopy(glyphs->GetOutput());
    mapper->SetInputData(out);
    mapper->ScalarVisibilityOff();
    actor->GetProperty()->SetColor(o->color.data());
    actor->GetProperty()->SetOpacity(1);
  }
  actor->SetVisibility(o->visible && (o->kind == ObjectKind::Landmarks || o->opacity > 0));
  bool distances = false;
  for (const auto& other : TheScene->objects())
  {
    distances = distances ||
                (other->kind == ObjectKind::Mesh && other->visible && other->showBoundaryDistance);
  }
  ColourBar->SetVisibility(distances);
}

void VolumeView::syncPlanes()
{
  for (std::size_t k = 0; k < 3; ++k)
  {
    if (!Slices[k] || !Planes[k])
    {
      continue;
    }
    const PlaneGrid& p = Slices[k]->plane();
    const bool show =
      ShowPlanes && ShowPictures && p.nu > 0 &&
      (TheScene->firstVisible(ObjectKind::Image) || TheScene->firstVisible(ObjectKind::Labels));
    Planes[k]->SetVisibility(show);
    PlaneFrames[k]->SetVisibility(ShowPlanes && p.nu > 0);
    if (p.nu == 0)
    {
      continue;
    }
    vtkNew<vtkMatrix4x4> m;
    for (int r = 0; r < 3; ++r)
    {
      m->SetElement(r, 0, p.u[r]);
      m->SetElement(r, 1, p.v[r]);
      m->SetElement(r, 2, p.normal()[r]);
      m->SetElement(r, 3, p.origin[r]);
    }
    Planes[k]->SetUserMatrix(m);
    vtkNew<vtkPoints> corners;
    for (const auto& [i, j] : { std::pair<double, double>{ -0.5, -0.5 },
           { p.nu - 0.5, -0.5 },
           { p.nu - 0.5, p.nv - 0.5 },
           { -0.5, p.nv - 0.5 } })
    {
      corners->InsertNextPoint(p.pixelToWorld(i, j).data());
    }
    vtkNew<vtkCellArray> loop;
    const vtkIdType ids[5] = { 0, 1, 2, 3, 0 };
    loop->InsertNextCell(5, ids);
    vtkNew<vtkPolyData> frame;
    frame->SetPoints(corners);
    frame->SetLines(loop);
    vtkPolyDataMapper::SafeDownCast(PlaneFrames[k]->GetMapper())->SetInputData(frame);
  }
}

void VolumeView::resetCamera()
{
  vtkCamera* cam = Renderer->GetActiveCamera();
  cam->SetFocalPoint(0, 0, 0);
  // From the front, a little from the patient's left and above: the three slice planes show.
  cam->SetPosition(0.45, -1, 0.35);
  cam->SetViewUp(0, 0, 1);
  double bounds[6];
  Renderer->ComputeVisiblePropBounds(bounds);
  if (bounds[0] <= bounds[1])
  {
    Renderer->ResetCamera(bounds);
    cam->Zoom(1.2);
    CameraFitted = true;
  }
  Renderer->ResetCameraClippingRange();
}

void VolumeView::scheduleRender()
{
  if (SliceView::renderingSuspended()) // one switch for every view
  {
    return;
  }
  if (Timer->isActive() && SinceRender.elapsed() > maxWaitMs)
  {
    return; // overdue: let the pending drawing happen
  }
  Timer->start(quietMs);
}

void VolumeView::renderNow()
{
  Timer->stop();
  syncPlanes();
  if (!CameraFitted)
  {
    resetCamera();
  }
  Renderer->ResetCameraClippingRange();
  QElapsedTimer t;
  t.start();
  renderWindow()->Render();
  update();
  if (std::getenv("GRAVIDA_PROFILE"))
  {
    std::fprintf(stderr, "3-D render %lld ms\n", t.elapsed());
  }
  SinceRender.restart();
}

void VolumeView::mousePressEvent(QMouseEvent* e)
{
  emit activated(this);
  ViewWidget::mousePressEvent(e);
}

QPoint VolumeView::widgetPosition(const Eigen::Vector3d& lps)
{
  renderNow();
  Renderer->SetWorldPoint(lps.x(), lps.y(), lps.z(), 1.0);
  Renderer->WorldToDisplay();
  const double* d = Renderer->GetDisplayPoint();
  const double ratio = devicePixelRatioF();
  const int* size = renderWindow()->GetSize();
  return QPoint(int(std::lround(d[0] / ratio)), int(std::lround((size[1] - 1 - d[1]) / ratio)));
}

void VolumeView::setPickMode(bool on)
{
  PickMode = on;
  if (!on)
  {
    setBrushRing(false);
  }
}

void VolumeView::setBrushRing(bool show,
  const Eigen::Vector3d& centre,
  const Eigen::Vector3d& normal,
  double radius,
  const Eigen::Vector3d& colour)
{
  if (!Ring)
  {
    if (!show)
    {
      return;
    }
    Ring = vtkSmartPointer<vtkActor>::New();
    vtkNew<vtkPolyDataMapper> mapper;
    Ring->SetMapper(mapper);
    Ring->PickableOff();
    Ring->GetProperty()->SetLineWidth(2.5);
    Ring->GetProperty()->SetLighting(false);
    Renderer->AddActor(Ring);
  }
  Ring->SetVisibility(show);
  if (show)
  {
    // A circle in the tangent plane, lifted off the surface by a millimetre so that it is not
    // hidden by the surface it lies on.
    vtkNew<vtkRegularPolygonSource> circle;
    circle->SetNumberOfSides(72);
    circle->GeneratePolygonOff();
    circle->SetRadius(radius);
    const Eigen::Vector3d n = normal.norm() > 0 ? normal.normalized() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d c = centre + n;
    circle->SetCenter(c.x(), c.y(), c.z());
    circle->SetNormal(n.x(), n.y(), n.z());
    circle->Update();
    vtkSmartPointer<vtkPolyData> ring = circle->GetOutput();
    static_cast<vtkPolyDataMapper*>(Ring->GetMapper())->SetInputData(ring);
    Ring->GetProperty()->SetColor(colour.x(), colour.y(), colour.z());
  }
  renderNow();
}

bool VolumeView::brushRingShown() const
{
  return Ring && Ring->GetVisibility();
}

int VolumeView::pickAt(const QPoint& position, Eigen::Vector3d& point, Eigen::Vector3d* normal)
{
  renderNow();
  const double ratio = devicePixelRatioF();
  const int* size = renderWindow()->GetSize();
  vtkNew<vtkCellPicker> picker;
  picker->SetTolerance(0.0005);
  // The scene's meshes only (not the slice planes), as they are shown.
  picker->PickFromListOn();
  for (const auto& [id, actor] : Actors)
  {
    if (actor->GetVisibility())
    {
      picker->AddPickList(actor);
    }
  }
  if (!picker->Pick(position.x() * ratio, size[1] - 1 - position.y() * ratio, 0, Renderer))
  {
    return -1;
  }
  for (const auto& [id, actor] : Actors)
  {
    if (actor.Get() == picker->GetActor())
    {
      const double* p = picker->GetPickPosition();
      point = Eigen::Vector3d(p[0], p[1], p[2]);
      if (normal)
      {
        const double* n = picker->GetPickNormal();
        *normal = Eigen::Vector3d(n[0], n[1], n[2]);
        if (normal->norm() > 0)
        {
          normal->normalize();
        }
      }
      return id;
    }
  }
  return -1;
}

bool VolumeView::eventFilter(QObject* watched, QEvent* e)
{
  // The camera is VTK's (the native window's events go on to its interactor); a click still
  // makes this the active pane. In brush mode the left button picks instead.
  if (watched == embeddedOpenGLWindow())
  {
    if (e->type() == QEvent::MouseButtonPress)
    {
      emit activated(this);
    }
    const auto* mouse = dynamic_cast<const QMouseEvent*>(e);
    if (PickMode && mouse &&
        ((e->type() == QEvent::MouseButtonPress && mouse->button() == Qt::LeftButton) ||
          (e->type() == QEvent::MouseMove && Picking && (mouse->buttons() & Qt::LeftButton)) ||
          (e->type() == QEvent::MouseButtonRelease && mouse->button() == Qt::LeftButton)))
    {
      if (e->type() == QEvent::MouseButtonRelease)
      {
        Picking = false;
        emit pickReleased();
        return true;
      }
      if (e->type() == QEvent::MouseButtonPress)
      {
        Picking = true;
        PickedInDrag = false;
      }
      Eigen::Vector3d p;
      const int id = pickAt(mouse->pos(), p);
      if (id >= 0)
      {
        // The first point that lands on a mesh starts the stroke, wherever the press was.
        emit picked(id, p, !PickedInDrag, mouse->modifiers());
        PickedInDrag = true;
      }
      return true;
    }
    if (Picking && mouse && e->type() == QEvent::MouseMove && !(mouse->buttons() & Qt::LeftButton))
    {
      Picking = false; // released outside the view
      emit pickReleased();
    }
    if (PickMode && mouse && e->type() == QEvent::MouseMove && mouse->buttons() == Qt::NoButton)
    {
      // The brush's circle follows the mouse: one pick per 25 ms at the latest position.
      HoverAt = mouse->pos();
      HoverModifiers = mouse->modifiers();
      if (!HoverTimer)
      {
        HoverTimer = new QTimer(this);
        HoverTimer->setSingleShot(true);
        HoverTimer->setInterval(25);
        connect(HoverTimer,
          &QTimer::timeout,
          this,
          [this]
          {
            if (!PickMode || Picking)
            {
              return;
            }
            Eigen::Vector3d p, n;
            const int id = pickAt(HoverAt, p, &n);
            emit hovered(id, p, n, HoverModifiers);
          });
      }
      if (!HoverTimer->isActive())
      {
        HoverTimer->start();
      }
    }
    if (PickMode && e->type() == QEvent::Leave)
    {
      emit hovered(-1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Qt::NoModifier);
    }
  }
  return ViewWidget::eventFilter(watched, e);
}

} // namespace gravida
