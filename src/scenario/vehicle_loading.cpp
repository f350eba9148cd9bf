// Vehicle and actuation files (vehicle_loading.hpp) and the public LoadVehicle/ListVehicles.
#include "scenario/vehicle_loading.hpp"

#include <algorithm>
#include <cstdlib>

#include "scenario/factories.hpp"
#include "uvtrack/common/text_file.hpp"
#include "uvtrack/scenario/scenario.hpp"

#ifndef UVTRACK_SOURCE_DATA_DIR
#define UVTRACK_SOURCE_DATA_DIR ""
#endif
#ifndef UVTRACK_INSTALL_DATA_DIR
#define UVTRACK_INSTALL_DATA_DIR ""
#endif

namespace uvtrack::scenario {

namespace fs = std::filesystem;

std::vector<fs::path> DataSearchPath() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("UVTRACK_DATA_DIR"); env && *env) dirs.emplace_back(env);
  if (std::string(UVTRACK_SOURCE_DATA_DIR).size() > 0) dirs.emplace_back(UVTRACK_SOURCE_DATA_DIR);
  if (std::string(UVTRACK_INSTALL_DATA_DIR).size() > 0) dirs.emplace_back(UVTRACK_INSTALL_DATA_DIR);
  return dirs;
}

std::vector<std::string> ListVehicles() {
  std::vector<std::string> names;
  for (const auto& d : DataSearchPath()) {
    const fs::path vd = d / "vehicles";
    std::error_code ec;
    if (!fs::is_directory(vd, ec)) continue;
    for (const auto& e : fs::directory_iterator(vd)) {
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
    }
    if (!names.empty()) break;  // the first directory that has vehicles wins
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool LooksLikePath(const std::string& s) {
  return s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".yaml");
}

namespace {

/// A device (/dev/zero), FIFO or folder named as an input file is refused here, where the message
/// is located at the key that names it (ReadTextFile refuses it too, later and without a location).
void RequireRegularFile(const fs::path& p, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    throw Error("'" + p.string() + "' is not a regular file (a folder, device or FIFO); give a " + what + " on disk");
  }
}

/// fs::exists, with a failed look-up (a name too long for the file system, a folder without
/// search permission, a symbolic link loop) reported as uvtrack::Error instead of
/// std::filesystem::filesystem_error. `what` names the file ("vehicle file").
bool PathExists(const fs::path& p, const std::string& what) {
  std::error_code ec;
  const bool found = fs::exists(p, ec);
  if (ec) throw Error(what + " '" + p.string() + "' cannot be looked up: " + ec.message());
  return found;
}

}  // namespace

fs::path ResolveVehicleFile(const std::string& name_or_path, const fs::path& base_dir) {
  if (LooksLikePath(name_or_path)) {
    fs::path p(name_or_path);
    if (p.is_relative()) p = base_dir / p;
    if (!PathExists(p, "vehicle file")) throw Error("vehicle file '" + p.string() + "' does not exist");
    RequireRegularFile(p, "vehicle file");
    return p;
  }
  for (const auto& d : DataSearchPath()) {
    const fs::path p = d / "vehicles" / (name_or_path + ".yaml");
    if (PathExists(p, "vehicle file")) return p;
  }
  std::string known;
  for (const auto& n : ListVehicles()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown vehicle '" + name_or_path + "'; shipped vehicles: " + (known.empty() ? "(none found)" : known) +
              " (or give a path to a vehicle file)");
}

ParsedVehicle ParseVehicleNode(const YAML::Node& node, const FileAttribution& files, SourceMap* map,
                               const std::string& root, double control_period, const std::string& expected_name) {
  ParsedVehicle pv;
  YamlReader reader(YAML::Node(), "", &files, map);
  if (!node.IsMap()) reader.Fail(node, root, "a vehicle must be a mapping (see docs/vehicle_format.md)");
  reader.Read(node, root, &pv.config);
  if (!expected_name.empty() && pv.config.name != expected_name) {
    map->Fail(root.empty() ? "name" : root + ".name",
              "name '" + pv.config.name + "' does not match the file name '" + expected_name + "'");
  }
  for (const auto& [key, src] : pv.config.provenance) {
    if (src.empty()) map->Fail((root.empty() ? "" : root + ".") + "provenance." + key, "empty source");
  }
  pv.params = ToVehicleParams(pv.config, *map, root);
  if (pv.config.actuation) {
    pv.default_actuation =
        BuildActuation(*pv.config.actuation, control_period, *map, root.empty() ? "actuation" : root + ".actuation");
  }
  return pv;
}

/// Resolves `actuation_file`: a path (relative to the scenario folder) or a name looked up as
/// <data>/vehicles/actuation/NAME.yaml.
fs::path ResolveActuationFile(const std::string& name_or_path, const fs::path& base_dir) {
  if (LooksLikePath(name_or_path)) {
    fs::path p(name_or_path);
    if (p.is_relative()) p = base_dir / p;
    if (!PathExists(p, "actuation file")) throw Error("actuation file '" + p.string() + "' does not exist");
    RequireRegularFile(p, "actuation file");
    return p;
  }
  std::string known;
  for (const auto& d : DataSearchPath()) {
    const fs::path p = d / "vehicles" / "actuation" / (name_or_path + ".yaml");
    if (PathExists(p, "actuation file")) return p;
    std::error_code ec;
    const fs::path dir = d / "vehicles" / "actuation";
    if (known.empty() && fs::is_directory(dir, ec)) {
      std::vector<std::string> names;
      for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
      }
      std::sort(names.begin(), names.end());
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    }
  }
  throw Error("unknown actuation file '" + name_or_path + "'; shipped actuation files (vehicles/actuation/): " +
              (known.empty() ? "(none found)" : known) + " (or give a path to a file)");
}


VehicleInfo LoadVehicle(const std::string& name_or_path) {
  const fs::path file = ResolveVehicleFile(name_or_path, fs::current_path());
  return LoadVehicleFromText(ReadTextFile(file, "YAML file"), file.string(), file.stem().string());
}

VehicleInfo LoadVehicleFromText(const std::string& yaml_text, const std::string& file_label,
                                const std::string& expected_name) {
  const YAML::Node node = ParseYaml(yaml_text, file_label);
  FileAttribution files{file_label, "", {}};
  SourceMap map;
  // The control period only matters for a rate-limited default actuation; 0.01 s stands in for display.
  ParsedVehicle pv = ParseVehicleNode(node, files, &map, "", 0.01, expected_name);
  VehicleInfo info;
  info.name = pv.config.name;
  info.file = file_label;
  info.description = pv.config.description;
  info.params = pv.params;
  info.sources = pv.config.sources;
  for (const auto& [k, v] : pv.config.provenance) info.provenance.push_back({k, v});
  info.missing_provenance = MissingProvenance(pv.config);
  info.default_actuation = pv.default_actuation;
  info.resolved_yaml = EmitYaml(YamlWriter::ToNode(pv.config));
  return info;
}

void MergeVehicleOverrides(VehicleSource* source, const YAML::Node& overrides, const std::string& scenario_label,
                           const std::string& display_prefix) {
  std::vector<std::string> paths;
  DeepMerge(&source->node, overrides, "", &paths);
  for (const auto& p : paths) {
    source->files.prefix_file[source->root.empty() ? p : source->root + "." + p] = {
        scenario_label, source->root.empty() ? display_prefix : std::string()};
  }
}

ParsedVehicle ParseVehicleSource(const VehicleSource& source, double control_period) {
  SourceMap vmap;
  vmap.Record("", {source.label(), 1, 1, ""});
  return ParseVehicleNode(source.node, source.files, &vmap, source.root, control_period, source.expected_name);
}

}  // namespace uvtrack::scenario
