#include "SceneModel.h"

#include "Scene.h"

#include <QComboBox>

#include <set>

namespace gravida
{

bool hasLandmarks(const LandmarkSet& set)
{
  int found = 0;
  for (const auto& l : set)
  {
    found += l.label == landmark_names::RightFemoralHead ||
             l.label == landmark_names::LeftFemoralHead || l.label == landmark_names::L3L4Disc;
  }
  return found == 3;
}

WomanModel sceneModel(const Scene& scene, const std::string& group, SceneModelIds* ids)
{
  WomanModel m;
  SceneModelIds found;
  for (const auto& o : scene.objects())
  {
    if (o->kind == ObjectKind::Mesh && o->mesh && o->group == group && o->role == MeshRole::Body &&
        found.body < 0)
    {
      found.body = o->id;
      m.body = *o->mesh;
      m.bodyRegions = o->regions;
    }
    else if (o->kind == ObjectKind::Mesh && o->mesh && o->group == group + "/ufu")
    {
      m.ufu.push_back({ o->name, *o->mesh });
      found.ufu.push_back(o->id);
    }
    else if (o->kind == ObjectKind::Mesh && o->mesh && o->group == group + "/skeleton")
    {
      m.skeleton.push_back({ o->name, *o->mesh });
    }
    else if (o->kind == ObjectKind::Mesh && o->mesh && o->group == group + "/collision")
    {
      if (o->name == "ufu (collision)")
      {
        m.ufuCollision = *o->mesh;
        found.ufu.push_back(o->id);
      }
      else if (o->name == "body (collision)")
      {
        m.bodyCollision = *o->mesh;
        found.bodyCollision.push_back(o->id);
      }
      else if (o->name == "skeleton (collision)")
      {
        m.skeletonCollision = *o->mesh;
      }
    }
    else if (o->kind == ObjectKind::Mesh && o->mesh && o->group == group + "/fat" &&
             o->name == FatLayerObjectName)
    {
      // A closed surface: the voxel model takes it as the fat's outer surface with nothing inside.
      m.fatOuter = *o->mesh;
      found.fat = o->id;
    }
    else if (o->kind == ObjectKind::Landmarks && o->group == group && hasLandmarks(o->landmarks))
    {
      m.landmarks = o->landmarks;
    }
  }
  if (ids)
  {
    *ids = std::move(found);
  }
  return m;
}

std::vector<std::string> sceneModelGroups(const Scene& scene)
{
  std::set<std::string> groups;
  for (const auto& o : scene.objects())
  {
    if (o->kind == ObjectKind::Mesh && o->role == MeshRole::Body && o->mesh)
    {
      groups.insert(o->group);
    }
  }
  return { groups.begin(), groups.end() };
}

QStringList sceneModelGroupList(const Scene& scene)
{
  QStringList out;
  for (const auto& g : sceneModelGroups(scene))
  {
    out << QString::fromStdString(g);
  }
  return out;
}

bool refillChoices(QComboBox* box, const QStringList& items)
{
  const QString current = box->currentText();
  const bool blocked = box->blockSignals(true);
  box->clear();
  box->addItems(items);
  box->setCurrentIndex(box->findText(current) >= 0 ? box->findText(current) : box->count() - 1);
  box->blockSignals(blocked);
  return box->currentText() != current;
}

} // namespace gravida
