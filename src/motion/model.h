#pragma once
// A model's articulated body as runtime data (paper, "Geometry" and "Degrees Of Freedom"): its
// parts, joined by rotational joints, and its deformations. Produced alike by the language's
// resolver (`define MODEL "lamp" { … }`, the prelude's humanoid) and by the importers of
// animation tools' files (`define MODEL "robot" from "robot.glb"`, io/gltf_reader.h), so that
// neither has to make the other's types; rig::Skeleton compiles it for the body. Names are the
// author's or the file's text: the language interns them where it looks them up.
//
// Axes and units as everywhere in the project (rig/skeleton.h): y up, the model faces +z, its
// left is +x; metres. At rest (every DOF 0) a part's axes are its parent's, so a part is placed
// by its joint's offset from its parent's joint alone.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "motion/clip.h"

namespace improv::motion {

inline constexpr std::uint32_t kNoPart = 0xffffffffu;

struct Part {
  std::string name;
  std::uint32_t parent = kNoPart;  // index into Model::parts, parents first; kNoPart: the root
  Vec3 at;                         // the joint's position in the parent's frame, metres
  Vec3 size{0.1, 0.1, 0.1};        // extents of its shape, metres
  Vec3 center;                     // the shape's centre relative to the joint, metres
  bool flip_pitch = false;         // a positive pitch turns this part the other way (arms)
  std::string shape;               // box (when empty), sphere, cylinder, face; none: not drawn
  std::string color;               // "#c08040" or a colour name; empty: the viewer's grey
};

struct Deform {
  std::string name;              // SMILE
  std::uint32_t part = kNoPart;  // the part it deforms, if the author said
};

// The files a viewer loads to draw a model's own mesh and skin in place of its parts' shapes
// (three.js reads the same glTF file the importer read): the file, then each buffer or image
// it names by a relative URI, as read, so a viewer never needs the disk.
struct Mesh {
  struct File {
    std::string uri;  // files[0]: the model file's own name; then the URIs as the file says
    std::string bytes;
  };
  std::vector<File> files;
  // The file's node each part is (glTF's node index, by part): a viewer poses that node by its
  // part, keeping the node's own rest rotation and scale, which the part's frame leaves out.
  std::vector<std::uint32_t> nodes;
};

struct Model {
  std::vector<Part> parts;  // the first part is the root
  std::vector<Deform> deforms;
  std::shared_ptr<const Mesh> mesh;  // a model read from a file with a mesh; else none

  // The part named `name` (exactly), kNoPart when the model has none.
  std::uint32_t find_part(const std::string& name) const;
};

}  // namespace improv::motion
