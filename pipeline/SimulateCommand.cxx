#include "SimulateCommand.h"

#include "AtomicFile.h"
#include "BvhIO.h"
#include "IOError.h"
#include "JsonReport.h"
#include "LabelTableIO.h"
#include "MeshIO.h"
#include "MeshRender.h"
#include "ModelFolder.h"
#include "VolumeMeshIO.h"
#include "VtkMeshConversion.h"

#include <nlohmann/json.hpp>

#include <vtkPolyData.h>

#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <ostream>

namespace gravida
{
namespace
{
nlohmann::json toJson(const DistanceStatistics& d)
{
  return { { "min", d.min }, { "p5", d.p5 }, { "median", d.median }, { "vertices", d.count } };
}


VolumeMesh latticeMesh(const PostureResult& r, const Eigen::VectorXd& nodes)
{
  VolumeMesh v;
  v.type = VolumeMesh::CellType::Hexahedron;
  const SparseGrid& g = r.lattice;
  std::vector<Eigen::Vector3d> displacement(g.nodes.size());
  std::vector<double> fixed(g.nodes.size());
  v.points.resize(g.nodes.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i)
  {
    v.points[i] = nodes.segment<3>(3 * long(i));
    displacement[i] = v.points[i] - g.nodes[i];
    fixed[i] = r.fixedNodes[i];
  }
  for (const auto& h : g.hexahedra)
  {
    v.cells.emplace_back(h.begin(), h.end());
  }
  v.pointVectors.emplace_back("displacement", std::move(displacement));
  v.pointScalars.emplace_back("fixed", std::move(fixed));
  v.cellScalars.emplace_back("matter_fraction", g.matterFraction);
  return v;
}

std::string frameName(const char* stem, std::size_t i, const char* ext)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%s_%03zu.%s", stem, i, ext);
  return buffer;
}
} // namespace

void runSimulateJob(const SimulateJob& job, std::ostream& log, const ProgressCallback& progress)
{
  requireOutputFolder(job.outputFolder);
  if (std::filesystem::equivalent(job.modelFolder, job.outputFolder))
  {
    throw IOError(
      job.outputFolder, "is the input model folder: write the standing model elsewhere");
  }
  job.options.validate();
  PostureOptions options = job.options;
  if (job.bvh)
  {
    options.motion = readBvh(*job.bvh);
  }
  reportProgress(progress, 0.0, "reading the model");
  const WomanModel model = readModelFolder(job.modelFolder);
  if (model.ufuCollision.empty())
  {
    throw IOError(job.modelFolder, "has no collision/ufu.vtp: run gravida embed to make the model");
  }
  PostureResult r;
  try
  {
    r = simulatePosture(model,
      options,
      [&](double f, const std::string& s) { reportProgress(progress, 0.05 + 0.85 * f, s); });
  }
  catch (const PostureInputError& e)
  {
    throw IOError(job.modelFolder, e.what());
  }
  const PostureReport& rep = r.report;

  // Write: the model, the lattice, the motion, the frames, the picture, the report.
  reportProgress(progress, 0.9, "writing");
  const auto& dir = job.outputFolder;
  writeModelFolder(dir, r.model);
  writeVolumeMesh(dir / "lattice.vtu", latticeMesh(r, r.latticeNodes));
  writeBvh(dir / "posture.bvh", r.motion);
  std::vector<CollectionEntry> collection;
  if (!r.frames.empty())
  {
    std::filesystem::create_directories(dir / "frames");
    std::string uterusName = rep.uterusTissue;
    const NamedMesh* uterus = model.findUfuTissue(uterusName);
    for (std::size_t i = 0; i < r.frames.size(); ++i)
    {
      const PostureFrame& f = r.frames[i];
      TriangleMesh body = model.body;
      body.points = f.body;
      writeMesh(dir / "frames" / frameName("body", i, "vtp"), body);
      collection.push_back({ f.time, 0, "frames/" + frameName("body", i, "vtp") });
      if (uterus)
      {
        TriangleMesh u = uterus->mesh;
        for (auto& p : u.points)
        {
          p = f.ufuMotion * p;
        }
        writeMesh(dir / "frames" / frameName("uterus", i, "vtp"), u);
        collection.push_back({ f.time, 1, "frames/" + frameName("uterus", i, "vtp") });
      }
      writeVolumeMesh(
        dir / "frames" / frameName("lattice", i, "vtu"), latticeMesh(r, f.latticeNodes));
      collection.push_back({ f.time, 2, "frames/" + frameName("lattice", i, "vtu") });
    }
    writeParaViewCollection(dir / "simulate.pvd", collection);
  }
  std::vector<std::string> warnings = rep.warnings;
  bool rendered = false;
  if (job.render)
  {
    if (!std::getenv("DISPLAY"))
    {
      warnings.push_back("no X display: simulate.png not rendered (run under xvfb-run)");
    }
    else
    {
      std::vector<vtkSmartPointer<vtkPolyData>> keep;
      auto panel = [&](const WomanModel& m)
      {
        std::vector<RenderItem> items;
        for (const auto& t : m.ufu)
        {
          keep.push_back(toPolyData(t.mesh));
          items.push_back(
            { keep.back(), tissueColour(t.name), t.name == "uterine wall" ? 0.45 : 1.0 });
        }
        for (const auto& b : m.skeleton)
        {
          keep.push_back(toPolyData(b.mesh));
          items.push_back({ keep.back(), { 0.93, 0.86, 0.70 }, 1.0 });
        }
        keep.push_back(toPolyData(m.body));
        items.push_back({ keep.back(), { 0.95, 0.76, 0.65 }, 0.3 });
        return items;
      };
      RenderOptions ro;
      ro.width = ro.height = job.renderSize;
      ro.views = { "left" };
      const auto& lm = model.landmarks;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& l : lm)
      {
        c += l.position / double(lm.size());
      }
      ro.focus = std::array<double, 6>{
        c.x() - 250, c.x() + 250, c.y() - 250, c.y() + 200, c.z() - 300, c.z() + 350
      };
      renderPanelsToPng({ panel(model), panel(r.model) }, ro, dir / "simulate.png");
      rendered = true;
    }
  }

  nlohmann::json doc;
  doc["generator"] = "gravida simulate";
  doc["model"] = job.modelFolder.string();
  doc["posture"] = toString(options.posture);
  doc["body"] = modelBodySource(job.modelFolder); // passed on for the later stages
  doc["angle_deg"] = options.posture == Posture::Standing && !job.bvh ? options.angleDegrees : 0.0;
  doc["bvh"] = job.bvh ? job.bvh->string() : "";
  doc["ufu_rotation_deg"] = rep.ufuRotationDegrees;
  doc["keep_clear_of_skeleton"] = options.keepClearOfSkeleton;
  doc["converged"] = rep.converged;
  doc["steps"] = rep.steps;
  doc["dynamic_steps"] = rep.dynamicSteps;
  doc["seconds"] = rep.seconds;
  doc["seconds_parts"] = { { "setup", rep.setupSeconds },
    { "motion", rep.motionSeconds },
    { "equilibrium", rep.equilibriumSeconds } };
  doc["cg_iterations"] = rep.cgIterations;
  doc["cg_capped_steps"] = rep.cgCappedSteps;
  doc["relative_residual"] = rep.relativeResidual;
  doc["relative_residual_definition"] =
    "||b - A dv|| / ||b|| of the last linear solve (SOFA's CG tolerance is on its square)";
  doc["force_residual"] = rep.forceResidual;
  doc["force_residual_definition"] =
    "||f|| / largest ||f_field|| over the free nodes at the end (0: every force balanced)";
  doc["max_penetration_mm"] = rep.maxPenetration;
  doc["penetration_at_rest_mm"] = rep.penetrationBefore;
  doc["contact"] = { { "points", rep.contactPoints },
    { "active", rep.activeContacts },
    { "wall_thickness_mm", options.wallThickness },
    { "largest_shortfall_mm", rep.contactViolation },
    { "augmentation_rounds", rep.augmentRounds } };
  doc["skin_to_uterine_wall_mm"] = { { "tissue", rep.uterusTissue },
    { "measured_from",
      "the anterior half of the tissue's outer surface (normal within 60 degrees "
      "of anterior) to the skin" },
    { "before", toJson(rep.skinToUterusBefore) },
    { "after", toJson(rep.skinToUterusAfter) } };
  doc["lattice"] = { { "cells", rep.cells },
    { "nodes", rep.nodes },
    { "cell_size_mm", rep.cellSize },
    { "fixed_nodes", rep.fixedNodes },
    { "bone_nodes", rep.boneNodes },
    { "bone_cover", { { "mm", rep.boneCover }, { "nodes_fixed", rep.boneCoverNodes },
                      { "skin_points", rep.boneCoverSkinPoints } } },
    { "inverted_cells", rep.invertedCells } };
  doc["material"] = { { "young_kpa", options.material.youngModulus },
    { "poisson", options.material.poissonRatio },
    { "density_kg_m3", options.density * 1e9 } };
  doc["solver"] = { { "time_step_s", options.solver.timeStep },
    { "rayleigh_mass", options.solver.rayleighMass },
    { "rayleigh_stiffness", options.solver.rayleighStiffness },
    { "max_cg_iterations", options.solver.maxCgIterations },
    { "cg_tolerance", options.solver.cgTolerance },
    { "settle_force_tolerance", options.settle.forceTolerance },
    { "settle_motion_tolerance_mm", options.settle.motionTolerance } };
  auto overlaps = [](const std::vector<BoneOverlap>& v)
  {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& b : v)
    {
      a.push_back({ { "bone", b.bone }, { "points", b.points }, { "depth_mm", b.depth } });
    }
    return a;
  };
  doc["uterus_inside_bone"] = { { "tissue", rep.uterusTissue },
    { "at_rest", overlaps(rep.boneOverlapBefore) },
    { "end", overlaps(rep.boneOverlapAfter) } };
  doc["max_displacement_mm"] = rep.maxDisplacement;
  doc["far_points_moved"] = rep.farPointsMoved;
  doc["fixed_beyond_mm"] = options.fixedBeyond;
  doc["frames"] = r.frames.size();
  doc["picture"] = rendered ? "simulate.png" : "";
  doc["notes"] = rep.notes;
  doc["warnings"] = warnings;
  writeJsonReport(dir / "report.json", doc);
  writeJsonReport(dir / "simulate.json", doc);
  reportProgress(progress, 1.0, "done");

  log << "simulate: " << toString(options.posture) << ", UFU turned " << std::setprecision(3)
      << rep.ufuRotationDegrees << " degrees about the femoral heads\n"
      << "  lattice " << rep.cells << " cells of " << rep.cellSize << " mm, " << rep.nodes
      << " nodes (" << rep.fixedNodes << " fixed)\n"
      << "  " << (rep.converged ? "converged" : "NOT converged") << " in " << rep.steps
      << " steps (" << rep.cgIterations << " CG iterations), " << std::setprecision(3)
      << rep.seconds << " s; largest displacement " << rep.maxDisplacement
      << " mm, deepest penetration " << rep.maxPenetration << " mm\n"
      << "  skin to " << rep.uterusTissue << ": min " << rep.skinToUterusBefore.min << " -> "
      << rep.skinToUterusAfter.min << " mm, median " << rep.skinToUterusBefore.median << " -> "
      << rep.skinToUterusAfter.median << " mm\n";
  for (const auto& n : rep.notes)
  {
    log << "  note: " << n << "\n";
  }
  for (const auto& w : warnings)
  {
    log << "  warning: " << w << "\n";
  }
  log << "  wrote " << dir.string() << "\n";
}

} // namespace gravida
