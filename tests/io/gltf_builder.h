#pragma once
// Writes small glTF 2.0 files for the tests (no sample assets are packaged for Debian or npm):
// nodes with their rest transforms, a skin, a mesh, and animations with keys, their data in one
// buffer, as a .gltf (JSON, the buffer a data: URI) or a .glb.

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "base/base64.h"

namespace improv::testing {

class GltfBuilder {
 public:
  GltfBuilder() {
    doc_ = {{"asset", {{"version", "2.0"}}}, {"scene", 0}, {"scenes", {{{"nodes", {0}}}}}};
  }

  // A node at `translation` in its parent's frame, turned by `rotation` (x y z w); -1: a root.
  int node(const std::string& name, std::vector<double> translation, int parent = -1,
           std::vector<double> rotation = {0, 0, 0, 1}) {
    const int index = static_cast<int>(doc_["nodes"].size());
    doc_["nodes"].push_back({{"name", name}, {"translation", translation}, {"rotation", rotation}});
    if (parent >= 0) doc_["nodes"][parent]["children"].push_back(index);
    return index;
  }
  void skin(const std::vector<int>& joints) { doc_["skins"].push_back({{"joints", joints}}); }
  // A mesh of one triangle on node `at`.
  void mesh(int at) {
    const int positions = floats({0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0}, "VEC3", true);
    doc_["meshes"].push_back({{"primitives", {{{"attributes", {{"POSITION", positions}}}}}}});
    doc_["nodes"][at]["mesh"] = static_cast<int>(doc_["meshes"].size()) - 1;
  }
  struct Channel {
    int node = 0;
    std::string path;  // rotation (x y z w a key) or translation
    std::vector<float> times, values;
    std::string interpolation = "LINEAR";
  };
  void animation(const std::string& name, const std::vector<Channel>& channels) {
    nlohmann::json a = {{"name", name},
                        {"channels", nlohmann::json::array()},
                        {"samplers", nlohmann::json::array()}};
    for (const Channel& c : channels) {
      const int input = floats(c.times, "SCALAR", true);
      const int output = floats(c.values, c.path == "rotation" ? "VEC4" : "VEC3", false);
      a["channels"].push_back(
          {{"sampler", a["samplers"].size()}, {"target", {{"node", c.node}, {"path", c.path}}}});
      a["samplers"].push_back(
          {{"input", input}, {"output", output}, {"interpolation", c.interpolation}});
    }
    doc_["animations"].push_back(a);
  }
  // An accessor of floats in the buffer.
  int floats(const std::vector<float>& values, const std::string& type, bool bounds) {
    while (bin_.size() % 4) bin_ += '\0';
    const std::size_t offset = bin_.size();
    bin_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
    const std::size_t width = type == "SCALAR" ? 1 : type == "VEC3" ? 3 : 4;
    doc_["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(float)}});
    nlohmann::json accessor = {{"bufferView", doc_["bufferViews"].size() - 1},
                               {"componentType", 5126},
                               {"count", values.size() / width},
                               {"type", type}};
    if (bounds && !values.empty()) {
      std::vector<float> lo(values.begin(), values.begin() + width), hi = lo;
      for (std::size_t i = 0; i < values.size(); ++i) {
        lo[i % width] = std::min(lo[i % width], values[i]);
        hi[i % width] = std::max(hi[i % width], values[i]);
      }
      accessor["min"] = lo;
      accessor["max"] = hi;
    }
    doc_["accessors"].push_back(accessor);
    return static_cast<int>(doc_["accessors"].size()) - 1;
  }
  nlohmann::json& json() { return doc_; }
  const std::string& buffer() const { return bin_; }

  // The file as JSON, its buffer embedded.
  std::string gltf() const {
    nlohmann::json doc = doc_;
    if (!bin_.empty()) {
      doc["buffers"] = {{{"byteLength", bin_.size()},
                         {"uri", "data:application/octet-stream;base64," + base64::encode(bin_)}}};
    }
    return doc.dump();
  }
  // The file as a .glb: the JSON chunk, then the buffer's.
  std::string glb() const {
    nlohmann::json doc = doc_;
    doc["buffers"] = {{{"byteLength", bin_.size()}}};
    std::string json = doc.dump(), bin = bin_;
    while (json.size() % 4) json += ' ';
    while (bin.size() % 4) bin += '\0';
    std::string out = "glTF";
    auto u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
    u32(static_cast<std::uint32_t>(json.size()));
    u32(0x4e4f534a);  // JSON
    out += json;
    u32(static_cast<std::uint32_t>(bin.size()));
    u32(0x004e4942);  // BIN
    out += bin;
    return out;
  }

 private:
  nlohmann::json doc_;
  std::string bin_;
};

}  // namespace improv::testing
