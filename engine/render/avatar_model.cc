#include "engine/render/avatar_model.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/render/mesh_building.h"

namespace evacsim::engine {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDegree = kPi / 180.0f;
constexpr float kReferenceHeightM = 1.75f;  // the dimensions below are for this height

constexpr float kHipSwing = 25.0f * kDegree;
constexpr float kShoulderSwing = 20.0f * kDegree;
constexpr float kKneeBend = 20.0f * kDegree;   // the swinging leg's, at its fastest
constexpr float kElbowBend = 12.0f * kDegree;  // arms never hang quite straight

// Heights of the joints and sizes of the parts at the reference height, in
// metres, after the usual anthropometric fractions of stature.
constexpr float kAnkleZ = 0.07f, kKneeZ = 0.50f, kHipZ = 0.93f, kShoulderZ = 1.43f;
constexpr float kHipY = 0.09f, kShoulderY = 0.225f;
constexpr float kFootHalf[3] = {0.13f, 0.05f, 0.035f};
constexpr float kFootAhead = 0.07f;  // the foot's centre ahead of the ankle
constexpr float kThighRadius = 0.075f, kShinRadius = 0.055f;
constexpr float kPelvisHalf[3] = {0.11f, 0.165f, 0.08f};
constexpr float kPelvisZ = 0.95f;
constexpr float kTorsoHalf[3] = {0.11f, 0.18f, 0.22f};
constexpr float kTorsoZ = 1.25f;
constexpr float kNeckRadius = 0.05f, kNeckBottom = 1.46f, kNeckTop = 1.56f;
constexpr float kHeadRadius = 0.11f;
constexpr float kUpperArmRadius = 0.045f, kUpperArmLength = 0.30f;
constexpr float kForearmRadius = 0.04f, kForearmLength = 0.26f;
constexpr float kHandHalf[3] = {0.03f, 0.02f, 0.08f};
constexpr int kLimbSides = 8;

// Rotation about y that swings a part hanging down from its joint forward
// (towards +x) by angle.
Eigen::Matrix3f SwingForward(float angle) {
  return Eigen::AngleAxisf(-angle, Eigen::Vector3f::UnitY()).toRotationMatrix();
}

Eigen::Isometry3f Pose(const Eigen::Matrix3f& rotation, const Eigen::Vector3f& position) {
  Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
  pose.linear() = rotation;
  pose.translation() = position;
  return pose;
}

// A limb hanging from joint along the rotated -z: a prism of the given length
// reaching `overlap` above the joint, so a bent joint shows no gap.
void AddLimb(const Eigen::Isometry3f& joint, float radius, float length, float overlap,
             const TriangleMesh::Color& color, TriangleMesh* mesh) {
  const float centre = -0.5f * (length - overlap);
  AppendTransformed(Prism(radius, length + overlap, kLimbSides, color),
                    joint * Eigen::Translation3f(0, 0, centre), mesh);
}

// One leg: the thigh from the hip at (0, side * hip_y, hip_z), the shin from
// the knee, the foot under the ankle. swing is the hip's angle, forward positive.
void AddLeg(float k, float side, float swing, float knee, const AvatarParams& p,
            TriangleMesh* mesh) {
  const Eigen::Isometry3f hip =
      Pose(SwingForward(swing), Eigen::Vector3f(0, side * k * kHipY, k * kHipZ));
  AddLimb(hip, k * kThighRadius, k * (kHipZ - kKneeZ), 0.0f, p.trousers, mesh);
  const Eigen::Isometry3f knee_joint =
      hip * Pose(SwingForward(-knee), Eigen::Vector3f(0, 0, -k * (kHipZ - kKneeZ)));
  AddLimb(knee_joint, k * kShinRadius, k * (kKneeZ - kAnkleZ), k * kShinRadius, p.trousers, mesh);
  const Eigen::Isometry3f ankle = knee_joint * Eigen::Translation3f(0, 0, -k * (kKneeZ - kAnkleZ));
  AppendTransformed(Box(k * Eigen::Vector3f(kFootHalf[0], kFootHalf[1], kFootHalf[2]), p.shoes),
                    ankle * Eigen::Translation3f(k * kFootAhead, 0, -k * kFootHalf[2]), mesh);
}

// One arm from the shoulder at (0, side * shoulder_y, shoulder_z); swing as for AddLeg.
void AddArm(float k, float side, float swing, const AvatarParams& p, TriangleMesh* mesh) {
  const Eigen::Isometry3f shoulder =
      Pose(SwingForward(swing), Eigen::Vector3f(0, side * k * kShoulderY, k * kShoulderZ));
  AddLimb(shoulder, k * kUpperArmRadius, k * kUpperArmLength, 0.0f, p.shirt, mesh);
  const Eigen::Isometry3f elbow =
      shoulder * Pose(SwingForward(kElbowBend), Eigen::Vector3f(0, 0, -k * kUpperArmLength));
  AddLimb(elbow, k * kForearmRadius, k * kForearmLength, k * kForearmRadius, p.skin, mesh);
  const Eigen::Vector3f hand_half(kHandHalf[0], kHandHalf[1], kHandHalf[2]);
  AppendTransformed(Box(k * hand_half, p.skin),
                    elbow * Eigen::Translation3f(0, 0, -k * (kForearmLength + kHandHalf[2])), mesh);
}

void AddTrunkAndHead(float k, float height, const AvatarParams& p, TriangleMesh* mesh) {
  const auto at = [](float x, float y, float z) {
    return Eigen::Isometry3f(Eigen::Translation3f(x, y, z));
  };
  AppendTransformed(
      Box(k * Eigen::Vector3f(kPelvisHalf[0], kPelvisHalf[1], kPelvisHalf[2]), p.trousers),
      at(0, 0, k * kPelvisZ), mesh);
  AppendTransformed(Box(k * Eigen::Vector3f(kTorsoHalf[0], kTorsoHalf[1], kTorsoHalf[2]), p.shirt),
                    at(0, 0, k * kTorsoZ), mesh);
  AppendTransformed(Prism(k * kNeckRadius, k * (kNeckTop - kNeckBottom), kLimbSides, p.skin),
                    at(0, 0, 0.5f * k * (kNeckBottom + kNeckTop)), mesh);
  // The sphere's pole is exact, so the standing figure's top is exactly height.
  AppendTransformed(Sphere(k * kHeadRadius, 8, 12, p.skin), at(0, 0, height - k * kHeadRadius),
                    mesh);
}

}  // namespace

void AvatarPose::Validate() const {
  if (!std::isfinite(walk_phase)) throw std::invalid_argument("walk_phase must be finite");
  if (!(walking >= 0.0f && walking <= 1.0f))
    throw std::invalid_argument("walking must be within 0..1");
}

void AvatarParams::Validate() const {
  if (!(height_m > 0.0f) || !std::isfinite(height_m))
    throw std::invalid_argument("height_m must be positive and finite");
}

TriangleMesh AvatarModel(const AvatarPose& pose, const AvatarParams& p) {
  pose.Validate();
  p.Validate();
  const float k = p.height_m / kReferenceHeightM;
  const float left = pose.walking * std::sin(pose.walk_phase);
  const float right = -left;
  // A leg moving forward (the derivative of its swing positive) bends its knee.
  const float left_knee = pose.walking * kKneeBend * std::fmax(0.0f, std::cos(pose.walk_phase));
  const float right_knee = pose.walking * kKneeBend * std::fmax(0.0f, -std::cos(pose.walk_phase));
  TriangleMesh mesh;
  AddLeg(k, 1.0f, kHipSwing * left, left_knee, p, &mesh);
  AddLeg(k, -1.0f, kHipSwing * right, right_knee, p, &mesh);
  AddArm(k, 1.0f, kShoulderSwing * right, p, &mesh);
  AddArm(k, -1.0f, kShoulderSwing * left, p, &mesh);
  AddTrunkAndHead(k, p.height_m, p, &mesh);
  // The swung legs lift the soles; the stance sole goes back onto the ground.
  float lowest = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector3f& v : mesh.vertices) lowest = std::fmin(lowest, v.z());
  for (Eigen::Vector3f& v : mesh.vertices) v.z() -= lowest;
  return mesh;
}

}  // namespace evacsim::engine
