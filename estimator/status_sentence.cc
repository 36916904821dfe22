// The estimator's one-line status message (nhc_estimator.h StatusSentence), kept out of Solve.
#include <string>

#include "estimator/nhc_estimator.h"

namespace vfe {

std::string StatusSentence(const EstimatorSummary& summary) {
  switch (summary.status) {
    case Status::kConverged:
      return "converged in " + std::to_string(summary.iterations) + " iterations";
    case Status::kMaxIterations:
      return "stopped after " + std::to_string(summary.iterations) +
             " iterations without converging";
    default:
      return summary.message;
  }
}

}  // namespace vfe
