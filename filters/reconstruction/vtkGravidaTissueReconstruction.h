/**
 * @class   vtkGravidaTissueReconstruction
 * @brief   closed, smooth tissue surfaces from a label image, one block per tissue
 *
 * Input: a vtkImageData whose active point scalars are tissue labels (integers 0..65535, 0 the
 * background), placed in the world by its origin, spacing and direction matrix (as VTK 9 and 3D
 * Slicer's segmentations keep them; LPS millimetres in Gravida). Output: a vtkMultiBlockDataSet
 * with one vtkPolyData block per reconstructed tissue, in the input's world frame, closed,
 * manifold and outward-oriented, named by the label table set with SetLabelName() ("label N"
 * otherwise). Each block carries field data: "label" (the value), "method" (mls, poisson, mc or
 * slicer: the method that made the mesh), "samples", "outliers", "mesh_volume_mm3" and
 * "label_volume_mm3".
 *
 * The work is done by gravida::reconstructTissues (TissueReconstruction.h: the MLS point-set
 * surface of seed 001 with its Poisson fallback, and the two baselines); this class only adapts it
 * to VTK's pipeline. Progress is reported with UpdateProgress.
 *
 * @warning
 * Bad input (no image, no scalars, several components, non-integral or out-of-range labels, a
 * label asked for that is absent, a support radius below the voxel size) is reported with
 * vtkErrorMacro and gives an empty output; GetLastError() says what is wrong and is empty after a
 * successful update. Warnings of the reconstruction (a tissue with too few samples, a switch to
 * Poisson) are in GetWarnings().
 *
 * @sa
 * gravida::reconstructTissues vtkDiscreteFlyingEdges3D vtkWindowedSincPolyDataFilter
 */
#pragma once

#include <vtkMultiBlockDataSetAlgorithm.h>

#include <map>
#include <string>
#include <vector>

class vtkGravidaTissueReconstruction : public vtkMultiBlockDataSetAlgorithm
{
public:
  static vtkGravidaTissueReconstruction* New();
  vtkTypeMacro(vtkGravidaTissueReconstruction, vtkMultiBlockDataSetAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum MethodType
  {
    MLS = 0,           ///< the MLS point-set surface (default)
    MarchingCubes = 1, ///< flying edges of each label's mask: the staircase
    Slicer = 2,        ///< 3D Slicer's closed-surface chain
    Poisson = 3        ///< CGAL's Poisson reconstruction of the same samples
  };

  ///@{
  /** The method (default MLS). */
  vtkSetClampMacro(Method, int, MLS, Poisson);
  vtkGetMacro(Method, int);
  ///@}

  ///@{
  /** MLS: the local fit, the algebraic sphere of APSS (default, true) or the plane of seed 001. */
  vtkSetMacro(SphereFit, bool);
  vtkGetMacro(SphereFit, bool);
  vtkBooleanMacro(SphereFit, bool);
  ///@}

  ///@{
  /** MLS: a locally adapted support where a tissue is thinner than the support (off by
   * default; see ReconstructionOptions::adaptiveSupport). */
  vtkSetMacro(AdaptiveSupport, bool);
  vtkGetMacro(AdaptiveSupport, bool);
  vtkBooleanMacro(AdaptiveSupport, bool);
  ///@}

  ///@{
  /** MLS and Poisson: the filtering's steps (ReconstructionOptions): Plane Fit passes (default
   * 3; 0 skips the outlier removal) and whether the PCA normals are estimated again after the
   * outlier removal and after the smoothing projection (both on by default). */
  vtkSetClampMacro(OutlierIterations, int, 0, VTK_INT_MAX);
  vtkGetMacro(OutlierIterations, int);
  vtkSetMacro(NormalsAfterOutliers, bool);
  vtkGetMacro(NormalsAfterOutliers, bool);
  vtkBooleanMacro(NormalsAfterOutliers, bool);
  vtkSetMacro(NormalsAfterSmoothing, bool);
  vtkGetMacro(NormalsAfterSmoothing, bool);
  vtkBooleanMacro(NormalsAfterSmoothing, bool);
  ///@}

  ///@{
  /**
   * Lengths in mm and counts, 0 for the automatic value (TissueReconstruction.h): the marching
   * grid (Resolution), the MLS support h (Support), k of the PCA normals (Neighbours), the final
   * Plane Fit Criterion bound (OutlierThreshold), the hole width above which Poisson takes over
   * (HoleThreshold; a negative value: never).
   */
  vtkSetMacro(Resolution, double);
  vtkGetMacro(Resolution, double);
  vtkSetMacro(Support, double);
  vtkGetMacro(Support, double);
  vtkSetMacro(Neighbours, int);
  vtkGetMacro(Neighbours, int);
  vtkSetMacro(OutlierThreshold, double);
  vtkGetMacro(OutlierThreshold, double);
  vtkSetMacro(HoleThreshold, double);
  vtkGetMacro(HoleThreshold, double);
  ///@}

  ///@{
  /** The labels to reconstruct; none added: every label present. */
  void AddLabel(int value);
  void RemoveAllLabels();
  ///@}

  /** The name of a label's block (default "label N"). */
  void SetLabelName(int value, const std::string& name);

  /** Empty when the last update succeeded, otherwise the sentence vtkErrorMacro reported. */
  const char* GetLastError() { return this->LastError.c_str(); }
  /** The reconstruction's warnings of the last update, each "name: text". */
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }

protected:
  vtkGravidaTissueReconstruction();
  ~vtkGravidaTissueReconstruction() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Method = MLS;
  bool SphereFit = true;
  bool AdaptiveSupport = false;
  int OutlierIterations = 3;
  bool NormalsAfterOutliers = true;
  bool NormalsAfterSmoothing = true;
  double Resolution = 0;
  double Support = 0;
  int Neighbours = 0;
  double OutlierThreshold = 0;
  double HoleThreshold = 0;
  std::vector<int> Labels;
  std::map<int, std::string> LabelNames;
  std::string LastError;
  std::vector<std::string> Warnings;

private:
  vtkGravidaTissueReconstruction(const vtkGravidaTissueReconstruction&) = delete;
  void operator=(const vtkGravidaTissueReconstruction&) = delete;
};
