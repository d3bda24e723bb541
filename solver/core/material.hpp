// SPDX-License-Identifier: MIT
// Micro-parameters, named as in thesis Table 4.3 (physics.md section 3).
#pragma once

namespace bpm {

/// Linear contact micro-parameters: k_n = 4 R E_c per ball (thesis eq 3.12).
struct ContactParams {
  double density = 0.0;  ///< grain density rho_p [kg/m^3]
  double Ec = 0.0;       ///< contact micro-modulus E_c [Pa]
  double kn_ks = 1.0;    ///< contact stiffness ratio k_n/k_s [-]
  double mu = 0.0;       ///< ball friction coefficient [-]
};

/// Parallel-bond micro-parameters (Potyondy & Cundall 2004; thesis eq 3.13).
struct BondParams {
  double lambda = 1.0;        ///< bond radius multiplier: R_bar = lambda min(RA, RB) [-]
  double Ec = 0.0;            ///< bond micro-modulus E_c_bar: k_n_bar = E_c_bar/(RA+RB) [Pa]
  double kn_ks = 1.0;         ///< bond stiffness ratio [-]
  double sigma_c_mean = 0.0;  ///< tensile strength mean [Pa]
  double sigma_c_sd = 0.0;    ///< tensile strength standard deviation [Pa]
  double tau_c_mean = 0.0;    ///< shear strength mean [Pa]
  double tau_c_sd = 0.0;      ///< shear strength standard deviation [Pa]
  double moment_factor = 1.0; ///< beta_bar, moment contribution to the peak stresses [-]
};

/// Thesis Table 4.3, the sandstone's micro-parameters: what the bench and the tests load.
inline constexpr ContactParams kTable43Contact{3400.0, 37.9e9, 1.9, 0.6};
inline constexpr BondParams kTable43Bond{1.0, 38.9e9, 1.9, 156e6, 35e6, 156e6, 35e6, 1.0};

}  // namespace bpm
