#include "engine/render/uav_model.h"

#include <cmath>
#include <stdexcept>

#include "engine/render/mesh_building.h"

namespace evacsim::engine {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kReferenceSpanM = 0.5f;  // the span the dimensions below are given for

// The frame's dimensions at the reference span, in metres.
// The body is large enough that, 16 m off (the whole UAV 8 px across in a
// 320 px, 70 degree view), its orange side still covers two pixels or more.
constexpr float kBodyRadius = 0.1f;  // 0.2 m across
constexpr float kBodyHeight = 0.1f;  // its orange sides show the marker from any side
constexpr float kPlateRadius = 0.083f;
constexpr float kPlateThickness = 0.006f;
constexpr float kArmHalfWidth = 0.011f;
constexpr float kArmHalfHeight = 0.008f;
constexpr float kMotorRadius = 0.016f;
constexpr float kMotorHeight = 0.024f;
constexpr float kRotorGap = 0.006f;      // between the motor's top and the disc
constexpr float kDiscThickness = 0.03f;  // a rotor guard seen edge-on still shows its colour
constexpr float kHubRadius = 0.007f;
constexpr float kLegOffset = 0.045f;  // the legs' and skids' distance from the axes
constexpr float kLegHalfWidth = 0.005f;
constexpr float kLegLength = 0.055f;
constexpr float kSkidHalfLength = 0.07f;
constexpr float kSkidHalfHeight = 0.004f;

Eigen::Isometry3f At(const Eigen::Vector3f& position, float yaw = 0.0f) {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.translate(position);
  pose.rotate(Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitZ()));
  return pose;
}

// The rotor's centre distance along x and y: its rim at span / 2.
float RotorOffset(const UavModelParams& p) {
  return 0.5f * (p.span_m - p.rotor_diameter_m);
}

void AddBody(const UavModelParams& p, float s, TriangleMesh* mesh) {
  // A flat of the octagon faces forward, so the body looks square to the axes.
  AppendTransformed(Prism(s * kBodyRadius, s * kBodyHeight, 8, p.marker), At({0, 0, 0}, kPi / 8),
                    mesh);
  const float plate_z = s * (0.5f * kBodyHeight + 0.5f * kPlateThickness);
  AppendTransformed(Prism(s * kPlateRadius, s * kPlateThickness, 8, p.marker),
                    At({0, 0, plate_z}, kPi / 8), mesh);
}

// One arm from the centre to the rotor at (sx, sy) * offset, with its motor,
// rotor disc and hub; the front rotors (sx > 0) in their own colour.
void AddArm(const UavModelParams& p, float s, float sx, float sy, TriangleMesh* mesh) {
  const float offset = RotorOffset(p);
  const float length = std::sqrt(2.0f) * offset;
  const float yaw = std::atan2(sy, sx);
  AppendTransformed(Box({0.5f * length, s * kArmHalfWidth, s * kArmHalfHeight}, p.frame),
                    At({0.5f * sx * offset, 0.5f * sy * offset, 0}, yaw), mesh);
  const Eigen::Vector3f tip(sx * offset, sy * offset, 0.0f);
  const float motor_bottom = s * kArmHalfHeight;
  const float motor_top = motor_bottom + s * kMotorHeight;
  AppendTransformed(Prism(s * kMotorRadius, s * kMotorHeight, 12, p.frame),
                    At(tip + Eigen::Vector3f(0, 0, 0.5f * (motor_bottom + motor_top))), mesh);
  const float disc_z = motor_top + s * (kRotorGap + 0.5f * kDiscThickness);
  const TriangleMesh::Color& color = sx > 0 ? p.front_rotors : p.back_rotors;
  AppendTransformed(Prism(0.5f * p.rotor_diameter_m, s * kDiscThickness, p.rotor_segments, color),
                    At(tip + Eigen::Vector3f(0, 0, disc_z)), mesh);
  // The hub carries the disc over the gap and shows its centre from above.
  const float hub_top = disc_z + s * kDiscThickness;
  AppendTransformed(Prism(s * kHubRadius, hub_top - motor_top, 8, p.frame),
                    At(tip + Eigen::Vector3f(0, 0, 0.5f * (motor_top + hub_top))), mesh);
}

void AddLandingGear(const UavModelParams& p, float s, TriangleMesh* mesh) {
  const float leg_top = -0.5f * s * kBodyHeight;
  const float leg_z = leg_top - 0.5f * s * kLegLength;
  for (float sx : {-1.0f, 1.0f}) {
    for (float sy : {-1.0f, 1.0f}) {
      AppendTransformed(
          Box(s * Eigen::Vector3f(kLegHalfWidth, kLegHalfWidth, 0.5f * kLegLength), p.frame),
          At({sx * s * kLegOffset, sy * s * kLegOffset, leg_z}), mesh);
    }
  }
  const float skid_z = leg_top - s * kLegLength - s * kSkidHalfHeight;
  for (float sy : {-1.0f, 1.0f}) {
    AppendTransformed(
        Box(s * Eigen::Vector3f(kSkidHalfLength, kLegHalfWidth, kSkidHalfHeight), p.frame),
        At({0, sy * s * kLegOffset, skid_z}), mesh);
  }
}

}  // namespace

void UavModelParams::Validate() const {
  if (!(rotor_diameter_m > 0.0f) || !std::isfinite(rotor_diameter_m))
    throw std::invalid_argument("rotor_diameter_m must be positive and finite");
  if (!(span_m > 0.0f) || !std::isfinite(span_m))
    throw std::invalid_argument("span_m must be positive and finite");
  // Neighbouring rotors 2 * offset apart must not overlap, and must clear the body.
  const float offset = RotorOffset(*this);
  const float scale = span_m / kReferenceSpanM;
  if (2.0f * offset < rotor_diameter_m || offset * std::sqrt(2.0f) < scale * kBodyRadius)
    throw std::invalid_argument("span_m too small for rotor_diameter_m: the rotors would overlap");
  if (rotor_segments < 3) throw std::invalid_argument("rotor_segments must be at least 3");
}

TriangleMesh UavModel(const UavModelParams& p) {
  p.Validate();
  const float s = p.span_m / kReferenceSpanM;
  TriangleMesh mesh;
  AddBody(p, s, &mesh);
  for (float sx : {-1.0f, 1.0f})
    for (float sy : {-1.0f, 1.0f}) AddArm(p, s, sx, sy, &mesh);
  AddLandingGear(p, s, &mesh);
  return mesh;
}

}  // namespace evacsim::engine
