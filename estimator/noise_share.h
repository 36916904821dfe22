#ifndef VFE_ESTIMATOR_NOISE_SHARE_H_
#define VFE_ESTIMATOR_NOISE_SHARE_H_

#include "estimator/sample_moments.h"

namespace vfe {

// The scale c in (0, 1] of the noise's expected share N of the measured moment S that the
// errors-in-variables correction S - c N may remove (docs/seed_derivation.txt, the corrected
// moment). A log can vary less than its stated noise allows (a GNSS/INS velocity is filtered, a
// simulated one may be noise-free): along the directions the drive does not excite, S is then
// smaller than N and S - N indefinite, and with it the normal equations. c is 1 where S - N is
// positive semidefinite (to round-off); otherwise half the largest scale that keeps it so (the
// regressors' own caps keep half of the measured moment too: NoiseMoment), found by bisection to
// 1e-3 relative.
double NoiseShareScale(const DataMatrix& S, const DataMatrix& N);

}  // namespace vfe

#endif  // VFE_ESTIMATOR_NOISE_SHARE_H_
