// One name from every header leeway/filter.hpp promises (see core_symbols.inc).
namespace uses_filter {
using ekf = leeway::Ekf<double, 3>;                                 // filter/ekf.hpp
using filter_core = leeway::Innovation<double>;                     // filter/filter_core.hpp
using gating = leeway::Gate<double>;                                // filter/gating.hpp
using jacobian_check = leeway::JacobianCheck<double>;               // filter/jacobian_check.hpp
using kalman_filter = leeway::KalmanFilter<double, 2, 1>;           // filter/kalman_filter.hpp
using models = leeway::RandomWalk<double, 3>;                       // filter/models.hpp
using small_matrix = decltype(leeway::symmetrize(*static_cast<Eigen::Matrix2d*>(nullptr)));  // filter/small_matrix.hpp
using ukf = leeway::Ukf<double, 3>;                                 // filter/ukf.hpp
}  // namespace uses_filter
