#include "rig/retarget.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace improv::rig {

namespace {

Mat3 matrix(const motion::Quat& q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  Mat3 r;
  r.m = {static_cast<float>(1 - 2 * (y * y + z * z)), static_cast<float>(2 * (x * y - w * z)),
         static_cast<float>(2 * (x * z + w * y)),     static_cast<float>(2 * (x * y + w * z)),
         static_cast<float>(1 - 2 * (x * x + z * z)), static_cast<float>(2 * (y * z - w * x)),
         static_cast<float>(2 * (x * z - w * y)),     static_cast<float>(2 * (y * z + w * x)),
         static_cast<float>(1 - 2 * (x * x + y * y))};
  return r;
}

Vec3f vec(const motion::Vec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

// `angle` moved by whole turns to lie within half a turn of `previous`.
float unwrap(float angle, float previous) {
  while (angle - previous > 180) angle -= 360;
  while (angle - previous < -180) angle += 360;
  return angle;
}

}  // namespace

RetargetedMotion retarget(const Skeleton& skeleton, const lang::ImportedMotion& motion) {
  RetargetedMotion curves;
  if (!motion.clip || motion.clip->frame_count == 0 || motion.clip->joints.empty()) return curves;
  const motion::Clip& clip = *motion.clip;
  const std::size_t parts = skeleton.part_count(), joints = clip.joints.size();

  // The file's rest pose: every joint's position, and whose ancestor each is.
  std::vector<Vec3f> rest(joints);
  for (std::size_t j = 0; j < joints; ++j) {
    const motion::Joint& joint = clip.joints[j];
    rest[j] = joint.parent == motion::kNoJoint ? vec(joint.offset)
                                               : rest[joint.parent] + vec(joint.offset);
  }
  auto descends = [&](std::uint32_t j, std::uint32_t ancestor) {
    for (std::uint32_t k = clip.joints[j].parent; k != motion::kNoJoint;
         k = clip.joints[k].parent) {
      if (k == ancestor) return true;
    }
    return false;
  };

  // Which joint moves each part, and whether the action plays that part.
  std::vector<std::uint32_t> joint_of(parts, motion::kNoJoint);
  std::vector<std::uint8_t> plays(parts, 0);
  for (const lang::JointPart& jp : motion.joints) {
    const std::uint32_t p = skeleton.find_part(jp.part);
    if (p == kNoIndex || jp.joint >= joints) continue;
    joint_of[p] = jp.joint;
    plays[p] = jp.plays ? 1 : 0;
  }

  // Each part's rest alignment A: the model's rest bone onto the file's.
  std::vector<Mat3> align(parts), align_inverse(parts);
  for (std::size_t p = 0; p < parts; ++p) {
    const std::uint32_t parent = skeleton.parent(p);
    align[p] = parent == kNoIndex ? Mat3{} : align[parent];  // a leaf follows its parent's bone
    const std::uint32_t j = joint_of[p];
    if (j == motion::kNoJoint || parent == kNoIndex) {
      align_inverse[p] = align[p].transposed();
      continue;
    }
    std::size_t child = parts;
    for (std::size_t c = p + 1; c < parts && child == parts; ++c) {
      if (skeleton.parent(c) == p) child = c;
    }
    Vec3f model_bone, file_bone;
    if (child < parts) {
      model_bone = skeleton.rest_position(child) - skeleton.rest_position(p);
      const std::uint32_t k = joint_of[child];
      if (k != motion::kNoJoint && descends(k, j)) file_bone = rest[k] - rest[j];
    }
    if (length(file_bone) == 0 && length(model_bone) > 0) {
      // The child joint (or End Site) whose bone lies nearest the model's: a chest's neck,
      // not its shoulders.
      const Vec3f want = normalize(model_bone);
      float best = -2;
      auto consider = [&](Vec3f bone) {
        if (length(bone) == 0) return;
        const float along = dot(normalize(bone), want);
        if (along > best) best = along, file_bone = bone;
      };
      for (std::size_t k = j + 1; k < joints; ++k) {
        if (clip.joints[k].parent == j) consider(vec(clip.joints[k].offset));
      }
      if (clip.joints[j].has_end) consider(vec(clip.joints[j].end));
    }
    if (length(model_bone) > 0 && length(file_bone) > 0) {
      align[p] = rotation_between(normalize(model_bone), normalize(file_bone));
    }
    align_inverse[p] = align[p].transposed();
  }

  // The frames played, and the scale of the root's travel.
  const double ft = clip.frame_time;
  const std::uint32_t last_frame = clip.frame_count - 1;
  const auto frame_at = [&](double seconds) {
    return static_cast<std::uint32_t>(
        std::clamp(std::round(seconds / ft), 0.0, static_cast<double>(last_frame)));
  };
  const std::uint32_t f0 = frame_at(motion.first);
  const std::uint32_t f1 = std::max(f0, frame_at(motion.last));
  const std::uint32_t frames = f1 - f0 + 1;
  float file_height = 0, model_height = 0;
  for (std::size_t j = 0; j < joints; ++j)
    file_height = std::max(file_height, rest[0].y - rest[j].y);
  for (std::size_t p = 0; p < parts; ++p) {
    model_height =
        std::max(model_height, skeleton.rest_position(0).y - skeleton.rest_position(p).y);
  }
  const double scale = file_height > 0 && model_height > 0 ? model_height / file_height : 0.01;

  // One rotation curve a played part; for the root, its bob (y) and, unless in place, its
  // travel (x, z).
  const double frames_per_second = motion.speed / ft;
  std::vector<std::size_t> rotation_of(parts, ~std::size_t{0});
  std::array<std::size_t, 3> position_of;  // of the root's x, y, z; only y is a DOF's
  position_of.fill(~std::size_t{0});
  for (std::size_t p = 0; p < parts; ++p) {
    if (!plays[p]) continue;
    rotation_of[p] = curves.rotations.size();
    PartRotation r;
    r.part = static_cast<std::uint32_t>(p);
    r.curve.keys.reserve(frames);
    r.curve.frames_per_second = frames_per_second;
    r.curve.loops = motion.loops;
    r.curve.pitch_sign = skeleton.pitch_sign(p);
    curves.rotations.push_back(std::move(r));
    if (skeleton.parent(p) != kNoIndex) continue;
    position_of[1] = curves.positions.size();
    DofCurve bob;
    bob.dof = position_dof(p) + 1;
    bob.curve.values.reserve(frames);
    bob.curve.frames_per_second = frames_per_second;
    bob.curve.loops = motion.loops;
    curves.positions.push_back(std::move(bob));
    if (motion.in_place) continue;
    for (motion::Curve* c : {&curves.travel.x, &curves.travel.z}) {
      c->values.reserve(frames);
      c->frames_per_second = frames_per_second;
      c->loops = motion.loops;
    }
  }
  if (curves.rotations.empty()) return curves;

  std::vector<motion::Quat> world(joints);
  std::vector<Mat3> model_world(parts);
  for (std::uint32_t f = f0; f <= f1; ++f) {
    for (std::size_t j = 0; j < joints; ++j) {
      const std::uint32_t parent = clip.joints[j].parent;
      world[j] = parent == motion::kNoJoint
                     ? clip.rotation(f, static_cast<std::uint32_t>(j))
                     : world[parent] * clip.rotation(f, static_cast<std::uint32_t>(j));
    }
    for (std::size_t p = 0; p < parts; ++p) {
      const std::uint32_t parent = skeleton.parent(p), j = joint_of[p];
      model_world[p] = j != motion::kNoJoint ? align_inverse[p] * matrix(world[j]) * align[p]
                       : parent == kNoIndex  ? Mat3{}
                                             : model_world[parent];
      if (!plays[p]) continue;
      const Mat3 local =
          parent == kNoIndex ? model_world[p] : model_world[parent].transposed() * model_world[p];
      std::array<float, 3> angles = angles_from_rotation(local);
      angles[0] *= skeleton.pitch_sign(p);
      RotationCurve& curve = curves.rotations[rotation_of[p]].curve;
      if (!curve.keys.empty()) {
        for (std::uint32_t axis = 0; axis < 3; ++axis) {
          angles[axis] = unwrap(angles[axis], curve.keys.back().angles[axis]);
        }
      }
      curve.add_key(local, angles);
      if (parent == kNoIndex) {
        const motion::Vec3 at = clip.root_positions[f], from = clip.root_positions[f0];
        curves.positions[position_of[1]].curve.values.push_back(
            static_cast<float>((at.y - from.y) * scale));
        if (!motion.in_place) {
          curves.travel.x.values.push_back(static_cast<float>((at.x - from.x) * scale));
          curves.travel.z.values.push_back(static_cast<float>((at.z - from.z) * scale));
        }
      }
    }
  }
  return curves;
}

}  // namespace improv::rig
