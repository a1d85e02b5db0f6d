// Label maps and intensity images through ITK: NIfTI, NRRD (incl. 3D Slicer .seg.nrrd), MetaImage
// and DICOM series (a folder). Geometry is kept exactly and expressed in LPS millimetres.
#pragma once

#include "ImageVolume.h"
#include "LabelHistogram.h"
#include "LabelTable.h"

#include <filesystem>
#include <string>
#include <vector>

namespace gravida
{

/// What a header says, without reading the voxels.
struct ImageInfo
{
  std::string format;        ///< "NIfTI", "NRRD", "MetaImage", "DICOM series"
  std::string componentType; ///< ITK's name: "unsigned_char", "short", "float", ...
  int components = 1;
  int dimensions = 3;
  ImageGeometry geometry;
  std::size_t dicomFiles = 0; ///< DICOM series only
  /// What the header says that a reader should know: a NIfTI file whose qform and sform
  /// disagree (niftiTransformDisagreement).
  std::vector<std::string> warnings;
};

ImageInfo readImageInfo(const std::filesystem::path& path);
/// For a NIfTI-1 file whose header holds a qform and an sform (both codes above 0) that place
/// its voxels differently, a sentence naming the file, what each says and which one the
/// reading used (ITK's rule, as 3D Slicer: the qform unless the two agree or the sform is
/// scanner-based; FSL, nibabel and mricron take the sform), and how to make them agree; empty
/// otherwise (agreeing transforms, one of them unset, another format). The Debian mricron
/// JHU white-matter atlas is such a file: its qform turns it upside down below the neck.
/// With GRAVIDA_NIFTI_TRANSFORM=sform in the environment, every NIfTI file with an sform of
/// orthogonal axes is read by its sform instead (readImageInfo, readLabelMap,
/// readIntensityImage), and the sentence says so.
std::string niftiTransformDisagreement(const std::filesystem::path& path);

/// Reads a segmentation. Integer voxel types, or float ones holding whole numbers in 0..65535.
/// For a .seg.nrrd the segments' names, colours and label values are returned in `segments`
/// (also for Slicer's older layered files, whose layers are merged when they do not overlap).
LabelMap readLabelMap(const std::filesystem::path& path, LabelTable* segments = nullptr);

/// Reads an intensity image as float.
IntensityImage readIntensityImage(const std::filesystem::path& path);

/// Writes a label map (unsigned 8 bit when every value fits, else 16 bit). For a .seg.nrrd the
/// segments present in the map are written with names and colours from `table`.
void writeLabelMap(
  const std::filesystem::path& path, const LabelMap& labels, const LabelTable* table = nullptr);

/// Writes a one-byte label grid (the voxel model) as unsigned 8 bit, atomically.
void writeLabelVolume(const std::filesystem::path& path, const ImageVolume<std::uint8_t>& labels);

/// Writes an intensity image as float, or, for a folder path, as a 16-bit DICOM series.
void writeIntensityImage(const std::filesystem::path& path, const IntensityImage& image);

/// Writes a DICOM MR series (signed 16-bit, values rounded) into the folder `folder`.
void writeDicomSeries(const std::filesystem::path& folder, const IntensityImage& image,
  const std::string& modality = "MR", const std::string& seriesDescription = "Gravida");

/// Throws IOError naming `path` unless the geometry is usable (positive sizes and spacings,
/// finite origin, orthonormal direction).
void validateGeometry(const std::filesystem::path& path, const ImageGeometry& g);


} // namespace gravida
