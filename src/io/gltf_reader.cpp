#include "io/gltf_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>  // tinygltf writes with it, though we never do
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

// tinygltf reads the JSON and the buffers; we read no images (a viewer decodes them) and no
// files (FsCallbacks below).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_FS
#define TINYGLTF_USE_CPP14
#include <tiny_gltf.h>

namespace improv::io {
namespace {

using motion::Quat;
using motion::Vec3;

// Thrown inside the reader with the message of the one error; caught at its entry.
struct Refused {
  std::string why;
};

[[noreturn]] void refuse(std::string why) { throw Refused{std::move(why)}; }

// --- the JSON's size, counted before tinygltf builds anything --------------------------------

// Counts the JSON's values without building them, so that no input makes tinygltf hold more
// than the limit of values (a glTF's bulk is its buffers: its JSON is small).
class Counter : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit Counter(std::size_t limit) : limit_(limit) {}
  bool null() override { return count(); }
  bool boolean(bool) override { return count(); }
  bool number_integer(number_integer_t) override { return count(); }
  bool number_unsigned(number_unsigned_t) override { return count(); }
  bool number_float(number_float_t, const string_t&) override { return count(); }
  bool string(string_t&) override { return count(); }
  bool binary(binary_t&) override { return count(); }
  bool start_object(std::size_t) override { return count(); }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return count(); }
  bool end_array() override { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    error = e.what();
    return false;
  }
  std::size_t values = 0;
  std::string error;

 private:
  bool count() { return ++values <= limit_; }
  std::size_t limit_;
};

void check_json_size(std::string_view json, const GltfLimits& limits) {
  Counter counter(limits.max_json_values);
  nlohmann::json::sax_parse(json.begin(), json.end(), &counter);
  if (counter.values > limits.max_json_values) {
    refuse(fmt::format("its JSON holds more than {} values", limits.max_json_values));
  }
  if (!counter.error.empty()) {
    std::string why = counter.error;
    if (auto at = why.find("] "); at != std::string::npos) why = why.substr(at + 2);
    refuse(fmt::format("its JSON is malformed: {}", why));
  }
}

// The JSON chunk of a .glb (magic "glTF", version 2, then a JSON chunk).
std::string_view glb_json(std::string_view bytes) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  if (bytes.size() < 20) refuse("it is too short for a binary glTF (.glb)");
  if (bytes.substr(0, 4) != "glTF") refuse("it is not a binary glTF: it does not start with glTF");
  if (u32(4) != 2) refuse(fmt::format("it is binary glTF version {}; only 2 is read", u32(4)));
  if (u32(8) > bytes.size()) {
    refuse(fmt::format("it is truncated: its header says {} bytes, the file has {}", u32(8),
                       bytes.size()));
  }
  const std::uint32_t length = u32(12);
  if (u32(16) != 0x4e4f534a) refuse("its first chunk is not JSON");
  if (length > bytes.size() - 20) refuse("it is truncated in its JSON chunk");
  return bytes.substr(20, length);
}

// --- the file's data, checked --------------------------------------------------------------

std::size_t components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

// Accessor `index` as floats, `want` components an element; every range checked.
std::vector<float> read_floats(const tinygltf::Model& m, int index, std::size_t want,
                               std::string_view what) {
  if (index < 0 || static_cast<std::size_t>(index) >= m.accessors.size()) {
    refuse(fmt::format("{} names accessor {}, which it does not have", what, index));
  }
  const tinygltf::Accessor& a = m.accessors[index];
  const std::string where = fmt::format("accessor {} ({})", index, what);
  if (components(a.type) != want) {
    refuse(fmt::format("{} has {} components an element; {} are needed", where, components(a.type),
                       want));
  }
  if (a.sparse.isSparse) refuse(fmt::format("{} is sparse, which is not read", where));
  std::size_t size = 0;
  bool normalized_int = false;
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      size = 4;
      break;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      size = 1, normalized_int = true;
      break;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      size = 2, normalized_int = true;
      break;
    default:
      refuse(fmt::format("{} is not of floats", where));
  }
  if (normalized_int && !a.normalized)
    refuse(fmt::format("{} is of integers, not normalized", where));
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= m.bufferViews.size()) {
    refuse(
        fmt::format("{} names buffer view {}, which the file does not have", where, a.bufferView));
  }
  const tinygltf::BufferView& view = m.bufferViews[a.bufferView];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= m.buffers.size()) {
    refuse(fmt::format("buffer view {} names buffer {}, which the file does not have", a.bufferView,
                       view.buffer));
  }
  const std::vector<unsigned char>& data = m.buffers[view.buffer].data;
  const std::uint64_t element = size * want;
  const std::uint64_t stride = view.byteStride ? view.byteStride : element;
  const std::uint64_t begin = std::uint64_t{view.byteOffset} + a.byteOffset;
  if (std::uint64_t{view.byteOffset} + view.byteLength > data.size() || stride < element ||
      (a.count > 0 && begin + stride * (std::uint64_t{a.count} - 1) + element >
                          view.byteOffset + view.byteLength)) {
    refuse(fmt::format("{} reaches past the end of its buffer", where));
  }
  std::vector<float> out(a.count * want);
  for (std::size_t i = 0; i < a.count; ++i) {
    const unsigned char* at = data.data() + begin + stride * i;
    for (std::size_t c = 0; c < want; ++c) {
      float v = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
          std::memcpy(&v, at + 4 * c, 4);
          break;
        case TINYGLTF_COMPONENT_TYPE_BYTE:
          v = std::max(static_cast<float>(static_cast<std::int8_t>(at[c])) / 127.0f, -1.0f);
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          v = at[c] / 255.0f;
          break;
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
          std::int16_t s;
          std::memcpy(&s, at + 2 * c, 2);
          v = std::max(s / 32767.0f, -1.0f);
          break;
        }
        default: {
          std::uint16_t s;
          std::memcpy(&s, at + 2 * c, 2);
          v = s / 65535.0f;
        }
      }
      if (!std::isfinite(v)) refuse(fmt::format("{} holds a value that is not finite", where));
      out[i * want + c] = v;
    }
  }
  return out;
}

Quat normalized(Quat q, std::string_view what) {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(n > 1e-6) || !std::isfinite(n)) refuse(fmt::format("{} is not a rotation", what));
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Quat conjugate(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }

Vec3 rotate(const Quat& q, const Vec3& v) {
  const Quat r = q * Quat{0, v.x, v.y, v.z} * conjugate(q);
  return {r.x, r.y, r.z};
}

Quat slerp(Quat a, Quat b, double t) {
  double d = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (d < 0) b = {-b.w, -b.x, -b.y, -b.z}, d = -d;
  double wa = 1 - t, wb = t;
  if (d < 0.9995) {
    const double angle = std::acos(std::min(d, 1.0)), s = std::sin(angle);
    wa = std::sin((1 - t) * angle) / s;
    wb = std::sin(t * angle) / s;
  }
  return normalized(
      {wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z},
      "an interpolated rotation");
}

// A node's rest transform: translation, rotation, uniform-enough scale.
struct Trs {
  Vec3 t;
  Quat r;
  Vec3 s{1, 1, 1};
};

Trs rest_of(const tinygltf::Node& node, std::size_t index) {
  const std::string what = fmt::format("node {}", index);
  auto finite = [&](const std::vector<double>& v) {
    for (double x : v) {
      if (!std::isfinite(x) || std::abs(x) > 1e7) refuse(fmt::format("{} has a bad number", what));
    }
  };
  Trs trs;
  if (node.matrix.size() == 16) {
    finite(node.matrix);
    const std::vector<double>& m = node.matrix;  // column-major
    trs.t = {m[12], m[13], m[14]};
    double sx = std::hypot(m[0], m[1], m[2]), sy = std::hypot(m[4], m[5], m[6]),
           sz = std::hypot(m[8], m[9], m[10]);
    if (!(sx > 1e-9 && sy > 1e-9 && sz > 1e-9)) refuse(fmt::format("{}'s matrix is flat", what));
    trs.s = {sx, sy, sz};
    const double r00 = m[0] / sx, r10 = m[1] / sx, r20 = m[2] / sx, r01 = m[4] / sy,
                 r11 = m[5] / sy, r21 = m[6] / sy, r02 = m[8] / sz, r12 = m[9] / sz,
                 r22 = m[10] / sz;
    const double trace = r00 + r11 + r22;
    Quat q;
    if (trace > 0) {
      const double s = std::sqrt(trace + 1) * 2;
      q = {s / 4, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s};
    } else if (r00 > r11 && r00 > r22) {
      const double s = std::sqrt(1 + r00 - r11 - r22) * 2;
      q = {(r21 - r12) / s, s / 4, (r01 + r10) / s, (r02 + r20) / s};
    } else if (r11 > r22) {
      const double s = std::sqrt(1 + r11 - r00 - r22) * 2;
      q = {(r02 - r20) / s, (r01 + r10) / s, s / 4, (r12 + r21) / s};
    } else {
      const double s = std::sqrt(1 + r22 - r00 - r11) * 2;
      q = {(r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, s / 4};
    }
    trs.r = normalized(q, what + "'s matrix");
    return trs;
  }
  if (!node.matrix.empty()) refuse(fmt::format("{}'s matrix does not have 16 numbers", what));
  finite(node.translation);
  finite(node.rotation);
  finite(node.scale);
  if (node.translation.size() == 3)
    trs.t = {node.translation[0], node.translation[1], node.translation[2]};
  if (node.rotation.size() == 4) {
    trs.r = normalized({node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]},
                       what + "'s rotation");
  }
  if (node.scale.size() == 3) trs.s = {node.scale[0], node.scale[1], node.scale[2]};
  return trs;
}

// A node's frame in the model: its rotation and its ancestors' (scale left out), the scale
// they add up to (exact for the uniform scales files use), and its origin.
struct Frame {
  Quat r;
  Vec3 scale{1, 1, 1};
  Vec3 origin;
};

// The largest distance from the model's origin, and the largest scale, a node may come to.
constexpr double kFarthest = 1e7;

Frame child_frame(const Frame& parent, const Trs& local, std::size_t index) {
  Frame f;
  const Vec3 scaled{local.t.x * parent.scale.x, local.t.y * parent.scale.y,
                    local.t.z * parent.scale.z};
  const Vec3 moved = rotate(parent.r, scaled);
  f.origin = {parent.origin.x + moved.x, parent.origin.y + moved.y, parent.origin.z + moved.z};
  f.r = parent.r * local.r;
  f.scale = {parent.scale.x * local.s.x, parent.scale.y * local.s.y, parent.scale.z * local.s.z};
  for (double v : {f.origin.x, f.origin.y, f.origin.z, f.scale.x, f.scale.y, f.scale.z}) {
    // A chain of large scales or translations multiplies up past any stage.
    if (!(std::fabs(v) <= kFarthest)) {
      refuse(
          fmt::format("node {} lies too far away (more than {} from the origin, or scaled "
                      "more than that)",
                      index, kFarthest));
    }
  }
  return f;
}

// --- the skeleton --------------------------------------------------------------------------

struct Skeleton {
  std::vector<std::uint32_t> parent_node;  // by node; kNoPart for a root
  std::vector<std::uint32_t> part_node;    // by part; kNoPart for a synthetic root
  std::vector<std::uint32_t> part_parent;  // by part
  std::vector<Frame> rest;                 // by node (only the needed ones are meaningful)
  std::vector<std::uint32_t> needed;       // the joints' nodes and their ancestors, parents first
};

Skeleton skeleton_of(const tinygltf::Model& m, const GltfLimits& limits, motion::Model& model) {
  const std::size_t n = m.nodes.size();
  Skeleton s;
  s.parent_node.assign(n, motion::kNoPart);
  for (std::size_t i = 0; i < n; ++i) {
    for (int c : m.nodes[i].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= n) {
        refuse(fmt::format("node {} has a child {}, which the file does not have", i, c));
      }
      if (s.parent_node[c] != motion::kNoPart || static_cast<std::size_t>(c) == i) {
        refuse(fmt::format("node {} is a child twice (the nodes must form trees)", c));
      }
      s.parent_node[c] = static_cast<std::uint32_t>(i);
    }
  }
  // A cycle: a chain of parents longer than the nodes.
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t steps = 0;
    for (std::uint32_t p = s.parent_node[i]; p != motion::kNoPart; p = s.parent_node[p]) {
      if (++steps > n) refuse(fmt::format("node {} is its own ancestor (a cycle)", i));
    }
  }
  // The joints: the first skin's, else every node.
  std::vector<std::uint8_t> is_joint(n, 0);
  if (!m.skins.empty()) {
    for (int j : m.skins[0].joints) {
      if (j < 0 || static_cast<std::size_t>(j) >= n) {
        refuse(fmt::format("skin 0 names joint node {}, which the file does not have", j));
      }
      if (is_joint[j]) refuse(fmt::format("skin 0 names node {} twice", j));
      is_joint[j] = 1;
    }
  } else {
    std::fill(is_joint.begin(), is_joint.end(), 1);
  }
  // Depth first from the roots, so parents come first; a joint's parent part is its nearest
  // ancestor that is a joint.
  std::vector<std::uint32_t> order, stack;
  for (std::size_t i = n; i-- > 0;) {
    if (s.parent_node[i] == motion::kNoPart) stack.push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<std::uint32_t> part_of(n, motion::kNoPart);
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    order.push_back(i);
    const auto& children = m.nodes[i].children;
    for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back(*c);
  }
  std::size_t joints = 0, roots = 0;
  for (std::uint32_t i : order) {
    if (!is_joint[i]) continue;
    ++joints;
    std::uint32_t a = s.parent_node[i];
    while (a != motion::kNoPart && !is_joint[a]) a = s.parent_node[a];
    roots += a == motion::kNoPart;
  }
  if (joints == 0) refuse("it has no nodes to make parts of");
  if (joints + (roots > 1) > limits.max_joints) {
    refuse(fmt::format("it has {} joints; a model has at most {}", joints, limits.max_joints));
  }
  if (roots > 1) {  // several top joints hang on one root at the origin
    s.part_node.push_back(motion::kNoPart);
    s.part_parent.push_back(motion::kNoPart);
  }
  for (std::uint32_t i : order) {
    if (!is_joint[i]) continue;
    std::uint32_t a = s.parent_node[i];
    while (a != motion::kNoPart && !is_joint[a]) a = s.parent_node[a];
    part_of[i] = static_cast<std::uint32_t>(s.part_node.size());
    s.part_node.push_back(i);
    s.part_parent.push_back(a != motion::kNoPart ? part_of[a] : roots > 1 ? 0 : motion::kNoPart);
  }
  // The nodes whose frames matter: the joints and their ancestors, parents first (in `order`).
  std::vector<std::uint8_t> needed(n, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!is_joint[i]) continue;
    for (std::uint32_t a = i; a != motion::kNoPart && !needed[a]; a = s.parent_node[a])
      needed[a] = 1;
  }
  s.rest.resize(n);
  for (std::uint32_t i : order) {
    if (!needed[i]) continue;
    s.needed.push_back(i);
    const Trs local = rest_of(m.nodes[i], i);
    s.rest[i] = child_frame(
        s.parent_node[i] == motion::kNoPart ? Frame{} : s.rest[s.parent_node[i]], local, i);
  }
  // The parts: names from the nodes, joints placed by their rest positions.
  std::vector<std::string> taken;
  for (std::size_t p = 0; p < s.part_node.size(); ++p) {
    motion::Part part;
    const std::uint32_t i = s.part_node[p];
    std::string base = i == motion::kNoPart      ? "root"
                       : m.nodes[i].name.empty() ? fmt::format("node{}", i)
                                                 : m.nodes[i].name;
    part.name = base;
    for (int k = 2; std::find(taken.begin(), taken.end(), part.name) != taken.end(); ++k) {
      part.name = fmt::format("{}_{}", base, k);
    }
    taken.push_back(part.name);
    part.parent = s.part_parent[p];
    const Vec3 at = i == motion::kNoPart ? Vec3{} : s.rest[i].origin;
    const Vec3 from = part.parent == motion::kNoPart || s.part_node[part.parent] == motion::kNoPart
                          ? Vec3{}
                          : s.rest[s.part_node[part.parent]].origin;
    part.at =
        part.parent == motion::kNoPart ? at : Vec3{at.x - from.x, at.y - from.y, at.z - from.z};
    part.size = {0.05, 0.05, 0.05};
    part.shape = "sphere";
    model.parts.push_back(std::move(part));
  }
  return s;
}

// --- animations ----------------------------------------------------------------------------

struct Channel {
  std::uint32_t node = 0;
  bool rotation = false;  // else translation
  int interpolation = 0;  // 0 linear, 1 step, 2 cubic spline
  std::vector<float> times, values;
};

// The value of a channel at `t`: `width` floats into `out`.
void sample(const Channel& c, double t, std::size_t width, double* out) {
  const std::size_t keys = c.times.size();
  const std::size_t stride = c.interpolation == 2 ? 3 : 1;  // in-tangent, value, out-tangent
  auto value = [&](std::size_t k, std::size_t i) {
    return static_cast<double>(c.values[(k * stride + (stride == 3 ? 1 : 0)) * width + i]);
  };
  std::size_t k =
      std::upper_bound(c.times.begin(), c.times.end(), static_cast<float>(t)) - c.times.begin();
  if (k == 0 || k == keys || c.interpolation == 1) {
    const std::size_t at = k == 0 ? 0 : k - 1;
    for (std::size_t i = 0; i < width; ++i) out[i] = value(at, i);
    return;
  }
  const std::size_t a = k - 1, b = k;
  const double span = c.times[b] - c.times[a];
  const double u = span > 0 ? (t - c.times[a]) / span : 0;
  if (c.interpolation == 2) {
    const double u2 = u * u, u3 = u2 * u;
    for (std::size_t i = 0; i < width; ++i) {
      const double out_tangent = c.values[(a * 3 + 2) * width + i];
      const double in_tangent = c.values[(b * 3) * width + i];
      out[i] = (2 * u3 - 3 * u2 + 1) * value(a, i) + (u3 - 2 * u2 + u) * span * out_tangent +
               (-2 * u3 + 3 * u2) * value(b, i) + (u3 - u2) * span * in_tangent;
    }
    return;
  }
  if (width == 4) {  // a rotation, x y z w: slerp
    const Quat q = slerp({value(a, 3), value(a, 0), value(a, 1), value(a, 2)},
                         {value(b, 3), value(b, 0), value(b, 1), value(b, 2)}, u);
    out[0] = q.x, out[1] = q.y, out[2] = q.z, out[3] = q.w;
    return;
  }
  for (std::size_t i = 0; i < width; ++i) out[i] = value(a, i) + (value(b, i) - value(a, i)) * u;
}

// The seconds between frames: the largest of the usual frame times on which every key lies,
// else 1/60 s.
double frame_time_of(const std::vector<Channel>& channels) {
  static constexpr double kRates[] = {24, 25, 30, 48, 50, 60, 120};
  for (double rate : kRates) {
    bool all = true;
    for (const Channel& c : channels) {
      for (float t : c.times) {
        const double f = t * rate;
        all = all && std::abs(f - std::round(f)) < 1e-3;
      }
    }
    if (all) return 1 / rate;
  }
  return 1.0 / 60;
}

motion::Clip clip_of(const tinygltf::Model& m, std::size_t index, const Skeleton& s,
                     const motion::Model& model, const GltfLimits& limits) {
  const tinygltf::Animation& animation = m.animations[index];
  const std::string what = fmt::format("animation {}", index);
  std::vector<Channel> channels;
  double last = 0;
  for (std::size_t ci = 0; ci < animation.channels.size(); ++ci) {
    const tinygltf::AnimationChannel& ch = animation.channels[ci];
    if (ch.target_path != "rotation" && ch.target_path != "translation")
      continue;  // scale, weights
    if (ch.target_node < 0 || static_cast<std::size_t>(ch.target_node) >= m.nodes.size()) {
      refuse(fmt::format("{} moves node {}, which the file does not have", what, ch.target_node));
    }
    if (ch.sampler < 0 || static_cast<std::size_t>(ch.sampler) >= animation.samplers.size()) {
      refuse(fmt::format("{} names sampler {}, which it does not have", what, ch.sampler));
    }
    const tinygltf::AnimationSampler& sampler = animation.samplers[ch.sampler];
    Channel c;
    c.node = static_cast<std::uint32_t>(ch.target_node);
    c.rotation = ch.target_path == "rotation";
    c.interpolation = sampler.interpolation == "STEP"          ? 1
                      : sampler.interpolation == "CUBICSPLINE" ? 2
                                                               : 0;
    const std::string key = fmt::format("{}'s channel {}", what, ci);
    c.times = read_floats(m, sampler.input, 1, key + "'s times");
    c.values = read_floats(m, sampler.output, c.rotation ? 4 : 3, key + "'s values");
    if (c.times.empty()) refuse(fmt::format("{} has no keys", key));
    for (std::size_t k = 0; k < c.times.size(); ++k) {
      if (c.times[k] < 0 || (k > 0 && c.times[k] < c.times[k - 1]) ||
          c.times[k] > limits.max_seconds) {
        refuse(fmt::format("{}'s times must rise from 0 to at most {} seconds", key,
                           limits.max_seconds));
      }
    }
    const std::size_t width = c.rotation ? 4 : 3, stride = c.interpolation == 2 ? 3 : 1;
    if (c.values.size() != c.times.size() * width * stride) {
      refuse(fmt::format("{} has {} keys but {} values", key, c.times.size(),
                         c.values.size() / width));
    }
    last = std::max(last, static_cast<double>(c.times.back()));
    channels.push_back(std::move(c));
  }
  motion::Clip clip;
  clip.name = animation.name.empty() ? fmt::format("animation{}", index) : animation.name;
  clip.frame_time = frame_time_of(channels);
  const double frames = std::round(last / clip.frame_time) + 1;
  const std::size_t parts = model.parts.size();
  if (frames > static_cast<double>(limits.max_frames) ||
      frames * static_cast<double>(s.needed.size() + parts) >
          static_cast<double>(limits.max_values)) {
    refuse(fmt::format("{} is too long: {} frames of {} nodes", what, frames, s.needed.size()));
  }
  clip.frame_count = static_cast<std::uint32_t>(frames);
  for (std::size_t p = 0; p < parts; ++p) {
    motion::Joint joint;
    joint.name = model.parts[p].name;
    joint.parent = model.parts[p].parent;
    joint.offset = model.parts[p].at;
    clip.joints.push_back(std::move(joint));
  }
  // Which channels move each node.
  std::vector<std::int32_t> turns(m.nodes.size(), -1), moves(m.nodes.size(), -1);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    (channels[c].rotation ? turns : moves)[channels[c].node] = static_cast<std::int32_t>(c);
  }
  std::vector<Frame> world(m.nodes.size());
  std::vector<Quat> turn(parts);
  clip.rotations.resize(static_cast<std::size_t>(clip.frame_count) * parts);
  clip.root_positions.resize(clip.frame_count);
  for (std::uint32_t f = 0; f < clip.frame_count; ++f) {
    const double t = f * clip.frame_time;
    for (std::uint32_t i : s.needed) {
      Trs local = rest_of(m.nodes[i], i);
      double v[4];
      if (moves[i] >= 0) {
        sample(channels[moves[i]], t, 3, v);
        local.t = {v[0], v[1], v[2]};
      }
      if (turns[i] >= 0) {
        sample(channels[turns[i]], t, 4, v);
        local.r = normalized({v[3], v[0], v[1], v[2]}, what + "'s rotation");
      }
      world[i] = child_frame(
          s.parent_node[i] == motion::kNoPart ? Frame{} : world[s.parent_node[i]], local, i);
    }
    // Each part's turn from its rest (world), then relative to its parent part's turn.
    for (std::size_t p = 0; p < parts; ++p) {
      const std::uint32_t i = s.part_node[p];
      turn[p] = i == motion::kNoPart ? Quat{} : world[i].r * conjugate(s.rest[i].r);
      const std::uint32_t parent = model.parts[p].parent;
      clip.rotations[static_cast<std::size_t>(f) * parts + p] =
          parent == motion::kNoPart ? turn[p] : conjugate(turn[parent]) * turn[p];
    }
    const std::uint32_t root = s.part_node[0];
    clip.root_positions[f] = root == motion::kNoPart ? Vec3{} : world[root].origin;
  }
  return clip;
}

// --- the files a glTF names -----------------------------------------------------------------

struct Files {
  const FileReader* read = nullptr;
  std::vector<motion::Mesh::File> read_files;  // every file read, by its URI
  std::string refused;                         // why the last one could not be read
};

std::string uri_of(const std::string& path) {
  return path.rfind("./", 0) == 0 ? path.substr(2) : path;
}

bool file_exists(const std::string& path, void* user) {
  auto& files = *static_cast<Files*>(user);
  const std::string uri = uri_of(path);
  for (const auto& f : files.read_files) {
    if (f.uri == uri) return true;
  }
  std::string why;
  std::optional<std::string> bytes = (*files.read)(uri, why);
  if (!bytes) {
    files.refused = fmt::format("{}: {}", uri, why);
    return false;
  }
  files.read_files.push_back({uri, std::move(*bytes)});
  return true;
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* user) {
  auto& files = *static_cast<Files*>(user);
  const std::string uri = uri_of(path);
  for (const auto& f : files.read_files) {
    if (f.uri == uri) {
      out->assign(f.bytes.begin(), f.bytes.end());
      return true;
    }
  }
  *err = "not read";
  return false;
}

std::string expand_file_path(const std::string& path, void*) { return path; }

bool no_image_decoding(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                       const unsigned char*, int, void*) {
  return true;  // a viewer decodes the images; the stage has no use for their pixels
}

std::string first_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (auto nl = text.find('\n'); nl != std::string::npos) text = text.substr(0, nl);
  return text;
}

motion::Imported read(std::string_view name, std::string_view bytes, const FileReader& read_uri,
                      const GltfLimits& limits) {
  std::string extension = std::filesystem::path(std::string(name)).extension().string();
  for (char& c : extension) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  const bool binary = extension == ".glb" || bytes.substr(0, 4) == "glTF";
  const std::string_view json = binary ? glb_json(bytes) : bytes;
  check_json_size(json, limits);
  {
    const nlohmann::json top = nlohmann::json::parse(json, nullptr, false);
    if (!top.is_object()) refuse("its JSON is not an object");
    const auto version = top.find("asset") != top.end() && top["asset"].is_object()
                             ? top["asset"].value("version", std::string())
                             : std::string();
    if (version.rfind("2.", 0) != 0) {
      refuse(version.empty() ? "it says no asset version: it is not glTF 2.0"
                             : fmt::format("it is glTF {}; only 2.0 is read", version));
    }
    for (const auto& [key, value] : top.items()) {
      if (value.is_array() && value.size() > limits.max_elements) {
        refuse(fmt::format("it has {} {}; at most {} are read", value.size(), key,
                           limits.max_elements));
      }
    }
  }
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) refuse("it is too large");
  Files files{&read_uri, {}, {}};
  files.read_files.push_back(
      {std::string(std::filesystem::path(std::string(name)).filename()), std::string(bytes)});
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&file_exists, &expand_file_path, &read_whole_file, nullptr, &files});
  loader.SetImageLoader(&no_image_decoding, nullptr);
  tinygltf::Model m;
  std::string err, warn;
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&m, &err, &warn,
                                              reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned int>(bytes.size()), "")
                : loader.LoadASCIIFromString(&m, &err, &warn, bytes.data(),
                                             static_cast<unsigned int>(bytes.size()), "");
  } catch (const std::exception& e) {
    refuse(fmt::format("it cannot be read: {}", e.what()));
  }
  if (!ok) {
    refuse(files.refused.empty()
               ? fmt::format("it is not glTF 2.0: {}", first_line(err))
               : fmt::format("it names a file that cannot be read: {}", files.refused));
  }
  motion::Imported imported;
  auto model = std::make_shared<motion::Model>();
  const Skeleton s = skeleton_of(m, limits, *model);
  if (!m.meshes.empty()) {
    auto mesh = std::make_shared<motion::Mesh>();
    mesh->files = std::move(files.read_files);
    mesh->nodes = s.part_node;
    model->mesh = std::move(mesh);
  }
  for (std::size_t a = 0; a < m.animations.size(); ++a) {
    imported.clips.push_back(
        std::make_shared<const motion::Clip>(clip_of(m, a, s, *model, limits)));
  }
  imported.model = std::move(model);
  return imported;
}

}  // namespace

std::optional<motion::Imported> read_gltf(std::string_view name, std::string_view bytes,
                                          const FileReader& read_uri, SourcePos at,
                                          Diagnostics& diagnostics, const GltfLimits& limits) {
  try {
    return read(name, bytes, read_uri, limits);
  } catch (const Refused& refused) {
    diagnostics.error(at, fmt::format("cannot import {}: {}", name, refused.why));
  } catch (const std::bad_alloc&) {
    diagnostics.error(at, fmt::format("cannot import {}: it is too large", name));
  }
  return std::nullopt;
}

}  // namespace improv::io
