// The 3-D view: the body (translucent), the UFU tissues, the skeleton, the landmarks and the three
// slice planes with their pictures, in world LPS millimetres; a mesh coloured by its distance to
// the segmentation boundary shows a colour bar. The camera starts anterior (looking posterior,
// superior up); the mouse turns (left), pans (middle) and zooms (right, wheel) it.
//
// A change (a slice moved, an object shown) is drawn once the changes pause for `quietMs`, or
// `maxWaitMs` after the last drawing while they go on: scrolling the slices keeps its pace however
// heavy the 3-D scene is, and the view always ends on the last state.
#pragma once

#include "ViewWidget.h"
#include <QElapsedTimer>
#include <QPoint>

#include <Eigen/Core>

#include <vtkSmartPointer.h>

#include <array>
#include <map>

class QTimer;
class vtkActor;
class vtkImageActor;
class vtkRenderer;
class vtkScalarBarActor;
class vtkLookupTable;

namespace gravida
{
class Scene;
class SliceView;

class VolumeView : public ViewWidget
{
  Q_OBJECT

public:
  VolumeView(Scene* scene, QWidget* parent = nullptr);
  ~VolumeView() override;

  /// The slice views whose planes are drawn.
  void setSliceViews(const std::array<SliceView*, 3>& views);
  /// The slice planes' frames, and (`pictures`) the slices' pictures on them.
  void setShowSlicePlanes(bool show);
  bool showSlicePlanes() const { return ShowPlanes; }
  void setShowSlicePictures(bool show);
  bool showSlicePictures() const { return ShowPictures; }
  void resetCamera();
  void renderNow();
  void scheduleRender();
  int quietMs = 120;
  int maxWaitMs = 3000;
  /// Distances shown by the colour bar run over +-this (mm).
  double distanceRange = 5.0;

  /// Brush mode (the fat tool): a left press and drag on a mesh emits picked() under the mouse
  /// instead of turning the camera, and the mouse moving over a mesh without a button emits
  /// hovered() (at most every 25 ms); the other buttons still pan and zoom.
  void setPickMode(bool on);
  bool pickMode() const { return PickMode; }
  /// The visible mesh surface under a point of the view (widget pixels, origin top left): its
  /// object, the LPS point and (when asked) the surface's unit normal there, or -1 when the ray
  /// meets no mesh.
  int pickAt(const QPoint& position, Eigen::Vector3d& point, Eigen::Vector3d* normal = nullptr);
  /// The brush's circle: radius `radius` (mm) about `centre` in the plane normal to `normal`,
  /// drawn over the surface in `colour` (RGB 0-1); hidden with `show` false.
  void setBrushRing(bool show,
    const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(),
    const Eigen::Vector3d& normal = Eigen::Vector3d::UnitZ(),
    double radius = 1,
    const Eigen::Vector3d& colour = Eigen::Vector3d::Ones());
  bool brushRingShown() const;
  /// Where an LPS point appears in the view (widget pixels, origin top left).
  QPoint widgetPosition(const Eigen::Vector3d& lps);

signals:
  void activated(VolumeView* view);
  /// In brush mode: a point on a mesh under the mouse (`first` at the press, then while dragging).
  void picked(int objectId, const Eigen::Vector3d& point, bool first,
    Qt::KeyboardModifiers modifiers);
  /// In brush mode, no button down: the mesh under the mouse (objectId -1: none, or the mouse
  /// left the view), with the surface's normal and the keyboard's modifiers.
  void hovered(int objectId, const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
    Qt::KeyboardModifiers modifiers);
  /// In brush mode: the button was released.
  void pickReleased();

protected:
  bool eventFilter(QObject* watched, QEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;

private:
  void syncActors();
  void syncActor(int id);
  void syncPlanes();

  Scene* TheScene;
  vtkSmartPointer<vtkRenderer> Renderer;
  std::map<int, vtkSmartPointer<vtkActor>> Actors;
  std::array<SliceView*, 3> Slices{ { nullptr, nullptr, nullptr } };
  std::array<vtkSmartPointer<vtkImageActor>, 3> Planes;
  std::array<vtkSmartPointer<vtkActor>, 3> PlaneFrames;
  vtkSmartPointer<vtkScalarBarActor> ColourBar;
  vtkSmartPointer<vtkLookupTable> DistanceColours;
  bool ShowPlanes = true, ShowPictures = false;
  bool PickMode = false, Picking = false, PickedInDrag = false;
  vtkSmartPointer<vtkActor> Ring;
  QTimer* HoverTimer = nullptr;
  QPoint HoverAt;
  Qt::KeyboardModifiers HoverModifiers;
  bool CameraFitted = false;
  QTimer* Timer = nullptr;
  QElapsedTimer SinceRender;
};

} // namespace gravida
