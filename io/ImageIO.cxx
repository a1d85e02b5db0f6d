// ITK's headers come first: they carry their own copy of Eigen (itkeigen) under the same include
// guards, and its Geometry module only compiles on top of its own Core.
#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkImageSeriesReader.h>
#include <itkImageSeriesWriter.h>
#include <itkMetaDataObject.h>
#include <itkNumericSeriesFileNames.h>
#include <itkVectorImage.h>

#include <gdcmUIDGenerator.h>

#include "ImageIO.h"

#include "AtomicFile.h"
#include "FileFormat.h"
#include "IOError.h"
#include "ItkMessage.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <unistd.h>
#include <mutex>
#include <optional>
#include <sstream>

namespace gravida
{
namespace
{
using FloatImage = itk::Image<float, 3>;

std::string formatName(const std::filesystem::path& path)
{
  const std::string ext = compoundExtension(path);
  if (ext == ".nii" || ext == ".nii.gz")
    return "NIfTI";
  if (ext == ".nrrd" || ext == ".nhdr")
    return "NRRD";
  if (ext == ".seg.nrrd")
    return "NRRD (3D Slicer segmentation)";
  if (ext == ".mha" || ext == ".mhd")
    return "MetaImage";
  return "unknown";
}

// The name ITK is given for `path`. ITK's NIfTI library, asked for X.nii.gz, reads X.nii instead
// when that file lies beside it (its header from one, its voxels from the other: an atlas
// gunzipped next to a converted copy read as text bytes for labels). Such a file is read
// through a link of its own in a private folder, removed at exit.
std::string itkName(const std::filesystem::path& path)
{
  const std::string ext = compoundExtension(path);
  std::error_code ec;
  if (ext != ".nii.gz")
  {
    return path.string();
  }
  const std::string file = path.filename().string();
  const auto sibling = path.parent_path() / (file.substr(0, file.size() - 3));
  if (!std::filesystem::exists(sibling, ec))
  {
    return path.string();
  }
  struct Links
  {
    std::mutex lock;
    std::filesystem::path folder;
    std::map<std::string, std::string> of;
    ~Links()
    {
      std::error_code e;
      if (!folder.empty())
      {
        std::filesystem::remove_all(folder, e);
      }
    }
  };
  static Links links;
  const std::lock_guard<std::mutex> hold(links.lock);
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  if (const auto it = links.of.find(absolute); it != links.of.end())
  {
    return it->second;
  }
  if (links.folder.empty())
  {
    links.folder = std::filesystem::temp_directory_path(ec) / ("gravida-nifti-" + std::to_string(::getpid()));
    std::filesystem::create_directories(links.folder, ec);
  }
  const auto link = links.folder / (std::to_string(links.of.size()) + ".nii.gz");
  std::filesystem::remove(link, ec);
  std::filesystem::create_symlink(absolute, link, ec);
  if (ec)
  {
    throw IOError(path, "lies beside " + sibling.filename().string() +
        ", which ITK's NIfTI reader would read in its place, and no link to it could be made (" +
        ec.message() + "): move one of the two");
  }
  links.of[absolute] = link.string();
  return link.string();
}

itk::ImageIOBase::Pointer createImageIO(const std::filesystem::path& path)
{
  if (fileKindOf(path) != FileKind::Image)
  {
    throw IOError(path, "is not an image file Gravida reads (expected .nii, .nii.gz, .nrrd, .nhdr, "
                        ".seg.nrrd, .mha, .mhd or a DICOM folder)");
  }
  itk::ImageIOBase::Pointer io = itk::ImageIOFactory::CreateImageIO(
    path.string().c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    throw IOError(path, "is not a valid " + formatName(path) + " file (no reader accepts its header)");
  }
  return io;
}

ImageGeometry geometryFromImageIO(const itk::ImageIOBase* io)
{
  ImageGeometry g;
  const unsigned n = std::min(3u, io->GetNumberOfDimensions());
  for (unsigned d = 0; d < 3; ++d)
  {
    g.size[d] = d < n ? static_cast<int>(io->GetDimensions(d)) : 1;
    g.spacing[d] = d < n ? io->GetSpacing(d) : 1.0;
    g.origin[d] = d < n ? io->GetOrigin(d) : 0.0;
  }
  for (unsigned c = 0; c < n; ++c)
  {
    const auto dir = io->GetDirection(c);
    for (unsigned r = 0; r < n; ++r)
    {
      g.direction(r, c) = dir[r];
    }
  }
  return g;
}

template <typename TImage>
ImageGeometry geometryFromItk(const TImage* image)
{
  ImageGeometry g;
  const auto region = image->GetLargestPossibleRegion();
  for (int d = 0; d < 3; ++d)
  {
    g.size[d] = static_cast<int>(region.GetSize()[d]);
    g.spacing[d] = image->GetSpacing()[d];
    g.origin[d] = image->GetOrigin()[d];
    for (int r = 0; r < 3; ++r)
    {
      g.direction(r, d) = image->GetDirection()(r, d);
    }
  }
  return g;
}

template <typename TImage>
void applyGeometry(TImage* image, const ImageGeometry& g)
{
  typename TImage::RegionType region;
  typename TImage::SizeType size;
  typename TImage::SpacingType spacing;
  typename TImage::PointType origin;
  typename TImage::DirectionType direction;
  for (int d = 0; d < 3; ++d)
  {
    size[d] = static_cast<itk::SizeValueType>(g.size[d]);
    spacing[d] = g.spacing[d];
    origin[d] = g.origin[d];
    for (int r = 0; r < 3; ++r)
    {
      direction(r, d) = g.direction(r, d);
    }
  }
  region.SetSize(size);
  image->SetRegions(region);
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
}

void checkDimensions(const std::filesystem::path& path, const itk::ImageIOBase* io)
{
  const unsigned n = io->GetNumberOfDimensions();
  if (n < 3)
  {
    throw IOError(path, "is " + std::to_string(n) + "-D; a 3-D image is needed");
  }
  for (unsigned d = 3; d < n; ++d)
  {
    if (io->GetDimensions(d) > 1)
    {
      throw IOError(path, "is " + std::to_string(n) + "-D with " +
          std::to_string(io->GetDimensions(d)) +
          " volumes along axis " + std::to_string(d + 1) +
          "; a 3-D image is needed (extract one volume first)");
    }
  }
}

// The file's ImageIO with its header read and its dimensionality checked.
itk::ImageIOBase::Pointer openHeader(const std::filesystem::path& path)
{
  auto io = createImageIO(path);
  io->SetFileName(itkName(path));
  try
  {
    io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw IOError(path, "the header cannot be read: " + shortItkMessage(e));
  }
  checkDimensions(path, io);
  return io;
}

bool isIntegerComponent(itk::IOComponentEnum c)
{
  using C = itk::IOComponentEnum;
  return c == C::UCHAR || c == C::CHAR || c == C::USHORT || c == C::SHORT || c == C::UINT ||
    c == C::INT || c == C::ULONG || c == C::LONG || c == C::ULONGLONG || c == C::LONGLONG;
}

bool isFloatComponent(itk::IOComponentEnum c)
{
  return c == itk::IOComponentEnum::FLOAT || c == itk::IOComponentEnum::DOUBLE;
}

// ITK's NIfTI reader returns whatever a cut gzip stream yields: inflate it here first and check
// that it ends cleanly and holds the header plus every voxel.
void checkGzipComplete(const std::filesystem::path& path, std::uint64_t voxelBytes)
{
  gzFile gz = gzopen(path.string().c_str(), "rb");
  if (!gz)
  {
    throw IOError(path, "cannot be opened as a gzip stream");
  }
  std::vector<char> buffer(1 << 20);
  std::uint64_t total = 0;
  int n = 0;
  while ((n = gzread(gz, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0)
  {
    total += static_cast<std::uint64_t>(n);
  }
  int err = Z_OK;
  const char* msg = gzerror(gz, &err);
  const bool broken = n < 0 || (err != Z_OK && err != Z_STREAM_END);
  const std::string why = broken ? std::string(msg ? msg : "corrupt stream") : std::string();
  gzclose(gz);
  if (broken)
  {
    throw IOError(path, "is truncated or corrupt (" + why + " after " + std::to_string(total) +
        " uncompressed bytes)");
  }
  if (total < voxelBytes + 348)
  {
    throw IOError(path, "is truncated: it holds " + std::to_string(total) +
        " uncompressed bytes, the header and voxels need at least " + std::to_string(voxelBytes + 348));
  }
}

void requireBytes(const std::filesystem::path& path, std::uint64_t held, std::uint64_t needed, const std::string& what)
{
  if (held < needed)
  {
    throw IOError(path, "is truncated: it holds " + std::to_string(held) + " bytes, " + what + " need " +
        std::to_string(needed));
  }
}

// ITK's NIfTI reader of an uncompressed .nii and its MetaImage reader (.mha, .mhd) return what a
// cut file holds, the rest zeros, without an error: the file must hold the header and every
// voxel (for compressed MetaImage data, the CompressedDataSize its header announces).
void checkRawComplete(const std::filesystem::path& path, std::uint64_t voxelBytes)
{
  const std::string ext = compoundExtension(path);
  std::error_code ec;
  if (ext == ".nii")
  {
    std::ifstream in(path, std::ios::binary);
    unsigned char h[176] = {};
    in.read(reinterpret_cast<char*>(h), sizeof h);
    auto word = [&h](int at, int bytes, bool swap)
    {
      std::uint64_t v = 0;
      for (int b = 0; b < bytes; ++b)
      {
        v |= static_cast<std::uint64_t>(h[at + (swap ? bytes - 1 - b : b)]) << (8 * b);
      }
      return v;
    };
    std::uint64_t offset = 0;
    for (const bool swap : { false, true })
    {
      const std::uint64_t size = word(0, 4, swap);
      if (size == 348)
      {
        const auto bits = static_cast<std::uint32_t>(word(108, 4, swap));
        float f = 0;
        std::memcpy(&f, &bits, sizeof f);
        offset = std::isfinite(f) && f > 352 ? static_cast<std::uint64_t>(f) : 352;
        break;
      }
      if (size == 540)
      {
        offset = std::max<std::uint64_t>(544, word(168, 8, swap));
        break;
      }
    }
    if (offset > 0)
    {
      requireBytes(path, std::filesystem::file_size(path, ec), offset + voxelBytes,
        "the header (" + std::to_string(offset) + ") and the voxels");
    }
    return;
  }
  if (ext != ".mha" && ext != ".mhd")
  {
    return;
  }
  std::ifstream in(path, std::ios::binary);
  std::string line, dataFile;
  bool compressed = false;
  std::uint64_t compressedSize = 0;
  while (std::getline(in, line))
  {
    const auto eq = line.find('=');
    if (eq == std::string::npos)
    {
      continue;
    }
    auto trim = [](std::string t)
    {
      const auto a = t.find_first_not_of(" \t\r");
      const auto b = t.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
    };
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (key == "CompressedData")
    {
      compressed = value == "True" || value == "true" || value == "1";
    }
    else if (key == "CompressedDataSize")
    {
      compressedSize = std::strtoull(value.c_str(), nullptr, 10);
    }
    else if (key == "ElementDataFile")
    {
      dataFile = value;
      break;
    }
  }
  std::uint64_t held = 0;
  if (dataFile == "LOCAL")
  {
    const auto at = in.tellg();
    if (at < 0)
    {
      return;
    }
    held = std::filesystem::file_size(path, ec) - static_cast<std::uint64_t>(at);
  }
  else if (!dataFile.empty() && dataFile != "LIST" && dataFile.find('%') == std::string::npos &&
    dataFile.find(' ') == std::string::npos)
  {
    const auto raw = path.parent_path() / dataFile;
    if (!std::filesystem::is_regular_file(raw, ec))
    {
      throw IOError(path, "names its voxel data file " + dataFile + ", which is missing");
    }
    held = std::filesystem::file_size(raw, ec);
  }
  else
  {
    return; // a list of slice files: left to ITK
  }
  if (compressed)
  {
    if (compressedSize > 0)
    {
      requireBytes(path, held, compressedSize, "the compressed voxels its header announces");
    }
    return;
  }
  requireBytes(path, held, voxelBytes, "the voxels");
}

// Reads the voxels into a double-precision scalar image, turning ITK's exceptions into IOError.
template <typename TImage>
typename TImage::Pointer readItk(const std::filesystem::path& path, itk::ImageIOBase* io)
{
  if (compoundExtension(path) == ".nii.gz")
  {
    checkGzipComplete(path, static_cast<std::uint64_t>(io->GetImageSizeInBytes()));
  }
  else
  {
    checkRawComplete(path, static_cast<std::uint64_t>(io->GetImageSizeInBytes()));
  }
  using Reader = itk::ImageFileReader<TImage>;
  auto reader = Reader::New();
  reader->SetFileName(itkName(path));
  reader->SetImageIO(io);
  try
  {
    reader->Update();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw IOError(path, "the voxel data cannot be read (truncated or corrupt file?): " +
        shortItkMessage(e));
  }
  return reader->GetOutput();
}

std::vector<std::string> dicomSeriesFiles(const std::filesystem::path& folder, std::string* uid)
{
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(false);
  // A folder without a series is said below, in one sentence: not also by ITK's "No Series were
  // found" warning on stderr.
  const bool warnings = itk::Object::GetGlobalWarningDisplay();
  itk::Object::GlobalWarningDisplayOff();
  std::vector<std::string> uids;
  try
  {
    names->SetDirectory(folder.string());
    uids = names->GetSeriesUIDs();
  }
  catch (const itk::ExceptionObject& e)
  {
    itk::Object::SetGlobalWarningDisplay(warnings);
    throw IOError(folder, "cannot be scanned for DICOM files: " + shortItkMessage(e));
  }
  itk::Object::SetGlobalWarningDisplay(warnings);
  if (uids.empty())
  {
    throw IOError(folder, "holds no DICOM series");
  }
  // Several series: take the one with the most slices, like most viewers do on drop.
  std::string best;
  std::vector<std::string> bestFiles;
  for (const auto& u : uids)
  {
    auto files = names->GetFileNames(u);
    if (files.size() > bestFiles.size())
    {
      bestFiles = files;
      best = u;
    }
  }
  if (uid)
  {
    *uid = best;
  }
  return bestFiles;
}

FloatImage::Pointer readDicomFloat(const std::filesystem::path& folder)
{
  const auto files = dicomSeriesFiles(folder, nullptr);
  auto reader = itk::ImageSeriesReader<FloatImage>::New();
  auto dicomIO = itk::GDCMImageIO::New();
  reader->SetImageIO(dicomIO);
  reader->SetFileNames(files);
  try
  {
    reader->Update();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw IOError(folder, "the DICOM series cannot be read: " + shortItkMessage(e));
  }
  return reader->GetOutput();
}

// Slicer .seg.nrrd metadata: SegmentN_Name, SegmentN_Color, SegmentN_LabelValue, SegmentN_Layer.
struct SegmentMeta
{
  LabelEntry entry;
  int layer = 0;
  bool hasLabelValue = false;
};

std::vector<SegmentMeta> readSegmentMetadata(
  const std::filesystem::path& path, const itk::MetaDataDictionary& dict)
{
  std::map<int, SegmentMeta> segments;
  for (const auto& key : dict.GetKeys())
  {
    if (key.rfind("Segment", 0) != 0 || key.rfind("Segmentation", 0) == 0)
    {
      continue;
    }
    const auto underscore = key.find('_');
    if (underscore == std::string::npos)
    {
      continue;
    }
    int index = 0;
    try
    {
      index = std::stoi(key.substr(7, underscore - 7));
    }
    catch (...)
    {
      continue;
    }
    std::string value;
    itk::ExposeMetaData<std::string>(dict, key, value);
    const std::string field = key.substr(underscore + 1);
    SegmentMeta& s = segments[index];
    std::istringstream in(value);
    if (field == "Name")
    {
      s.entry.name = value;
    }
    else if (field == "Color")
    {
      double r = 0, g = 0, b = 0;
      if (!(in >> r >> g >> b))
      {
        throw IOError(path, "segment " + std::to_string(index) + " has a malformed colour '" +
            value + "'");
      }
      s.entry.rgb = { { int(std::lround(r * 255)), int(std::lround(g * 255)),
        int(std::lround(b * 255)) } };
    }
    else if (field == "LabelValue")
    {
      long v = -1;
      if (!(in >> v) || v < 1 || v > 65535)
      {
        throw IOError(path, "segment " + std::to_string(index) + " has an invalid label value '" +
            value + "'");
      }
      s.entry.value = static_cast<LabelValue>(v);
      s.hasLabelValue = true;
    }
    else if (field == "Layer")
    {
      in >> s.layer;
    }
  }
  std::vector<SegmentMeta> out;
  for (auto& [index, s] : segments)
  {
    if (!s.hasLabelValue)
    {
      s.entry.value = 1; // Slicer's layered files without a label value store 1 in each layer
    }
    if (s.entry.name.empty())
    {
      s.entry.name = "Segment_" + std::to_string(index + 1);
    }
    out.push_back(s);
  }
  return out;
}

bool isSegNrrd(const std::filesystem::path& path)
{
  return compoundExtension(path) == ".seg.nrrd";
}

template <typename T>
std::string dsString(T v)
{
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}
} // namespace

void validateGeometry(const std::filesystem::path& path, const ImageGeometry& g)
{
  for (int d = 0; d < 3; ++d)
  {
    if (g.size[d] <= 0)
    {
      throw IOError(path, "has an empty dimension (size " + std::to_string(g.size[d]) + ")");
    }
    if (!(g.spacing[d] > 0.0) || !std::isfinite(g.spacing[d]))
    {
      throw IOError(path, "has an invalid voxel spacing " + dsString(g.spacing[d]) + " along axis " +
          std::to_string(d + 1));
    }
    if (!std::isfinite(g.origin[d]))
    {
      throw IOError(path, "has a non-finite origin");
    }
  }
  if (!g.direction.allFinite())
  {
    throw IOError(path, "has a non-finite direction matrix");
  }
  const double err = (g.direction.transpose() * g.direction - Eigen::Matrix3d::Identity())
                       .cwiseAbs()
                       .maxCoeff();
  if (err > 1e-4)
  {
    throw IOError(path, "has a non-orthonormal direction matrix (sheared or scaled axes, "
                        "deviation " + dsString(err) + "); resample it to an orthonormal grid first");
  }
}

namespace
{
// A NIfTI-1 header's two placements of its voxels, in RAS millimetres: the qform (NIfTI-1
// "method 2": the rotation of the quaternion (b, c, d), the spacings, the third one's sign from
// qfac (pixdim[0]), and the offsets) and the sform (its three rows), with their codes.
struct NiftiTransforms
{
  int qformCode = 0, sformCode = 0;
  Eigen::Matrix3d Q, S;
  Eigen::Vector3d qOffset, sOffset, spacing;
};

std::optional<NiftiTransforms> readNiftiTransforms(const std::filesystem::path& path)
{
  const std::string ext = compoundExtension(path);
  if (ext != ".nii" && ext != ".nii.gz")
  {
    return std::nullopt;
  }
  unsigned char h[348];
  gzFile gz = gzopen(path.string().c_str(), "rb"); // reads plain files as they are
  if (!gz)
  {
    return std::nullopt;
  }
  const int n = gzread(gz, h, sizeof h);
  gzclose(gz);
  if (n != static_cast<int>(sizeof h))
  {
    return std::nullopt;
  }
  // Little- or big-endian: sizeof_hdr is 348 either way round (NIfTI-2's 540 is left alone).
  const bool swap = !(h[0] == 92 && h[1] == 1 && h[2] == 0 && h[3] == 0);
  if (swap && !(h[0] == 0 && h[1] == 0 && h[2] == 1 && h[3] == 92))
  {
    return std::nullopt;
  }
  auto bytes = [&](int at, int size, void* out)
  {
    unsigned char b[4];
    for (int i = 0; i < size; ++i)
    {
      b[i] = h[at + (swap ? size - 1 - i : i)];
    }
    std::memcpy(out, b, static_cast<std::size_t>(size));
  };
  auto f32 = [&](int at)
  {
    float v;
    bytes(at, 4, &v);
    return static_cast<double>(v);
  };
  auto i16 = [&](int at)
  {
    std::int16_t v;
    bytes(at, 2, &v);
    return static_cast<int>(v);
  };
  NiftiTransforms t;
  t.qformCode = i16(252);
  t.sformCode = i16(254);
  const double b = f32(256), c = f32(260), d = f32(264);
  const double a = std::sqrt(std::max(0.0, 1.0 - (b * b + c * c + d * d)));
  Eigen::Matrix3d R;
  R << a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c),
    2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b),
    2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b;
  const double qfac = f32(76) < 0 ? -1.0 : 1.0;
  t.spacing = Eigen::Vector3d(std::abs(f32(80)), std::abs(f32(84)), std::abs(f32(88)));
  t.Q = R * Eigen::Vector3d(t.spacing[0], t.spacing[1], qfac * t.spacing[2]).asDiagonal();
  t.qOffset = Eigen::Vector3d(f32(268), f32(272), f32(276));
  for (int r = 0; r < 3; ++r)
  {
    for (int col = 0; col < 3; ++col)
    {
      t.S(r, col) = f32(280 + 16 * r + 4 * col);
    }
    t.sOffset[r] = f32(280 + 16 * r + 12);
  }
  if (!t.Q.allFinite() || !t.S.allFinite() || !t.qOffset.allFinite() || !t.sOffset.allFinite())
  {
    return std::nullopt;
  }
  return t;
}

bool samePlacement(const Eigen::Matrix3d& A, const Eigen::Vector3d& a, const Eigen::Matrix3d& B,
  const Eigen::Vector3d& b, double scale)
{
  return (A - B).cwiseAbs().maxCoeff() <= 1e-3 * scale && (a - b).cwiseAbs().maxCoeff() <= 1e-2;
}

bool sformWanted()
{
  const char* v = std::getenv("GRAVIDA_NIFTI_TRANSFORM");
  return v && std::string(v) == "sform";
}

// The sform's placement in LPS, where GRAVIDA_NIFTI_TRANSFORM=sform asks for it and the header
// has an sform of orthogonal axes (a skewed one is no geometry Gravida keeps).
std::optional<ImageGeometry> wantedSformGeometry(const std::filesystem::path& path, const ImageGeometry& read)
{
  if (!sformWanted())
  {
    return std::nullopt;
  }
  const auto t = readNiftiTransforms(path);
  if (!t || t->sformCode <= 0)
  {
    return std::nullopt;
  }
  const Eigen::Vector3d spacing = t->S.colwise().norm().transpose();
  if (spacing.minCoeff() <= 0)
  {
    return std::nullopt;
  }
  const Eigen::Matrix3d flip = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  const Eigen::Matrix3d D = flip * t->S * spacing.cwiseInverse().asDiagonal();
  if ((D.transpose() * D - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3)
  {
    return std::nullopt;
  }
  ImageGeometry g = read;
  g.spacing = spacing;
  g.direction = D;
  g.origin = flip * t->sOffset;
  return g;
}

// The geometry a NIfTI file is read with: ITK's, or the sform's where asked for.
ImageGeometry placed(const std::filesystem::path& path, const ImageGeometry& read)
{
  const auto s = wantedSformGeometry(path, read);
  return s ? *s : read;
}
} // namespace

namespace
{
// The sentence for `path`, whose header holds `t` and which was read with the geometry `read`
// (LPS).
std::string transformDisagreement(const std::filesystem::path& path, const NiftiTransforms& t,
  const ImageGeometry& read)
{
  if (t.qformCode <= 0 || t.sformCode <= 0)
  {
    return {};
  }
  const double scale = std::max(1e-6, t.spacing.maxCoeff());
  if (samePlacement(t.Q, t.qOffset, t.S, t.sOffset, scale))
  {
    return {};
  }
  // Each voxel axis by the anatomical direction it runs towards (RAS letters), and the first
  // voxel's centre.
  auto axes = [](const Eigen::Matrix3d& M)
  {
    std::string code;
    for (int col = 0; col < 3; ++col)
    {
      int k = 0;
      M.col(col).cwiseAbs().maxCoeff(&k);
      code += M(k, col) >= 0 ? "RAS"[k] : "LPI"[k];
    }
    return code;
  };
  auto mm = [](const Eigen::Vector3d& v)
  {
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
    return o.str();
  };
  // Which one the reading took: its geometry, back in RAS, against each.
  const Eigen::Matrix3d flip = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  const Eigen::Matrix3d M = flip * read.direction * read.spacing.asDiagonal();
  const Eigen::Vector3d o = flip * read.origin;
  const int used = samePlacement(M, o, t.Q, t.qOffset, scale) ? 1 // the qform
                   : samePlacement(M, o, t.S, t.sOffset, scale) ? 2 // the sform
                                                                   : 0;
  const std::string file = path.filename().string();
  const std::string what = file + ": its qform and sform disagree (the qform orients the voxels " +
                           axes(t.Q) + " with the first at " + mm(t.qOffset) + " mm RAS, the sform " +
                           axes(t.S) + " at " + mm(t.sOffset) + "); ";
  if (used == 1)
  {
    return what + "Gravida reads the qform, as ITK and 3D Slicer do, while FSL, nibabel and "
                  "mricron take the sform: if the image must line up with others in the sform's "
                  "space, set GRAVIDA_NIFTI_TRANSFORM=sform, or make the two agree in a copy "
                  "(GRAVIDA_NIFTI_TRANSFORM=sform gravida convert " + file +
           " COPY.nii.gz) or in the file (FSL: fslorient -copysform2qform " + file + ")";
  }
  if (used == 2)
  {
    return what + (sformWanted() ? "Gravida reads the sform (GRAVIDA_NIFTI_TRANSFORM=sform), as "
                                   "FSL, nibabel and mricron do, while ITK and 3D Slicer take the qform"
                                 : "Gravida reads the sform, as ITK does for a scanner's sform and "
                                   "FSL, nibabel and mricron always do");
  }
  return what + "Gravida's reading follows neither exactly";
}
} // namespace

std::string niftiTransformDisagreement(const std::filesystem::path& path)
{
  const auto t = readNiftiTransforms(path);
  if (!t || t->qformCode <= 0 || t->sformCode <= 0)
  {
    return {};
  }
  try
  {
    return transformDisagreement(path, *t, placed(path, geometryFromImageIO(openHeader(path).GetPointer())));
  }
  catch (const std::exception&)
  {
    return {}; // the header cannot be read: the reading itself says so
  }
}

ImageInfo readImageInfo(const std::filesystem::path& path)
{
  requireReadableFile(path, true);
  ImageInfo info;
  if (fileKindOf(path) == FileKind::DicomSeries)
  {
    const auto files = dicomSeriesFiles(path, nullptr);
    auto image = readDicomFloat(path);
    info.format = "DICOM series";
    info.dicomFiles = files.size();
    auto io = itk::GDCMImageIO::New();
    io->SetFileName(files.front());
    try
    {
      io->ReadImageInformation();
      info.componentType = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
    }
    catch (const itk::ExceptionObject&)
    {
      info.componentType = "unknown";
    }
    info.geometry = geometryFromItk(image.GetPointer());
    validateGeometry(path, info.geometry);
    return info;
  }
  auto io = openHeader(path);
  info.format = formatName(path);
  info.componentType = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  info.components = static_cast<int>(io->GetNumberOfComponents());
  info.dimensions = static_cast<int>(io->GetNumberOfDimensions());
  info.geometry = placed(path, geometryFromImageIO(io));
  validateGeometry(path, info.geometry);
  if (const auto t = readNiftiTransforms(path))
  {
    if (std::string note = transformDisagreement(path, *t, info.geometry); !note.empty())
    {
      info.warnings.push_back(std::move(note));
    }
  }
  return info;
}

LabelMap readLabelMap(const std::filesystem::path& path, LabelTable* segments)
{
  requireReadableFile(path, true);
  if (segments)
  {
    *segments = LabelTable();
  }
  LabelMap out;
  if (fileKindOf(path) == FileKind::DicomSeries)
  {
    auto image = readDicomFloat(path);
    out.geometry = geometryFromItk(image.GetPointer());
    validateGeometry(path, out.geometry);
    const float* buf = image->GetBufferPointer();
    out.data.resize(out.geometry.voxelCount());
    for (std::size_t i = 0; i < out.data.size(); ++i)
    {
      const float v = buf[i];
      if (!(v >= 0.0f && v <= 65535.0f) || v != std::floor(v))
      {
        throw IOError(path, "holds a voxel value " + dsString(v) +
            " that is not a label (labels are whole numbers 0..65535)");
      }
      out.data[i] = static_cast<LabelValue>(v);
    }
    return out;
  }

  auto io = openHeader(path);
  const auto component = io->GetComponentType();
  if (!isIntegerComponent(component) && !isFloatComponent(component))
  {
    throw IOError(path, "has voxel type " + itk::ImageIOBase::GetComponentTypeAsString(component) +
        ", which cannot hold labels");
  }
  const unsigned components = io->GetNumberOfComponents();
  std::vector<SegmentMeta> segMeta;
  if (isSegNrrd(path))
  {
    segMeta = readSegmentMetadata(path, io->GetMetaDataDictionary());
  }
  if (components > 1 && !(isSegNrrd(path) && !segMeta.empty()))
  {
    throw IOError(path, "has " + std::to_string(components) +
        " values per voxel (a vector, colour or 4-D image); a scalar 3-D label map is needed");
  }

  ImageGeometry g = geometryFromImageIO(io);
  validateGeometry(path, g);

  // Read through a double vector image: exact for every integer type ITK labels use.
  using VecImage = itk::VectorImage<double, 3>;
  auto image = readItk<VecImage>(path, io);
  out.geometry = placed(path, geometryFromItk(image.GetPointer()));
  out.data.assign(out.geometry.voxelCount(), 0);
  const double* buf = image->GetBufferPointer();
  std::size_t overlaps = 0;
  for (std::size_t i = 0; i < out.data.size(); ++i)
  {
    for (unsigned c = 0; c < components; ++c)
    {
      const double v = buf[i * components + c];
      if (!std::isfinite(v))
      {
        throw IOError(path, "holds non-finite voxel values (NaN or infinity)");
      }
      if (v < 0.0 || v > 65535.0 || v != std::floor(v))
      {
        throw IOError(path, "holds a voxel value " + dsString(v) +
            " that is not a label (labels are whole numbers 0..65535)");
      }
      if (v == 0.0)
      {
        continue;
      }
      LabelValue label = static_cast<LabelValue>(v);
      if (components > 1)
      {
        // Older Slicer files: one layer per segment; map (layer, value) to the segment.
        label = 0;
        for (std::size_t s = 0; s < segMeta.size(); ++s)
        {
          if (segMeta[s].layer == static_cast<int>(c) &&
            segMeta[s].entry.value == static_cast<LabelValue>(v))
          {
            label = static_cast<LabelValue>(s + 1);
          }
        }
        if (label == 0)
        {
          continue;
        }
        if (out.data[i] != 0)
        {
          ++overlaps;
        }
      }
      out.data[i] = label;
    }
  }
  if (overlaps > 0)
  {
    throw IOError(path, "has overlapping segments (" + std::to_string(overlaps) +
        " voxels belong to two segments); a label map needs non-overlapping segments");
  }
  if (segments && !segMeta.empty())
  {
    for (std::size_t s = 0; s < segMeta.size(); ++s)
    {
      LabelEntry e = segMeta[s].entry;
      if (components > 1)
      {
        e.value = static_cast<LabelValue>(s + 1);
      }
      if (segments->find(e.value))
      {
        throw IOError(path, "has two segments with label value " + std::to_string(e.value) +
            " in the same layer");
      }
      segments->set(e);
    }
  }
  return out;
}

IntensityImage readIntensityImage(const std::filesystem::path& path)
{
  requireReadableFile(path, true);
  IntensityImage out;
  FloatImage::Pointer image;
  if (fileKindOf(path) == FileKind::DicomSeries)
  {
    image = readDicomFloat(path);
  }
  else
  {
    auto io = openHeader(path);
    if (io->GetNumberOfComponents() != 1)
    {
      throw IOError(path, "has " + std::to_string(io->GetNumberOfComponents()) +
          " values per voxel (a vector, colour or 4-D image); a scalar 3-D image is needed");
    }
    const auto c = io->GetComponentType();
    if (!isIntegerComponent(c) && !isFloatComponent(c))
    {
      throw IOError(path, "has an unsupported voxel type " +
          itk::ImageIOBase::GetComponentTypeAsString(c));
    }
    validateGeometry(path, geometryFromImageIO(io));
    image = readItk<FloatImage>(path, io);
  }
  out.geometry = placed(path, geometryFromItk(image.GetPointer()));
  validateGeometry(path, out.geometry);
  const float* buf = image->GetBufferPointer();
  out.data.assign(buf, buf + out.geometry.voxelCount());
  const auto bad = std::count_if(out.data.begin(), out.data.end(),
    [](float v) { return !std::isfinite(v); });
  if (bad > 0)
  {
    throw IOError(path, "holds " + std::to_string(bad) + " non-finite voxel values (NaN or infinity)");
  }
  return out;
}

namespace
{
template <typename TPixel>
void writeScalarImage(const std::filesystem::path& finalPath, const std::filesystem::path& tmp,
  const ImageGeometry& g, const std::function<TPixel(std::size_t)>& value,
  const itk::MetaDataDictionary* dict)
{
  using Image = itk::Image<TPixel, 3>;
  auto image = Image::New();
  applyGeometry(image.GetPointer(), g);
  image->Allocate();
  TPixel* buf = image->GetBufferPointer();
  const std::size_t n = g.voxelCount();
  for (std::size_t i = 0; i < n; ++i)
  {
    buf[i] = value(i);
  }
  if (dict)
  {
    image->SetMetaDataDictionary(*dict);
  }
  auto writer = itk::ImageFileWriter<Image>::New();
  writer->SetFileName(tmp.string());
  writer->SetInput(image);
  const std::string ext = compoundExtension(finalPath);
  writer->SetUseCompression(ext != ".nii"); // .nii is uncompressed by definition
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject& e)
  {
    throw IOError(finalPath, "cannot be written: " + shortItkMessage(e));
  }
}

void requireImagePath(const std::filesystem::path& path)
{
  if (fileKindOf(path) != FileKind::Image)
  {
    throw IOError(path, "has no image extension Gravida writes (.nii, .nii.gz, .nrrd, .nhdr, "
                        ".seg.nrrd, .mha, .mhd)");
  }
}

void requireData(const std::filesystem::path& path, const ImageGeometry& g, std::size_t n)
{
  validateGeometry(path, g);
  if (n != g.voxelCount())
  {
    throw IOError(path, "cannot be written: the image holds " + std::to_string(n) +
        " voxels but its geometry needs " + std::to_string(g.voxelCount()));
  }
}
} // namespace

void writeLabelMap(const std::filesystem::path& path, const LabelMap& labels, const LabelTable* table)
{
  requireImagePath(path);
  requireData(path, labels.geometry, labels.data.size());
  const LabelValue maxLabel =
    labels.data.empty() ? 0 : *std::max_element(labels.data.begin(), labels.data.end());

  itk::MetaDataDictionary dict;
  const bool seg = isSegNrrd(path);
  if (seg)
  {
    const auto& gs = labels.geometry.size;
    const std::string extent = "0 " + std::to_string(gs[0] - 1) + " 0 " + std::to_string(gs[1] - 1) +
      " 0 " + std::to_string(gs[2] - 1);
    itk::EncapsulateMetaData<std::string>(dict, "Segmentation_MasterRepresentation", "Binary labelmap");
    itk::EncapsulateMetaData<std::string>(dict, "Segmentation_SourceRepresentation", "Binary labelmap");
    itk::EncapsulateMetaData<std::string>(
      dict, "Segmentation_ContainedRepresentationNames", "Binary labelmap|");
    itk::EncapsulateMetaData<std::string>(dict, "Segmentation_Extent", extent);
    itk::EncapsulateMetaData<std::string>(dict, "Segmentation_ReferenceImageExtentOffset", "0 0 0");
    int index = 0;
    for (const auto& [value, count] : labelHistogram(labels))
    {
      if (value == 0)
      {
        continue;
      }
      (void)count;
      LabelEntry e;
      e.value = value;
      e.name = "label " + std::to_string(value);
      e.rgb = distinctColour(value); // as the workstation draws a label no table names
      if (table && table->find(value))
      {
        e = *table->find(value);
      }
      const std::string p = "Segment" + std::to_string(index++) + "_";
      std::ostringstream color;
      color << std::setprecision(6) << e.rgb[0] / 255.0 << " " << e.rgb[1] / 255.0 << " "
            << e.rgb[2] / 255.0;
      itk::EncapsulateMetaData<std::string>(dict, p + "Color", color.str());
      itk::EncapsulateMetaData<std::string>(dict, p + "ColorAutoGenerated", "0");
      itk::EncapsulateMetaData<std::string>(dict, p + "Extent", extent);
      itk::EncapsulateMetaData<std::string>(dict, p + "ID", "Segment_" + std::to_string(value));
      itk::EncapsulateMetaData<std::string>(dict, p + "LabelValue", std::to_string(value));
      itk::EncapsulateMetaData<std::string>(dict, p + "Layer", "0");
      itk::EncapsulateMetaData<std::string>(dict, p + "Name", e.name);
      itk::EncapsulateMetaData<std::string>(dict, p + "NameAutoGenerated", "0");
      itk::EncapsulateMetaData<std::string>(dict, p + "Tags", "|");
    }
  }
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    if (maxLabel <= 255)
    {
      writeScalarImage<unsigned char>(path, tmp, labels.geometry,
        [&](std::size_t i) { return static_cast<unsigned char>(labels.data[i]); },
        seg ? &dict : nullptr);
    }
    else
    {
      writeScalarImage<unsigned short>(path, tmp, labels.geometry,
        [&](std::size_t i) { return labels.data[i]; }, seg ? &dict : nullptr);
    }
  });
}

void writeLabelVolume(const std::filesystem::path& path, const ImageVolume<std::uint8_t>& labels)
{
  requireImagePath(path);
  requireData(path, labels.geometry, labels.data.size());
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    writeScalarImage<unsigned char>(path, tmp, labels.geometry,
      [&](std::size_t i) { return labels.data[i]; }, nullptr);
  });
}

void writeIntensityImage(const std::filesystem::path& path, const IntensityImage& image)
{
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec) || path.extension().empty())
  {
    writeDicomSeries(path, image);
    return;
  }
  requireImagePath(path);
  requireData(path, image.geometry, image.data.size());
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    writeScalarImage<float>(path, tmp, image.geometry, [&](std::size_t i) { return image.data[i]; },
      nullptr);
  });
}

void writeDicomSeries(const std::filesystem::path& folder, const IntensityImage& image,
  const std::string& modality, const std::string& seriesDescription)
{
  requireData(folder, image.geometry, image.data.size());
  for (float v : image.data)
  {
    if (!std::isfinite(v) || v < -32768.0f || v > 32767.0f)
    {
      throw IOError(folder, "cannot be written as DICOM: a voxel value " + dsString(v) +
          " does not fit in 16 bits");
    }
  }
  using Image3 = itk::Image<short, 3>;
  using Image2 = itk::Image<short, 2>;
  auto img = Image3::New();
  applyGeometry(img.GetPointer(), image.geometry);
  img->Allocate();
  for (std::size_t i = 0; i < image.data.size(); ++i)
  {
    img->GetBufferPointer()[i] = static_cast<short>(std::lround(image.data[i]));
  }
  const ImageGeometry& g = image.geometry;
  gdcm::UIDGenerator uidGen;
  const std::string studyUID = uidGen.Generate();
  const std::string seriesUID = uidGen.Generate();
  const std::string frameUID = uidGen.Generate();

  writeAtomically(folder, [&](const std::filesystem::path& tmp) {
    std::filesystem::create_directory(tmp);
    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    auto names = itk::NumericSeriesFileNames::New();
    names->SetSeriesFormat((tmp / "slice%04d.dcm").string());
    names->SetStartIndex(1);
    names->SetEndIndex(g.size[2]);
    names->SetIncrementIndex(1);

    std::vector<itk::MetaDataDictionary> dicts(g.size[2]);
    std::vector<itk::MetaDataDictionary*> dictPtrs;
    std::ostringstream orient;
    orient << dsString(g.direction(0, 0)) << "\\" << dsString(g.direction(1, 0)) << "\\"
           << dsString(g.direction(2, 0)) << "\\" << dsString(g.direction(0, 1)) << "\\"
           << dsString(g.direction(1, 1)) << "\\" << dsString(g.direction(2, 1));
    for (int k = 0; k < g.size[2]; ++k)
    {
      auto& d = dicts[k];
      const Eigen::Vector3d pos = g.indexToWorld(Eigen::Vector3d(0, 0, k));
      itk::EncapsulateMetaData<std::string>(d, "0008|0060", modality);
      itk::EncapsulateMetaData<std::string>(d, "0008|0016", "1.2.840.10008.5.1.4.1.1.4");
      itk::EncapsulateMetaData<std::string>(d, "0008|103e", seriesDescription);
      itk::EncapsulateMetaData<std::string>(d, "0010|0010", "Gravida^Phantom");
      itk::EncapsulateMetaData<std::string>(d, "0020|000d", studyUID);
      itk::EncapsulateMetaData<std::string>(d, "0020|000e", seriesUID);
      itk::EncapsulateMetaData<std::string>(d, "0020|0052", frameUID);
      itk::EncapsulateMetaData<std::string>(d, "0008|0018", uidGen.Generate());
      itk::EncapsulateMetaData<std::string>(d, "0020|0011", "1");
      itk::EncapsulateMetaData<std::string>(d, "0020|0013", std::to_string(k + 1));
      itk::EncapsulateMetaData<std::string>(d, "0020|0032",
        dsString(pos[0]) + "\\" + dsString(pos[1]) + "\\" + dsString(pos[2]));
      itk::EncapsulateMetaData<std::string>(d, "0020|0037", orient.str());
      itk::EncapsulateMetaData<std::string>(d, "0018|0050", dsString(g.spacing[2]));
      itk::EncapsulateMetaData<std::string>(d, "0018|0088", dsString(g.spacing[2]));
      itk::EncapsulateMetaData<std::string>(d, "0028|0030",
        dsString(g.spacing[1]) + "\\" + dsString(g.spacing[0]));
      dictPtrs.push_back(&d);
    }
    auto writer = itk::ImageSeriesWriter<Image3, Image2>::New();
    writer->SetInput(img);
    writer->SetImageIO(io);
    writer->SetFileNames(names->GetFileNames());
    writer->SetMetaDataDictionaryArray(&dictPtrs);
    try
    {
      writer->Update();
    }
    catch (const itk::ExceptionObject& e)
    {
      throw IOError(folder, "the DICOM series cannot be written: " + shortItkMessage(e));
    }
  });
}

} // namespace gravida
