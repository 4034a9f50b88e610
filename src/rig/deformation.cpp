#include "rig/deformation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace improv::rig {

DeformationTarget make_target(const Mesh& base, std::span<const Vec3f> moved, float epsilon) {
  DeformationTarget target;
  const std::size_t n = std::min(base.vertices.size(), moved.size());
  for (std::size_t i = 0; i < n; ++i) {
    Vec3f d = moved[i] - base.vertices[i];
    if (length(d) > epsilon) {
      target.vertices.push_back(static_cast<std::uint32_t>(i));
      target.displacements.push_back(d);
    }
  }
  return target;
}

void deform(const Mesh& base, std::span<const DeformationTarget> targets,
            std::span<const float> weights, std::span<Vec3f> out) {
  std::copy(base.vertices.begin(), base.vertices.end(), out.begin());
  for (std::size_t k = 0; k < targets.size() && k < weights.size(); ++k) {
    float w = weights[k];
    if (w == 0) continue;
    const DeformationTarget& target = targets[k];
    for (std::size_t i = 0; i < target.vertices.size(); ++i) {
      out[target.vertices[i]] = out[target.vertices[i]] + target.displacements[i] * w;
    }
  }
}

Face make_face(Vec3f size) {
  // A latitude-longitude ellipsoid: rings from the crown (0) to the chin (kRings), kSegments
  // around, longitude 0 at the front (+z), positive towards +x (the actor's left).
  constexpr int kRings = 16, kSegments = 24;
  const float rx = size.x / 2, ry = size.y / 2, rz = size.z / 2;
  const float pi = std::numbers::pi_v<float>;
  Face face;
  Mesh& mesh = face.mesh;
  for (int r = 0; r <= kRings; ++r) {
    float polar = pi * static_cast<float>(r) / kRings;
    for (int s = 0; s < kSegments; ++s) {
      float around = 2 * pi * static_cast<float>(s) / kSegments;
      mesh.vertices.push_back({rx * std::sin(polar) * std::sin(around), ry * std::cos(polar),
                               rz * std::sin(polar) * std::cos(around)});
    }
  }
  for (int r = 0; r < kRings; ++r) {
    for (int s = 0; s < kSegments; ++s) {
      std::uint32_t a = r * kSegments + s, b = r * kSegments + (s + 1) % kSegments;
      std::uint32_t c = a + kSegments, d = b + kSegments;
      mesh.triangles.insert(mesh.triangles.end(), {a, c, b, b, c, d});
    }
  }
  auto index = [](int ring, int segment) {
    return static_cast<std::uint32_t>(ring * kSegments + (segment + kSegments) % kSegments);
  };
  // The mouth: ring 11 (below the middle), segments −3..3 across the front. A smile lifts the
  // corners most and the centre a little less than nothing (the lip stretches); a frown is the
  // same displacement reversed.
  std::vector<Vec3f> smiling = mesh.vertices;
  constexpr int kMouthRing = 11;
  for (int s = -3; s <= 3; ++s) {
    float across = static_cast<float>(s) / 3;  // −1 right corner … 1 left corner
    float lift = ry * (0.12f * across * across - 0.02f);
    for (int ring = kMouthRing - 1; ring <= kMouthRing + 1; ++ring) {
      float falloff = ring == kMouthRing ? 1.0f : 0.4f;
      smiling[index(ring, s)].y += lift * falloff;
      smiling[index(ring, s)].z += std::fabs(across) * rz * 0.03f * falloff;
    }
  }
  face.smile = make_target(mesh, smiling);
  face.mouth_corner_left = index(kMouthRing, 3);
  face.mouth_corner_right = index(kMouthRing, -3);
  face.lip_centre = index(kMouthRing, 0);
  // The eyes: ring 6, segments ±2..±4; a blink pulls the upper lids (rings 5 and 6) down.
  std::vector<Vec3f> blinking = mesh.vertices;
  for (int side : {-1, 1}) {
    for (int s = 2; s <= 4; ++s) {
      blinking[index(5, side * s)].y -= ry * 0.08f;
      blinking[index(6, side * s)].y -= ry * 0.04f;
    }
  }
  face.blink = make_target(mesh, blinking);
  face.eyelid_left = index(5, 3);
  return face;
}

}  // namespace improv::rig
