#include "vehicle/modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "common/constants.hpp"

namespace quakerail::vehicle {

std::vector<VehicleMode> suspension_modes(const TrainModel& train) {
  std::vector<int> free;
  for (const Body& b : train.bodies)
    if (b.kind != BodyKind::Wheelset)
      for (int s = 0; s < kSlots; ++s)
        if (b.dof[s] >= 0) free.push_back(b.dof[s]);
  const int n = static_cast<int>(free.size());
  Eigen::MatrixXd k(n, n), m = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    m(i, i) = train.mass[free[i]];
    for (int j = 0; j < n; ++j) k(i, j) = train.reference_stiffness(free[i], free[j]);
  }
  k = 0.5 * (k + k.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m);
  std::vector<VehicleMode> modes;
  for (int mode = 0; mode < n; ++mode) {
    VehicleMode vm;
    const double lambda = std::max(0.0, solver.eigenvalues()[mode]);
    vm.frequency = std::sqrt(lambda) / (2.0 * kPi);
    vm.shape.assign(train.dof_count, 0.0);
    vm.energy_share.assign(train.dof_count, 0.0);
    const Eigen::VectorXd phi = solver.eigenvectors().col(mode);
    double total = 0.0;
    for (int i = 0; i < n; ++i) total += m(i, i) * phi[i] * phi[i];
    for (int i = 0; i < n; ++i) {
      vm.shape[free[i]] = phi[i];
      vm.energy_share[free[i]] = m(i, i) * phi[i] * phi[i] / total;
    }
    std::vector<int> order(train.dof_count);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return vm.energy_share[a] > vm.energy_share[b]; });
    std::ostringstream d;
    for (int i = 0; i < 3 && vm.energy_share[order[i]] >= 0.05; ++i)
      d << (i ? ", " : "") << train.dof_names[order[i]] << " " << std::lround(100 * vm.energy_share[order[i]]) << "%";
    vm.description = d.str();
    modes.push_back(std::move(vm));
  }
  return modes;
}

}  // namespace quakerail::vehicle
