// The model a group of the scene holds, as the stages take it: the body (its regions), the unit's
// tissues (group/ufu), the bones (group/skeleton), the collision models (group/collision), the
// fat layer (group/fat: the closed surface of its tetrahedra) and the landmarks. What the posture
// and voxel tools run on, whether the group was read from a model folder or made by a tool.
#pragma once

#include "WomanModel.h"

#include <QStringList>

#include <string>
#include <vector>

class QComboBox;

namespace gravida
{
class Scene;

/// The scene objects the model came from.
struct SceneModelIds
{
  int body = -1;
  std::vector<int> ufu;           ///< the unit's tissues and its collision model
  std::vector<int> bodyCollision;
  int fat = -1;
};

/// The name of the fat layer's object (in group/fat) and of its tissue.
inline const char* FatLayerObjectName = "subcutaneous fat";

/// The set holds the three landmarks of the registration (femoral heads, L3/L4 disc).
bool hasLandmarks(const LandmarkSet& set);

/// The model of `group`; empty parts where the scene has none.
WomanModel sceneModel(const Scene& scene, const std::string& group, SceneModelIds* ids = nullptr);

/// The groups of the scene holding a body mesh (the models).
std::vector<std::string> sceneModelGroups(const Scene& scene);
QStringList sceneModelGroupList(const Scene& scene);

/// Refills a tool's choice of model with `items` without its signals: the current one kept when it
/// is still there, else the last (the newest). True when the current item changed.
bool refillChoices(QComboBox* box, const QStringList& items);

} // namespace gravida
