#pragma once
// Deformation DOFs (paper, "Degrees Of Freedom": "the author must provide a 'deformation
// target,' a version of the model (or just some parts of the model) in which some vertices have
// been moved. For each deformation target, the Improv system detects which vertices have been
// moved, and builds a data structure containing the x,y,z displacement for each such vertex").
//
// A deformed mesh is the base plus Σ weightₖ · displacementₖ over its targets: linear in each
// weight, so SMILE = 0.5 is half a smile and SMILE = −1 moves every mouth vertex the other way,
// a frown (the paper: "negative values for SMILE, to make the face frown"), and weights past 1
// extrapolate.

#include <cstdint>
#include <span>
#include <vector>

#include "rig/skeleton.h"

namespace improv::rig {

// A triangle mesh in its part's frame, metres.
struct Mesh {
  std::vector<Vec3f> vertices;
  std::vector<std::uint32_t> triangles;  // three vertex indices a triangle
};

// Only the vertices a target moves, with their displacements (sorted by vertex).
struct DeformationTarget {
  std::vector<std::uint32_t> vertices;
  std::vector<Vec3f> displacements;
};

// Detects the moved vertices of `moved` (the base mesh's vertices, some displaced) against
// `base`: those that moved further than `epsilon` metres. `moved` must have as many vertices as
// `base` (extra ones are ignored, missing ones count as unmoved).
DeformationTarget make_target(const Mesh& base, std::span<const Vec3f> moved,
                              float epsilon = 1e-6f);

// out = base + Σ weights[k] · targets[k] (out.size() must be base.vertices.size(); weights as
// many as targets). No allocation.
void deform(const Mesh& base, std::span<const DeformationTarget> targets,
            std::span<const float> weights, std::span<Vec3f> out);

// The built-in `face` shape: a procedural head (an ellipsoid of `size`, facing +z, centred on
// the origin) with the humanoid's two targets, SMILE (mouth corners up, lower lip stretched) and
// BLINK (upper eyelids down).
struct Face {
  Mesh mesh;
  DeformationTarget smile, blink;
  // Mouth corners and the lip centre, eye lids: vertices tests and viewers can follow.
  std::uint32_t mouth_corner_left = 0, mouth_corner_right = 0, lip_centre = 0, eyelid_left = 0;
};

Face make_face(Vec3f size);

}  // namespace improv::rig
