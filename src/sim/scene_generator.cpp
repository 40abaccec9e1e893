#include "passive_force_control/sim/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace passive_force_control::sim {
namespace {

// One Firefly body in the style of the hand-written scenes (classes from firefly.xml).
void writeVehicle(std::ostringstream& o, const std::string& name, double x, double y, double z) {
  o << "    <body name=\"" << name << "\" pos=\"" << x << ' ' << y << ' ' << z
    << "\" childclass=\"firefly\">\n"
    << "      <freejoint name=\"" << name << "_joint\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"1.53\" diaginertia=\"0.0347563 0.0458929 0.0806\"/>\n"
    << "      <geom name=\"" << name << "_collision\" class=\"firefly_collision\"/>\n"
    << "      <geom class=\"firefly_hull\"/>\n";
  for (int a : {30, 90, 150})
    o << "      <geom class=\"firefly_arm\" euler=\"0 0 " << a << "\"/>\n";
  for (int i = 0; i < 6; ++i) {
    const double angle = (30.0 + 60.0 * i) * M_PI / 180.0;
    o << "      <geom class=\"" << (i % 2 == 0 ? "firefly_rotor_ccw" : "firefly_rotor_cw")
      << "\" pos=\"" << 0.215 * std::cos(angle) << ' ' << 0.215 * std::sin(angle) << " 0.03\"/>\n";
  }
  o << "      <site name=\"" << name << "_bottom\" class=\"firefly_bottom\"/>\n"
    << "    </body>\n";
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("transport_n scene: " + what);
}

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

// Point of the object's outline at azimuth a (payload frame).
Eigen::Vector2d outlinePoint(const TransportSceneSpec& s, double a) {
  const Eigen::Vector2d dir(std::cos(a), std::sin(a));
  if (s.shape == PayloadShape::kDisc) return s.payload_radius * dir;
  const double tx = std::abs(dir.x()) > 1e-12 ? 0.5 * s.payload_length / std::abs(dir.x()) : 1e300;
  const double ty = std::abs(dir.y()) > 1e-12 ? 0.5 * s.payload_width / std::abs(dir.y()) : 1e300;
  return std::min(tx, ty) * dir;
}

bool onObject(const TransportSceneSpec& s, const Eigen::Vector2d& p) {
  constexpr double kTolerance = 1e-9;  // m: default points lie exactly on the outline
  if (!p.allFinite()) return false;
  if (s.shape == PayloadShape::kDisc) return p.norm() <= s.payload_radius + kTolerance;
  return std::abs(p.x()) <= 0.5 * s.payload_length + kTolerance &&
         std::abs(p.y()) <= 0.5 * s.payload_width + kTolerance;
}

void validate(const TransportSceneSpec& s) {
  check(s.vehicle_count >= kMinTransportVehicles && s.vehicle_count <= kMaxTransportVehicles,
        "vehicle_count must be in [" + std::to_string(kMinTransportVehicles) + ", " +
            std::to_string(kMaxTransportVehicles) + "], got " + std::to_string(s.vehicle_count));
  if (s.shape == PayloadShape::kDisc) {
    check(std::isfinite(s.payload_radius) && s.payload_radius > 0.05,
          "payload_radius must be > 0.05 m");
  } else {
    check(std::isfinite(s.payload_length) && s.payload_length > 0.1 &&
              std::isfinite(s.payload_width) && s.payload_width > 0.1,
          "payload_size must be > 0.1 m in x and y");
  }
  check(std::isfinite(s.payload_mass) && s.payload_mass > 0.0, "payload_mass must be > 0");
  check(std::isfinite(s.payload_thickness) && s.payload_thickness > 0.0,
        "payload_thickness must be > 0");
  check(std::isfinite(s.wire_length) && s.wire_length > 0.0, "wire_length must be > 0");
  check(std::isfinite(s.vehicle_offset) && s.vehicle_offset >= 0.0, "vehicle_offset must be >= 0");
  check(std::isfinite(s.payload_height) && std::isfinite(s.vehicle_height) &&
            s.vehicle_height > s.payload_height,
        "vehicle_height must be above payload_height");
  check(std::isfinite(s.vehicle_mass) && s.vehicle_mass > 0.0 &&
            std::isfinite(s.vehicle_max_thrust) && s.vehicle_max_thrust > 0.0 &&
            std::isfinite(s.gravity) && s.gravity > 0.0,
        "vehicle_mass, vehicle_max_thrust and gravity must be > 0");
  check(
      std::isfinite(s.min_thrust_margin) && s.min_thrust_margin >= 0.0 && s.min_thrust_margin < 1.0,
      "min_thrust_margin must be in [0, 1)");
  check(s.attachments.empty() || static_cast<int>(s.attachments.size()) == s.vehicle_count,
        "attachments: " + std::to_string(s.attachments.size()) + " points for " +
            std::to_string(s.vehicle_count) + " vehicles");
  for (std::size_t i = 0; i < s.attachments.size(); ++i) {
    const Eigen::Vector2d& p = s.attachments[i];
    check(onObject(s, p), "attachment " + std::to_string(i + 1) + " (" + fixed(p.x(), 3) + ", " +
                              fixed(p.y(), 3) + ") m lies outside the object");
  }
  // Shared hover: N vehicles carry themselves and the object; keep the margin free.
  const double margin = transportThrustMargin(s);
  if (margin < s.min_thrust_margin) {
    const double n = s.vehicle_count;
    const double per_vehicle = (s.vehicle_mass + s.payload_mass / n) * s.gravity;
    check(false, std::to_string(s.vehicle_count) + " vehicles cannot lift a " +
                     fixed(s.payload_mass, 3) + " kg object: each must hold " +
                     fixed(per_vehicle, 1) + " N of its " + fixed(s.vehicle_max_thrust, 1) +
                     " N maximum thrust, thrust margin " + fixed(100.0 * margin, 1) +
                     " % < the required " + fixed(100.0 * s.min_thrust_margin, 1) + " %");
  }
}

}  // namespace

double transportThrustMargin(const TransportSceneSpec& s) {
  const double n = s.vehicle_count;
  return 1.0 - (n * s.vehicle_mass + s.payload_mass) * s.gravity / (n * s.vehicle_max_thrust);
}

TransportLayout transportLayout(const TransportSceneSpec& s) {
  validate(s);
  TransportLayout layout;
  const double a0 = s.shape == PayloadShape::kDisc ? 0.0 : 0.25 * M_PI;
  for (int i = 0; i < s.vehicle_count; ++i) {
    const Eigen::Vector2d p = s.attachments.empty()
                                  ? outlinePoint(s, a0 + 2.0 * M_PI * i / s.vehicle_count)
                                  : s.attachments[static_cast<std::size_t>(i)];
    const Eigen::Vector2d out =
        p.norm() > 1e-9 ? Eigen::Vector2d(p.normalized()) : Eigen::Vector2d::Zero();
    const Eigen::Vector2d v = p + s.vehicle_offset * out;
    layout.attachments.emplace_back(p.x(), p.y(), 0.5 * s.payload_thickness);
    layout.vehicles.emplace_back(v.x(), v.y(), s.vehicle_height);
  }
  // Neighbouring vehicles' prop guards (radius 0.33 m) must not overlap at the start.
  for (int i = 0; i < s.vehicle_count; ++i) {
    for (int j = i + 1; j < s.vehicle_count; ++j) {
      const double d = (layout.vehicles[i] - layout.vehicles[j]).head<2>().norm();
      check(d > 0.7, "firefly" + std::to_string(i + 1) + " and firefly" + std::to_string(j + 1) +
                         " start " + fixed(d, 3) +
                         " m apart (< 0.7 m): move the attachments apart or raise vehicle_offset");
    }
  }
  return layout;
}

std::string transportSceneXml(const TransportSceneSpec& s, const std::string& include_directory) {
  const TransportLayout layout = transportLayout(s);
  const std::string dir = include_directory.empty() ? "" : include_directory + "/";
  const double m = s.payload_mass;
  const double h = s.payload_thickness;
  Eigen::Vector3d inertia;
  std::string geom;
  std::ostringstream shape;
  shape << std::setprecision(9);
  if (s.shape == PayloadShape::kDisc) {
    const double r = s.payload_radius;
    // Solid disc: I_z = m r^2 / 2, I_x = I_y = m (3 r^2 + h^2) / 12.
    inertia << m * (3.0 * r * r + h * h) / 12.0, m * (3.0 * r * r + h * h) / 12.0, 0.5 * m * r * r;
    shape << "type=\"cylinder\" size=\"" << r << ' ' << 0.5 * h << "\"";
    geom = "disc of radius " + fixed(r, 3) + " m";
  } else {
    const double lx = s.payload_length, ly = s.payload_width;
    // Solid box: I_x = m (w^2 + h^2) / 12, I_y = m (l^2 + h^2) / 12, I_z = m (l^2 + w^2) / 12.
    inertia << m * (ly * ly + h * h) / 12.0, m * (lx * lx + h * h) / 12.0,
        m * (lx * lx + ly * ly) / 12.0;
    shape << "type=\"box\" size=\"" << 0.5 * lx << ' ' << 0.5 * ly << ' ' << 0.5 * h << "\"";
    geom = fixed(lx, 3) + " x " + fixed(ly, 3) + " m plate";
  }

  std::ostringstream o;
  o << std::setprecision(9);
  o << "<!-- transport_n, generated by passive_force_control::sim::transportSceneXml: "
    << s.vehicle_count << " Fireflies around a " << m << " kg " << geom << ", one " << s.wire_length
    << " m wire each. Do not edit: regenerate. -->\n"
    << "<mujoco model=\"transport_" << s.vehicle_count << "\">\n"
    << "  <include file=\"" << dir << "common.xml\"/>\n"
    << "  <include file=\"" << dir << "firefly.xml\"/>\n"
    << "  <worldbody>\n";
  for (int i = 0; i < s.vehicle_count; ++i) {
    const Eigen::Vector3d& v = layout.vehicles[static_cast<std::size_t>(i)];
    writeVehicle(o, "firefly" + std::to_string(i + 1), v.x(), v.y(), v.z());
  }
  o << "    <body name=\"payload\" pos=\"0 0 " << s.payload_height << "\">\n"
    << "      <freejoint name=\"payload_joint\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << m << "\" diaginertia=\"" << inertia.x() << ' '
    << inertia.y() << ' ' << inertia.z() << "\"/>\n"
    << "      <geom name=\"payload_" << (s.shape == PayloadShape::kDisc ? "disc" : "plate") << "\" "
    << shape.str() << " material=\"carton\" friction=\"0.8 0.005 0.0001\"/>\n";
  for (int i = 0; i < s.vehicle_count; ++i) {
    const Eigen::Vector3d& a = layout.attachments[static_cast<std::size_t>(i)];
    o << "      <site name=\"payload_rim" << i + 1 << "\" pos=\"" << a.x() << ' ' << a.y() << ' '
      << a.z() << "\"/>\n";
  }
  o << "    </body>\n  </worldbody>\n  <tendon>\n";
  for (int i = 0; i < s.vehicle_count; ++i) {
    o << "    <spatial name=\"wire" << i + 1 << "\" class=\"wire\" range=\"0 " << s.wire_length
      << "\">\n      <site site=\"firefly" << i + 1 << "_bottom\"/>\n      <site site=\"payload_rim"
      << i + 1 << "\"/>\n    </spatial>\n";
  }
  o << "  </tendon>\n</mujoco>\n";
  return o.str();
}

bool payloadShapeFromString(const std::string& name, PayloadShape* shape) {
  if (name == "disc") {
    *shape = PayloadShape::kDisc;
  } else if (name == "plate") {
    *shape = PayloadShape::kPlate;
  } else {
    return false;
  }
  return true;
}

void writeTransportScene(const TransportSceneSpec& spec, const std::string& models_directory,
                         const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path out_dir = fs::absolute(fs::path(path)).parent_path();
  // MuJoCo resolves includes relative to the main file only (absolute paths are not honoured).
  const fs::path rel = fs::relative(fs::absolute(models_directory), out_dir);
  std::ofstream f(path);
  if (!f) throw std::runtime_error("transport_n scene: cannot write '" + path + "'");
  f << transportSceneXml(spec, rel.generic_string() == "." ? "" : rel.generic_string());
  if (!f) throw std::runtime_error("transport_n scene: writing '" + path + "' failed");
}

}  // namespace passive_force_control::sim
