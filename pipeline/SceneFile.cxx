#include "SceneFile.h"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace gravida
{
namespace fs = std::filesystem;

SceneError::SceneError(const fs::path& file, const std::string& key, const std::string& problem)
  : std::invalid_argument(file.string() + ": " + (key.empty() ? "" : key + ": ") + problem)
  , Key(key)
{
}

namespace
{
std::string typeName(const nlohmann::json& v)
{
  switch (v.type())
  {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::array:
      return "a list";
    case nlohmann::json::value_t::object:
      return "an object";
    default:
      return "a number";
  }
}

std::string show(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

/// One object of the scene, read key by key: each value is checked, recorded (with its default)
/// in the normalised document, and at the end any key not read is an error naming the known ones.
class Section
{
public:
  Section(const nlohmann::json* object, std::string path, const fs::path& file, nlohmann::json& out)
    : Object(object)
    , Path(std::move(path))
    , File(file)
    , Out(out)
  {
    if (Object && !Object->is_null() && !Object->is_object())
    {
      fail("", "must be an object, not " + typeName(*Object));
    }
    if (!Out.is_object())
    {
      Out = nlohmann::json::object();
    }
  }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const
  {
    throw SceneError(File, key.empty() ? Path : join(key), problem);
  }
  std::string join(const std::string& key) const { return Path.empty() ? key : Path + "." + key; }

  const nlohmann::json* get(const std::string& key)
  {
    Known.insert(key);
    if (!Object || Object->is_null())
    {
      return nullptr;
    }
    const auto it = Object->find(key);
    return it == Object->end() ? nullptr : &*it;
  }
  bool has(const std::string& key)
  {
    const nlohmann::json* v = get(key);
    return v && !v->is_null();
  }

  double number(const std::string& key, double fallback, double lo, double hi, bool loOpen = false,
    bool hiOpen = false)
  {
    const nlohmann::json* v = get(key);
    double x = fallback;
    if (v && !v->is_null())
    {
      if (!v->is_number())
      {
        fail(key, "must be a number, not " + typeName(*v));
      }
      x = v->get<double>();
    }
    if (!std::isfinite(x) || (loOpen ? x <= lo : x < lo) || (hiOpen ? x >= hi : x > hi))
    {
      fail(key, show(x) + " is outside " + (loOpen ? "(" : "[") + show(lo) + ", " + show(hi) +
                  (hiOpen ? ")" : "]"));
    }
    Out[key] = x;
    return x;
  }
  std::optional<double> optionalNumber(const std::string& key, double lo, double hi)
  {
    if (!has(key))
    {
      Out[key] = nullptr;
      return std::nullopt;
    }
    return number(key, 0, lo, hi);
  }
  int integer(const std::string& key, int fallback, int lo, int hi)
  {
    const double x = number(key, fallback, lo, hi);
    if (x != std::floor(x))
    {
      fail(key, "must be a whole number, not " + show(x));
    }
    Out[key] = int(x);
    return int(x);
  }
  bool flag(const std::string& key, bool fallback)
  {
    const nlohmann::json* v = get(key);
    bool b = fallback;
    if (v && !v->is_null())
    {
      if (!v->is_boolean())
      {
        fail(key, "must be true or false, not " + typeName(*v));
      }
      b = v->get<bool>();
    }
    Out[key] = b;
    return b;
  }
  std::string text(const std::string& key, const std::string& fallback)
  {
    const nlohmann::json* v = get(key);
    std::string s = fallback;
    if (v && !v->is_null())
    {
      if (!v->is_string())
      {
        fail(key, "must be a string, not " + typeName(*v));
      }
      s = v->get<std::string>();
    }
    Out[key] = s;
    return s;
  }
  std::string choice(const std::string& key, const std::string& fallback,
    const std::vector<std::string>& options)
  {
    const std::string s = text(key, fallback);
    if (std::find(options.begin(), options.end(), s) == options.end())
    {
      std::string list;
      for (const auto& o : options)
      {
        list += (list.empty() ? "" : ", ") + o;
      }
      fail(key, "'" + s + "' is not one of " + list);
    }
    return s;
  }
  /// A file, relative to the scene's folder; it must exist. The document keeps it as written.
  fs::path file(const std::string& key, bool required)
  {
    const nlohmann::json* v = get(key);
    if (!v || v->is_null())
    {
      if (required)
      {
        fail(key, "is required (a file, relative to the scene file)");
      }
      Out[key] = nullptr;
      return {};
    }
    if (!v->is_string() || v->get<std::string>().empty())
    {
      fail(key, "must be a file name, not " + typeName(*v));
    }
    Out[key] = *v;
    return resolve(key, v->get<std::string>());
  }
  fs::path resolve(const std::string& key, const std::string& name) const
  {
    fs::path p = name;
    if (p.is_relative())
    {
      p = File.parent_path() / p;
    }
    p = fs::absolute(p).lexically_normal();
    std::error_code ec;
    if (!fs::exists(p, ec))
    {
      fail(key, "'" + name + "' does not exist (looked for " + p.string() + ")");
    }
    return p;
  }
  /// A sub-object; `present` tells whether the scene has it (null or absent: no).
  Section section(const std::string& key)
  {
    const nlohmann::json* v = get(key);
    Out[key] = nlohmann::json::object();
    return Section(v, join(key), File, Out[key]);
  }
  nlohmann::json& out() { return Out; }
  const nlohmann::json* object() const { return Object; }

  void finish() const
  {
    if (!Object || Object->is_null())
    {
      return;
    }
    for (const auto& [key, value] : Object->items())
    {
      if (!Known.count(key))
      {
        std::string list;
        for (const auto& k : Known)
        {
          list += (list.empty() ? "" : ", ") + k;
        }
        fail(key, "is not a key of " + (Path.empty() ? std::string("a scene") : Path) +
                    " (known: " + list + ")");
      }
    }
  }

private:
  const nlohmann::json* Object;
  std::string Path;
  const fs::path& File;
  nlohmann::json& Out;
  std::set<std::string> Known;
};

void readMaterial(Section s, ElasticMaterial& m, double young, double poisson)
{
  m.youngModulus = s.number("young_kpa", young, 0, 1e6, true);
  m.poissonRatio = s.number("poisson", poisson, 0, 0.5, false, true);
  s.finish();
}
} // namespace

void rebaseScenePaths(nlohmann::json& document, const fs::path& from, const fs::path& to)
{
  auto rebase = [&](nlohmann::json* v, std::initializer_list<const char*> keep)
  {
    if (!v || !v->is_string())
    {
      return;
    }
    const std::string s = v->get<std::string>();
    for (const char* k : keep)
    {
      if (s == k)
      {
        return;
      }
    }
    fs::path p = s;
    if (p.is_relative())
    {
      p = fs::absolute(from / p).lexically_normal();
    }
    *v = (to.empty() ? p : p.lexically_relative(fs::absolute(to).lexically_normal())).generic_string();
  };
  auto at = [&](std::initializer_list<const char*> keys) -> nlohmann::json*
  {
    nlohmann::json* node = &document;
    for (const char* k : keys)
    {
      if (!node->is_object() || !node->contains(k))
      {
        return nullptr;
      }
      node = &(*node)[k];
    }
    return node;
  };
  for (const char* k : { "labels", "label_table", "landmarks", "image" })
  {
    rebase(at({ "unit", "segmentation", k }), {});
  }
  rebase(at({ "body", "mesh" }), { "builtin" });
  rebase(at({ "body", "landmarks" }), {});
  rebase(at({ "fat", "strokes" }), {});
  rebase(at({ "fat", "no_fat" }), { "default", "none" });
}

void applySceneSetting(nlohmann::json& document, const std::string& setting, const fs::path& file)
{
  const auto eq = setting.find('=');
  if (eq == std::string::npos || eq == 0)
  {
    throw SceneError(file, "", "'" + setting + "' is not KEY=VALUE (a dotted key of the scene)");
  }
  const std::string key = setting.substr(0, eq), text = setting.substr(eq + 1);
  nlohmann::json value = nlohmann::json::parse(text, nullptr, false);
  if (value.is_discarded())
  {
    value = text; // not JSON: a string
  }
  nlohmann::json* node = &document;
  std::string done;
  std::istringstream parts(key);
  std::vector<std::string> names;
  for (std::string part; std::getline(parts, part, '.');)
  {
    if (part.empty())
    {
      throw SceneError(file, key, "has an empty part");
    }
    names.push_back(part);
  }
  for (std::size_t i = 0; i + 1 < names.size(); ++i)
  {
    done += (done.empty() ? "" : ".") + names[i];
    if (node->is_null())
    {
      *node = nlohmann::json::object();
    }
    if (!node->is_object())
    {
      throw SceneError(file, key, done + " is not an object");
    }
    nlohmann::json& next = (*node)[names[i]];
    if (next.is_null())
    {
      next = nlohmann::json::object(); // "--set fat.strokes=s.json" on a scene without fat
    }
    node = &next;
  }
  if (!node->is_object())
  {
    throw SceneError(file, key, (done.empty() ? std::string("the scene") : done) + " is not an object");
  }
  (*node)[names.back()] = value;
}

SceneDescription parseScene(const nlohmann::json& document, const fs::path& fileIn)
{
  const fs::path file = fs::absolute(fileIn).lexically_normal();
  if (!document.is_object())
  {
    throw SceneError(file, "", "a scene is a JSON object, not " + typeName(document));
  }
  SceneDescription d;
  d.file = file;
  nlohmann::json out = nlohmann::json::object();
  Section top(&document, "", file, out);

  const nlohmann::json* version = top.get("gravida_scene");
  if (!version)
  {
    top.fail("gravida_scene", "is missing (the format version: 1)");
  }
  if (!version->is_number_integer() || version->get<int>() < 1)
  {
    top.fail("gravida_scene", "must be the format version, a whole number (1)");
  }
  if (version->get<int>() > SceneFormatVersion)
  {
    top.fail("gravida_scene", "version " + std::to_string(version->get<int>()) +
                                " is newer than this program reads (" +
                                std::to_string(SceneFormatVersion) + "): update Gravida");
  }
  out["gravida_scene"] = SceneFormatVersion;
  d.name = top.text("name", file.stem().string());

  // The unit.
  {
    Section unit = top.section("unit");
    if (!unit.object())
    {
      unit.fail("", "is required: a phantom {...} or a segmentation {...}");
    }
    const bool phantom = unit.has("phantom"), segmentation = unit.has("segmentation");
    if (phantom == segmentation)
    {
      unit.fail("", phantom ? "has both a phantom and a segmentation: give one"
                            : "needs a phantom {...} or a segmentation {...}");
    }
    if (phantom)
    {
      Section p = unit.section("phantom");
      PhantomParameters pp;
      if (!p.has("ga_weeks"))
      {
        p.fail("ga_weeks", "is required (gestational age, weeks of amenorrhea, 8-40)");
      }
      pp.gestationalAgeWeeks = p.number("ga_weeks", 0, 8, 40);
      pp.modality = p.choice("modality", "mri", { "mri", "us" }) == "us" ? Modality::Ultrasound
                                                                         : Modality::MRI;
      const std::string pres =
        p.choice("presentation", "cephalic", { "cephalic", "breech", "transverse" });
      pp.presentation = pres == "breech" ? Presentation::Breech
        : pres == "transverse"           ? Presentation::Transverse
                                         : Presentation::Cephalic;
      const std::string site = p.choice("placenta", "anterior", { "anterior", "posterior", "fundal" });
      pp.placenta = site == "posterior" ? PlacentaSite::Posterior
        : site == "fundal"              ? PlacentaSite::Fundal
                                        : PlacentaSite::Anterior;
      pp.seed = unsigned(p.integer("seed", 1, 0, 1 << 30));
      p.finish();
      d.phantom = pp;
    }
    else
    {
      Section s = unit.section("segmentation");
      SceneSegmentation seg;
      seg.labels = s.file("labels", true);
      if (const fs::path t = s.file("label_table", false); !t.empty())
      {
        seg.labelTable = t;
      }
      seg.landmarks = s.file("landmarks", true);
      if (const fs::path i = s.file("image", false); !i.empty())
      {
        seg.image = i;
      }
      s.finish();
      d.segmentation = seg;
    }
    unit.finish();
  }

  // The reconstruction.
  {
    Section r = top.section("reconstruction");
    d.reconstructionMethod = r.choice(
      "method", "mls", { "truth", "mls", "poisson", "mc", "slicer" });
    if (d.reconstructionMethod == "truth" && !d.phantom)
    {
      r.fail("method", "'truth' (the exact surfaces) needs a phantom unit");
    }
    if (d.reconstructionMethod != "truth")
    {
      d.reconstruction.method = reconstructionMethod(d.reconstructionMethod);
    }
    d.reconstruction.fit = mlsFit(r.choice("fit", "sphere", { "sphere", "plane" }));
    d.reconstruction.support = r.number("support_mm", 0, 0, 100);
    d.reconstruction.resolution = r.number("resolution_mm", 0, 0, 20);
    d.reconstruction.neighbours = r.integer("k", 0, 0, 1000);
    d.reconstruction.holeThreshold = r.number("hole_threshold_mm", 0, 0, 1e9);
    d.reconstruction.adaptiveSupport = r.flag("adaptive_support", false);
    r.finish();
  }

  // The body.
  {
    Section b = top.section("body");
    const std::string mesh = b.text("mesh", "builtin");
    if (mesh == "builtin")
    {
      d.body = "builtin";
      const double stature = b.number("stature_mm", 1670, 1000, 2000);
      const double bmi = b.number("bmi", 22, 15, 45);
      d.bodyParameters = BodyParameters::forStature(stature, bmi);
      b.out()["landmarks"] = nullptr;
      b.get("landmarks");
      if (b.has("landmarks"))
      {
        b.fail("landmarks", "is for a body mesh (the built-in body has its own)");
      }
    }
    else
    {
      d.body = b.resolve("mesh", mesh).string();
      d.bodyLandmarks = b.file("landmarks", true);
      b.get("stature_mm");
      b.get("bmi");
      if (b.has("stature_mm") || b.has("bmi"))
      {
        b.fail(b.has("stature_mm") ? "stature_mm" : "bmi", "is for the built-in body, not a mesh");
      }
    }
    d.bodySpacing = b.number("spacing_mm", 4, 0.5, 20);
    b.finish();
  }

  // The embedding.
  {
    Section e = top.section("embedding");
    d.similarity = e.flag("similarity", false);
    const std::string deform = e.choice("deform", "auto", { "auto", "always", "never" });
    d.deform = deform == "always" ? HostingMode::Always
      : deform == "never"         ? HostingMode::Never
                                  : HostingMode::Auto;
    d.wall = e.number("wall_mm", 15, 5, 60);
    d.inclination = e.optionalNumber("inclination_deg", -60, 80);
    e.finish();
  }

  // The posture and the materials.
  {
    Section p = top.section("posture");
    d.posture.posture =
      p.choice("name", "supine", { "supine", "standing" }) == "standing" ? Posture::Standing
                                                                        : Posture::Supine;
    d.posture.angleDegrees = p.number("angle_deg", 35, 0, 90);
    d.posture.keepClearOfSkeleton = p.flag("keep_clear_of_skeleton", true);
    d.posture.cellSize = p.number("cell_mm", 20, 5, 100);
    p.finish();
  }
  FatLayerOptions fatOptions;
  {
    Section m = top.section("materials");
    readMaterial(m.section("trunk"), d.posture.material, 20, 0.45);
    readMaterial(m.section("fat"), fatOptions.settling.material, fatOptions.settling.material.youngModulus,
      fatOptions.settling.material.poissonRatio);
    m.finish();
  }

  // The fat layer (absent or null: none).
  if (top.has("fat"))
  {
    Section f = top.section("fat");
    SceneFat fat;
    fat.strokes = f.file("strokes", true);
    const std::string noFat = f.text("no_fat", "default");
    fat.noFat = noFat == "default" || noFat == "none" ? noFat : f.resolve("no_fat", noFat).string();
    fat.drawnOn = f.choice("drawn_on", d.body == "builtin" ? "rest" : "model", { "rest", "model" });
    if (fat.drawnOn == "rest" && d.body != "builtin")
    {
      f.fail("drawn_on", "'rest' (the built-in body at rest) needs the built-in body");
    }
    fat.options = fatOptions;
    fat.options.settle = f.flag("settle", true);
    fat.options.volume.maxVolume = f.number("max_tet_volume_mm3", 0, 0, 1e9);
    fat.options.volume.radiusEdgeRatio =
      f.number("radius_edge", fat.options.volume.radiusEdgeRatio, 1, 100, true);
    f.finish();
    d.fat = fat;
  }
  else
  {
    top.get("fat");
    out["fat"] = nullptr;
  }

  // The voxel model (null: none; absent: the defaults).
  const nlohmann::json* voxels = top.get("voxels");
  if (voxels && voxels->is_null())
  {
    out["voxels"] = nullptr;
  }
  else
  {
    Section v = top.section("voxels");
    SceneVoxels vx;
    vx.spacing = v.number("spacing_mm", 2, 0.1, 20);
    if (const nlohmann::json* f = v.get("formats"); f && !f->is_null())
    {
      if (!f->is_array() || f->empty())
      {
        v.fail("formats", "must be a list of nifti, mha, gprmax");
      }
      vx.formats.clear();
      for (const auto& x : *f)
      {
        if (!x.is_string() || (x != "nifti" && x != "mha" && x != "gprmax"))
        {
          v.fail("formats", x.dump() + " is not one of nifti, mha, gprmax");
        }
        vx.formats.push_back(x.get<std::string>());
      }
    }
    v.out()["formats"] = vx.formats;
    vx.debye = v.choice("dispersion", "none", { "none", "debye" }) == "debye";
    vx.checkSelfIntersections = v.flag("self_intersection_check", true);
    v.finish();
    d.voxels = vx;
  }

  if (const nlohmann::json* f = top.get("frequencies_hz"); f && !f->is_null())
  {
    const nlohmann::json list = f->is_array() ? *f : nlohmann::json::array({ *f });
    if (list.empty())
    {
      top.fail("frequencies_hz", "must hold at least one frequency");
    }
    d.frequencies.clear();
    for (const auto& x : list)
    {
      if (!x.is_number() || !(x.get<double>() >= 10 && x.get<double>() <= 10e9))
      {
        top.fail("frequencies_hz", x.dump() + " is not a frequency in 10 Hz - 10 GHz");
      }
      d.frequencies.push_back(x.get<double>());
    }
  }
  out["frequencies_hz"] = d.frequencies;

  {
    Section o = top.section("outputs");
    d.pictures = o.flag("pictures", true);
    d.checks = o.flag("checks", true);
    o.finish();
  }
  top.finish();
  d.document = std::move(out);
  return d;
}

SceneDescription readScene(const fs::path& file, const std::vector<std::string>& settings)
{
  std::ifstream in(file);
  if (!in)
  {
    std::error_code ec;
    throw SceneError(file, "", fs::exists(file, ec) ? "cannot be read" : "does not exist");
  }
  nlohmann::json doc;
  try
  {
    doc = nlohmann::json::parse(in);
  }
  catch (const nlohmann::json::parse_error& e)
  {
    std::string what = e.what();
    const auto p = what.find("parse error");
    throw SceneError(file, "", "is not JSON (" + (p == std::string::npos ? what : what.substr(p)) + ")");
  }
  for (const auto& s : settings)
  {
    applySceneSetting(doc, s, file);
  }
  return parseScene(doc, file);
}

} // namespace gravida
