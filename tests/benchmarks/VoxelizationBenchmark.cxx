// Gravida's voxeliser against VTK's vtkPolyDataToImageStencil (the one most VTK tools use: Slicer's
// closed-surface-to-labelmap among them) on the same meshes and the same grid, in the same run.
// Not a test: prints a table (docs/voxelization.md quotes it). Run:
//   build/tests/benchmarks/gravida_voxelization_benchmark MODEL_DIR [--spacing MM ...] [--threads N]
//     [--truth N] [--why]
// MODEL_DIR is a model folder (docs/voxelization.md makes the 32-week one). For each spacing (default
// 2, 1 and 0.5 mm): wall time and peak memory of each method, each in a process of its own (forked
// once the meshes are loaded; its peak resident memory reset at the fork), against the target of
// twice the output grid plus the meshes; the voxels where the two disagree, and for N of them
// (default 200) which of the two is right, by an independent inside test: the winding number as
// the sum of the solid angles of every triangle (van Oosterom and Strackee 1983), with no ray;
// --why prints the voxels where Gravida is not right, with every tissue's winding number there.
// The stencil paints the tissues in the order of Gravida's rule (lower priority first; among equal
// priorities the larger mesh first, then the lower label), so that both follow the same priorities
// and differ only where they decide a voxel centre is inside a mesh.
#include "ModelFolder.h"
#include "ModelVoxelization.h"
#include "TissuePropertiesIO.h"
#include "TissueVoxelization.h"
#include "VtkMeshConversion.h"

#include <vtkImageData.h>
#include <vtkImageStencilData.h>
#include <vtkMultiThreader.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataToImageStencil.h>
#include <vtkSMPTools.h>

#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

using namespace gravida;

namespace
{
double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// kB of /proc/self/status's field ("VmRSS", "VmHWM").
double statusKb(const char* field)
{
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line))
  {
    if (line.rfind(key, 0) == 0)
    {
      return std::stod(line.substr(key.size()));
    }
  }
  return 0;
}

double meshBytes(const TriangleMesh& m)
{
  return double(m.points.size() * sizeof(Eigen::Vector3d) + m.triangles.size() * sizeof(std::array<int, 3>));
}

struct Run
{
  double seconds = 0;
  double peakBytes = 0; ///< the meshes (one copy, its input) and what it allocates above them
};

// Runs `work(out)` in a child process writing the grid into `shared`; returns its time and peak:
// the highest resident memory above the memory at the fork, plus `meshBytes`.
template <typename Work>
Run inChild(std::uint8_t* shared, std::size_t bytes, double meshBytes, Work work)
{
  int pipeFd[2];
  if (pipe(pipeFd) != 0)
  {
    std::perror("pipe");
    std::exit(2);
  }
  const pid_t pid = fork();
  if (pid == 0)
  {
    close(pipeFd[0]);
    std::ofstream("/proc/self/clear_refs") << "5"; // the peak resident memory from here
    const double rss0 = statusKb("VmRSS");
    const double t0 = now();
    Run r;
    work(shared, bytes, r); // sets peakBytes itself before copying into `shared`
    r.seconds = now() - t0 - r.seconds; // r.seconds: the copy's time, not counted
    r.peakBytes += meshBytes - rss0 * 1024;
    if (write(pipeFd[1], &r, sizeof r) != ssize_t(sizeof r))
    {
      _exit(3);
    }
    _exit(0);
  }
  close(pipeFd[1]);
  Run r;
  const bool got = read(pipeFd[0], &r, sizeof r) == ssize_t(sizeof r);
  close(pipeFd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
  {
    std::fprintf(stderr, "the child failed (status %d)\n", status);
    std::exit(2);
  }
  return r;
}

// The generalized winding number of `q` about a mesh: the solid angles of its triangles over 4 pi.
double windingNumber(const TriangleMesh& m, const Eigen::Vector3d& q)
{
  double w = 0;
  for (const auto& t : m.triangles)
  {
    const Eigen::Vector3d a = m.points[t[0]] - q, b = m.points[t[1]] - q, c = m.points[t[2]] - q;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    w += 2 * std::atan2(num, den);
  }
  return w / (4 * M_PI);
}

struct Ordered
{
  const VoxelTissue* tissue;
  double volume;
};
} // namespace

int main(int argc, char** argv)
{
  if (argc < 2 || std::string(argv[1]) == "--help")
  {
    std::printf("usage: %s MODEL_DIR [--spacing MM ...] [--threads N] [--truth N]\n", argv[0]);
    return argc < 2 ? 1 : 0;
  }
  std::vector<double> spacings;
  int threads = 0, truthSamples = 200;
  bool why = false;
  for (int i = 2; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--spacing" && i + 1 < argc)
    {
      spacings.push_back(std::stod(argv[++i]));
    }
    else if (a == "--threads" && i + 1 < argc)
    {
      threads = std::stoi(argv[++i]);
    }
    else if (a == "--why")
    {
      why = true;
    }
    else if (a == "--truth" && i + 1 < argc)
    {
      truthSamples = std::stoi(argv[++i]);
    }
    else
    {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 1;
    }
  }
  if (spacings.empty())
  {
    spacings = { 2, 1, 0.5 };
  }
  if (threads > 0)
  {
    vtkSMPTools::Initialize(threads);
    vtkMultiThreader::SetGlobalMaximumNumberOfThreads(threads);
  }
  ModelFolderReadOptions ro;
  ro.requireUfu = false;
  ro.readCollision = false;
  const WomanModel model = readModelFolder(argv[1], ro);
  const std::vector<VoxelTissue> tissues = modelTissues(model, defaultTissueProperties());
  double meshes = 0;
  std::size_t triangles = 0;
  std::vector<const TriangleMesh*> all;
  std::vector<Ordered> order;
  for (const auto& t : tissues)
  {
    double v = 0;
    for (const auto& m : t.meshes)
    {
      meshes += meshBytes(m);
      triangles += m.triangles.size();
      all.push_back(&m);
      v += signedVolume(m);
    }
    order.push_back({ &t, v });
  }
  // Gravida's rule as a painting order: the last painter wins.
  std::sort(order.begin(), order.end(),
    [](const Ordered& a, const Ordered& b)
    {
      if (a.tissue->priority != b.tissue->priority)
      {
        return a.tissue->priority < b.tissue->priority;
      }
      if (a.volume != b.volume)
      {
        return a.volume > b.volume;
      }
      return a.tissue->label < b.tissue->label;
    });
  std::printf("model %s: %zu tissues, %zu triangles, meshes %.0f MB; %d threads\n", argv[1],
    tissues.size(), triangles, meshes / 1e6, threads > 0 ? threads : vtkSMPTools::GetEstimatedNumberOfThreads());
  std::printf("%-8s %-16s %10s %10s %10s %9s %10s %12s\n", "spacing", "grid", "voxels(M)",
    "method", "time(s)", "peak(MB)", "target(MB)", "ratio");

  for (double h : spacings)
  {
    const ImageGeometry g = voxelGridFor(all, h, h);
    const std::size_t bytes = g.voxelCount();
    const double target = 2.0 * double(bytes) + meshes;
    auto* a = static_cast<std::uint8_t*>(
      mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
    auto* b = static_cast<std::uint8_t*>(
      mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
    if (a == MAP_FAILED || b == MAP_FAILED)
    {
      std::perror("mmap");
      return 2;
    }
    const Run gravida = inChild(a, bytes, meshes,
      [&](std::uint8_t* out, std::size_t n, Run& r)
      {
        const VoxelLabels labels = voxelizeTissues(tissues, g);
        r.peakBytes = statusKb("VmHWM") * 1024;
        const double t = now();
        std::memcpy(out, labels.data.data(), n);
        r.seconds = now() - t;
      });
    const Run stencil = inChild(b, bytes, meshes,
      [&](std::uint8_t* out, std::size_t n, Run& r)
      {
        vtkNew<vtkImageData> image;
        image->SetOrigin(g.origin.data());
        image->SetSpacing(g.spacing.data());
        image->SetExtent(0, g.size[0] - 1, 0, g.size[1] - 1, 0, g.size[2] - 1);
        image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
        auto* v = static_cast<std::uint8_t*>(image->GetScalarPointer());
        std::memset(v, 0, n);
        for (const auto& o : order)
        {
          for (const auto& m : o.tissue->meshes)
          {
            // The sub-extent of the mesh's bounds, as Gravida takes (and Slicer's conversion).
            Eigen::Vector3d lo = m.points[0], hi = m.points[0];
            for (const auto& p : m.points)
            {
              lo = lo.cwiseMin(p);
              hi = hi.cwiseMax(p);
            }
            int ext[6];
            for (int d = 0; d < 3; ++d)
            {
              ext[2 * d] = std::max(0, int(std::floor((lo[d] - g.origin[d]) / g.spacing[d])));
              ext[2 * d + 1] = std::min(g.size[d] - 1, int(std::ceil((hi[d] - g.origin[d]) / g.spacing[d])));
            }
            vtkSmartPointer<vtkPolyData> pd = toPolyData(m);
            vtkNew<vtkPolyDataToImageStencil> s;
            s->SetInputData(pd);
            s->SetOutputOrigin(g.origin.data());
            s->SetOutputSpacing(g.spacing.data());
            s->SetOutputWholeExtent(ext);
            s->Update();
            vtkImageStencilData* st = s->GetOutput();
            for (int k = ext[4]; k <= ext[5]; ++k)
            {
              for (int j = ext[2]; j <= ext[3]; ++j)
              {
                int iter = 0, r1 = 0, r2 = 0;
                while (st->GetNextExtent(r1, r2, ext[0], ext[1], j, k, iter))
                {
                  std::uint8_t* row = v + (std::size_t(k) * std::size_t(g.size[1]) + std::size_t(j)) * std::size_t(g.size[0]);
                  std::fill(row + r1, row + r2 + 1, o.tissue->label);
                }
              }
            }
          }
        }
        r.peakBytes = statusKb("VmHWM") * 1024;
        const double t = now();
        std::memcpy(out, v, n);
        r.seconds = now() - t;
      });
    char grid[64];
    std::snprintf(grid, sizeof grid, "%dx%dx%d", g.size[0], g.size[1], g.size[2]);
    std::printf("%-8g %-16s %10.1f %10s %10.2f %9.0f %10.0f %12s\n", h, grid, double(bytes) / 1e6, "gravida",
      gravida.seconds, gravida.peakBytes / 1e6, target / 1e6, "");
    char ratio[64];
    std::snprintf(ratio, sizeof ratio, "x%.2f time", stencil.seconds / gravida.seconds);
    std::printf("%-8s %-16s %10s %10s %10.2f %9.0f %10.0f %12s\n", "", "", "", "stencil", stencil.seconds,
      stencil.peakBytes / 1e6, target / 1e6, ratio);

    // Where they disagree, and who is right there.
    // A uniform sample of them (reservoir sampling).
    std::vector<std::size_t> differ;
    std::size_t disagree = 0;
    std::mt19937_64 rng(7);
    for (std::size_t i = 0; i < bytes; ++i)
    {
      if (a[i] != b[i])
      {
        ++disagree;
        if (differ.size() < std::size_t(truthSamples))
        {
          differ.push_back(i);
        }
        else
        {
          const std::size_t r = std::uniform_int_distribution<std::size_t>(0, disagree - 1)(rng);
          if (r < differ.size())
          {
            differ[r] = i;
          }
        }
      }
    }
    std::vector<int> verdict(differ.size(), 0); // 1 gravida right, 2 stencil right, 0 neither
    vtkSMPTools::For(0, vtkIdType(differ.size()),
      [&](vtkIdType first, vtkIdType last)
      {
        for (vtkIdType s = first; s < last; ++s)
        {
          const std::size_t i = differ[std::size_t(s)];
          const int x = int(i % std::size_t(g.size[0]));
          const int y = int((i / std::size_t(g.size[0])) % std::size_t(g.size[1]));
          const int z = int(i / (std::size_t(g.size[0]) * std::size_t(g.size[1])));
          const Eigen::Vector3d q = g.indexToWorld(Eigen::Vector3d(x, y, z));
          std::uint8_t truth = 0;
          bool onSurface = false;
          for (const auto& o : order) // the last tissue that holds it wins
          {
            double w = 0;
            for (const auto& m : o.tissue->meshes)
            {
              w += windingNumber(m, q);
            }
            if (w >= 0.5)
            {
              truth = o.tissue->label;
            }
            // Half a turn: the centre is on the surface (to rounding), where in and out are both
            // right; Gravida decides by simulation of simplicity.
            onSurface = onSurface || std::abs(std::abs(w) - 0.5) < 0.01;
          }
          verdict[std::size_t(s)] = onSurface ? 3 : truth == a[i] ? 1 : truth == b[i] ? 2 : 0;
          if (why && truth != a[i])
          {
            std::string w;
            for (const auto& o : order)
            {
              double sum = 0;
              for (const auto& m : o.tissue->meshes)
              {
                sum += windingNumber(m, q);
              }
              w += " " + o.tissue->name + " " + std::to_string(sum) + ";";
            }
            std::printf("  voxel (%d %d %d) at (%.4f %.4f %.4f) mm: gravida %d, stencil %d, truth %d; winding:%s\n",
              x, y, z, q.x(), q.y(), q.z(), int(a[i]), int(b[i]), int(truth), w.c_str());
          }
        }
      });
    const auto right1 = std::count(verdict.begin(), verdict.end(), 1);
    const auto right2 = std::count(verdict.begin(), verdict.end(), 2);
    const auto surface = std::count(verdict.begin(), verdict.end(), 3);
    std::printf("         %zu voxels disagree (%.5f %% of the grid); of %zu checked by the solid-angle "
                "winding number, gravida right %ld, stencil right %ld, centre on a surface (both right) %ld, "
                "neither %ld\n",
      disagree, 100.0 * double(disagree) / double(bytes), differ.size(), long(right1), long(right2),
      long(surface), long(differ.size()) - long(right1) - long(right2) - long(surface));
    std::fflush(stdout);
    munmap(a, bytes);
    munmap(b, bytes);
  }
  return 0;
}
