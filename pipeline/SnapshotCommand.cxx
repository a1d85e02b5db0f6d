#include "SnapshotCommand.h"

#include "AtomicFile.h"
#include "IOError.h"
#include "ImageIO.h"
#include "LabelHistogram.h"
#include "LabelTableIO.h"
#include "PlaneResampling.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>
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
// The width in pixels of `text` at `size` points (0 without a text renderer).
int textWidth(const std::string& text, int size)
{
  vtkTextRenderer* renderer = vtkTextRenderer::GetInstance();
  if (!renderer)
  {
    return 0;
  }
  vtkNew<vtkTextProperty> prop;
  prop->SetFontSize(size);
  prop->SetFontFamilyToArial();
  int box[4] = { 0, 0, 0, 0 };
  renderer->GetBoundingBox(prop, text, box, 72);
  return box[1] - box[0] + 1;
}

// Draws `text` (black on white) into the RGB image at (x, y) from the top-left, by VTK's FreeType
// text renderer (no window); returns false when no text renderer is available.
bool drawText(vtkImageData* rgbImage, const std::string& text, int x, int y, int size)
{
  vtkTextRenderer* renderer = vtkTextRenderer::GetInstance();
  if (!renderer)
  {
    return false;
  }
  vtkNew<vtkTextProperty> prop;
  prop->SetFontSize(size);
  prop->SetColor(0, 0, 0);
  prop->SetFontFamilyToArial();
  vtkNew<vtkImageData> glyphs;
  if (!renderer->RenderString(prop, text, glyphs, nullptr, 72) || glyphs->GetNumberOfScalarComponents() < 4)
  {
    return false;
  }
  int gd[3], od[3];
  glyphs->GetDimensions(gd);
  rgbImage->GetDimensions(od);
  int te[4] = { 0, 0, 0, 0 };
  renderer->GetBoundingBox(prop, text, te, 72);
  const int tw = te[1] - te[0] + 1, th = te[3] - te[2] + 1;
  auto* src = static_cast<unsigned char*>(glyphs->GetScalarPointer());
  auto* dst = static_cast<unsigned char*>(rgbImage->GetScalarPointer());
  for (int j = 0; j < std::min(th, gd[1]); ++j)
  {
    for (int i = 0; i < std::min(tw, gd[0]); ++i)
    {
      const int ox = x + i, oy = od[1] - 1 - (y + (th - 1 - j)); // image rows run bottom-up
      if (ox < 0 || ox >= od[0] || oy < 0 || oy >= od[1])
      {
        continue;
      }
      const unsigned char* s = src + 4 * (std::size_t(j) * std::size_t(gd[0]) + std::size_t(i));
      unsigned char* d = dst + 3 * (std::size_t(oy) * std::size_t(od[0]) + std::size_t(ox));
      const double a = s[3] / 255.0;
      for (int k = 0; k < 3; ++k)
      {
        d[k] = static_cast<unsigned char>(std::lround((1 - a) * d[k] + a * s[k]));
      }
    }
  }
  return true;
}

template <typename LabelVolume>
void renderSlice(const IntensityImage* image, const LabelVolume* labels, const LabelTable& table,
  const std::string& plane, int index, double opacity, const std::filesystem::path& output,
  double pixel = 0, const std::vector<std::pair<LabelValue, std::string>>* legend = nullptr,
  const std::vector<LineSegment>* outlines = nullptr)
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
          const std::array<int, 3> col = table.colourOf(l);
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
  if (outlines)
  {
    // A point's continuous pixel position: pixel x covers index floor(x px / spacing), whose
    // centre is origin + index spacing (the grid axis-aligned, as the voxel model's is).
    auto pixelOf = [&](const Eigen::Vector3d& p, int axis, bool flip)
    {
      const double t = (p[axis] - g.origin[axis]) / g.spacing[axis] + 0.5; // in voxel edges
      return (flip ? g.size[axis] - t : t) * g.spacing[axis] / px;
    };
    for (const LineSegment& s : *outlines)
    {
      const double x0 = pixelOf(s.a, u, false), y0 = pixelOf(s.a, v, v == 1);
      const double x1 = pixelOf(s.b, u, false), y1 = pixelOf(s.b, v, v == 1);
      const int steps = 1 + int(std::ceil(2 * std::max(std::abs(x1 - x0), std::abs(y1 - y0))));
      for (int k = 0; k <= steps; ++k)
      {
        const double f = double(k) / steps;
        const int x = int(std::floor(x0 + f * (x1 - x0))), y = int(std::floor(y0 + f * (y1 - y0)));
        if (x >= 0 && x < W && y >= 0 && y < H)
        {
          unsigned char* q = rgb + 3 * (static_cast<std::size_t>(y) * W + x);
          q[0] = q[1] = q[2] = 0;
        }
      }
    }
  }
  if (legend && !legend->empty())
  {
    // A panel under the slice: one row a tissue, its colour and its line of text.
    const int row = 22, pad = 6, panelH = pad + row * int(legend->size());
    int widest = 0;
    for (const auto& entry : *legend)
    {
      widest = std::max(widest, textWidth(entry.second, 14));
    }
    const int PW = std::max(W, pad + 32 + widest + pad);
    vtkNew<vtkImageData> framed;
    framed->SetDimensions(PW, H + panelH, 1);
    framed->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* f = static_cast<unsigned char*>(framed->GetScalarPointer());
    std::fill(f, f + 3 * std::size_t(PW) * std::size_t(H + panelH), static_cast<unsigned char>(255));
    for (int y = 0; y < H; ++y) // the slice at the top (rows run bottom-up)
    {
      std::copy(rgb + 3 * std::size_t(y) * std::size_t(W), rgb + 3 * (std::size_t(y) + 1) * std::size_t(W),
        f + 3 * ((std::size_t(y) + std::size_t(panelH)) * std::size_t(PW)));
      std::fill(f + 3 * ((std::size_t(y) + std::size_t(panelH)) * std::size_t(PW) + std::size_t(W)),
        f + 3 * ((std::size_t(y) + std::size_t(panelH) + 1) * std::size_t(PW)), static_cast<unsigned char>(0));
    }
    for (std::size_t r = 0; r < legend->size(); ++r)
    {
      const std::array<int, 3> col = table.colourOf((*legend)[r].first);
      const int top = H + pad + row * int(r); // from the top
      for (int y = top + 3; y < top + row - 3; ++y)
      {
        for (int x = pad; x < pad + 24; ++x)
        {
          unsigned char* d = f + 3 * (std::size_t(H + panelH - 1 - y) * std::size_t(PW) + std::size_t(x));
          for (int k = 0; k < 3; ++k)
          {
            d[k] = static_cast<unsigned char>(col[std::size_t(k)]);
          }
        }
      }
      drawText(framed, (*legend)[r].second, pad + 32, top + 3, 14);
    }
    out->ShallowCopy(framed);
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
    if (const std::string why = intensityImageReason(labels, job.labels->string()); !why.empty())
    {
      throw std::invalid_argument(why + " (--image takes the image)");
    }
    table = labelTableForMap(*job.labels, embedded, labelHistogram(labels), job.labelTable).table;
    if (job.image && !labels.geometry.sameGrid(image.geometry, 1e-3))
    {
      // Another grid (an atlas over a T1 of its space): onto the image's, nearest voxel.
      labels = resampleOnto(labels, image.geometry);
    }
  }
  renderSlice(job.image ? &image : nullptr, job.labels ? &labels : nullptr, table, job.plane,
    job.index, job.opacity, job.output);
}

void writeLabelSlicePng(const ImageVolume<std::uint8_t>& labels, const LabelTable& table,
  const std::string& plane, int index, const std::filesystem::path& output, double pixel,
  const std::vector<std::pair<LabelValue, std::string>>& legend, const std::vector<LineSegment>& outlines)
{
  renderSlice<ImageVolume<std::uint8_t>>(nullptr, &labels, table, plane, index, 1.0, output, pixel,
    legend.empty() ? nullptr : &legend, outlines.empty() ? nullptr : &outlines);
}

} // namespace gravida
