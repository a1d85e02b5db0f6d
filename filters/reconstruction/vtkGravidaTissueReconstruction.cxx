#include "vtkGravidaTissueReconstruction.h"

#include "TissueReconstruction.h"
#include "VtkMeshConversion.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

vtkStandardNewMacro(vtkGravidaTissueReconstruction)

namespace
{
/// The VTK enumeration lists the methods in gravida::ReconstructionMethod's order.
gravida::ReconstructionMethod methodOf(int m)
{
  using M = gravida::ReconstructionMethod;
  static_assert(static_cast<int>(M::MLS) == vtkGravidaTissueReconstruction::MLS &&
      static_cast<int>(M::MarchingCubes) == vtkGravidaTissueReconstruction::MarchingCubes &&
      static_cast<int>(M::Slicer) == vtkGravidaTissueReconstruction::Slicer &&
      static_cast<int>(M::Poisson) == vtkGravidaTissueReconstruction::Poisson,
    "the two enumerations must agree");
  return static_cast<gravida::ReconstructionMethod>(m);
}

/// The label map of a VTK image: geometry from origin, spacing and direction matrix; integral
/// scalars in 0..65535.
gravida::LabelMap toLabelMap(vtkImageData* image)
{
  vtkDataArray* scalars = image->GetPointData() ? image->GetPointData()->GetScalars() : nullptr;
  if (!scalars)
  {
    throw std::invalid_argument("the input image has no point scalars (labels).");
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    throw std::invalid_argument("the label scalars have " +
      std::to_string(scalars->GetNumberOfComponents()) + " components; labels have one.");
  }
  int dims[3];
  image->GetDimensions(dims);
  gravida::LabelMap labels;
  labels.geometry.size = { { dims[0], dims[1], dims[2] } };
  double v[3];
  image->GetSpacing(v);
  labels.geometry.spacing = Eigen::Vector3d(v[0], v[1], v[2]);
  image->GetOrigin(v);
  labels.geometry.origin = Eigen::Vector3d(v[0], v[1], v[2]);
  vtkMatrix3x3* d = image->GetDirectionMatrix();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      labels.geometry.direction(r, c) = d->GetElement(r, c);
    }
  }
  if (labels.geometry.voxelCount() == 0)
  {
    throw std::invalid_argument("the input image is empty.");
  }
  labels.data.resize(labels.geometry.voxelCount());
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(labels.data.size()); ++i)
  {
    const double x = scalars->GetComponent(i, 0);
    if (!(x >= 0 && x <= std::numeric_limits<gravida::LabelValue>::max()) || x != std::floor(x))
    {
      throw std::invalid_argument("voxel " + std::to_string(i) + " holds " + std::to_string(x) +
        ", which is not a label (an integer from 0 to 65535).");
    }
    labels.data[static_cast<std::size_t>(i)] = static_cast<gravida::LabelValue>(x);
  }
  return labels;
}

template <typename Array, typename Value>
void addField(vtkFieldData* f, const char* name, Value value)
{
  vtkNew<Array> a;
  a->SetName(name);
  a->InsertNextValue(value);
  f->AddArray(a);
}
} // namespace

vtkGravidaTissueReconstruction::vtkGravidaTissueReconstruction()
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
}

vtkGravidaTissueReconstruction::~vtkGravidaTissueReconstruction() = default;

void vtkGravidaTissueReconstruction::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << gravida::toString(methodOf(this->Method)) << "\n";
  os << indent << "SphereFit: " << (this->SphereFit ? "on" : "off") << "\n";
  os << indent << "AdaptiveSupport: " << (this->AdaptiveSupport ? "on" : "off") << "\n";
  os << indent << "OutlierIterations: " << this->OutlierIterations << "\n";
  os << indent << "NormalsAfterOutliers: " << (this->NormalsAfterOutliers ? "on" : "off") << "\n";
  os << indent << "NormalsAfterSmoothing: " << (this->NormalsAfterSmoothing ? "on" : "off") << "\n";
  os << indent << "Resolution: " << this->Resolution << "\n";
  os << indent << "Support: " << this->Support << "\n";
  os << indent << "Neighbours: " << this->Neighbours << "\n";
  os << indent << "OutlierThreshold: " << this->OutlierThreshold << "\n";
  os << indent << "HoleThreshold: " << this->HoleThreshold << "\n";
  os << indent << "Labels: " << this->Labels.size() << (this->Labels.empty() ? " (all)" : "") << "\n";
  os << indent << "LastError: " << this->LastError << "\n";
}

void vtkGravidaTissueReconstruction::AddLabel(int value)
{
  this->Labels.push_back(value);
  this->Modified();
}

void vtkGravidaTissueReconstruction::RemoveAllLabels()
{
  if (!this->Labels.empty())
  {
    this->Labels.clear();
    this->Modified();
  }
}

void vtkGravidaTissueReconstruction::SetLabelName(int value, const std::string& name)
{
  this->LabelNames[value] = name;
  this->Modified();
}

int vtkGravidaTissueReconstruction::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkGravidaTissueReconstruction::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkMultiBlockDataSet* output = vtkMultiBlockDataSet::GetData(outputVector);
  this->LastError.clear();
  this->Warnings.clear();
  try
  {
    if (!input)
    {
      throw std::invalid_argument("no input image.");
    }
    const gravida::LabelMap labels = toLabelMap(input);
    std::vector<gravida::LabelValue> which;
    for (int value : this->Labels)
    {
      if (value <= 0 || value > std::numeric_limits<gravida::LabelValue>::max())
      {
        throw std::invalid_argument("label " + std::to_string(value) + " is not a tissue label.");
      }
      if (std::find(labels.data.begin(), labels.data.end(), value) == labels.data.end())
      {
        throw std::invalid_argument("label " + std::to_string(value) + " is not in the image.");
      }
      which.push_back(static_cast<gravida::LabelValue>(value));
    }
    gravida::ReconstructionOptions o;
    o.method = methodOf(this->Method);
    o.fit = this->SphereFit ? gravida::MlsFit::Sphere : gravida::MlsFit::Plane;
    o.adaptiveSupport = this->AdaptiveSupport;
    o.outlierIterations = this->OutlierIterations;
    o.normalsAfterOutliers = this->NormalsAfterOutliers;
    o.normalsAfterSmoothing = this->NormalsAfterSmoothing;
    o.resolution = this->Resolution;
    o.support = this->Support;
    o.neighbours = this->Neighbours;
    o.outlierThreshold = this->OutlierThreshold;
    o.holeThreshold =
      this->HoleThreshold < 0 ? std::numeric_limits<double>::infinity() : this->HoleThreshold;
    const auto surfaces = gravida::reconstructTissues(labels, which, o,
      [this](double fraction, const std::string&) { this->UpdateProgress(fraction); });
    output->SetNumberOfBlocks(0);
    unsigned int block = 0;
    for (const auto& s : surfaces)
    {
      const auto named = this->LabelNames.find(s.label);
      const std::string name =
        named != this->LabelNames.end() ? named->second : "label " + std::to_string(s.label);
      for (const auto& w : s.warnings)
      {
        this->Warnings.push_back(name + ": " + w);
      }
      if (s.mesh.triangles.empty())
      {
        continue;
      }
      vtkSmartPointer<vtkPolyData> mesh = gravida::toPolyData(s.mesh);
      vtkFieldData* f = mesh->GetFieldData();
      addField<vtkIntArray>(f, "label", static_cast<int>(s.label));
      addField<vtkStringArray>(f, "method", s.method);
      addField<vtkDoubleArray>(f, "samples", static_cast<double>(s.samples));
      addField<vtkDoubleArray>(f, "outliers", static_cast<double>(s.outliers));
      addField<vtkDoubleArray>(f, "mesh_volume_mm3", s.meshVolume);
      addField<vtkDoubleArray>(f, "label_volume_mm3", s.labelVolume);
      output->SetBlock(block, mesh);
      output->GetMetaData(block)->Set(vtkMultiBlockDataSet::NAME(), name.c_str());
      ++block;
    }
  }
  catch (const std::exception& e)
  {
    output->SetNumberOfBlocks(0);
    this->LastError = e.what();
    vtkErrorMacro(<< this->LastError);
    return 0;
  }
  return 1;
}
