#pragma once
// G(s) of paper eq. (10): ZMP displacement per unit end-effector force for the reduced model of
// a load of mass m on an equivalent spring-damper (k, c) at height z_load:
//   G(s) = (z c s + z k + g m) / ((m s^2 + c s + k) m_tot g)

#include <complex>
#include <optional>
#include <vector>

namespace zimp {

struct ReducedArmModel {
  double load_mass = 0.0;   // kg (equivalent moving mass)
  double stiffness = 0.0;   // N/m
  double damping = 0.0;     // N s/m
  double load_height = 0.0;  // m above ground
  double total_mass = 0.0;  // robot + arm + load, kg
};

std::complex<double> zmp_transfer_function(const ReducedArmModel& model, std::complex<double> s);

struct BodeResponse {
  std::vector<double> frequency_hz;
  std::vector<double> magnitude;  // m/N
  std::vector<double> phase_deg;
  std::optional<double> peak_hz;  // resonant peak above the low-frequency gain, if any
  double peak_gain_db = 0.0;      // its height above the low-frequency gain (0 with no peak)
};

// A peak counts when an interior local maximum rises this far above the lowest frequency's gain.
inline constexpr double kResonantPeakMinDb = 0.1;

// Log-spaced from f_min to f_max, `points` samples.
std::vector<double> log_space(double f_min, double f_max, int points);
BodeResponse bode(const ReducedArmModel& model, const std::vector<double>& frequency_hz);

}  // namespace zimp
