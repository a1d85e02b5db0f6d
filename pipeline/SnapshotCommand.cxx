#include "SnapshotCommand.h"

#include "AtomicFile.h"
#include "IOError.h"
#include "ImageIO.h"
#include "LabelTableIO.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gravida
{

namespace
{
// One slice of an image with labels blended over it (either may be null), at true aspect.
template <typename LabelVolume>
void renderSlice(const IntensityImage* image, const LabelVolume* labels, const LabelTable& table,
  const std::string& plane, int index, double opacity, const std::filesystem::path& output,
  double pixel = 0)
{
  const ImageGeometry& g = image ? image->geometry : labels->geometry;
  // In-plane axes (u, v) and the slice axis w, in index space.
  int u = 0, v = 1, w = 2;
  if (plane == "coronal")
  {
    u = 0, v = 2, w = 1;
  }
  else if (plane == "sagittal")
  {
    u = 1, v = 2, w = 0;
  }
  else if (plane != "axial")
  {
    throw std::invalid_argument("plane '" + plane + "' is not axial, coronal or sagittal");
  }
  const int slice = index < 0 ? g.size[w] / 2 : index;
  if (slice >= g.size[w])
  {
    throw std::invalid_argument("slice " + std::to_string(slice) + " is outside 0.." + std::to_string(g.size[w] - 1));
  }
  float lo = 0, hi = 1;
  if (image)
  {
    std::vector<float> sorted = image->data;
    const std::size_t n = sorted.size();
    std::nth_element(sorted.begin(), sorted.begin() + n / 100, sorted.end());
    lo = sorted[n / 100];
    std::nth_element(sorted.begin(), sorted.begin() + n * 995 / 1000, sorted.end());
    hi = std::max(lo + 1e-3f, sorted[n * 995 / 1000]);
  }
  // Square output pixels of the finer in-plane spacing (or the size asked).
  const double px = pixel > 0 ? pixel : std::min(g.spacing[u], g.spacing[v]);
  const int W = static_cast<int>(std::lround(g.size[u] * g.spacing[u] / px));
  const int H = static_cast<int>(std::lround(g.size[v] * g.spacing[v] / px));
  vtkNew<vtkImageData> out;
  out->SetDimensions(W, H, 1);
  out->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* rgb = static_cast<unsigned char*>(out->GetScalarPointer());
  int idx[3];
  idx[w] = slice;
  auto labelAt = [&](int a, int b) -> LabelValue {
    int q[3];
    q[w] = slice;
    q[u] = std::clamp(a, 0, g.size[u] - 1);
    q[v] = std::clamp(b, 0, g.size[v] - 1);
    return labels->at(q[0], q[1], q[2]);
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
    {
      idx[u] = std::min(g.size[u] - 1, static_cast<int>(x * px / g.spacing[u]));
      idx[v] = std::min(g.size[v] - 1, static_cast<int>(y * px / g.spacing[v]));
      if (v == 1)
      {
        idx[v] = g.size[v] - 1 - idx[v]; // axial: anterior (low P) at the top
      }
      double grey = 0;
      if (image)
      {
        grey = std::clamp((image->at(idx[0], idx[1], idx[2]) - lo) / (hi - lo), 0.0f, 1.0f) * 255.0;
      }
      double c[3] = { grey, grey, grey };
      if (labels)
      {
        const LabelValue l = labels->at(idx[0], idx[1], idx[2]);
        if (l != 0)
        {
          const LabelEntry* e = table.find(l);
          const std::array<int, 3> col = e ? e->rgb : std::array<int, 3>{ { 255, 0, 255 } };
          const bool edge = labelAt(idx[u] - 1, idx[v]) != l || labelAt(idx[u] + 1, idx[v]) != l ||
            labelAt(idx[u], idx[v] - 1) != l || labelAt(idx[u], idx[v] + 1) != l;
          const double a = image ? (edge ? 0.9 : opacity) : 1.0;
          for (int k = 0; k < 3; ++k)
          {
            c[k] = (1 - a) * c[k] + a * col[k];
          }
        }
      }
      unsigned char* p = rgb + 3 * (static_cast<std::size_t>(y) * W + x);
      for (int k = 0; k < 3; ++k)
      {
        p[k] = static_cast<unsigned char>(std::lround(c[k]));
      }
    }
  // The PNG's first row is the image's last: superior (axial: anterior) is up, patient right on
  // the left, as radiologists read.
  vtkNew<vtkPNGWriter> writer;
  writeAtomically(output, [&](const std::filesystem::path& tmp) {
    writer->SetFileName(tmp.string().c_str());
    writer->SetInputData(out);
    writer->Write();
    if (writer->GetErrorCode() != 0)
    {
      throw IOError(output, "cannot be written");
    }
  });
}
} // namespace

void runSnapshot(const SnapshotJob& job)
{
  if (!job.image && !job.labels)
  {
    throw std::invalid_argument("snapshot needs an image, a label map, or both");
  }
  IntensityImage image;
  LabelMap labels;
  LabelTable table = defaultLabelTable();
  if (job.image)
  {
    image = readIntensityImage(*job.image);
  }
  if (job.labels)
  {
    LabelTable embedded;
    labels = readLabelMap(*job.labels, &embedded);
    if (job.labelTable)
    {
      table = readLabelTable(*job.labelTable);
    }
    else if (!embedded.empty())
    {
      table = embedded;
    }
    if (job.image && !labels.geometry.sameGrid(image.geometry, 1e-3))
    {
      throw IOError(*job.labels, "is not on the grid of " + job.image->string());
    }
  }
  renderSlice(job.image ? &image : nullptr, job.labels ? &labels : nullptr, table, job.plane,
    job.index, job.opacity, job.output);
}

void writeLabelSlicePng(const ImageVolume<std::uint8_t>& labels, const LabelTable& table,
  const std::string& plane, int index, const std::filesystem::path& output, double pixel)
{
  renderSlice<ImageVolume<std::uint8_t>>(nullptr, &labels, table, plane, index, 1.0, output, pixel);
}

} // namespace gravida
