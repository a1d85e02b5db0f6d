// The register-and-embed tool: the utero-fetal unit (a group of tissue meshes and its landmark
// set) placed into the built-in woman or a loaded body mesh with its landmarks, by embedUfu
// (UfuEmbedding.h) on a worker thread. The placed model joins the scene; the residual of each
// landmark, the RMS, the placement checks, notes and warnings are shown, and the model can be
// saved as a model folder. "Register" alone fits the landmarks and shows the residuals.
#pragma once

#include "UfuEmbedding.h"

#include <QWidget>

#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QPushButton;
class QTextBrowser;

namespace gravida
{
class MainWindow;
class Scene;

class EmbeddingPanel : public QWidget
{
  Q_OBJECT

public:
  EmbeddingPanel(Scene* scene, MainWindow* window);

  /// What the controls choose (shared meshes, copied into an UfuEmbeddingInput by input());
  /// choice() throws std::invalid_argument when something is missing.
  struct Choice
  {
    std::vector<std::pair<std::string, std::shared_ptr<const TriangleMesh>>> ufu;
    LandmarkSet ufuLandmarks;
    std::shared_ptr<const TriangleMesh> body; ///< null: the built-in woman
    std::string bodyName;
    LandmarkSet bodyLandmarks;
    UfuEmbeddingInput input() const;
  };
  Choice choice() const;
  /// Fits the UFU landmarks onto the body's; shows and returns the result (nothing on bad input:
  /// the reason is reported).
  std::optional<LandmarkRegistrationResult> registerOnly();
  /// Starts the embedding in the background.
  bool embed();
  /// The last embedded model and its report.
  const std::optional<WomanModel>& model() const { return Model; }
  /// The built-in body's stature (mm) and the similarity choice, as the controls say.
  double stature() const;
  bool similarity() const;
  void setBodyChoice(double statureMm, bool similarity);
  const EmbeddingReport& report() const { return Report; }
  QTextBrowser* results() const { return Results; }
  void selectUfu(const QString& group, int landmarkSet);

signals:
  void finished(bool ok);

private:
  void syncChoices();
  const LandmarkSet& builtInLandmarks(double stature);
  void showReport();

  Scene* TheScene;
  MainWindow* Window;
  QComboBox *Ufu, *UfuLandmarks, *Body, *BodyLandmarks;
  QDoubleSpinBox* Stature;
  QCheckBox* Similarity;
  QPushButton *Register, *Embed, *Save;
  QTextBrowser* Results;
  std::optional<WomanModel> Model;
  EmbeddingReport Report;
  int Runs = 0;
  std::map<double, LandmarkSet> BuiltInLandmarks;
};

} // namespace gravida
