#include "sim/mujoco_model_cache.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "sim/mujoco_terrain.h"
#include "sim/suspension_geometry.h"
#include "sim/tyre_forces.h"

#ifndef VFE_MODELS_DIR
#define VFE_MODELS_DIR "models"
#endif

namespace vfe::sim {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read model file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The content between <mujoco ...> and </mujoco>.
std::string MujocoBody(const std::string& xml, const std::string& path) {
  const std::size_t open = xml.find("<mujoco");
  const std::size_t open_end = open == std::string::npos ? open : xml.find('>', open);
  const std::size_t close = xml.rfind("</mujoco>");
  if (open_end == std::string::npos || close == std::string::npos || close < open_end) {
    throw std::runtime_error("model file '" + path + "' is not a <mujoco> document");
  }
  return xml.substr(open_end + 1, close - open_end - 1);
}

// Writes an MJCF string into a private VFS and compiles it (mj_loadXML reads only from the VFS when
// the file is there, so nothing touches the disk).
MjModelPtr CompileXml(const std::string& file_name, const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file_name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("cannot create MuJoCo VFS file for '" + file_name + "'");
  }
  const int index = mj_findFileVFS(vfs.get(), file_name.c_str());
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
  char error[1024] = "";
  MjModelPtr model(mj_loadXML(file_name.c_str(), vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!model) throw std::runtime_error("MuJoCo cannot compile '" + file_name + "': " + error);
  return model;
}

}  // namespace

std::string ModelsDir() {
  if (const char* dir = std::getenv("VFE_MODELS_DIR"); dir != nullptr && *dir != '\0') return dir;
  if (const char* src = std::getenv("VFE_SOURCE_DIR"); src != nullptr && *src != '\0') {
    return std::string(src) + "/models";
  }
  return VFE_MODELS_DIR;
}

bool IsKnownVehicle(const std::string& name) { return name == "car" || name == "suv"; }

std::string ComposeSceneXml(const std::string& vehicle, const std::string& terrain,
                            double timestep_s) {
  const std::string dir = ModelsDir();
  const std::string vehicle_path = dir + "/" + vehicle + ".xml";
  const std::string terrain_path = dir + "/terrain_" + terrain + ".xml";
  char option[256];
  // Elliptic friction cones (isotropic tyre friction); CG solver (converges to the same solution as
  // Newton in 1-2 iterations here, and is about 10 % faster per step for this 16-dof model).
  std::snprintf(
      option, sizeof(option),
      "  <option timestep=\"%.17g\" cone=\"elliptic\" solver=\"CG\" gravity=\"0 0 -9.81\"/>\n",
      timestep_s);
  std::string xml =
      "<mujoco model=\"" + vehicle + "_on_" + terrain + "\">\n  <compiler angle=\"radian\"/>\n";
  xml += option;
  // The tyres make no MuJoCo contacts (sim/tyre_forces.h); room for the joint limits (bump stops,
  // steering) and any stray contact, which MuJoCo warns about if full (that fails the drive). The
  // solver stack grows with njmax^2, and every mjData zeroes it. userdata: the tyre states.
  char size[128];
  std::snprintf(size, sizeof(size), "  <size nconmax=\"40\" njmax=\"200\" nuserdata=\"%d\"/>\n",
                kTyreUserdataSize);
  xml += size;
  xml += MujocoBody(ReadFile(vehicle_path), vehicle_path);
  xml += MujocoBody(ReadFile(terrain_path), terrain_path);
  xml += "</mujoco>\n";
  return xml;
}

std::shared_ptr<const MujocoScene> GetMujocoScene(const std::string& vehicle,
                                                  const std::string& terrain, double timestep_s,
                                                  const RoadSlope& slope) {
  using Key = std::tuple<std::string, std::string, double, double, double>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const MujocoScene>> cache;
  const Key key(vehicle, terrain, timestep_s, slope.grade_percent, slope.crossfall_percent);
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(key); it != cache.end()) return it->second;

  auto scene = std::make_shared<MujocoScene>();
  scene->name = vehicle + " on " + terrain;
  if (!slope.IsLevel()) {
    char text[96];
    std::snprintf(text, sizeof text, " (grade %g %%, crossfall %g %%)", slope.grade_percent,
                  slope.crossfall_percent);
    scene->name += text;
  }
  scene->model = CompileXml(vehicle + "_on_" + terrain + ".xml",
                            ComposeSceneXml(vehicle, terrain, timestep_s));
  TiltRoad(scene->model.get(), slope);
  ApplySuspensionGeometry(scene->model.get(), vehicle);
  scene->vehicle = ReadVehicleModelInfo(scene->model.get(), vehicle);
  scene->road = RoadSurface(scene->model.get(), scene->name);
  cache.emplace(key, scene);
  return scene;
}

}  // namespace vfe::sim
