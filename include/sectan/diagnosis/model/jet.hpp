// sectan::diagnosis: the automatic-differentiation scalar, the one Ceres type model/ knows.
//
// The effects' hooks and the simulator are written for `double` and for `jet`, so fit/fit.hpp
// can hand them to ceres::DynamicAutoDiffCostFunction; nothing else in data/ or model/ includes
// Ceres. Discrete decisions on a jet read its value with sectan::detail::scalar_part
// (<sectan/resistance.hpp>).
#pragma once

#include <ceres/jet.h>

namespace sectan::diagnosis {

/// Jet width used for automatic differentiation (ceres::DynamicAutoDiffCostFunction stride).
inline constexpr int jet_stride = 4;
using jet = ceres::Jet<double, jet_stride>;

} // namespace sectan::diagnosis
