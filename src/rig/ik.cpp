#include "rig/ik.h"

#include <algorithm>
#include <cmath>

namespace improv::rig {

namespace {

// Turns joint `joint` by `rotation` (a rotation in the actor's frame about the joint), then
// recomputes the transforms below it.
void rotate_joint(const Skeleton& skeleton, std::uint32_t joint, const Mat3& rotation,
                  std::span<Mat3> local, std::span<Transform> model_space) {
  Mat3 world = rotation * model_space[joint].rotation;
  std::uint32_t parent = skeleton.parent(joint);
  local[joint] = parent == kNoIndex ? world : model_space[parent].rotation.transposed() * world;
  model_space[joint].rotation = world;
  forward_kinematics_from(skeleton, local, joint + 1, model_space, skeleton.subtree_end(joint));
}

// The start of bone i of the chain and its end (the next joint, or the effector).
Vec3f bone_end(const IkChain& chain, std::size_t i, std::span<const Transform> model_space) {
  std::uint32_t end = i + 1 < chain.joint_count ? chain.joints[i + 1] : chain.effector;
  return model_space[end].translation;
}

}  // namespace

IkChain make_chain(const Skeleton& skeleton, std::uint32_t effector) {
  IkChain chain;
  chain.effector = effector;
  if (effector >= skeleton.part_count()) return chain;
  std::array<std::uint32_t, kMaxChainJoints> upward{};
  std::uint32_t count = 0;
  std::uint32_t joint = skeleton.parent(effector);
  while (joint != kNoIndex && skeleton.parent(joint) != kNoIndex && count < kMaxChainJoints) {
    upward[count++] = joint;
    std::uint32_t above = skeleton.parent(joint);
    if (skeleton.parent(above) == kNoIndex || skeleton.child_count(above) != 1) {
      if (count == 1 && skeleton.parent(above) != kNoIndex) upward[count++] = above;
      break;
    }
    joint = above;
  }
  chain.joint_count = count;
  for (std::uint32_t i = 0; i < count; ++i) chain.joints[i] = upward[count - 1 - i];
  return chain;
}

float chain_reach(const IkChain& chain, std::span<const Transform> model_space) {
  float reach = 0;
  for (std::size_t i = 0; i < chain.joint_count; ++i) {
    reach += length(bone_end(chain, i, model_space) - model_space[chain.joints[i]].translation);
  }
  return reach;
}

Vec3f reachable_target(const IkChain& chain, std::span<const Transform> model_space, Vec3f target,
                       const bool fixed[3]) {
  if (chain.joint_count == 0) return target;
  const Vec3f top = model_space[chain.joints[0]].translation;
  const float reach = chain_reach(chain, model_space) * 0.9999f;
  float t[3] = {target.x - top.x, target.y - top.y, target.z - top.z};
  float fixed_squared = 0, free_squared = 0;
  for (int axis = 0; axis < 3; ++axis)
    (fixed[axis] ? fixed_squared : free_squared) += t[axis] * t[axis];
  if (fixed_squared >= reach * reach || fixed_squared + free_squared <= reach * reach) {
    return target;
  }
  float scale = std::sqrt((reach * reach - fixed_squared) / free_squared);
  for (int axis = 0; axis < 3; ++axis) {
    if (!fixed[axis]) t[axis] *= scale;
  }
  return {top.x + t[0], top.y + t[1], top.z + t[2]};
}

void solve_two_bone(const Skeleton& skeleton, const IkChain& chain, Vec3f target,
                    std::span<Mat3> local, std::span<Transform> model_space) {
  std::uint32_t top = chain.joints[0], middle = chain.joints[1];
  Vec3f a = model_space[top].translation, b = model_space[middle].translation;
  Vec3f c = model_space[chain.effector].translation;
  float upper = length(b - a), lower = length(c - b);
  if (upper <= 0 || lower <= 0) return;
  // 1. The middle joint: the angle at b that makes |c − a| the target's distance.
  float reach =
      std::clamp(length(target - a), std::fabs(upper - lower) + 1e-5f, upper + lower - 1e-5f);
  Vec3f to_top = normalize(a - b), to_end = normalize(c - b);
  float current = std::acos(std::clamp(dot(to_top, to_end), -1.0f, 1.0f));
  float wanted = std::acos(std::clamp(
      (upper * upper + lower * lower - reach * reach) / (2 * upper * lower), -1.0f, 1.0f));
  Vec3f axis = cross(to_top, to_end);
  if (length(axis) < 1e-4f) axis = model_space[middle].rotation * Vec3f{1, 0, 0};
  axis = normalize(axis);
  // Rotating the lower bone about (a − b) × (c − b) opens the angle at b.
  if (std::fabs(wanted - current) > 0) {
    rotate_joint(skeleton, middle, axis_angle(axis, wanted - current), local, model_space);
  }
  // 2. The top joint: the smallest swing that points a → c at the target.
  Vec3f now = normalize(model_space[chain.effector].translation - a);
  Vec3f goal = normalize(target - a);
  if (length(target - a) > 0) {
    rotate_joint(skeleton, top, rotation_between(now, goal), local, model_space);
  }
}

void solve_fabrik(const Skeleton& skeleton, const IkChain& chain, Vec3f target,
                  std::span<Mat3> local, std::span<Transform> model_space,
                  const FabrikOptions& options) {
  const std::size_t n = chain.joint_count;  // bones; points 0..n
  std::array<Vec3f, kMaxChainJoints + 1> p;
  std::array<float, kMaxChainJoints> bone;
  for (std::size_t i = 0; i < n; ++i) p[i] = model_space[chain.joints[i]].translation;
  p[n] = model_space[chain.effector].translation;
  for (std::size_t i = 0; i < n; ++i) bone[i] = length(p[i + 1] - p[i]);
  const Vec3f base = p[0];
  const float max_bend = options.max_bend_degrees * 3.14159265f / 180.0f;
  const float cos_max = std::cos(max_bend);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (length(p[n] - target) < options.tolerance) break;
    // Backward: from the target to the base.
    p[n] = target;
    for (std::size_t i = n; i-- > 0;) p[i] = p[i + 1] + normalize(p[i] - p[i + 1]) * bone[i];
    // Forward: from the base out, bending no joint past its limit.
    p[0] = base;
    for (std::size_t i = 0; i < n; ++i) {
      Vec3f direction = normalize(p[i + 1] - p[i]);
      if (i > 0) {
        Vec3f previous = normalize(p[i] - p[i - 1]);
        if (dot(previous, direction) < cos_max) {
          Vec3f axis = cross(previous, direction);
          if (length(axis) < 1e-6f) axis = cross(previous, Vec3f{1, 0, 0});
          if (length(axis) < 1e-6f) axis = cross(previous, Vec3f{0, 1, 0});
          direction = axis_angle(normalize(axis), max_bend) * previous;
        }
      }
      p[i + 1] = p[i] + direction * bone[i];
    }
  }
  // Turn each joint, top first, so its bone points where FABRIK put it.
  for (std::size_t i = 0; i < n; ++i) {
    Vec3f start = model_space[chain.joints[i]].translation;
    Vec3f now = normalize(bone_end(chain, i, model_space) - start);
    Vec3f goal = normalize(p[i + 1] - start);
    rotate_joint(skeleton, chain.joints[i], rotation_between(now, goal), local, model_space);
  }
}

void solve_ik(const Skeleton& skeleton, const IkChain& chain, Vec3f target, std::span<Mat3> local,
              std::span<Transform> model_space, const FabrikOptions& options) {
  if (chain.joint_count == 0) return;
  if (chain.joint_count == 2) return solve_two_bone(skeleton, chain, target, local, model_space);
  if (chain.joint_count > 2)
    return solve_fabrik(skeleton, chain, target, local, model_space, options);
  // One joint: aim it.
  std::uint32_t joint = chain.joints[0];
  Vec3f start = model_space[joint].translation;
  Vec3f now = normalize(model_space[chain.effector].translation - start);
  Vec3f goal = normalize(target - start);
  if (length(target - start) > 0) {
    rotate_joint(skeleton, joint, rotation_between(now, goal), local, model_space);
  }
}

}  // namespace improv::rig
