#include "sim/road_surface.h"

#include <stdexcept>

#include "sim/iso8608_road.h"
#include "sim/mujoco_terrain.h"

namespace vfe::sim {
namespace {

// The roughness named by a terrain's `vfe_road_roughness` text; null for an unknown name. Each is
// part of the model: fixed tile and placement seeds, the same road on every run.
std::shared_ptr<const RoughRoad> MakeRoughness(const std::string& name) {
  if (name == "bumpy")
    return std::make_shared<const RoughRoad>(BumpyRoadHeightAndSlope, kBumpyRoadPeriodM,
                                             0xb0adb0adULL);
  if (name.size() == 9 && name.compare(0, 8, "iso8608 ") == 0) {
    const char road_class = name[8];
    auto tile =
        std::make_shared<const Iso8608Road>(road_class, 8608u + static_cast<unsigned>(road_class));
    return std::make_shared<const RoughRoad>(
        [tile](double x, double y, double* dh_dx, double* dh_dy) {
          return tile->HeightAndSlope(x, y, dh_dx, dh_dy);
        },
        kIsoRoadPeriodM, 0x150860800ULL + static_cast<unsigned>(road_class));
  }
  return nullptr;
}

}  // namespace

RoadSurface::RoadSurface(const mjModel* m, const std::string& scene_name) {
  const int geom = mj_name2id(m, mjOBJ_GEOM, "road");
  if (geom < 0) throw std::runtime_error("scene '" + scene_name + "': no geom 'road'");
  if (m->geom_type[geom] != mjGEOM_PLANE || m->geom_bodyid[geom] != 0)
    throw std::runtime_error("scene '" + scene_name + "': geom 'road' must be a static plane");
  // A plane geom is z = 0 in its own frame; the frame's z axis is the normal.
  mjtNum R[9];
  mju_quat2Mat(R, m->geom_quat + 4 * geom);
  plane_point_W_ =
      Eigen::Vector3d(m->geom_pos[3 * geom], m->geom_pos[3 * geom + 1], m->geom_pos[3 * geom + 2]);
  plane_normal_W_ = Eigen::Vector3d(R[2], R[5], R[8]).normalized();
  const int text = mj_name2id(m, mjOBJ_TEXT, "vfe_road_roughness");
  if (text < 0) return;
  const std::string name(m->text_data + m->text_adr[text]);
  roughness_ = MakeRoughness(name);
  if (!roughness_)
    throw std::runtime_error("scene '" + scene_name + "': vfe_road_roughness '" + name +
                             "': expected bumpy or iso8608 A, B, C, D");
  const int tile = mj_name2id(m, mjOBJ_BODY, "terrain_tile");
  if (tile < 0 || m->body_mocapid[tile] < 0)
    throw std::runtime_error("scene '" + scene_name +
                             "': road roughness needs the mocap body 'terrain_tile'");
  tile_mocap_ = m->body_mocapid[tile];
}

RoadPoint RoadSurface::At(const mjData* d, double x, double y) const {
  // n . (p - p0) = 0 solved for z, plus the roughness relative to its origin.
  const Eigen::Vector3d& n = plane_normal_W_;
  RoadPoint r;
  r.z_m = plane_point_W_.z() -
          (n.x() * (x - plane_point_W_.x()) + n.y() * (y - plane_point_W_.y())) / n.z();
  r.n_W = n;
  if (!roughness_) return r;
  const double* c = d->mocap_pos + 3 * tile_mocap_;
  double dh_dx = 0.0, dh_dy = 0.0;
  r.z_m += roughness_->HeightAndSlope(x - c[0], y - c[1], &dh_dx, &dh_dy);
  r.n_W = Eigen::Vector3d(n.x() / n.z() - dh_dx, n.y() / n.z() - dh_dy, 1.0).normalized();
  return r;
}

}  // namespace vfe::sim
