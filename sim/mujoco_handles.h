// RAII owners for MuJoCo's C objects (MuJoCo's own test/fixture.h pattern): one shared read-only
// mjModel, one mjData per simulation call.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>

namespace vfe::sim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

}  // namespace vfe::sim
