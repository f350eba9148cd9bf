// Actuator metrics: pure functions of a run log that say how much of a controller's command the
// actuation could not deliver and how long its actuators sat at their limits. Rules as in
// metrics.hpp (TimeWindow closed, no interpolation; trapezoidal integrals for time averages of
// continuous signals; misuse throws uvtrack::Error: a missing column, an empty window, t_from >=
// t_to, a non-monotone time column, a window too short for a time average). Used by the study
// remus100-real-actuators (docs/studies/remus100-real-actuators.md, which defines each measure).
//
// Held signals. The controller's command tau_cmd.*, the allocation residual act.residual_* and
// the `saturated` flag are set at a controller sample and held until the next one; fractions of
// time and the masked sums below weight sample k by the interval that follows it, t_{k+1} - t_k
// (the zero-order-hold rule of SaturatedFraction), so the last sample of the window has no weight.
#pragma once

#include <string>
#include <string_view>

#include "uvtrack/metrics/metrics.hpp"
#include "uvtrack/sim/log.hpp"

namespace uvtrack::metrics {

/// The allocation-residual column of DOF `dof` (0..5) as a speed-dependent allocation logs it:
/// "act.residual_surge" ... "act.residual_yaw" (docs/actuation.md §3.13.3). Throws for dof
/// outside 0..5.
std::string ResidualColumn(int dof);

/// Time RMS of a column over the window, sqrt( (1/T) ∫ x² dt ) (trapezoidal); with a single
/// sample in the window, |x| of that sample. NaN when a sample in the window is NaN.
double ColumnRms(const sim::Log& log, std::string_view column, const TimeWindow& window = {});

/// Time RMS of the command shortfall tau_cmd.<dof> - tau.<dof> over the window (trapezoidal):
/// what the actuation did not apply of the held command. For a direct generalized force this is
/// exactly what its limits and its unactuated DOFs removed; for an actuation with dynamics it also
/// holds the lag. Columns tau_cmd.X..N and tau.X..N (TauColumn).
double CommandShortfallRms(const sim::Log& log, int dof, const TimeWindow& window = {});

/// Fraction of the window's time during which |x| >= (1 - band) * limit, with the zero-order-hold
/// weights above: Σ_{k<e-1} 1[|x_k| >= (1 - band) limit] (t_{k+1} - t_k) / (t_e - t_b). E.g. a fin
/// "at its limit" (column act.<fin>.angle_deg, limit its max angle in degrees, band 0.01) or a
/// propeller at its speed limit. Throws when limit is not a positive finite number or band is
/// outside [0, 1). A NaN sample counts as not at the limit.
double FractionAtLimit(const sim::Log& log, std::string_view column, double limit, double band = 0.01,
                       const TimeWindow& window = {});

/// The allocation round trip on the samples where the actuation did not saturate: with
/// w_k = (t_{k+1} - t_k) [saturated_k = 0] over the window (zero-order hold),
///   command_rms  = sqrt( Σ w_k c_k² / Σ w_k ),  c = tau_cmd.<dof>
///   residual_rms = sqrt( Σ w_k r_k² / Σ w_k ),  r = `residual_column` (default ResidualColumn(dof))
///   ratio        = residual_rms / command_rms  (NaN when command_rms = 0 or no unsaturated time)
/// and unsaturated_fraction = Σ w_k / (t_e - t_b). Columns t, saturated, tau_cmd.<dof>, residual.
struct UnsaturatedResidual {
  double command_rms = 0.0;
  double residual_rms = 0.0;
  double ratio = 0.0;
  double unsaturated_fraction = 0.0;
};
UnsaturatedResidual UnsaturatedResidualRatio(const sim::Log& log, int dof, const TimeWindow& window = {},
                                             std::string_view residual_column = {});

}  // namespace uvtrack::metrics
