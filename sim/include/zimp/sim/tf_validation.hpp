#pragma once
// Paper Fig. 5a: the ZMP transfer function G(s) of core/ against the simulator. The trunk is held
// fixed (welded to the world at the standing height, legs held at the standing pose by the
// standing PD, ground contacts off); a chirp force along world x acts at the end-effector; the
// "contact" ZMP is the centre of pressure of the wrench the world applies to hold the trunk (what
// the ground would carry), on the plane z = 0. Its response per newton is compared in magnitude
// with G(s) from core's reduced model (analyze_arm(...).reduced).

#include <vector>

#include "zimp/core/params.hpp"
#include "zimp/core/transfer_function.hpp"

namespace zimp::sim {

struct TfValidationOptions {
  double payload_kg = 2.5;
  ArmRegime regime = ArmRegime::CD;
  double amplitude = 5.0;      // N, chirp amplitude (small: the comparison is of a linear model)
  double f_start = 1.0;        // Hz
  double f_end = 100.0;        // Hz
  double sweep_seconds = 40.0;  // exponential sweep
  double tail_seconds = 5.0;    // zero force afterwards, so the response decays inside the window
  double timestep = 0.0005;     // s (10 samples a period at 100 Hz would be too coarse)
  int points = 60;              // log-spaced comparison frequencies from f_start to f_end
  int bands = 10;               // log bands the points are grouped into
};

struct TfBand {
  double f_low = 0.0, f_high = 0.0;  // Hz
  double sim_gain_db = 0.0;          // mean 20 log10 |ZMP/F| (m/N) over the band's points
  double model_gain_db = 0.0;        // mean 20 log10 |G| over them
  double agreement_percent = 0.0;    // mean point agreement (below) over the band
};

struct TfValidation {
  std::vector<double> frequency_hz;
  std::vector<double> sim_magnitude;    // m/N
  std::vector<double> model_magnitude;  // m/N
  std::vector<double> point_agreement;  // percent per point
  std::vector<TfBand> bands;
  // Headline: the system-identification "fit" of the Bode magnitude curve as drawn (dB over
  // log-spaced frequencies): 100 (1 - ||dB_sim - dB_G|| / ||dB_G - mean(dB_G)||).
  double match_percent = 0.0;
  double agreement_percent = 0.0;  // mean of the point agreements
  ReducedArmModel model;       // what G(s) was evaluated with
};

// Point agreement: 100 * max(0, 1 - | |H_sim| - |G| | / |G|) (relative magnitude error, clipped).
double magnitude_agreement_percent(double sim, double model);
// Fit of a curve to a reference: 100 (1 - ||y - ref|| / ||ref - mean(ref)||), may be negative.
double fit_percent(const std::vector<double>& y, const std::vector<double>& ref);

// Runs the fixed-base chirp in-process and compares. Throws std::invalid_argument /
// std::domain_error for set-ups core cannot analyse (no spring set, collapse).
TfValidation validate_transfer_function(const RobotParams& robot, const ArmParams& arm, const TfValidationOptions& options);

}  // namespace zimp::sim
