#include "bb/estimators/gaussian/ekf.h"
#include "bb/estimators/gaussian/kf.h"
#include "bb/estimators/gaussian/ukf.h"
#include "bb/estimators/particle/pf.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/set_membership/sbm.h"
#include "bb/estimators/set_membership/sm_box.h"
#include "bb/estimators/set_membership/sm_ellipsoid.h"
#include "bb/estimators/set_membership/sm_sdp.h"

namespace bb {

void RegisterBuiltinEstimators(Registry& registry) {
  RegisterSmEllipsoid(registry);
  RegisterSmSdp(registry);
  RegisterSbm(registry);
  RegisterSmBox(registry);
  RegisterKalmanFilter(registry);
  RegisterExtendedKalmanFilter(registry);
  RegisterUnscentedKalmanFilter(registry);
  RegisterParticleFilter(registry);
}

Registry& PluginHostRegistry() {
  static Registry registry = [] {
    Registry r;
    RegisterBuiltinEstimators(r);
    return r;
  }();
  return registry;
}

const Registry& BuiltinRegistry() { return PluginHostRegistry(); }

}  // namespace bb
