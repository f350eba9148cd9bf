// Builders from configs to library objects (private). Each validates and reports errors through
// the SourceMap (file:line: key: message).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>

#include "scenario/actuation_config.hpp"
#include "scenario/controller_config.hpp"
#include "scenario/reference_config.hpp"
#include "uvtrack/actuation/actuation.hpp"
#include "uvtrack/control/controller.hpp"
#include "uvtrack/model/vehicle_params.hpp"
#include "uvtrack/reference/reference.hpp"

namespace uvtrack::scenario {

DofMask ParseDofListForActuation(const std::vector<std::string>& names, const SourceMap& map, const std::string& path);

std::shared_ptr<const actuation::Actuation> BuildActuation(const ActuationConfig& c, double control_period,
                                                           const SourceMap& map, const std::string& path);

std::shared_ptr<const reference::ReferenceGenerator> BuildReference(const ReferenceConfig& c, const SourceMap& map,
                                                                    const std::string& path);

/// Context needed to build a controller: the loop facts, the nominal model (never the plant's
/// perturbed truth), and a loader for other vehicles named by a controller.
struct ControllerBuildContext {
  control::ControlContext control;
  model::VehicleParams nominal;
  std::filesystem::path base_dir;
  /// Loads a nominal model: `vehicle` (name or path; empty = the scenario's vehicle as described)
  /// with `overrides` merged in. Errors point at `path`.
  std::function<model::VehicleParams(const std::string& vehicle, const YAML::Node& overrides, const std::string& path)>
      load_nominal;
};

std::shared_ptr<const control::Controller> BuildController(const ControllerConfig& c, const ControllerBuildContext& ctx,
                                                           const SourceMap& map, const std::string& path);

// The seed-000 exponential-coordinate controllers (se3_controller_factory.cpp).
std::shared_ptr<const control::Controller> BuildSe3Pd(const Se3PdConfig& c, const control::ControlContext& ctx);
std::shared_ptr<const control::Controller> BuildSe3Mbc(const Se3MbcConfig& c, const control::ControlContext& ctx,
                                                       const model::VehicleParams& nominal, const SourceMap& map,
                                                       const std::string& path);
std::shared_ptr<const control::Controller> BuildSe3Ambc(const Se3AmbcConfig& c, const control::ControlContext& ctx,
                                                        const model::VehicleParams& nominal, const SourceMap& map,
                                                        const std::string& path);

/// Every controller type tag with a one-line description (for `uvtrack list controllers`).
std::vector<std::pair<std::string, std::string>> ControllerTypes();
/// Every trajectory type tag with a one-line description.
std::vector<std::pair<std::string, std::string>> TrajectoryTypes();

}  // namespace uvtrack::scenario
