#include "ReconstructionReport.h"

#include <vtkSMPTools.h>

#include <algorithm>
#include <string>

namespace gravida
{

double largestHole(const TriangleMesh& mesh,
  const PointCloudIndex& samples,
  const FieldOfView& view,
  double capReach)
{
  std::vector<double> d(mesh.points.size(), 0.0);
  vtkSMPTools::For(0,
    static_cast<vtkIdType>(d.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        d[i] =
          view.distance(mesh.points[i]) > -capReach ? 0.0 : samples.nearestDistance(mesh.points[i]);
      }
    });
  return d.empty() ? 0.0 : 2.0 * *std::max_element(d.begin(), d.end());
}

void describeMeshes(std::vector<TissueSurface>& out,
  const std::map<LabelValue, MeshProperties>& known)
{
  for (auto& s : out)
  {
    if (s.mesh.empty())
    {
      if (s.warnings.empty() && s.labelVolume > 0)
      {
        s.warnings.push_back("no surface was produced for label " + std::to_string(s.label));
      }
      continue;
    }
    const auto found = known.find(s.label);
    const MeshProperties p = found != known.end() ? found->second : computeMeshProperties(s.mesh);
    s.closed = p.closed;
    s.components = p.components;
    s.meshVolume = p.signedVolume;
    if (!p.closed)
    {
      s.warnings.push_back("the mesh of label " + std::to_string(s.label) + " is not closed (" +
                           std::to_string(p.boundaryEdges) + " boundary edges, " +
                           std::to_string(p.nonManifoldEdges) + " non-manifold edges)");
    }
  }
}

} // namespace gravida
