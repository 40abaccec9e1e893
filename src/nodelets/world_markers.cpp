#include "world_markers.h"

#include <mujoco/mujoco.h>
#include <tf2_eigen/tf2_eigen.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdio>
#include <utility>

namespace passive_force_control {

namespace {

constexpr int kHiddenGroup = 3;  // MuJoCo's viewer hides groups >= 3 by default

Eigen::Vector3d geomPosition(const mjData* d, int g) {
  return Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * g);
}

Eigen::Matrix3d geomRotation(const mjData* d, int g) {
  // MuJoCo's rotation matrices are row-major.
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
}

// The colour the MuJoCo renderer uses: the material's when the geom has one.
const float* geomRgba(const mjModel* m, int g) {
  const int mat = m->geom_matid[g];
  return mat >= 0 ? m->mat_rgba + 4 * mat : m->geom_rgba + 4 * g;
}

}  // namespace

std::array<float, 3> WorldMarkers::tensionColour(double tension, const WorldMarkerSettings& s) {
  if (!(tension > s.slack_tension)) return {0.55F, 0.55F, 0.55F};  // slack (or NaN)
  const float f = static_cast<float>(std::clamp(tension / s.full_tension, 0.0, 1.0));
  return {1.0F, 0.9F * (1.0F - f), 0.1F};  // yellow (just taut) to red (full_tension)
}

WorldMarkers::WorldMarkers(const sim::MujocoWorld& world, std::string frame,
                           WorldMarkerSettings settings)
    : frame_(std::move(frame)), settings_(settings) {
  const mjModel* m = world.mujocoModel();
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_group[g] >= kHiddenGroup || geomRgba(m, g)[3] <= 0.0F) continue;
    const int type = m->geom_type[g];
    const double* q = m->geom_quat + 4 * g;  // in its body: the world's for a world geom
    const Eigen::Vector3d normal =
        Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized() * Eigen::Vector3d::UnitZ();
    if (type == mjGEOM_PLANE && normal.z() > 0.99) continue;  // the floor
    if (type != mjGEOM_PLANE && type != mjGEOM_SPHERE && type != mjGEOM_CAPSULE &&
        type != mjGEOM_ELLIPSOID && type != mjGEOM_CYLINDER && type != mjGEOM_BOX &&
        type != mjGEOM_MESH) {
      continue;  // height fields and others: not drawn
    }
    geoms_.push_back(g);
    const char* body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    geom_ns_.emplace_back(body != nullptr && m->geom_bodyid[g] != 0 ? body : "world");
  }
  for (const sim::WireTruth& w : world.groundTruth().wires) {
    wire_tendons_.push_back(mj_name2id(m, mjOBJ_TENDON, w.name.c_str()));
    wire_labels_ += (wire_labels_.empty() ? "" : ",") + w.name;
  }
}

void WorldMarkers::build(const sim::MujocoWorld& world, const ros::Time& stamp,
                         visualization_msgs::MarkerArray* markers) const {
  const mjModel* m = world.mujocoModel();
  const mjData* d = world.mujocoData();
  const sim::GroundTruth& truth = world.groundTruth();
  markers->markers.reserve(markers->markers.size() + geoms_.size() + 2 * wire_tendons_.size());
  const auto base = [&](const std::string& ns, int id) {
    visualization_msgs::Marker mk;
    mk.header.stamp = stamp;
    mk.header.frame_id = frame_;
    mk.ns = ns;
    mk.id = id;
    mk.action = visualization_msgs::Marker::ADD;
    mk.pose.orientation.w = 1.0;
    return mk;
  };
  for (std::size_t i = 0; i < geoms_.size(); ++i) {
    const int g = geoms_[i];
    visualization_msgs::Marker mk = base(geom_ns_[i], g);
    const double* size = m->geom_size + 3 * g;
    switch (m->geom_type[g]) {
      case mjGEOM_BOX:
        mk.type = visualization_msgs::Marker::CUBE;
        tf2::toMsg(Eigen::Vector3d(2 * size[0], 2 * size[1], 2 * size[2]), mk.scale);
        break;
      case mjGEOM_SPHERE:
        mk.type = visualization_msgs::Marker::SPHERE;
        mk.scale.x = mk.scale.y = mk.scale.z = 2 * size[0];
        break;
      case mjGEOM_ELLIPSOID:
        mk.type = visualization_msgs::Marker::SPHERE;
        tf2::toMsg(Eigen::Vector3d(2 * size[0], 2 * size[1], 2 * size[2]), mk.scale);
        break;
      case mjGEOM_CAPSULE:  // radius, half-length of the cylinder part: drawn end to end
        mk.type = visualization_msgs::Marker::CYLINDER;
        tf2::toMsg(Eigen::Vector3d(2 * size[0], 2 * size[0], 2 * (size[1] + size[0])), mk.scale);
        break;
      case mjGEOM_CYLINDER:
        mk.type = visualization_msgs::Marker::CYLINDER;
        tf2::toMsg(Eigen::Vector3d(2 * size[0], 2 * size[0], 2 * size[1]), mk.scale);
        break;
      case mjGEOM_PLANE:  // a finite plane (half-sizes x, y; 0 = infinite: 10 m drawn)
        mk.type = visualization_msgs::Marker::CUBE;
        tf2::toMsg(Eigen::Vector3d(size[0] > 0 ? 2 * size[0] : 20.0,
                                   size[1] > 0 ? 2 * size[1] : 20.0, 0.01),
                   mk.scale);
        break;
      default: {  // mesh: its triangles, in the geom's frame
        mk.type = visualization_msgs::Marker::TRIANGLE_LIST;
        mk.scale.x = mk.scale.y = mk.scale.z = 1.0;
        const int mesh = m->geom_dataid[g];
        if (mesh < 0) continue;
        const float* vert = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
        const int* face = m->mesh_face + 3 * m->mesh_faceadr[mesh];
        for (int f = 0; f < m->mesh_facenum[mesh]; ++f) {
          for (int k = 0; k < 3; ++k) {
            const float* v = vert + 3 * face[3 * f + k];
            geometry_msgs::Point p;
            p.x = v[0];
            p.y = v[1];
            p.z = v[2];
            mk.points.push_back(p);
          }
        }
        break;
      }
    }
    mk.pose.position = tf2::toMsg(geomPosition(d, g));
    mk.pose.orientation = tf2::toMsg(Eigen::Quaterniond(geomRotation(d, g)));
    const float* rgba = geomRgba(m, g);
    mk.color.r = rgba[0];
    mk.color.g = rgba[1];
    mk.color.b = rgba[2];
    mk.color.a = rgba[3];
    markers->markers.push_back(std::move(mk));
  }
  for (std::size_t w = 0; w < wire_tendons_.size() && w < truth.wires.size(); ++w) {
    const int t = wire_tendons_[w];
    if (t < 0) continue;
    const double tension = truth.wires[w].tension;
    const std::array<float, 3> rgb = tensionColour(tension, settings_);
    visualization_msgs::Marker mk = base("wires", static_cast<int>(w));
    mk.type = visualization_msgs::Marker::LINE_STRIP;
    mk.scale.x = settings_.wire_width;
    mk.color.r = rgb[0];
    mk.color.g = rgb[1];
    mk.color.b = rgb[2];
    mk.color.a = 1.0F;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int j = 0; j < d->ten_wrapnum[t]; ++j) {
      const Eigen::Map<const Eigen::Vector3d> p(d->wrap_xpos + 3 * (d->ten_wrapadr[t] + j));
      mk.points.push_back(tf2::toMsg(Eigen::Vector3d(p)));
      sum += p;
    }
    if (mk.points.size() < 2) continue;
    markers->markers.push_back(mk);
    if (!settings_.tension_labels) continue;
    visualization_msgs::Marker label = base("wire_tension", static_cast<int>(w));
    label.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    label.pose.position = tf2::toMsg(Eigen::Vector3d(sum / static_cast<double>(mk.points.size())));
    label.scale.z = 0.09;
    label.color = mk.color;
    char text[96];
    std::snprintf(text, sizeof(text), "%s %.1f N", truth.wires[w].name.c_str(), tension);
    label.text = text;
    markers->markers.push_back(std::move(label));
  }
}

}  // namespace passive_force_control
