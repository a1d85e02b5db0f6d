#include "vtkGravidaFatBrush.h"

#include "FatBrush.h"
#include "VtkMeshConversion.h"

#include <vtkDoubleArray.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkGravidaFatBrush)

namespace
{
std::vector<double> copyPoints(vtkPoints* points)
{
  std::vector<double> xyz;
  for (vtkIdType i = 0; points && i < points->GetNumberOfPoints(); ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    xyz.insert(xyz.end(), p, p + 3);
  }
  return xyz;
}

std::vector<Eigen::Vector3d> toVectors(const std::vector<double>& xyz)
{
  std::vector<Eigen::Vector3d> v;
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
  {
    v.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  }
  return v;
}
} // namespace

void vtkGravidaFatBrush::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Strokes: " << this->Strokes.size() << "\n";
  os << indent << "NoFatPoints: " << this->NoFat.size() / 3 << "\n";
}

void vtkGravidaFatBrush::AddStroke(vtkPoints* points, double radius, double depth)
{
  this->Strokes.push_back({ copyPoints(points), radius, depth });
  this->Modified();
}

void vtkGravidaFatBrush::RemoveAllStrokes()
{
  this->Strokes.clear();
  this->Modified();
}

void vtkGravidaFatBrush::SetNoFatPoints(vtkPoints* points)
{
  this->NoFat = copyPoints(points);
  this->Modified();
}

int vtkGravidaFatBrush::RequestData(vtkInformation*,
  vtkInformationVector** inputs,
  vtkInformationVector* output)
{
  this->LastError.clear();
  vtkPolyData* skin = vtkPolyData::GetData(inputs[0]);
  vtkPolyData* out = vtkPolyData::GetData(output);
  const gravida::TriangleMesh mesh = gravida::toTriangleMesh(skin);
  try
  {
    if (mesh.points.size() != std::size_t(skin->GetNumberOfPoints()))
    {
      throw std::invalid_argument("the skin has points that are not vertices of its triangles");
    }
    gravida::FatSculpture sculpture(mesh);
    if (!this->NoFat.empty())
    {
      sculpture.markNoFat(toVectors(this->NoFat), {});
    }
    for (const auto& s : this->Strokes)
    {
      sculpture.apply(gravida::FatStroke{ toVectors(s.xyz), s.radius, s.depth });
      this->UpdateProgress(double(&s - this->Strokes.data() + 1) / double(this->Strokes.size()));
    }
    out->ShallowCopy(skin);
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(skin->GetNumberOfPoints());
    const auto& sculpted = sculpture.sculpted().points;
    for (std::size_t i = 0; i < sculpted.size(); ++i)
    {
      points->SetPoint(vtkIdType(i), sculpted[i].data());
    }
    out->SetPoints(points);
    vtkNew<vtkDoubleArray> thickness;
    thickness->SetName("fat_thickness_mm");
    const std::vector<double> t = sculpture.thickness();
    thickness->SetNumberOfValues(vtkIdType(t.size()));
    for (std::size_t i = 0; i < t.size(); ++i)
    {
      thickness->SetValue(vtkIdType(i), t[i]);
    }
    out->GetPointData()->AddArray(thickness);
  }
  catch (const std::exception& e)
  {
    out->Initialize();
    this->LastError = e.what();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}
