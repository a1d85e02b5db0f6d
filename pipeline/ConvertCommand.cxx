#include "ConvertCommand.h"

#include "FileFormat.h"
#include "IOError.h"
#include "ImageIO.h"
#include "LabelHistogram.h"
#include "LabelTableIO.h"
#include "LandmarkIO.h"
#include "MeshIO.h"

#include <vtkPolyData.h>

namespace gravida
{

std::string convertFile(const std::filesystem::path& input, const std::filesystem::path& output,
  const std::optional<std::filesystem::path>& labelTable)
{
  requireReadableFile(input, true);
  const FileKind in = fileKindOf(input);
  FileKind out = fileKindOf(output);
  if (out == FileKind::Unknown && output.extension().empty() && in == FileKind::Image)
  {
    out = FileKind::DicomSeries;
  }
  const bool inImage = in == FileKind::Image || in == FileKind::DicomSeries;
  const bool outImage = out == FileKind::Image || out == FileKind::DicomSeries;
  if (inImage != outImage || (!inImage && in != out) || in == FileKind::Unknown)
  {
    throw IOError(output, "cannot be made from " + input.string() +
        ": convert works between formats of one kind (image, mesh, landmarks, label table)");
  }
  switch (in)
  {
    case FileKind::Image:
    case FileKind::DicomSeries:
    {
      const ImageInfo info = readImageInfo(input);
      const bool floating = info.componentType.find("float") != std::string::npos ||
        info.componentType.find("double") != std::string::npos;
      if (floating || out == FileKind::DicomSeries)
      {
        writeIntensityImage(output, readIntensityImage(input));
        return {};
      }
      LabelTable embedded;
      const LabelMap labels = readLabelMap(input, &embedded);
      // The names reconstruct and the workstation would give it: an atlas's FILE.nii.txt beside it
      // becomes the segments' names (JHU's 48 tracts were written as fetal tissues).
      const LabelMapTable names = labelTableForMap(input, embedded, labelHistogram(labels), labelTable);
      writeLabelMap(output, labels, &names.table);
      return compoundExtension(output) == ".seg.nrrd" ? names.missing : std::string();
    }
    case FileKind::Mesh:
      writePolyData(output, readPolyData(input));
      return {};
    case FileKind::Landmarks:
      writeLandmarks(output, readLandmarks(input));
      return {};
    case FileKind::LabelTable:
      writeLabelTable(output, readLabelTable(input));
      return {};
    default:
      throw IOError(input, "is of a kind convert does not handle");
  }
}

} // namespace gravida
