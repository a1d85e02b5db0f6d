/**
 * @class   vtkGravidaFatBrush
 * @brief   the skin sculpted by fat strokes: the Wendland brush of gravida::FatSculpture
 *
 * Input 0: the skin (triangles, outward). Each stroke added with AddStroke() is a list of points
 * (LPS mm) at which the brush is applied once, with its radius h and depth alpha: every skin
 * vertex within h of the vertex nearest the point moves along its normal by alpha w(r),
 * w(r) = (1 - r/h)^4 (4 r/h + 1) (seed 000 eq. (1)-(2); docs/fat.md). Vertices nearest to the
 * no-fat points never move. Every update replays all strokes from the input skin, so the output
 * is a function of the input and the strokes alone (same bits each time).
 *
 * Output: the input with its points moved (same points in the same order, same cells) and the
 * point data "fat_thickness_mm" (the height over the input skin along its normal).
 *
 * @warning
 * Bad input (no triangles, a radius that is not positive, a non-finite point) is reported with
 * vtkErrorMacro, the output is empty, and GetLastError() says what is wrong.
 */
#pragma once

#include <vtkPolyDataAlgorithm.h>
#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkPoints;

class vtkGravidaFatBrush : public vtkPolyDataAlgorithm
{
public:
  static vtkGravidaFatBrush* New();
  vtkTypeMacro(vtkGravidaFatBrush, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** A stroke: the brush applied at each of `points` in turn (copied), radius and depth in mm. */
  void AddStroke(vtkPoints* points, double radius, double depth);
  void RemoveAllStrokes();
  int GetNumberOfStrokes() const { return int(this->Strokes.size()); }

  /** Skin vertices nearest to these points never move (copied; nullptr: none). */
  void SetNoFatPoints(vtkPoints* points);

  /** What went wrong in the last update, empty after a good one. */
  const std::string& GetLastError() const { return this->LastError; }

protected:
  vtkGravidaFatBrush() = default;
  ~vtkGravidaFatBrush() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  struct Stroke
  {
    std::vector<double> xyz;
    double radius = 0, depth = 0;
  };
  std::vector<Stroke> Strokes;
  std::vector<double> NoFat;
  std::string LastError;

private:
  vtkGravidaFatBrush(const vtkGravidaFatBrush&) = delete;
  void operator=(const vtkGravidaFatBrush&) = delete;
};
