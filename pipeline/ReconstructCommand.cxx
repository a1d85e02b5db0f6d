#include "ReconstructCommand.h"

#include "AtomicFile.h"
#include "IOError.h"
#include "ImageIO.h"
#include "JsonReport.h"
#include "LabelHistogram.h"
#include "LabelTableIO.h"
#include "MeshIO.h"
#include "PhantomCommand.h"
#include "VtkMeshConversion.h"

#include <nlohmann/json.hpp>

#include <vtkPolyData.h>

#include <cctype>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <stdexcept>

#include <unistd.h>

namespace gravida
{

void runReconstructJob(const ReconstructJob& job,
  std::ostream& log,
  const ProgressCallback& progress)
{
  const auto t0 = std::chrono::steady_clock::now();
  LabelTable embedded;
  const LabelMap labels = readLabelMap(job.labels, &embedded);
  const auto histogram = labelHistogram(labels);
  const LabelMapTable names = labelTableForMap(job.labels, embedded, histogram, job.labelTable);
  const LabelTable& table = names.table;
  if (job.format != "vtp" && job.format != "stl" && job.format != "ply" && job.format != "obj")
  {
    throw std::invalid_argument("format '" + job.format + "' is not vtp, stl, ply or obj");
  }
  std::vector<LabelValue> which;
  for (const auto& item : job.only)
  {
    const bool number =
      !item.empty() &&
      std::all_of(item.begin(), item.end(), [](unsigned char c) { return std::isdigit(c); });
    if (number)
    {
      const long v = std::stol(item);
      if (v < 1 || v > 65535)
      {
        throw std::invalid_argument("label value " + item + " is not in 1..65535");
      }
      which.push_back(static_cast<LabelValue>(v));
    }
    else if (const LabelEntry* e = table.findByName(item))
    {
      which.push_back(e->value);
    }
    else
    {
      const std::string from = names.table.empty()
        ? std::string(": the map has no label table (each label is 'label N'; give --labels TABLE)")
        : names.source.empty() ? std::string(" in Gravida's tissue table")
                               : " in the label table " + names.source.filename().string();
      std::string say = "no label is named '" + item + "'" + from;
      const auto near = table.findByWords(item);
      if (!near.empty())
      {
        say += "; labels whose names hold those words:";
        for (std::size_t n = 0; n < std::min<std::size_t>(near.size(), 8); ++n)
        {
          say += (n ? ", " : " ") + std::to_string(near[n]->value) + " '" + near[n]->name + "'";
        }
        if (near.size() > 8)
        {
          say += " and " + std::to_string(near.size() - 8) + " more";
        }
      }
      throw std::invalid_argument(say + " (--only takes a label's value or its whole name)");
    }
  }
  requireOutputFolder(job.outputFolder);
  const ReconstructionOptions resolved = resolvedOptions(job.options, labels.geometry);
  std::size_t labelCount = 0;
  // The names of the map's labels as they were chosen, kept in the folder (labels.txt) so that
  // whoever opens it later (the workstation, a moved copy) names the meshes the same way, even
  // when the table was given on the command line; none when Gravida's own names were taken.
  LabelTable present;
  for (const auto& [v, count] : histogram)
  {
    labelCount += v != 0 && count > 0 ? 1 : 0;
    if (const LabelEntry* e = table.find(v); e && count > 0)
    {
      present.set(*e);
    }
  }
  if (labelCount == 0)
  {
    throw std::invalid_argument(
      job.labels.string() +
      " holds no label but the background (0): there is nothing to reconstruct");
  }
  // An image given for its segmentation (a T1 of whole numbers reads as 249 labels) would
  // otherwise be meshed label by label for many minutes.
  if (const std::string why = intensityImageReason(labels, job.labels.string()); !why.empty())
  {
    throw std::invalid_argument(why);
  }
  std::vector<std::string> warnings;
  if (labelCount > 255)
  {
    warnings.push_back(
      "the map holds " + std::to_string(labelCount) +
      " labels, more than the 255 a one-byte voxel model (gravida voxelize) holds; every label "
      "is reconstructed");
  }
  if (const std::string w = niftiTransformDisagreement(job.labels); !w.empty())
  {
    warnings.push_back(w + "; the meshes lie where the map was read");
  }
  if (!names.missing.empty())
  {
    // A map from elsewhere (an atlas, another tool's segmentation) would otherwise get the
    // names of Gravida's tissues without a word: label 6 of a brain atlas written as
    // fetal_body.vtp, which the later stages then take for the fetus.
    warnings.push_back(names.missing + "; give --labels TABLE if the map numbers other tissues");
  }
  const auto surfaces = reconstructTissues(labels, which, resolved, progress);

  // Everything is written into a temporary folder beside the output and moved in at the end,
  // so that a failure leaves no partial output.
  const std::filesystem::path target = job.outputFolder;
  const std::filesystem::path staging =
    (target.has_parent_path() ? target.parent_path() : ".") /
    ("." + target.filename().string() + ".partial-" + std::to_string(::getpid()));
  std::filesystem::remove_all(staging);
  std::filesystem::create_directories(staging);
  double seconds = 0;
  try
  {
    nlohmann::json tissues = nlohmann::json::array();
    for (const auto& s : surfaces)
    {
      const std::string name = table.nameOf(s.label);
      nlohmann::json t = { { "label", s.label },
        { "name", name },
        { "method", s.method },
        { "method_reason", s.methodReason },
        { "samples", s.samples },
        { "outliers_removed", s.outliers },
        { "specks_removed", s.specks },
        { "triangles", s.mesh.triangles.size() },
        { "closed", s.closed },
        { "components", s.components },
        { "mesh_volume_mm3", s.meshVolume },
        { "label_volume_mm3", s.labelVolume },
        { "seconds",
          { { "sampling", s.secondsSampling },
            { "normals", s.secondsNormals },
            { "filtering", s.secondsFiltering },
            { "meshing", s.secondsMeshing } } },
        { "warnings", s.warnings } };
      if (s.method == "mls" || s.method == "poisson")
      {
        t["largest_hole_mm"] = s.largestHole;
      }
      if (!table.empty() && !table.find(s.label)) // an empty table is said once, in `missing`
      {
        t["warnings"].push_back(
          "label " + std::to_string(s.label) + " is not in the label table: named '" + name + "'");
      }
      if (!s.mesh.empty())
      {
        auto pd = toPolyData(s.mesh);
        const std::string file = fileStemForTissue(name) + "." + job.format;
        writePolyData(staging / file, pd);
        t["file"] = file;
      }
      tissues.push_back(t);
    }
    const bool keepTable = names.missing.empty() && !present.empty();
    if (keepTable)
    {
      writeLabelTable(staging / "labels.txt", present, LabelTableFormat::ItkSnap);
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json doc = { { "input", job.labels.string() },
      { "label_table",
        names.source.empty() ? nlohmann::json(nullptr) : nlohmann::json(names.source.string()) },
      { "label_table_file", keepTable ? nlohmann::json("labels.txt") : nlohmann::json(nullptr) },
      { "method", toString(resolved.method) },
      { "resolution_mm", resolved.resolution },
      { "fit", toString(resolved.fit) },
      { "support_mm", resolved.support },
      { "adaptive_support", resolved.adaptiveSupport },
      { "neighbours", resolved.neighbours },
      { "outlier_threshold_mm", resolved.outlierThreshold },
      { "outlier_iterations", resolved.outlierIterations },
      { "normals_after_outliers", resolved.normalsAfterOutliers },
      { "normals_after_smoothing", resolved.normalsAfterSmoothing },
      { "speck_voxels", resolved.speckVoxels },
      { "hole_threshold_mm", resolved.holeThreshold },
      { "bound_by_label_map", resolved.boundByLabelMap },
      { "bound_reach_voxels", { resolved.boundReach, resolved.boundReachThick } },
      { "seconds_total", seconds },
      { "warnings", warnings },
      { "tissues", tissues } };
    writeJsonReport(staging / "report.json", doc);
    std::filesystem::create_directories(target);
    for (const auto& entry : std::filesystem::directory_iterator(staging))
    {
      std::filesystem::rename(entry.path(), target / entry.path().filename());
    }
    std::filesystem::remove(staging);
  }
  catch (...)
  {
    std::error_code ec;
    std::filesystem::remove_all(staging, ec);
    throw;
  }
  log << "reconstruct: " << toString(resolved.method) << ", grid " << resolved.resolution << " mm";
  if (resolved.method == ReconstructionMethod::MLS ||
      resolved.method == ReconstructionMethod::Poisson)
  {
    log << ", " << toString(resolved.fit) << " fit, support " << resolved.support << " mm, k "
        << resolved.neighbours;
  }
  if (resolved.method == ReconstructionMethod::MLS)
  {
    log << ", Poisson on holes over " << resolved.holeThreshold << " mm";
  }
  log << "\n" << std::fixed << std::setprecision(1);
  for (const auto& s : surfaces)
  {
    log << "  " << std::setw(3) << s.label << "  " << std::left << std::setw(22)
        << table.nameOf(s.label) << std::right << std::setw(9) << s.mesh.triangles.size()
        << " triangles" << std::setw(11) << s.meshVolume / 1000.0 << " mL (labels "
        << s.labelVolume / 1000.0 << " mL)" << (s.closed ? "" : "  NOT CLOSED");
    if (s.methodReason != "requested")
    {
      log << "  " << s.method << " (" << s.methodReason << ")";
    }
    log << "\n";
    for (const auto& w : s.warnings)
    {
      log << "       warning: " << w << "\n";
    }
    if (!table.empty() && !table.find(s.label))
    {
      log << "       warning: label " << s.label << " is not in the label table\n";
    }
  }
  for (const auto& w : warnings)
  {
    log << "  warning: " << w << "\n";
  }
  log << "  wrote " << job.outputFolder.string() << " in " << seconds << " s\n";
}

} // namespace gravida
