#include "GprMaxIO.h"

#include "AtomicFile.h"
#include "IOError.h"

#include <hdf5.h>

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace gravida
{
namespace
{
// Closes an HDF5 handle when it goes out of scope.
struct Handle
{
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle()
  {
    if (id >= 0)
    {
      close(id);
    }
  }
};
} // namespace

std::string gprMaxName(const std::string& name)
{
  std::string s;
  for (char c : name)
  {
    if (c == ' ' || c == '\t')
    {
      s += '_';
    }
    else if (c != ':' && c != '{' && c != '}')
    {
      s += c;
    }
  }
  return s.empty() ? "material" : s;
}

void writeGprMaxModel(const std::filesystem::path& folder, const ImageVolume<std::uint8_t>& labels,
  const std::vector<GprMaxMaterial>& materials, double frequency)
{
  if (materials.size() > 32767)
  {
    throw IOError(folder, "too many materials for gprMax's int16 indices");
  }
  {
    const auto& s = labels.geometry.spacing;
    const double dt = 1 / (299792458.0 * std::sqrt(1e6 / (s[0] * s[0]) + 1e6 / (s[1] * s[1]) + 1e6 / (s[2] * s[2])));
    for (const auto& m : materials)
    {
      for (const auto& pole : m.debyePoles)
      {
        if (!(pole.second > dt))
        {
          std::ostringstream msg;
          msg << "the Debye relaxation time " << pole.second << " s of " << m.name
              << " is not above the grid's time step " << dt << " s";
          throw IOError(folder / "materials.txt", msg.str());
        }
      }
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec)
  {
    throw IOError(folder, "cannot be created: " + ec.message());
  }
  std::array<std::int16_t, 256> index;
  index.fill(-1);
  for (std::size_t m = 0; m < materials.size(); ++m)
  {
    index[materials[m].label] = std::int16_t(m);
  }
  const ImageGeometry& g = labels.geometry;
  const hsize_t nx = hsize_t(g.size[0]), ny = hsize_t(g.size[1]), nz = hsize_t(g.size[2]);
  const std::filesystem::path h5 = folder / "model.h5";
  writeAtomically(h5,
    [&](const std::filesystem::path& tmp)
    {
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      Handle file{ H5Fcreate(tmp.string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose };
      if (file.id < 0)
      {
        throw IOError(h5, "cannot be created");
      }
      const hsize_t dims[3] = { nx, ny, nz };
      Handle space{ H5Screate_simple(3, dims, nullptr), H5Sclose };
      // Chunked by x-plane and deflated when the library can (h5py, which gprMax reads with,
      // always can): a body is mostly air and a few tissues, a tenth of the raw size or less.
      Handle create{ H5Pcreate(H5P_DATASET_CREATE), H5Pclose };
      const hsize_t chunk[3] = { 1, ny, nz };
      if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0)
      {
        H5Pset_chunk(create.id, 3, chunk);
        H5Pset_deflate(create.id, 4);
      }
      Handle data{ H5Dcreate2(file.id, "/data", H5T_STD_I16LE, space.id, H5P_DEFAULT, create.id,
                     H5P_DEFAULT),
        H5Dclose };
      if (data.id < 0)
      {
        throw IOError(h5, "cannot hold the dataset /data");
      }
      // One plane of constant x at a time: C order puts z fastest, Gravida's grids x.
      std::vector<std::int16_t> plane(std::size_t(ny * nz));
      const hsize_t count[3] = { 1, ny, nz };
      Handle memory{ H5Screate_simple(3, count, nullptr), H5Sclose };
      for (hsize_t i = 0; i < nx; ++i)
      {
        for (hsize_t j = 0; j < ny; ++j)
        {
          for (hsize_t k = 0; k < nz; ++k)
          {
            const std::uint8_t label = labels.at(int(i), int(j), int(k));
            if (label != 0 && index[label] < 0)
            {
              throw IOError(h5, "label " + std::to_string(int(label)) + " of the grid has no material");
            }
            plane[std::size_t(j * nz + k)] = index[label];
          }
        }
        const hsize_t start[3] = { i, 0, 0 };
        H5Sselect_hyperslab(space.id, H5S_SELECT_SET, start, nullptr, count, nullptr);
        if (H5Dwrite(data.id, H5T_NATIVE_INT16, memory.id, space.id, H5P_DEFAULT, plane.data()) < 0)
        {
          throw IOError(h5, "cannot be written");
        }
      }
      const double dxdydz[3] = { 1e-3 * g.spacing[0], 1e-3 * g.spacing[1], 1e-3 * g.spacing[2] };
      const hsize_t three = 3;
      Handle attrSpace{ H5Screate_simple(1, &three, nullptr), H5Sclose };
      Handle attr{ H5Acreate2(file.id, "dx_dy_dz", H5T_IEEE_F64LE, attrSpace.id, H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose };
      if (attr.id < 0 || H5Awrite(attr.id, H5T_NATIVE_DOUBLE, dxdydz) < 0)
      {
        throw IOError(h5, "cannot hold the attribute dx_dy_dz");
      }
    });
  writeAtomically(folder / "materials.txt",
    [&](const std::filesystem::path& tmp)
    {
      std::ofstream out(tmp);
      out << std::setprecision(8);
      for (const auto& m : materials)
      {
        out << "#material: " << m.relativePermittivity << " " << m.conductivity << " "
            << m.relativePermeability << " " << m.magneticLoss << " " << gprMaxName(m.name) << "\n";
        if (!m.debyePoles.empty())
        {
          out << "#add_dispersion_debye: " << m.debyePoles.size();
          for (const auto& [delta, tau] : m.debyePoles)
          {
            out << " " << delta << " " << tau;
          }
          out << " " << gprMaxName(m.name) << "\n";
        }
      }
      if (!out)
      {
        throw IOError(folder / "materials.txt", "cannot be written");
      }
    });
  writeAtomically(folder / "model.in",
    [&](const std::filesystem::path& tmp)
    {
      // The model with 10 cells of free space all round, its lower corner there.
      const double dx = 1e-3 * g.spacing[0], dy = 1e-3 * g.spacing[1], dz = 1e-3 * g.spacing[2];
      const int pad = 10;
      std::ofstream out(tmp);
      out << std::setprecision(9);
      out << "#title: Gravida voxel model, tissue properties at " << frequency << " Hz\n";
      out << "#domain: " << dx * double(nx + 2 * pad) << " " << dy * double(ny + 2 * pad) << " "
          << dz * double(nz + 2 * pad) << "\n";
      out << "#dx_dy_dz: " << dx << " " << dy << " " << dz << "\n";
      out << "#time_window: 3e-9\n";
      out << "#geometry_objects_read: " << dx * pad << " " << dy * pad << " " << dz * pad
          << " model.h5 materials.txt\n";
      if (!out)
      {
        throw IOError(folder / "model.in", "cannot be written");
      }
    });
}

ImageVolume<std::int16_t> readGprMaxGeometry(const std::filesystem::path& file, Eigen::Vector3d* dxdydz)
{
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle f{ H5Fopen(file.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose };
  if (f.id < 0)
  {
    throw IOError(file, "is not an HDF5 file");
  }
  Handle data{ H5Dopen2(f.id, "/data", H5P_DEFAULT), H5Dclose };
  if (data.id < 0)
  {
    throw IOError(file, "has no dataset /data");
  }
  Handle space{ H5Dget_space(data.id), H5Sclose };
  hsize_t dims[3] = { 0, 0, 0 };
  if (H5Sget_simple_extent_ndims(space.id) != 3 || H5Sget_simple_extent_dims(space.id, dims, nullptr) < 0)
  {
    throw IOError(file, "/data is not three-dimensional");
  }
  std::vector<std::int16_t> c(std::size_t(dims[0] * dims[1] * dims[2]));
  if (H5Dread(data.id, H5T_NATIVE_INT16, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.data()) < 0)
  {
    throw IOError(file, "/data cannot be read");
  }
  ImageGeometry g;
  g.size = { int(dims[0]), int(dims[1]), int(dims[2]) };
  Eigen::Vector3d d(0, 0, 0);
  Handle attr{ H5Aopen(f.id, "dx_dy_dz", H5P_DEFAULT), H5Aclose };
  if (attr.id < 0 || H5Aread(attr.id, H5T_NATIVE_DOUBLE, d.data()) < 0)
  {
    throw IOError(file, "has no attribute dx_dy_dz");
  }
  g.spacing = 1e3 * d;
  if (dxdydz)
  {
    *dxdydz = d;
  }
  ImageVolume<std::int16_t> v(g, 0);
  for (hsize_t i = 0; i < dims[0]; ++i)
  {
    for (hsize_t j = 0; j < dims[1]; ++j)
    {
      for (hsize_t k = 0; k < dims[2]; ++k)
      {
        v.at(int(i), int(j), int(k)) = c[std::size_t((i * dims[1] + j) * dims[2] + k)];
      }
    }
  }
  return v;
}

} // namespace gravida
