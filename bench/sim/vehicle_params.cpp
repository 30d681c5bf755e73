#include "bench/sim/vehicle_params.hpp"

#include <cmath>

#include "scenes/check.hpp"

namespace rappids {

void VehicleParams::validate() const {
  using namespace check;
  positive("VehicleParams.mass_kg", mass_kg);
  positive("VehicleParams.motor_diagonal_m", motor_diagonal_m);
  positive("VehicleParams.prop_diameter_m", prop_diameter_m);
  non_negative("VehicleParams.motor_mass_kg", motor_mass_kg);
  if (!(kMotorCount * motor_mass_kg < mass_kg))
    fail("VehicleParams.motor_mass_kg", "times 4 must be < mass_kg", motor_mass_kg);
  positive("VehicleParams.body_size_m.x", body_size_m.x());
  positive("VehicleParams.body_size_m.y", body_size_m.y());
  positive("VehicleParams.body_size_m.z", body_size_m.z());
  positive("VehicleParams.gravity_m_s2", gravity_m_s2);
  non_negative("VehicleParams.air_density_kg_m3", air_density_kg_m3);
  non_negative("VehicleParams.drag_coefficient", drag_coefficient);
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    non_negative(std::string("VehicleParams.drag_area_m2.") + axes[i], drag_area_m2[i]);
    non_negative(std::string("VehicleParams.linear_drag_N_s_m.") + axes[i], linear_drag_N_s_m[i]);
  }
}

double VehicleParams::disk_area_m2() const {
  return 0.25 * M_PI * prop_diameter_m * prop_diameter_m;
}

Eigen::Matrix3d VehicleParams::inertia_B() const {
  const double L = motor_diagonal_m / (2.0 * std::sqrt(2.0));
  const double mm = motor_mass_kg;
  const double mb = mass_kg - kMotorCount * mm;
  const double sx = body_size_m.x(), sy = body_size_m.y(), sz = body_size_m.z();
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  J(0, 0) = 4.0 * mm * L * L + mb * (sy * sy + sz * sz) / 12.0;
  J(1, 1) = 4.0 * mm * L * L + mb * (sx * sx + sz * sz) / 12.0;
  J(2, 2) = 4.0 * mm * 2.0 * L * L + mb * (sx * sx + sy * sy) / 12.0;
  return J;
}

Eigen::Vector3d VehicleParams::quadratic_drag_N_s2_m2() const {
  return 0.5 * air_density_kg_m3 * drag_coefficient * drag_area_m2;
}

std::array<MotorMount, kMotorCount> VehicleParams::motor_layout() const {
  const double L = motor_diagonal_m / (2.0 * std::sqrt(2.0));
  return {{{Eigen::Vector3d(L, -L, 0.0), -1.0},
           {Eigen::Vector3d(-L, L, 0.0), -1.0},
           {Eigen::Vector3d(L, L, 0.0), 1.0},
           {Eigen::Vector3d(-L, -L, 0.0), 1.0}}};
}

Eigen::Vector3d VehicleParams::drag_force_B(const Eigen::Vector3d& v_B) const {
  const Eigen::Vector3d kq = quadratic_drag_N_s2_m2();
  Eigen::Vector3d f;
  for (int i = 0; i < 3; ++i) f[i] = -(linear_drag_N_s_m[i] + kq[i] * std::abs(v_B[i])) * v_B[i];
  return f;
}

}  // namespace rappids
