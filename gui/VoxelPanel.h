// The voxel tool: a model of the scene (a model folder opened, or what the embedding, posture and
// fat tools made) into the labelled grid of `gravida voxelize` (filters/voxelization/
// ModelVoxelization.h) in the background, at the spacing asked, with the fat layer when the model
// has one. The grid joins the scene as the label map the slices show (the slices then step voxel
// by voxel through it: paging the voxel model), each tissue's properties at the chosen frequency
// after its name in the status bar, and a table of the tissues (voxels, volume, mass,
// conductivity, permittivity). "Save voxel model..." writes the folder `gravida voxelize` writes
// (pipeline/VoxelizeCommand.h: writeVoxelModelFolder).
#pragma once

#include "ModelVoxelization.h"
#include "WomanModel.h"

#include <QWidget>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace gravida
{
class MainWindow;
class Scene;

class VoxelPanel : public QWidget
{
  Q_OBJECT

public:
  VoxelPanel(Scene* scene, MainWindow* window);
  ~VoxelPanel() override;

  /// The groups holding a body mesh.
  QStringList modelGroups() const;
  void selectModel(const QString& group);
  void setSpacing(double mm);
  /// The frequency of the properties shown (Hz).
  void setFrequency(double hz);
  double spacing() const;
  double frequency() const; ///< Hz
  bool selfIntersectionCheck() const;
  void setSelfIntersectionCheck(bool on);

  /// Voxelises the chosen model in the background (false when it cannot start: reported).
  bool voxelize();
  const std::optional<VoxelModel>& result() const { return Result; }
  /// The voxel model's object in the scene, -1 before one is made.
  int voxelObjectId() const { return VoxelId; }
  /// Writes the last voxel model as `gravida voxelize` does (throws as writeVoxelModelFolder).
  void save(const std::filesystem::path& folder);
  QTableWidget* table() const { return Table; }

signals:
  void voxelized(bool ok);

private:
  void syncChoices();
  void updateEstimate();
  void showTable();

  Scene* TheScene;
  MainWindow* Window;
  QComboBox* Model;
  QDoubleSpinBox *Spacing, *FrequencyMhz;
  QCheckBox* SelfCheck;
  QLabel *Estimate, *Status;
  QPushButton *Run, *Save;
  QTableWidget* Table;

  std::optional<VoxelModel> Result;
  std::shared_ptr<const WomanModel> Source; ///< the model voxelised
  std::string SourceGroup;
  double SourceSpacing = 0;
  int VoxelId = -1;
};

} // namespace gravida
