#include "scene/scene.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/error.h"

namespace tetcast {
namespace fs = std::filesystem;

namespace {

// Rejects keys of `node` not in `known`, naming the file and the offending key.
void CheckKeys(const YAML::Node& node, const std::set<std::string>& known, const std::string& file,
               const std::string& where) {
  if (!node.IsMap()) throw InputError(file, where, "must be a mapping");
  for (const auto& kv : node) {
    // A YAML key can be a list or a mapping (`? [a, b]: 1`); a scene's keys are plain names.
    if (!kv.first.IsScalar()) throw InputError(file, where, "has a key that is not a plain name");
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(file, where.empty() ? key : where + "." + key,
                       "unknown key '" + key + "' (known: " + list + ")");
    }
  }
}

template <typename T>
T As(const YAML::Node& n, const std::string& file, const std::string& where) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(file, where, "has the wrong type");
  }
}

// A number every renderer computes with: .nan and .inf are read by YAML as numbers, and would
// make a view, a colour or a range of NaNs.
double AsFinite(const YAML::Node& n, const std::string& file, const std::string& where) {
  const double v = As<double>(n, file, where);
  if (!std::isfinite(v)) throw InputError(file, where, "must be a finite number");
  return v;
}

Vec3 AsVec3(const YAML::Node& n, const std::string& file, const std::string& where) {
  if (!n.IsSequence() || n.size() != 3) throw InputError(file, where, "must be a list of 3 numbers");
  return {AsFinite(n[0], file, where), AsFinite(n[1], file, where), AsFinite(n[2], file, where)};
}

template <typename E>
E AsEnum(const YAML::Node& n, const std::vector<std::pair<std::string, E>>& values,
         const std::string& file, const std::string& where) {
  const std::string s = As<std::string>(n, file, where);
  std::string list;
  for (const auto& [name, v] : values) {
    if (name == s) return v;
    list += (list.empty() ? "" : ", ") + name;
  }
  throw InputError(file, where, "'" + s + "' is not one of: " + list);
}

TransferFunction LoadTfPoints(const YAML::Node& pts, const std::string& file, const std::string& where) {
  if (!pts.IsSequence()) throw InputError(file, where, "points must be a list of [t, r, g, b, tau]");
  std::vector<TfPoint> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const YAML::Node p = pts[i];
    const std::string w = where + "[" + std::to_string(i) + "]";
    if (!p.IsSequence() || p.size() != 5) throw InputError(file, w, "must be [t, r, g, b, tau]");
    out.push_back({As<double>(p[0], file, w),
                   {As<double>(p[1], file, w), As<double>(p[2], file, w), As<double>(p[3], file, w),
                    As<double>(p[4], file, w)}});
  }
  return TransferFunction(out, file);
}

void ApplyTransferFunction(Scene& s, const YAML::Node& n, const std::string& file) {
  if (n.IsScalar()) {
    s.tf_name = n.as<std::string>();
    s.tf = TransferFunction::Preset(s.tf_name, file);
    return;
  }
  CheckKeys(n, {"preset", "file", "points", "name"}, file, "transfer_function");
  if (n["preset"]) {
    s.tf_name = As<std::string>(n["preset"], file, "transfer_function.preset");
    s.tf = TransferFunction::Preset(s.tf_name, file);
  } else if (n["file"]) {
    // A transfer function in its own YAML file: {points: [...]}, path relative to the scene.
    const fs::path p = fs::path(file).parent_path() / As<std::string>(n["file"], file, "transfer_function.file");
    YAML::Node tfnode;
    try {
      tfnode = YAML::LoadFile(p.string());
    } catch (const YAML::Exception& e) {
      throw InputError(p.string(), "", std::string("cannot read transfer function: ") + e.what());
    }
    CheckKeys(tfnode, {"points", "name"}, p.string(), "");
    s.tf = LoadTfPoints(tfnode["points"], p.string(), "points");
    s.tf_name = p.stem().string();
  } else if (n["points"]) {
    s.tf = LoadTfPoints(n["points"], file, "transfer_function.points");
    s.tf_name = "inline";
  } else {
    throw InputError(file, "transfer_function", "needs preset, file or points");
  }
  if (n["name"]) s.tf_name = As<std::string>(n["name"], file, "transfer_function.name");
}

void ApplyCamera(Scene& s, const YAML::Node& n, const std::string& file) {
  CheckKeys(n, {"azimuth", "elevation", "direction", "up", "framing", "margin", "zoom", "projection", "center"},
            file, "camera");
  CameraSpec& c = s.camera;
  if (n["projection"] && As<std::string>(n["projection"], file, "camera.projection") != "orthographic")
    throw InputError(file, "camera.projection",
                     "only 'orthographic' is supported (the thesis and its code use orthographic views)");
  if (n["direction"] || n["up"]) {
    if (!n["direction"] || !n["up"]) throw InputError(file, "camera", "direction and up go together");
    if (n["azimuth"] || n["elevation"])
      throw InputError(file, "camera", "give either direction/up or azimuth/elevation, not both");
    c.explicit_vectors = true;
    c.direction = AsVec3(n["direction"], file, "camera.direction");
    c.up = AsVec3(n["up"], file, "camera.up");
  }
  if (n["azimuth"]) c.azimuth = AsFinite(n["azimuth"], file, "camera.azimuth"), c.explicit_vectors = false;
  if (n["elevation"]) c.elevation = AsFinite(n["elevation"], file, "camera.elevation"), c.explicit_vectors = false;
  if (n["framing"])
    c.framing = AsEnum<Framing>(n["framing"], {{"fit", Framing::kFit}, {"peer", Framing::kPeer}}, file,
                                "camera.framing");
  if (n["center"]) {
    c.center = AsVec3(n["center"], file, "camera.center");
    c.has_center = true;
  }
  if (n["margin"]) c.margin = As<double>(n["margin"], file, "camera.margin");
  if (n["zoom"]) c.zoom = AsFinite(n["zoom"], file, "camera.zoom");
  if (!(c.zoom > 0)) throw InputError(file, "camera.zoom", "must be > 0");
  if (!(c.margin >= 0 && c.margin < 10)) throw InputError(file, "camera.margin", "must be in [0, 10)");
}

void ApplyIntegrator(Scene& s, const YAML::Node& n, const std::string& file) {
  if (n.IsScalar()) {
    s.integrator.name = n.as<std::string>();
  } else {
    CheckKeys(n, {"name", "table_size", "lookup", "split_at_breakpoints"}, file, "integrator");
    if (n["name"]) s.integrator.name = As<std::string>(n["name"], file, "integrator.name");
    if (n["table_size"]) s.integrator.psi_table_size = As<int>(n["table_size"], file, "integrator.table_size");
    if (n["lookup"])
      s.integrator.psi_nearest = AsEnum<bool>(n["lookup"], {{"nearest", true}, {"bilinear", false}}, file,
                                              "integrator.lookup");
    if (n["split_at_breakpoints"])
      s.integrator.psi_split_at_breakpoints =
          As<bool>(n["split_at_breakpoints"], file, "integrator.split_at_breakpoints");
  }
  // Validate the name now, with the file in the message (building a Psi table here would be wasted).
  const auto names = IntegratorNames();
  if (std::find(names.begin(), names.end(), s.integrator.name) == names.end())
    throw InputError(file, "integrator", "unknown integrator '" + s.integrator.name + "'; known: thesis, linear, psi");
  if (s.integrator.psi_table_size < 2 || s.integrator.psi_table_size > 4096)
    throw InputError(file, "integrator.table_size", "must be in [2, 4096]");
}

void Apply(Scene& s, const YAML::Node& root, const std::string& file, const std::string& scene_dir, int depth) {
  CheckKeys(root,
            {"extends", "description", "camera", "image", "background", "transfer_function", "scalar_range",
             "length_unit", "extinction_scale", "integrator", "termination_opacity", "precision", "degenerate",
             "quantize", "threads", "work_split", "zsweep_bands", "simd", "max_steps_per_ray", "visible_face_subset"},
            file, "");
  if (root["extends"]) {
    if (depth > 8) throw InputError(file, "extends", "chain is too deep (a cycle?)");
    const std::string base = As<std::string>(root["extends"], file, "extends");
    fs::path p = fs::path(file).parent_path() / (base + ".yaml");
    if (!fs::exists(p)) p = fs::path(scene_dir) / (base + ".yaml");
    if (!fs::exists(p)) throw InputError(file, "extends", "scene '" + base + "' not found");
    YAML::Node b;
    try {
      b = YAML::LoadFile(p.string());
    } catch (const YAML::Exception& e) {
      throw InputError(p.string(), "", std::string("YAML error: ") + e.what());
    }
    Apply(s, b, p.string(), scene_dir, depth + 1);
  }
  if (root["camera"]) ApplyCamera(s, root["camera"], file);
  if (root["image"]) {
    const YAML::Node im = root["image"];
    CheckKeys(im, {"width", "height"}, file, "image");
    if (im["width"]) s.width = As<int>(im["width"], file, "image.width");
    if (im["height"]) s.height = As<int>(im["height"], file, "image.height");
    if (s.width < 1 || s.height < 1) throw InputError(file, "image", "width and height must be >= 1");
  }
  if (root["background"]) {
    const Vec3 b = AsVec3(root["background"], file, "background");
    s.background = {b.x, b.y, b.z};
  }
  if (root["transfer_function"]) ApplyTransferFunction(s, root["transfer_function"], file);
  if (root["scalar_range"]) {
    const YAML::Node r = root["scalar_range"];
    if (r.IsScalar() && r.as<std::string>() == "auto") {
      s.scalar_range.reset();
    } else {
      if (!r.IsSequence() || r.size() != 2) throw InputError(file, "scalar_range", "must be auto or [min, max]");
      s.scalar_range =
          std::array<double, 2>{AsFinite(r[0], file, "scalar_range"), AsFinite(r[1], file, "scalar_range")};
      if (!((*s.scalar_range)[1] > (*s.scalar_range)[0]))
        throw InputError(file, "scalar_range", "max must exceed min");
    }
  }
  if (root["length_unit"])
    s.length_unit = AsEnum<LengthUnit>(root["length_unit"],
                                       {{"world", LengthUnit::kWorld},
                                        {"longest_edge", LengthUnit::kLongestEdge},
                                        {"diagonal", LengthUnit::kDiagonal}},
                                       file, "length_unit");
  if (root["extinction_scale"]) {
    s.extinction_scale = As<double>(root["extinction_scale"], file, "extinction_scale");
    // Infinite would make a cell of zero extinction NaN (0 * inf) instead of clear.
    if (!(s.extinction_scale >= 0) || !std::isfinite(s.extinction_scale))
      throw InputError(file, "extinction_scale", "must be finite and >= 0");
  }
  if (root["integrator"]) ApplyIntegrator(s, root["integrator"], file);
  if (root["termination_opacity"]) {
    s.termination_opacity = As<double>(root["termination_opacity"], file, "termination_opacity");
    if (!(s.termination_opacity > 0 && s.termination_opacity <= 1))
      throw InputError(file, "termination_opacity", "must be in (0, 1]");
  }
  if (root["precision"])
    s.precision = AsEnum<Precision>(root["precision"], {{"float", Precision::kFloat}, {"double", Precision::kDouble}},
                                    file, "precision");
  if (root["degenerate"]) {
    const YAML::Node d = root["degenerate"];
    if (d.IsScalar()) {
      s.degenerate = AsEnum<DegenerateStrategy>(d,
                                                {{"default", DegenerateStrategy::kDefault},
                                                 {"none", DegenerateStrategy::kNone},
                                                 {"useset", DegenerateStrategy::kUseSet},
                                                 {"perturb", DegenerateStrategy::kPerturb}},
                                                file, "degenerate");
    } else {
      CheckKeys(d, {"strategy", "epsilon"}, file, "degenerate");
      if (d["strategy"])
        s.degenerate = AsEnum<DegenerateStrategy>(d["strategy"],
                                                  {{"default", DegenerateStrategy::kDefault},
                                                   {"none", DegenerateStrategy::kNone},
                                                   {"useset", DegenerateStrategy::kUseSet},
                                                   {"perturb", DegenerateStrategy::kPerturb}},
                                                  file, "degenerate.strategy");
      if (d["epsilon"]) {
        s.degenerate_epsilon = As<double>(d["epsilon"], file, "degenerate.epsilon");
        if (!(s.degenerate_epsilon > 0 && s.degenerate_epsilon < 0.5))
          throw InputError(file, "degenerate.epsilon", "must be in (0, 0.5) (a barycentric tolerance)");
      }
    }
  }
  if (root["quantize"])
    s.quantize = AsEnum<Quantize>(root["quantize"], {{"round", Quantize::kRound}, {"truncate", Quantize::kTruncate}},
                                  file, "quantize");
  if (root["threads"]) {
    s.threads = As<int>(root["threads"], file, "threads");
    if (s.threads < 1 || s.threads > 1024) throw InputError(file, "threads", "must be in [1, 1024]");
  }
  if (root["work_split"]) {
    const YAML::Node v = root["work_split"];
    CheckKeys(v, {"mode", "tile_size", "balance"}, file, "work_split");
    if (v["mode"])
      s.work_split = AsEnum<WorkSplit>(
          v["mode"], {{"visible-faces", WorkSplit::kVisibleFaces},
                     {"image-tiles", WorkSplit::kImageTiles},
                     {"mesh-parts", WorkSplit::kMeshParts}},
          file,
          "work_split.mode");
    if (v["balance"])
      s.work_balance = AsEnum<WorkBalance>(v["balance"], {{"static", WorkBalance::kStatic}, {"dynamic", WorkBalance::kDynamic}},
                                           file, "work_split.balance");
    if (v["tile_size"]) s.tile_size = As<int>(v["tile_size"], file, "work_split.tile_size");
    if (s.tile_size < 1 || s.tile_size > 4096) throw InputError(file, "work_split.tile_size", "must be in [1, 4096]");
  }
  if (root["zsweep_bands"]) {
    s.zsweep_bands = As<int>(root["zsweep_bands"], file, "zsweep_bands");
    if (s.zsweep_bands < 0 || s.zsweep_bands > 65536) throw InputError(file, "zsweep_bands", "must be in [0, 65536]");
  }
  if (root["simd"]) s.simd = AsEnum<bool>(root["simd"], {{"auto", true}, {"off", false}}, file, "simd");
  if (root["visible_face_subset"]) {
    const YAML::Node v = root["visible_face_subset"];
    CheckKeys(v, {"count", "max_crossings"}, file, "visible_face_subset");
    if (v["count"]) s.face_subset = As<int>(v["count"], file, "visible_face_subset.count");
    if (v["max_crossings"])
      s.subset_max_crossings = As<long>(v["max_crossings"], file, "visible_face_subset.max_crossings");
    if (s.face_subset < 0 || s.subset_max_crossings < 1)
      throw InputError(file, "visible_face_subset", "count must be >= 0 and max_crossings >= 1");
  }
  if (root["max_steps_per_ray"]) {
    s.max_steps_per_ray = As<long>(root["max_steps_per_ray"], file, "max_steps_per_ray");
    if (s.max_steps_per_ray < 0) throw InputError(file, "max_steps_per_ray", "must be >= 0");
  }
}

}  // namespace

namespace {

// "a.b.c=value" -> {a: {b: {c: value}}}, merged into `root`.
void AddOverride(YAML::Node& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", text, "expected KEY=VALUE (e.g. precision=double)");
  const std::string path = text.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw InputError("--set", text, std::string("value is not valid YAML: ") + e.what());
  }
  std::vector<std::string> keys;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    keys.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node child = chain.back()[keys[i]];
    if (!child.IsMap()) {
      child = YAML::Node(YAML::NodeType::Map);
      chain.back()[keys[i]] = child;
    }
    chain.push_back(child);
  }
  chain.back()[keys.back()] = value;
}

// The --set overrides, applied after the file as one more layer.
void ApplyOverrides(Scene& s, const std::vector<std::string>& overrides, const std::string& file,
                    const std::string& scene_dir) {
  if (overrides.empty()) return;
  YAML::Node over(YAML::NodeType::Map);
  for (const auto& o : overrides) AddOverride(over, o);
  Apply(s, over, file + " (--set)", scene_dir, 0);
}

}  // namespace

Scene LoadScene(const std::string& file_or_name, const std::string& scene_dir,
                const std::vector<std::string>& overrides) {
  fs::path p(file_or_name);
  if (!fs::exists(p) && p.extension() != ".yaml" && p.extension() != ".yml")
    p = fs::path(scene_dir) / (file_or_name + ".yaml");
  if (!fs::exists(p))
    throw InputError(file_or_name, "", "scene not found (looked for a file and for " + p.string() + ")");
  YAML::Node root;
  try {
    root = YAML::LoadFile(p.string());
  } catch (const YAML::Exception& e) {
    throw InputError(p.string(), "", std::string("YAML error: ") + e.what());
  }
  Scene s;
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  Apply(s, root, p.string(), scene_dir, 0);
  ApplyOverrides(s, overrides, p.string(), scene_dir);
  s.name = p.stem().string();
  s.source = p.string();
  return s;
}

Scene SceneFromYaml(const std::string& yaml, const std::string& name, const std::string& scene_dir,
                    const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(name, "", std::string("YAML error: ") + e.what());
  }
  Scene s;
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  const std::string dir = scene_dir.empty() ? DefaultSceneDir() : scene_dir;
  Apply(s, root, name, dir, 0);
  ApplyOverrides(s, overrides, name, dir);
  s.name = name;
  s.source = name;
  return s;
}

std::string DefaultSceneFor(const std::string& mesh_name, const std::string& scene_dir) {
  const std::string own = scene_dir + "/" + mesh_name + ".yaml";
  if (fs::exists(own)) return own;
  return scene_dir + "/default.yaml";
}

std::string DefaultSceneDir() {
  if (const char* env = std::getenv("TETCAST_SCENE_DIR"); env && *env) return env;
  std::vector<fs::path> candidates = {fs::current_path() / "configs/scenes"};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path())
      candidates.push_back(d / "configs/scenes");
  for (const auto& c : candidates)
    if (fs::is_directory(c)) return c.string();
  return "configs/scenes";
}

std::string ToString(Precision p) { return p == Precision::kFloat ? "float" : "double"; }

std::string ToString(WorkSplit w) {
  switch (w) {
    case WorkSplit::kVisibleFaces: return "visible-faces";
    case WorkSplit::kImageTiles: return "image-tiles";
    case WorkSplit::kMeshParts: return "mesh-parts";
  }
  return "visible-faces";
}
std::string ToString(WorkBalance b) { return b == WorkBalance::kStatic ? "static" : "dynamic"; }

std::string ToString(DegenerateStrategy d) {
  switch (d) {
    case DegenerateStrategy::kDefault: return "default";
    case DegenerateStrategy::kNone: return "none";
    case DegenerateStrategy::kUseSet: return "useset";
    case DegenerateStrategy::kPerturb: return "perturb";
  }
  return "?";
}

std::string ToString(LengthUnit u) {
  switch (u) {
    case LengthUnit::kWorld: return "world";
    case LengthUnit::kLongestEdge: return "longest_edge";
    case LengthUnit::kDiagonal: return "diagonal";
  }
  return "?";
}

double LengthUnitInWorld(const Scene& scene, const Mesh& mesh) {
  switch (scene.length_unit) {
    case LengthUnit::kWorld: return 1.0;
    case LengthUnit::kLongestEdge: return mesh.LongestEdge();
    case LengthUnit::kDiagonal: return Length(mesh.ComputeBounds().Extent());
  }
  return 1.0;
}

}  // namespace tetcast
