// Vectorised serial N_Vector reductions (see fast_reductions.hpp).
#include "solver/fast_reductions.hpp"

#include <nvector/nvector_serial.h>

#include <Eigen/Core>
#include <cmath>

namespace ibond {
namespace {

using ConstMap = Eigen::Map<const Eigen::ArrayXd>;

ConstMap view(N_Vector v) { return ConstMap(NV_DATA_S(v), NV_LENGTH_S(v)); }

realtype dot(N_Vector x, N_Vector y) { return (view(x) * view(y)).sum(); }

realtype wrmsNorm(N_Vector x, N_Vector w) {
  const auto n = NV_LENGTH_S(x);
  return n > 0 ? std::sqrt((view(x) * view(w)).square().sum() / double(n)) : 0.0;
}

realtype wrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  const auto n = NV_LENGTH_S(x);
  return n > 0 ? std::sqrt((view(id) > 0.0).select(view(x) * view(w), 0.0).square().sum() / double(n)) : 0.0;
}

}  // namespace

void useFastReductions(N_Vector v) {
  v->ops->nvdotprod = dot;
  v->ops->nvwrmsnorm = wrmsNorm;
  v->ops->nvwrmsnormmask = wrmsNormMask;
}

}  // namespace ibond
