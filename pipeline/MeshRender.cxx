#include "MeshRender.h"

#include "AtomicFile.h"
#include "IOError.h"
#include "LabelTableIO.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkImageAppend.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

#include <stdexcept>

namespace gravida
{

std::array<double, 3> tissueColour(const std::string& name)
{
  if (const LabelEntry* e = defaultLabelTable().findByName(name))
  {
    return { e->rgb[0] / 255.0, e->rgb[1] / 255.0, e->rgb[2] / 255.0 };
  }
  return { 0.8, 0.8, 0.8 };
}

namespace
{
// Renders the items in every view of the options and appends the pictures to `append`.
void renderPanel(const std::vector<RenderItem>& items,
  const RenderOptions& options,
  vtkImageAppend* append)
{
  if (items.empty())
  {
    throw std::invalid_argument("nothing to render");
  }
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(options.background[0], options.background[1], options.background[2]);
  renderer->SetUseDepthPeeling(true);
  renderer->SetMaximumNumberOfPeels(8);
  for (const auto& item : items)
  {
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(item.mesh);
    normals->SplittingOff();
    normals->ConsistencyOn();
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(normals->GetOutputPort());
    mapper->ScalarVisibilityOff();
    if (!item.scalars.empty())
    {
      vtkNew<vtkLookupTable> table;
      table->SetNumberOfTableValues(256);
      for (int i = 0; i < 256; ++i)
      {
        const double t = i / 255.0;
        table->SetTableValue(i,
          (1 - t) * item.color[0] + t * item.scalarColor[0],
          (1 - t) * item.color[1] + t * item.scalarColor[1],
          (1 - t) * item.color[2] + t * item.scalarColor[2]);
      }
      table->SetTableRange(item.scalarRange[0], item.scalarRange[1]);
      table->Build();
      mapper->SetLookupTable(table);
      mapper->SetScalarModeToUsePointFieldData();
      mapper->SelectColorArray(item.scalars.c_str());
      mapper->SetScalarRange(item.scalarRange[0], item.scalarRange[1]);
      mapper->UseLookupTableScalarRangeOn();
      mapper->ScalarVisibilityOn();
    }
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(item.color[0], item.color[1], item.color[2]);
    actor->GetProperty()->SetOpacity(item.opacity);
    actor->GetProperty()->SetSpecular(0.2);
    actor->GetProperty()->SetSpecularPower(20);
    renderer->AddActor(actor);
  }
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetAlphaBitPlanes(1);
  window->SetMultiSamples(0);
  window->AddRenderer(renderer);
  window->SetSize(options.width, options.height);

  for (const auto& view : options.views)
  {
    // LPS world: +x patient left, +y posterior, +z superior.
    vtkCamera* cam = renderer->GetActiveCamera();
    cam->SetFocalPoint(0, 0, 0);
    cam->SetViewUp(0, 0, 1);
    if (view == "anterior")
      cam->SetPosition(0, -1, 0);
    else if (view == "left")
      cam->SetPosition(1, 0, 0);
    else if (view == "right")
      cam->SetPosition(-1, 0, 0);
    else if (view == "superior")
    {
      cam->SetPosition(0, 0, 1);
      cam->SetViewUp(0, -1, 0);
    }
    else if (view == "oblique")
      cam->SetPosition(0.8, -1, 0.5);
    else
      throw std::invalid_argument(
        "unknown view '" + view + "' (anterior, left, right, superior, oblique)");
    if (options.focus)
    {
      std::array<double, 6> box = *options.focus;
      renderer->ResetCamera(box.data());
      cam->Zoom(1.3);
    }
    else
    {
      renderer->ResetCamera();
      cam->Zoom(1.1);
    }
    renderer->ResetCameraClippingRange();
    window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkNew<vtkImageData> copy;
    copy->DeepCopy(grab->GetOutput());
    append->AddInputData(copy);
  }
}

void writePng(vtkImageAppend* append, const std::filesystem::path& output)
{
  append->Update();
  writeAtomically(output,
    [&](const std::filesystem::path& tmp)
    {
      vtkNew<vtkPNGWriter> writer;
      writer->SetFileName(tmp.string().c_str());
      writer->SetInputConnection(append->GetOutputPort());
      writer->Write();
      if (writer->GetErrorCode() != 0)
      {
        throw IOError(output, "cannot be written");
      }
    });
}
} // namespace

void renderMeshesToPng(const std::vector<RenderItem>& items,
  const RenderOptions& options,
  const std::filesystem::path& output)
{
  vtkNew<vtkImageAppend> append;
  append->SetAppendAxis(0);
  renderPanel(items, options, append);
  writePng(append, output);
}

void renderPanelsToPng(const std::vector<std::vector<RenderItem>>& panels,
  const RenderOptions& options,
  const std::filesystem::path& output)
{
  if (panels.empty())
  {
    throw std::invalid_argument("nothing to render");
  }
  vtkNew<vtkImageAppend> append;
  append->SetAppendAxis(0);
  for (const auto& items : panels)
  {
    renderPanel(items, options, append);
  }
  writePng(append, output);
}

} // namespace gravida
