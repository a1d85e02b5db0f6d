#include "BuildReport.h"

#include "GrowthCurves.h"
#include "IOError.h"
#include "JsonReport.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace gravida
{
namespace fs = std::filesystem;
using namespace growth;

namespace
{
std::string html(const std::string& s)
{
  std::string o;
  for (char c : s)
  {
    switch (c)
    {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string num(double v, int digits = 1)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

double number(const nlohmann::json& j, const char* key, double fallback = NAN)
{
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

std::string base64(const std::string& bytes)
{
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3)
  {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8 | (unsigned char)bytes[i + 2];
    o += t[v >> 18 & 63];
    o += t[v >> 12 & 63];
    o += t[v >> 6 & 63];
    o += t[v & 63];
  }
  if (i + 1 == bytes.size())
  {
    const unsigned v = (unsigned char)bytes[i] << 16;
    o += t[v >> 18 & 63];
    o += t[v >> 12 & 63];
    o += "==";
  }
  else if (i + 2 == bytes.size())
  {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8;
    o += t[v >> 18 & 63];
    o += t[v >> 12 & 63];
    o += t[v >> 6 & 63];
    o += '=';
  }
  return o;
}

// "(x, y, z)" of a JSON point in whole millimetres, "(?)" when it is not one.
std::string pointText(const nlohmann::json& doc, const char* key)
{
  const auto it = doc.find(key);
  if (it == doc.end() || !it->is_array() || it->size() != 3 || !(*it)[0].is_number() || !(*it)[1].is_number() ||
    !(*it)[2].is_number())
  {
    return "(?)";
  }
  return "(" + num((*it)[0].get<double>(), 0) + ", " + num((*it)[1].get<double>(), 0) + ", " +
    num((*it)[2].get<double>(), 0) + ")";
}

// A JSON list by its key, empty when it is missing or not a list.
const nlohmann::json& list(const nlohmann::json& doc, const char* key)
{
  static const nlohmann::json none = nlohmann::json::array();
  const auto it = doc.find(key);
  return it != doc.end() && it->is_array() ? *it : none;
}

std::string picture(const fs::path& png, const std::string& caption)
{
  std::ifstream in(png, std::ios::binary);
  if (!in)
  {
    return "";
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return "<figure><img alt=\"" + html(caption) + "\" src=\"data:image/png;base64," + base64(bytes) +
         "\"><figcaption>" + html(caption) + "</figcaption></figure>\n";
}

/// The fetal tissues whose masses make the fetus's weight in the voxel model.
bool fetal(const std::string& tissue)
{
  for (const char* t : { "fetal body", "fetal brain", "cerebrospinal fluid", "eyes", "lungs",
         "heart", "stomach", "urinary bladder", "spine", "fetal bone", "fetal skeleton" })
  {
    if (tissue == t)
    {
      return true;
    }
  }
  return false;
}

/// The fetal weight from the voxel model (the fetal tissues' masses), grams; NaN without one.
double voxelFetalWeight(const nlohmann::json& voxels)
{
  if (!voxels.is_object() || !voxels.contains("tissues"))
  {
    return NAN;
  }
  double g = 0;
  for (const auto& t : voxels["tissues"])
  {
    if (fetal(t.value("name", "")))
    {
      g += number(t, "mass_g", 0);
    }
  }
  return g > 0 ? g : NAN;
}
} // namespace

std::vector<ReportCheck> buildChecks(const fs::path& folder, const SceneDescription& scene)
{
  std::vector<ReportCheck> checks;
  const nlohmann::json recon = readJsonReport(folder / "reconstruct" / "report.json");
  if (recon.is_object())
  {
    for (const auto& t : recon["tissues"])
    {
      const bool closed = t.value("closed", false);
      const int pieces = t.value("components", 0);
      checks.push_back({ "the " + t.value("name", "?") + " mesh is closed", closed,
        std::to_string(pieces) + (pieces == 1 ? " component, " : " components, ") +
          std::to_string(t.value("triangles", 0)) + " triangles, " +
          num(number(t, "mesh_volume_mm3") / 1000) + " ml (labels " +
          num(number(t, "label_volume_mm3") / 1000) + " ml)" });
    }
  }
  const nlohmann::json embed = readJsonReport(folder / "embed" / "embed.json");
  if (embed.is_object())
  {
    const auto& c = embed["checks"];
    checks.push_back({ "the unit lies inside the body", c.value("inside_body", false),
      "skin clearance " + num(number(c, "skin_clearance_mm")) + " mm, " +
        std::to_string(c.value("ufu_points_outside_body", 0)) + " points outside" });
    checks.push_back({ "the unit is clear of the skeleton", c.value("clear_of_skeleton", false),
      "clearance " + num(number(c, "skeleton_clearance_mm")) + " mm" });
    const double wall = number(c["abdominal_wall_mm"], "skin_to_uterus_min");
    checks.push_back({ "abdominal wall in front of the uterus (at least 5 mm)", wall >= 5,
      "least " + num(wall) + " mm, median " + num(number(c["abdominal_wall_mm"], "skin_to_uterus_median")) + " mm" });
    const double rms = number(embed["registration"], "rms_mm");
    checks.push_back({ "registration residual (RMS under 5 mm)", rms < 5, num(rms, 3) + " mm" });
    // With the check stage, its CGAL test of the final body (below) stands for embed's finding.
    const bool checkStage = fs::exists(folder / "check" / "checks.json");
    for (const auto& w : embed["warnings"])
    {
      if (checkStage)
      {
        break;
      }
      const std::string s = w.get<std::string>();
      if (s.find("crosses itself") != std::string::npos)
      {
        checks.push_back({ "the body does not cross itself", false, s });
      }
    }
  }
  const nlohmann::json sim = readJsonReport(folder / "simulate" / "simulate.json");
  if (sim.is_object())
  {
    checks.push_back({ "the posture simulation converged", sim.value("converged", false),
      "relative residual " + num(number(sim, "relative_residual"), 8) + ", " +
        std::to_string(sim.value("steps", 0)) + " steps" });
    const double pen = number(sim, "max_penetration_mm", 0);
    checks.push_back({ "no penetration of the uterus into the wall (under 1 mm)", pen < 1, num(pen, 2) + " mm" });
  }
  const nlohmann::json fat = readJsonReport(folder / "fat" / "fat.json");
  if (fat.is_object())
  {
    const double between = number(fat, "fat_volume_ml"), tets = number(fat, "tetrahedra_volume_ml");
    checks.push_back({ "the fat's tetrahedra hold the layer (within 2 %)",
      std::abs(tets - between) <= 0.02 * between,
      num(tets, 2) + " ml of tetrahedra, " + num(between, 2) + " ml between the skins" });
    if (fat.contains("settle") && fat["settle"].is_object())
    {
      checks.push_back({ "the fat settled", fat["settle"].value("converged", false),
        std::to_string(fat["settle"].value("steps", 0)) + " steps" });
    }
  }
  const nlohmann::json meshChecks = readJsonReport(folder / "check" / "checks.json");
  if (meshChecks.is_object())
  {
    // The final model's meshes (the check stage): one line per kind of check, the failures named.
    std::string open, crossing;
    std::size_t meshes = 0, touching = 0;
    for (const auto& m : list(meshChecks, "meshes"))
    {
      ++meshes;
      const std::string name = m.value("name", "?");
      if (!m.value("closed", false) || !m.value("manifold", false) || !m.value("oriented_outward", true))
      {
        open += (open.empty() ? "" : "; ") + name + ": " + std::to_string(m.value("boundary_edges", 0)) +
          " boundary edges, " + std::to_string(m.value("non_manifold_edges", 0)) + " non-manifold edges" +
          (m.value("oriented_outward", true) ? "" : ", not oriented outward");
      }
      const std::size_t pairs = m.value("self_intersecting_pairs", std::size_t(0)),
                        touch = m.value("touching_pairs", std::size_t(0));
      touching += touch;
      if (pairs > touch)
      {
        crossing += (crossing.empty() ? "" : "; ") + name + ": " + std::to_string(pairs - touch) +
          " pairs, the first near " + pointText(m, "first_crossing_lps_mm") + " mm";
      }
      else if (!m.value("self_intersection_checked", false))
      {
        crossing += (crossing.empty() ? "" : "; ") + name + ": not checked (not manifold)";
      }
    }
    checks.push_back({ "every mesh of the model is closed, manifold and oriented outward", open.empty(),
      open.empty() ? std::to_string(meshes) + " meshes" : open });
    checks.push_back({ "no mesh crosses itself (CGAL self_intersections)", crossing.empty(),
      crossing.empty() ? std::to_string(meshes) + " meshes" +
          (touching ? ", " + std::to_string(touching) + " pairs of triangles touching at a point" : "")
                       : crossing });
    std::string inside, outside;
    for (const auto& o : list(meshChecks, "overlaps"))
    {
      std::string& to = o.value("rule", "") == "inside" ? outside : inside;
      to += (to.empty() ? "" : "; ") + std::to_string(o.value("vertices", 0)) + " vertices of " + o.value("mesh", "?") +
        (o.value("rule", "") == "inside" ? " outside " : " inside ") + o.value("other", "?") + ", by up to " +
        num(number(o, "deepest_mm"), 2) + " mm near " + pointText(o, "where_lps_mm");
    }
    const std::size_t untested = list(meshChecks, "pairs_not_tested").size();
    if (untested > 0)
    {
      inside += (inside.empty() ? "" : "; ") + std::to_string(untested) +
        " pairs not tested (a mesh not closed or not consistently oriented)";
    }
    checks.push_back({ "no tissue inside another (unit, bones, fat)", inside.empty(),
      inside.empty() ? std::to_string(meshChecks.value("pairs_checked", 0)) + " pairs of meshes" : inside });
    checks.push_back({ "every part of the model inside the body", outside.empty(),
      outside.empty() ? "every vertex within " + num(number(meshChecks, "tolerance_mm"), 3) + " mm" : outside });
  }
  const nlohmann::json vox = readJsonReport(folder / "voxelize" / "report.json");
  if (vox.is_object())
  {
    for (const auto& t : vox["tissues"])
    {
      checks.push_back({ "the " + t.value("name", "?") + " voxels hold its mesh's volume",
        t.value("volume_within_a_tenth_voxel_layer", false),
        num(number(t, "inside_voxel_volume_ml"), 1) + " ml of voxels, " +
          num(number(t, "mesh_volume_ml"), 1) + " ml of mesh" });
    }
    const double efw = voxelFetalWeight(vox);
    if (scene.phantom && scene.phantom->gestationalAgeWeeks >= 14 && std::isfinite(efw))
    {
      const double standard = fetalWeightG(scene.phantom->gestationalAgeWeeks);
      checks.push_back({ "fetal weight within 25 % of the growth standard", std::abs(efw / standard - 1) <= 0.25,
        num(efw, 0) + " g in the voxel model, " + num(standard, 0) + " g expected at " +
          num(scene.phantom->gestationalAgeWeeks, 1) + " weeks" });
    }
  }
  return checks;
}

void writeBuildReport(const fs::path& folder, const nlohmann::json& build, const SceneDescription& scene)
{
  const std::vector<ReportCheck> checks = buildChecks(folder, scene);
  std::size_t failed = 0;
  for (const auto& c : checks)
  {
    failed += !c.passed;
  }
  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Gravida: "
    << html(scene.name) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:2em;max-width:1200px;color:#222}"
       "h1{margin-bottom:0}table{border-collapse:collapse;margin:0.5em 0 1.5em}"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}td:first-child,th:first-child{text-align:left}"
       ".fail{background:#fdd;color:#900;font-weight:bold}.pass{color:#060}"
       "#summary{padding:0.6em 1em;margin:1em 0;border-radius:4px}"
       "#summary.fail{border:2px solid #c00}#summary.pass{background:#efe;border:2px solid #3a3}"
       "figure{display:inline-block;margin:0 1em 1em 0;vertical-align:top}img{max-width:560px;border:1px solid #ccc}"
       "figcaption{font-size:90%;color:#555}\n</style></head>\n<body>\n";
  h << "<h1>" << html(scene.name) << "</h1>\n<p>" << html(build.value("scene", "")) << ", built by "
    << html(build.value("program", "")) << " in " << num(number(build, "seconds", 0), 1) << " s; the model: <code>"
    << html(build.value("model", "")) << "/</code></p>\n";

  // The checks, a failed one first and in red.
  h << "<div id=\"summary\" class=\"" << (failed ? "fail" : "pass") << "\">"
    << (failed ? std::to_string(failed) + " of " + std::to_string(checks.size()) + " checks failed"
               : "all " + std::to_string(checks.size()) + " checks passed")
    << "</div>\n<table id=\"checks\"><tr><th>check</th><th>result</th><th>figures</th></tr>\n";
  for (int pass = 0; pass < 2; ++pass)
  {
    for (const auto& c : checks)
    {
      if (c.passed == bool(pass))
      {
        h << "<tr class=\"" << (c.passed ? "pass" : "fail") << "\"><td>" << html(c.name) << "</td><td>"
          << (c.passed ? "passed" : "FAILED") << "</td><td>" << html(c.detail) << "</td></tr>\n";
      }
    }
  }
  h << "</table>\n";

  // Pictures.
  h << "<h2>Views</h2>\n";
  for (const auto& [file, caption] : std::vector<std::pair<fs::path, std::string>>{
         { folder / "embed" / "embed.png", "the unit in the body (embedding): front, left side" },
         { folder / "simulate" / "simulate.png", "standing: the body deformed, the unit turned" },
         { folder / "check" / "unit.png", "the unit close up in the final model: front, left side" },
         { folder / "fat" / "fat.png", "the fat layer: the skin coloured by the fat's thickness" },
         { folder / "voxelize" / "axial.png", "the voxel model, axial through the unit" },
         { folder / "voxelize" / "coronal.png", "the voxel model, coronal" },
         { folder / "voxelize" / "sagittal.png", "the voxel model, sagittal" } })
  {
    h << picture(file, caption);
  }

  // Tissues.
  const nlohmann::json vox = readJsonReport(folder / "voxelize" / "report.json");
  if (vox.is_object())
  {
    h << "<h2>Tissues of the voxel model</h2>\n<p>" << num(number(vox, "spacing_mm"), 2)
      << " mm voxels, total mass " << num(number(vox, "total_mass_kg"), 2)
      << " kg</p>\n<table><tr><th>tissue</th><th>label</th><th>Gabriel tissue</th><th>volume (ml)</th>"
         "<th>mass (g)</th><th>mesh (ml)</th>";
    for (double f : scene.frequencies)
    {
      h << "<th>σ at " << num(f / 1e6, 0) << " MHz (S/m)</th><th>εr</th>";
    }
    h << "</tr>\n";
    for (const auto& t : vox["tissues"])
    {
      h << "<tr><td>" << html(t.value("name", "")) << "</td><td>" << t.value("label", 0) << "</td><td>"
        << html(t.value("gabriel_tissue", "")) << "</td><td>" << num(number(t, "volume_ml"), 1) << "</td><td>"
        << num(number(t, "mass_g"), 0) << "</td><td>" << num(number(t, "mesh_volume_ml"), 1) << "</td>";
      for (const auto& p : t["properties"])
      {
        h << "<td>" << num(number(p, "conductivity_s_per_m"), 3) << "</td><td>"
          << num(number(p, "relative_permittivity"), 1) << "</td>";
      }
      h << "</tr>\n";
    }
    h << "</table>\n";
  }

  // Biometry against the growth curves.
  const nlohmann::json phantom = readJsonReport(folder / "phantom" / "phantom.json");
  if (scene.phantom && phantom.is_object())
  {
    const double ga = scene.phantom->gestationalAgeWeeks;
    h << "<h2>Fetal biometry</h2>\n<table><tr><th>measure</th><th>the phantom (mm, g)</th>"
         "<th>growth standard at " << num(ga, 1) << " weeks</th></tr>\n";
    const auto& b = phantom["biometry_targets_mm"];
    auto row = [&](const char* name, double value, double standard)
    {
      if (std::isfinite(value) && value > 0)
      {
        h << "<tr><td>" << name << "</td><td>" << num(value, 1) << "</td><td>"
          << (std::isfinite(standard) ? num(standard, 1) : "") << "</td></tr>\n";
      }
    };
    row("crown-rump length", number(b, "crown_rump_length"), ga <= 14 ? crownRumpLengthMm(ga) : NAN);
    row("biparietal diameter", number(b, "biparietal_diameter"), ga >= 12 ? biparietalDiameterMm(ga) : NAN);
    row("head circumference", number(b, "head_circumference"), ga >= 12 ? headCircumferenceMm(ga) : NAN);
    row("abdominal circumference", number(b, "abdominal_circumference"), ga >= 12 ? abdominalCircumferenceMm(ga) : NAN);
    row("femur length", number(b, "femur_length"), ga >= 12 ? femurLengthMm(ga) : NAN);
    row("mean sac diameter", number(b, "mean_sac_diameter"), ga <= 14 ? meanSacDiameterMm(ga) : NAN);
    if (ga >= 14)
    {
      row("estimated fetal weight (voxel model's fetal tissues)", voxelFetalWeight(vox), fetalWeightG(ga));
    }
    h << "</table>\n";
  }

  // Position, registration, physics, fat.
  const nlohmann::json embed = readJsonReport(folder / "embed" / "embed.json");
  if (embed.is_object())
  {
    const auto& w = embed["checks"]["abdominal_wall_mm"];
    h << "<h2>The unit's position</h2>\n<table>";
    if (scene.phantom)
    {
      h << "<tr><td>presentation</td><td>" << toString(scene.phantom->presentation) << "</td></tr>"
        << "<tr><td>placenta</td><td>" << html(scene.document["unit"]["phantom"].value("placenta", "")) << "</td></tr>";
    }
    h << "<tr><td>in the pelvic region</td><td>" << num(100 * number(embed["checks"], "pelvic_region_fraction"), 0)
      << " %</td></tr><tr><td>skin to uterus, least / median (mm)</td><td>" << num(number(w, "skin_to_uterus_min"))
      << " / " << num(number(w, "skin_to_uterus_median")) << "</td></tr></table>\n";
    h << "<h2>Registration</h2>\n<table><tr><th>landmark</th><th>residual (mm)</th></tr>";
    for (const auto& r : embed["registration"]["residuals"])
    {
      h << "<tr><td>" << html(r.value("landmark", "")) << "</td><td>" << num(number(r, "residual_mm"), 3) << "</td></tr>";
    }
    h << "</table>\n";
  }
  const nlohmann::json sim = readJsonReport(folder / "simulate" / "simulate.json");
  if (sim.is_object())
  {
    const auto& d = sim["skin_to_uterine_wall_mm"];
    h << "<h2>Standing</h2>\n<table><tr><td>the unit turned</td><td>" << num(number(sim, "ufu_rotation_deg"))
      << " deg</td></tr><tr><td>converged</td><td>" << (sim.value("converged", false) ? "yes" : "no")
      << "</td></tr><tr><td>steps, CG iterations</td><td>" << sim.value("steps", 0) << ", " << sim.value("cg_iterations", 0)
      << "</td></tr><tr><td>largest displacement</td><td>" << num(number(sim, "max_displacement_mm")) << " mm</td></tr>"
      << "<tr><td>skin to uterine wall before, least / median</td><td>" << num(number(d["before"], "min")) << " / "
      << num(number(d["before"], "median")) << " mm</td></tr><tr><td>after</td><td>" << num(number(d["after"], "min"))
      << " / " << num(number(d["after"], "median")) << " mm</td></tr></table>\n";
  }
  const nlohmann::json fat = readJsonReport(folder / "fat" / "fat.json");
  if (fat.is_object())
  {
    const auto& t = fat["thickness_mm"];
    h << "<h2>Fat layer</h2>\n<table><tr><td>volume</td><td>" << num(number(fat, "fat_volume_ml"), 1)
      << " ml</td></tr><tr><td>thickness mean / max</td><td>" << num(number(t, "mean")) << " / " << num(number(t, "max"))
      << " mm</td></tr><tr><td>tetrahedra</td><td>" << fat.value("tetrahedra", 0) << "</td></tr></table>\n";
  }

  if (const nlohmann::json meshChecks = readJsonReport(folder / "check" / "checks.json"); meshChecks.is_object())
  {
    h << "<h2>Mesh checks of the model</h2>\n<p>" << html(meshChecks.value("self_intersection_test", "")) << "; "
      << html(meshChecks.value("overlap_test", "")) << "</p>\n<table><tr><th>mesh</th><th>triangles</th>"
         "<th>components</th><th>closed</th><th>manifold</th><th>crossing pairs</th><th>touching pairs</th>"
         "<th>volume (ml)</th></tr>\n";
    for (const auto& m : list(meshChecks, "meshes"))
    {
      const bool ok = m.value("passed", false);
      h << "<tr" << (ok ? "" : " class=\"fail\"") << "><td>" << html(m.value("name", "")) << "</td><td>"
        << m.value("triangles", 0) << "</td><td>" << m.value("components", 0) << "</td><td>"
        << (m.value("closed", false) ? "yes" : "no") << "</td><td>" << (m.value("manifold", false) ? "yes" : "no")
        << "</td><td>"
        << (m.value("self_intersection_checked", false)
               ? std::to_string(m.value("self_intersecting_pairs", 0) - m.value("touching_pairs", 0))
               : std::string("not checked"))
        << "</td><td>" << m.value("touching_pairs", 0) << "</td><td>" << num(number(m, "volume_ml"), 1)
        << "</td></tr>\n";
    }
    h << "</table>\n";
  }

  h << "<h2>Stages</h2>\n<table><tr><th>stage</th><th>status</th><th>seconds</th><th>what</th></tr>";
  for (const auto& s : build["stages"])
  {
    h << "<tr><td>" << html(s.value("name", "")) << "</td><td>" << html(s.value("status", "")) << "</td><td>"
      << num(number(s, "seconds", 0), 1) << "</td><td>" << html(s.value("what", "")) << "</td></tr>";
  }
  h << "</table>\n";
  // For a headless browser's test: how many pictures the page could draw.
  h << "<script>window.addEventListener('load',function(){var i=document.images,n=0;"
       "for(var k=0;k<i.length;k++){if(i[k].complete&&i[k].naturalWidth>0)n++;}"
       "document.body.setAttribute('data-pictures',n+'/'+i.length);});</script>\n</body></html>\n";
  std::ofstream out(folder / "report.html");
  out << h.str();
  if (!out)
  {
    throw IOError(folder / "report.html", "cannot be written");
  }
}

} // namespace gravida
