#include "FatVolume.h"

#include "CorotationalTetrahedronFem.h"
#include "MeshSelfIntersection.h"

#define TETLIBRARY
#include <tetgen.h>

#include <Eigen/Geometry>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <map>
#include <string>
#include <utility>

namespace gravida
{
namespace
{
std::string tetgenReason(int code)
{
  switch (code)
  {
    case 1:
      return "out of memory";
    case 3:
      return "the layer's surface intersects itself (a sculpted skin that folds over itself or "
             "into the body)";
    case 4:
      return "a very small input feature (points closer than TetGen's tolerance)";
    case 5:
      return "two very close facets (the sculpted skin nearly touching another part of the skin)";
    case 10:
      return "an input error";
    default:
      return "an internal error (code " + std::to_string(code) + ")";
  }
}

// TetGen 1.5 frees its memory twice when it stops on input it cannot mesh (terminatetetgen frees
// the mesh, then the mesh's destructor frees it again while the exception unwinds): the process
// crashes instead of catching the error. So TetGen runs in a child process (fork): the child sends
// the points and tetrahedra back through a pipe, and its printed report (to an unlinked temporary
// file) gives the reason when it fails. The child only runs TetGen, which is single-threaded.
struct TetGenResult
{
  std::vector<double> points;
  std::vector<int> tetrahedra;
};

bool writeAll(int fd, const void* data, std::size_t bytes)
{
  const char* p = static_cast<const char*>(data);
  while (bytes > 0)
  {
    const ssize_t n = ::write(fd, p, bytes);
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      return false;
    }
    p += n;
    bytes -= std::size_t(n);
  }
  return true;
}

// The last lines TetGen printed that say what went wrong.
std::string tetgenLog(int fd)
{
  std::string text;
  ::lseek(fd, 0, SEEK_SET);
  char buffer[4096];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof(buffer))) > 0;)
  {
    text.append(buffer, std::size_t(n));
  }
  std::string reason;
  std::size_t start = 0;
  while (start < text.size())
  {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos)
    {
      end = text.size();
    }
    const std::string line = text.substr(start, end - start);
    for (const char* key : { "intersect", "Error", "error", "close", "small", "Unable", "Failed" })
    {
      if (line.find(key) != std::string::npos)
      {
        reason = line;
        break;
      }
    }
    start = end + 1;
  }
  return reason;
}

TetGenResult tetrahedralizeIsolated(const std::string& switches, tetgenio& in)
{
  int data[2];
  if (::pipe2(data, O_CLOEXEC) != 0)
  {
    throw FatVolumeError("cannot run TetGen: no pipe");
  }
  char logName[] = "/tmp/gravida-tetgen-XXXXXX";
  const int log = ::mkostemp(logName, O_CLOEXEC);
  if (log < 0)
  {
    ::close(data[0]);
    ::close(data[1]);
    throw FatVolumeError("cannot run TetGen: no temporary file");
  }
  ::unlink(logName);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    ::close(data[0]);
    ::close(data[1]);
    ::close(log);
    throw FatVolumeError("cannot run TetGen: fork failed");
  }
  if (pid == 0)
  {
    // The child: TetGen, its result down the pipe, and out by _exit whatever happens (it must
    // never return into the parent's code).
    bool ok = false;
    try
    {
      ::close(data[0]);
      ::dup2(log, 1);
      std::setvbuf(stdout, nullptr, _IONBF, 0); // a crash keeps what was printed
      tetgenio out;
      int code = 0;
      std::vector<char> sw(switches.begin(), switches.end());
      sw.push_back(0);
      try
      {
        tetrahedralize(sw.data(), &in, &out);
      }
      catch (int c)
      {
        code = c;
      }
      const long header[3] = { code,
        code ? 0 : out.numberofpoints,
        code ? 0 : out.numberoftetrahedra };
      ok = writeAll(data[1], header, sizeof(header));
      if (ok && code == 0)
      {
        ok = writeAll(data[1], out.pointlist, sizeof(REAL) * 3 * std::size_t(out.numberofpoints)) &&
             writeAll(data[1],
               out.tetrahedronlist,
               sizeof(int) * 4 * std::size_t(out.numberoftetrahedra));
      }
    }
    catch (...)
    {
      ok = false;
    }
    ::_exit(ok ? 0 : 3);
  }
  ::close(data[1]);
  std::vector<char> bytes;
  char buffer[1 << 16];
  for (;;)
  {
    const ssize_t n = ::read(data[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      break;
    }
    bytes.insert(bytes.end(), buffer, buffer + n);
  }
  ::close(data[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR)
  {
  }
  const std::string reason = tetgenLog(log);
  ::close(log);
  const std::string why = reason.empty() ? "" : " (TetGen: \"" + reason + "\")";
  long header[3] = { 0, 0, 0 };
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.size() < sizeof(header))
  {
    throw FatVolumeError(std::string("TetGen could not mesh the fat layer") +
                         (WIFSIGNALED(status) ? " (it stopped on the layer's surface)" : "") + why +
                         ": the sculpted skin probably crosses itself or another part of the skin");
  }
  std::memcpy(header, bytes.data(), sizeof(header));
  if (header[0] != 0)
  {
    throw FatVolumeError("TetGen could not mesh the fat layer: " + tetgenReason(int(header[0])) + why);
  }
  const std::size_t np = std::size_t(header[1]), nt = std::size_t(header[2]);
  if (bytes.size() != sizeof(header) + sizeof(REAL) * 3 * np + sizeof(int) * 4 * nt)
  {
    throw FatVolumeError("TetGen's output was cut short");
  }
  TetGenResult r;
  r.points.resize(3 * np);
  r.tetrahedra.resize(4 * nt);
  std::memcpy(r.points.data(), bytes.data() + sizeof(header), sizeof(REAL) * 3 * np);
  std::memcpy(
    r.tetrahedra.data(), bytes.data() + sizeof(header) + sizeof(REAL) * 3 * np, sizeof(int) * 4 * nt);
  return r;
}

// "(x, y, z) mm" of a report's first crossing, LPS.
std::string where(const SelfIntersectionReport& r)
{
  char text[96];
  std::snprintf(text,
    sizeof(text),
    "(%.0f, %.0f, %.0f) mm",
    r.firstCrossing.x(),
    r.firstCrossing.y(),
    r.firstCrossing.z());
  return text;
}

} // namespace

void FatVolumeOptions::validate() const
{
  if (!(std::isfinite(minThickness) && minThickness >= 0))
  {
    throw std::invalid_argument("fat volume: min_thickness must be finite and >= 0 mm");
  }
  if (!(std::isfinite(radiusEdgeRatio) && radiusEdgeRatio > 1 && radiusEdgeRatio < 1e6))
  {
    throw std::invalid_argument("fat volume: the radius-edge ratio bound must lie in (1, 1e6)");
  }
  if (!(std::isfinite(minDihedralDegrees) && minDihedralDegrees >= 0 && minDihedralDegrees < 30))
  {
    throw std::invalid_argument("fat volume: the minimum dihedral angle must lie in [0, 30) deg");
  }
  if (!(std::isfinite(maxVolume) && maxVolume >= 0 && maxVolume < 1e9))
  {
    throw std::invalid_argument("fat volume: the largest tetrahedron volume must lie in [0, 1e9) mm^3");
  }
}

double volumeBetweenSkins(const TriangleMesh& inner, const TriangleMesh& outer)
{
  if (inner.points.size() != outer.points.size() || inner.triangles != outer.triangles)
  {
    throw std::invalid_argument("fat volume: the inner and outer skins differ in points or "
                                "triangles (the outer must be the inner's points moved)");
  }
  // The two skins share their border where it does not move: the difference does not depend on
  // the origin of the cones.
  return signedVolume(outer) - signedVolume(inner);
}

double tetrahedronMinDihedralDegrees(const std::array<Eigen::Vector3d, 4>& p)
{
  // Face normals (outward up to a common sign); the dihedral angle at the edge shared by faces i
  // and j (i, j the vertices opposite them) is pi minus the angle between their normals.
  std::array<Eigen::Vector3d, 4> n;
  for (int i = 0; i < 4; ++i)
  {
    const auto& a = p[std::size_t((i + 1) % 4)];
    const auto& b = p[std::size_t((i + 2) % 4)];
    const auto& c = p[std::size_t((i + 3) % 4)];
    Eigen::Vector3d v = (b - a).cross(c - a);
    if (v.dot(p[std::size_t(i)] - a) > 0)
    {
      v = -v; // outward: away from the opposite vertex
    }
    const double len = v.norm();
    if (!(len > 0))
    {
      return 0;
    }
    n[std::size_t(i)] = v / len;
  }
  double smallest = 180;
  for (int i = 0; i < 4; ++i)
  {
    for (int j = i + 1; j < 4; ++j)
    {
      const double c = std::clamp(-n[std::size_t(i)].dot(n[std::size_t(j)]), -1.0, 1.0);
      smallest = std::min(smallest, std::acos(c) * 180 / M_PI);
    }
  }
  return smallest;
}

double tetrahedronRadiusEdgeRatio(const std::array<Eigen::Vector3d, 4>& p)
{
  const Eigen::Vector3d a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
  const double det = 2 * a.dot(b.cross(c));
  double shortest = std::min({ a.norm(), b.norm(), c.norm(), (p[2] - p[1]).norm(),
    (p[3] - p[1]).norm(), (p[3] - p[2]).norm() });
  if (!(std::abs(det) > 0) || !(shortest > 0))
  {
    return std::numeric_limits<double>::infinity();
  }
  const Eigen::Vector3d centre =
    (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b)) /
    det;
  return centre.norm() / shortest;
}

FatVolume buildFatVolume(const TriangleMesh& inner,
  const TriangleMesh& outer,
  const FatVolumeOptions& options)
{
  options.validate();
  if (inner.points.size() != outer.points.size() || inner.triangles != outer.triangles)
  {
    throw std::invalid_argument("fat volume: the inner and outer skins differ in points or "
                                "triangles (the outer must be the inner's points moved)");
  }
  const std::size_t n = inner.points.size();
  for (const auto& t : inner.triangles)
  {
    for (int v : t)
    {
      if (v < 0 || std::size_t(v) >= n)
      {
        throw std::invalid_argument("fat volume: a triangle names point " + std::to_string(v) +
                                    " of " + std::to_string(n));
      }
    }
  }
  std::vector<char> thick(n, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    const double t = (outer.points[i] - inner.points[i]).norm();
    if (!std::isfinite(t))
    {
      throw std::invalid_argument(
        "fat volume: point " + std::to_string(i) + " of a skin is not finite");
    }
    thick[i] = t > options.minThickness;
  }
  // Where the layer would pinch. A vertex at most minThickness thick is one point of both sheets,
  // which closes the layer on itself where the layer's border passes through the vertex once (two
  // border edges of the layer's triangles meet there: its rim). A thin vertex inside the layer (a
  // no-fat line across it, a no-fat point) would make the sheets touch along an edge or at a
  // point: four triangles on an edge, two pockets of fat touching, no manifold for the checks, the
  // voxeliser or a solver. So are both ends of a thin edge that two layer triangles share (a line
  // two rows long between pockets, where each end may still count two border edges). Such a
  // vertex keeps a bridge of fat (BridgeThickness along its normal), so the layer passes under the
  // line as one thin sheet. Bridged vertices join the layer and may make their neighbours' rim
  // pinch in turn: repeated until none does (the thick vertices only grow: at most n rounds).
  std::vector<Eigen::Vector3d> outerPoints = outer.points;
  FatVolume out;
  out.bridged.assign(n, 0);
  {
    std::vector<Eigen::Vector3d> normal(n, Eigen::Vector3d::Zero());
    for (const auto& t : inner.triangles)
    {
      const Eigen::Vector3d a = inner.points[std::size_t(t[0])],
                            b = inner.points[std::size_t(t[1])],
                            c = inner.points[std::size_t(t[2])];
      const Eigen::Vector3d area = (b - a).cross(c - a); // twice the area, outward
      for (int v : t)
      {
        normal[std::size_t(v)] += area;
      }
    }
    for (std::size_t round = 0; round <= n; ++round)
    {
      std::map<std::pair<int, int>, int> use;
      std::vector<char> inLayer(n, 0);
      for (const auto& t : inner.triangles)
      {
        if (thick[std::size_t(t[0])] || thick[std::size_t(t[1])] || thick[std::size_t(t[2])])
        {
          for (int k = 0; k < 3; ++k)
          {
            const int a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
            ++use[{ std::min(a, b), std::max(a, b) }];
            inLayer[std::size_t(a)] = 1;
          }
        }
      }
      std::vector<int> border(n, 0);
      std::vector<char> pinch(n, 0);
      for (const auto& [edge, count] : use)
      {
        const auto a = std::size_t(edge.first), b = std::size_t(edge.second);
        if (count == 1)
        {
          ++border[a];
          ++border[b];
        }
        else if (count == 2 && !thick[a] && !thick[b])
        {
          pinch[a] = pinch[b] = 1;
        }
      }
      std::size_t bridged = 0;
      for (std::size_t v = 0; v < n; ++v)
      {
        if (inLayer[v] && !thick[v] && (border[v] != 2 || pinch[v]))
        {
          if (!(normal[v].norm() > 0))
          {
            throw FatVolumeError("fat volume: skin point " + std::to_string(v) +
                                 " lies inside the layer with no fat and its triangles have no "
                                 "area: no bridge can be laid under it");
          }
          thick[v] = 1;
          outerPoints[v] = inner.points[v] + BridgeThickness * normal[v].normalized();
          out.bridged[v] = 1;
          ++bridged;
        }
      }
      out.bridgedPoints += bridged;
      if (bridged == 0)
      {
        break;
      }
    }
  }
  // The layer's triangles and nodes: inner node for every vertex of a layer triangle, an outer
  // node for the thick ones.
  out.innerNode.assign(n, -1);
  out.outerNode.assign(n, -1);
  std::vector<std::array<int, 3>> layer;
  for (const auto& t : inner.triangles)
  {
    if (thick[std::size_t(t[0])] || thick[std::size_t(t[1])] || thick[std::size_t(t[2])])
    {
      layer.push_back(t);
    }
  }
  if (layer.empty())
  {
    return out;
  }
  for (const auto& t : layer)
  {
    for (int v : t)
    {
      if (out.innerNode[std::size_t(v)] < 0)
      {
        out.innerNode[std::size_t(v)] = int(out.points.size());
        out.points.push_back(inner.points[std::size_t(v)]);
        out.surface.push_back(1);
      }
    }
  }
  for (std::size_t v = 0; v < n; ++v)
  {
    if (out.innerNode[v] >= 0)
    {
      if (thick[v])
      {
        out.outerNode[v] = int(out.points.size());
        out.points.push_back(outerPoints[v]);
        out.surface.push_back(2);
      }
      else
      {
        out.outerNode[v] = out.innerNode[v];
      }
    }
  }
  // Facets: the inner sheet reversed (its triangles face the body, away from the fat), the outer
  // sheet as given, and a wall where a layer edge is used once and is not closed by shared points.
  std::vector<std::array<int, 3>> facets;
  std::map<std::pair<int, int>, int> edgeUse;
  for (const auto& t : layer)
  {
    const int i0 = out.innerNode[std::size_t(t[0])], i1 = out.innerNode[std::size_t(t[1])],
              i2 = out.innerNode[std::size_t(t[2])];
    const int o0 = out.outerNode[std::size_t(t[0])], o1 = out.outerNode[std::size_t(t[1])],
              o2 = out.outerNode[std::size_t(t[2])];
    facets.push_back({ i0, i2, i1 });
    facets.push_back({ o0, o1, o2 });
    for (int k = 0; k < 3; ++k)
    {
      int a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      ++edgeUse[{ std::min(a, b), std::max(a, b) }];
    }
  }
  for (const auto& t : layer)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      if (edgeUse[{ std::min(a, b), std::max(a, b) }] != 1 ||
          (!thick[std::size_t(a)] && !thick[std::size_t(b)]))
      {
        continue;
      }
      const int ia = out.innerNode[std::size_t(a)], ib = out.innerNode[std::size_t(b)];
      const int oa = out.outerNode[std::size_t(a)], ob = out.outerNode[std::size_t(b)];
      // Facing out of the layer (away from the triangle's third vertex).
      if (oa != ia)
      {
        facets.push_back({ ia, ob, oa });
      }
      if (ob != ib)
      {
        facets.push_back({ ia, ib, ob });
      }
    }
  }
  out.enclosedVolume = 0;
  {
    Eigen::Vector3d o = Eigen::Vector3d::Zero();
    for (const auto& p : out.points)
    {
      o += p / double(out.points.size());
    }
    for (const auto& f : facets)
    {
      out.enclosedVolume += (out.points[std::size_t(f[0])] - o)
                              .dot((out.points[std::size_t(f[1])] - o)
                                     .cross(out.points[std::size_t(f[2])] - o)) /
                            6;
    }
  }

  tetgenio in;
  in.firstnumber = 0;
  in.numberofpoints = int(out.points.size());
  in.pointlist = new REAL[3 * out.points.size()];
  for (std::size_t i = 0; i < out.points.size(); ++i)
  {
    for (int d = 0; d < 3; ++d)
    {
      in.pointlist[3 * i + std::size_t(d)] = out.points[i][d];
    }
  }
  in.numberoffacets = int(facets.size());
  in.facetlist = new tetgenio::facet[facets.size()];
  in.facetmarkerlist = new int[facets.size()];
  for (std::size_t i = 0; i < facets.size(); ++i)
  {
    tetgenio::facet& f = in.facetlist[i];
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    f.numberofholes = 0;
    f.holelist = nullptr;
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k)
    {
      f.polygonlist[0].vertexlist[k] = facets[i][std::size_t(k)];
    }
    in.facetmarkerlist[i] = 1;
  }
  // p: a piecewise linear complex; Y: keep the boundary as given; q: quality refinement; z: from
  // 0; J: keep every input point (indices stay). Not quiet: its report goes to a file, for the
  // reason when it fails.
  char switches[128];
  // (Fixed-point numbers: TetGen reads no exponents.)
  std::string quality;
  if (options.refine)
  {
    char q[64];
    std::snprintf(q, sizeof(q), "q%.6f/%.6f", options.radiusEdgeRatio, options.minDihedralDegrees);
    quality = q;
  }
  if (options.maxVolume > 0)
  {
    char a[64];
    std::snprintf(a, sizeof(a), "a%.6f", options.maxVolume);
    quality += a;
  }
  std::snprintf(switches, sizeof(switches), "pYzJ%s", quality.c_str());
  // The layer's own sheets are checked first, for a clear reason: the sculpted skin's triangles
  // over the layer must not cross one another more than the original skin's do.
  {
    TriangleMesh sheetOuter, sheetInner;
    sheetOuter.points = outerPoints;
    sheetInner.points = inner.points;
    sheetOuter.triangles = sheetInner.triangles = layer;
    const SelfIntersectionReport o = selfIntersections(sheetOuter);
    const SelfIntersectionReport i = selfIntersections(sheetInner);
    if (i.checked && i.pairs > i.touching)
    {
      throw FatSkinError("the skin under the layer crosses itself (" +
                           std::to_string(i.pairs - i.touching) +
                           " pairs of its triangles, the first near " + where(i) +
                           "): no volume can be meshed on it");
    }
    if (o.checked && o.pairs - o.touching > i.pairs - i.touching)
    {
      throw FatVolumeError("the sculpted skin folds over itself: " +
                           std::to_string((o.pairs - o.touching) - (i.pairs - i.touching)) +
                           " pairs of its triangles cross, the first near " + where(o) +
                           " (a stroke too deep for the skin's curvature there, or a skin "
                           "irregular there: smooth it); use a smaller depth or a larger radius");
    }
    // The closed surface TetGen is given (a manifold: no-fat marks are bridged): the sculpted
    // sheet must not pass through the skin under it.
    TriangleMesh closed;
    closed.points = out.points;
    closed.triangles = facets;
    const SelfIntersectionReport c = selfIntersections(closed, true);
    if (c.checked && c.pairs > c.touching)
    {
      throw FatVolumeError("the sculpted skin passes through the skin under it: " +
                           std::to_string(c.pairs - c.touching) +
                           " pairs of the layer's triangles cross, the first near " + where(c) +
                           " (a stroke too deep for the skin's curvature there, or a skin "
                           "irregular there: smooth it); use a smaller depth or a larger radius");
    }
  }
  const TetGenResult result = tetrahedralizeIsolated(switches, in);
  const std::size_t given = std::size_t(in.numberofpoints), got = result.points.size() / 3;
  if (got < given)
  {
    throw FatVolumeError("TetGen returned fewer points than it was given (" +
                         std::to_string(got) + " < " + std::to_string(given) + ")");
  }
  for (std::size_t i = given; i < got; ++i)
  {
    out.points.emplace_back(
      result.points[3 * i], result.points[3 * i + 1], result.points[3 * i + 2]);
    out.surface.push_back(0);
  }
  out.steinerPoints = got - given;
  out.tetrahedra.resize(result.tetrahedra.size() / 4);
  for (std::size_t e = 0; e < out.tetrahedra.size(); ++e)
  {
    auto& t = out.tetrahedra[e];
    for (int k = 0; k < 4; ++k)
    {
      t[std::size_t(k)] = result.tetrahedra[4 * e + std::size_t(k)];
      if (t[std::size_t(k)] < 0 || std::size_t(t[std::size_t(k)]) >= got)
      {
        throw FatVolumeError("TetGen returned a tetrahedron with a bad node index");
      }
    }
    const auto& p = out.points;
    if (tetrahedronVolume(p[std::size_t(t[0])], p[std::size_t(t[1])], p[std::size_t(t[2])],
          p[std::size_t(t[3])]) < 0)
    {
      std::swap(t[1], t[2]);
    }
  }
  measureFatVolume(out);
  return out;
}

std::size_t measureFatVolume(FatVolume& v)
{
  v.minDihedralDegrees = v.tetrahedra.empty() ? 0 : 180;
  v.maxRadiusEdgeRatio = 0;
  v.tetrahedraVolume = 0;
  std::size_t inverted = 0;
  for (const auto& t : v.tetrahedra)
  {
    std::array<Eigen::Vector3d, 4> p;
    for (int k = 0; k < 4; ++k)
    {
      p[std::size_t(k)] = v.points[std::size_t(t[std::size_t(k)])];
    }
    const double volume = tetrahedronVolume(p[0], p[1], p[2], p[3]);
    inverted += volume <= 0;
    v.tetrahedraVolume += volume;
    v.minDihedralDegrees = std::min(v.minDihedralDegrees, tetrahedronMinDihedralDegrees(p));
    v.maxRadiusEdgeRatio = std::max(v.maxRadiusEdgeRatio, tetrahedronRadiusEdgeRatio(p));
  }
  return inverted;
}

} // namespace gravida
