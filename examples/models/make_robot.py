#!/usr/bin/env python3
"""Writes robot.gltf beside this script: a glTF 2.0 robot for examples/robot.improv.

Its skeleton uses the usual joint names (Hips, Spine, Neck, Head, LeftArm, LeftForeArm, ...), so
its animations also play on the humanoid. Each bone is a box skinned wholly to its joint; the
buffer is embedded as a data: URI. Its animation "Wave" raises the right arm and waves the
forearm, looping once a second and a half. Run it again to make the same file.
"""
import base64, json, math, os, struct

# name, parent, translation from the parent's joint (metres), box size (x y z), box centre
BONES = [
    ("Hips", None, (0, 0.95, 0), (0.32, 0.16, 0.2), (0, 0, 0)),
    ("Spine", "Hips", (0, 0.1, 0), (0.36, 0.42, 0.22), (0, 0.22, 0)),
    ("Neck", "Spine", (0, 0.45, 0), (0.08, 0.08, 0.08), (0, 0.04, 0)),
    ("Head", "Neck", (0, 0.08, 0), (0.22, 0.24, 0.22), (0, 0.12, 0)),
    ("LeftArm", "Spine", (0.22, 0.4, 0), (0.09, 0.3, 0.09), (0, -0.15, 0)),
    ("LeftForeArm", "LeftArm", (0, -0.3, 0), (0.08, 0.27, 0.08), (0, -0.135, 0)),
    ("LeftHand", "LeftForeArm", (0, -0.27, 0), (0.07, 0.1, 0.04), (0, -0.05, 0)),
    ("RightArm", "Spine", (-0.22, 0.4, 0), (0.09, 0.3, 0.09), (0, -0.15, 0)),
    ("RightForeArm", "RightArm", (0, -0.3, 0), (0.08, 0.27, 0.08), (0, -0.135, 0)),
    ("RightHand", "RightForeArm", (0, -0.27, 0), (0.07, 0.1, 0.04), (0, -0.05, 0)),
    ("LeftUpLeg", "Hips", (0.1, -0.05, 0), (0.12, 0.42, 0.12), (0, -0.21, 0)),
    ("LeftLeg", "LeftUpLeg", (0, -0.42, 0), (0.1, 0.42, 0.1), (0, -0.21, 0)),
    ("LeftFoot", "LeftLeg", (0, -0.42, 0), (0.1, 0.05, 0.2), (0, -0.03, 0.05)),
    ("RightUpLeg", "Hips", (-0.1, -0.05, 0), (0.12, 0.42, 0.12), (0, -0.21, 0)),
    ("RightLeg", "RightUpLeg", (0, -0.42, 0), (0.1, 0.42, 0.1), (0, -0.21, 0)),
    ("RightFoot", "RightLeg", (0, -0.42, 0), (0.1, 0.05, 0.2), (0, -0.03, 0.05)),
]
index = {b[0]: i for i, b in enumerate(BONES)}

def world(i):
    name, parent, t, _, _ = BONES[i]
    if parent is None:
        return t
    p = world(index[parent])
    return tuple(a + b for a, b in zip(p, t))

buffer = bytearray()
views, accessors = [], []

def add(fmt, values, count, type_, component, target=None, bounds=False):
    while len(buffer) % 4:
        buffer.append(0)
    offset = len(buffer)
    buffer.extend(struct.pack("<" + fmt * len(values), *values))
    view = {"buffer": 0, "byteOffset": offset, "byteLength": len(buffer) - offset}
    if target:
        view["target"] = target
    views.append(view)
    accessor = {"bufferView": len(views) - 1, "componentType": component, "count": count,
                "type": type_}
    if bounds:
        width = len(values) // count
        accessor["min"] = [min(values[k::width]) for k in range(width)]
        accessor["max"] = [max(values[k::width]) for k in range(width)]
    accessors.append(accessor)
    return len(accessors) - 1

# The mesh: a box a bone, in the model's frame (the mesh's node is at the origin).
positions, normals, joints, weights, indices = [], [], [], [], []
for i, (_, _, _, size, centre) in enumerate(BONES):
    c = tuple(a + b for a, b in zip(world(i), centre))
    h = tuple(s / 2 for s in size)
    for axis in range(3):
        for sign in (-1, 1):
            n = [0, 0, 0]
            n[axis] = sign
            u, v = [(a, b) for a, b in [(1, 2), (2, 0), (0, 1)]][axis]
            base = len(positions) // 3
            for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = list(c)
                p[axis] += sign * h[axis]
                p[u] += su * h[u]
                p[v] += sv * h[v]
                positions += p
                normals += n
                joints += [i, 0, 0, 0]
                weights += [1, 0, 0, 0]
            quad = [0, 1, 2, 0, 2, 3] if sign > 0 else [0, 2, 1, 0, 3, 2]
            indices += [base + k for k in quad]
vertices = len(positions) // 3
attributes = {
    "POSITION": add("f", positions, vertices, "VEC3", 5126, 34962, bounds=True),
    "NORMAL": add("f", normals, vertices, "VEC3", 5126, 34962),
    "JOINTS_0": add("H", joints, vertices, "VEC4", 5123, 34962),
    "WEIGHTS_0": add("f", weights, vertices, "VEC4", 5126, 34962),
}
index_accessor = add("H", indices, len(indices), "SCALAR", 5123, 34963)
# Inverse bind matrices: each joint at its rest position, unturned.
ibm = []
for i in range(len(BONES)):
    x, y, z = world(i)
    ibm += [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -x, -y, -z, 1]
ibm_accessor = add("f", ibm, len(BONES), "MAT4", 5126)

# "Wave": the right arm up and out, the forearm swinging, 30 frames a second for 1.5 s.
def about(axis, degrees):
    s = math.sin(math.radians(degrees) / 2)
    q = [0.0, 0.0, 0.0, math.cos(math.radians(degrees) / 2)]
    q["xyz".index(axis)] = s
    return q

frames = 46
times = [f / 30 for f in range(frames)]
arm, fore = [], []
for f in range(frames):
    phase = 2 * math.pi * f / (frames - 1)
    arm += about("z", -150)  # raised: turned about z, out to the robot's right (-x) and up
    fore += about("z", 35 * math.sin(phase))
time_accessor = add("f", times, frames, "SCALAR", 5126, bounds=True)
animation = {
    "name": "Wave",
    "samplers": [
        {"input": time_accessor, "output": add("f", arm, frames, "VEC4", 5126)},
        {"input": time_accessor, "output": add("f", fore, frames, "VEC4", 5126)},
    ],
    "channels": [
        {"sampler": 0, "target": {"node": index["RightArm"], "path": "rotation"}},
        {"sampler": 1, "target": {"node": index["RightForeArm"], "path": "rotation"}},
    ],
}

nodes = []
for i, (name, parent, t, _, _) in enumerate(BONES):
    node = {"name": name, "translation": list(t)}
    children = [j for j, b in enumerate(BONES) if b[1] == name]
    if children:
        node["children"] = children
    nodes.append(node)
nodes.append({"name": "Body", "mesh": 0, "skin": 0})
gltf = {
    "asset": {"version": "2.0", "generator": "examples/models/make_robot.py"},
    "scene": 0,
    "scenes": [{"nodes": [0, len(nodes) - 1]}],
    "nodes": nodes,
    "skins": [{"joints": list(range(len(BONES))), "inverseBindMatrices": ibm_accessor,
               "skeleton": 0}],
    "meshes": [{"name": "Robot", "primitives": [{"attributes": attributes,
                                                 "indices": index_accessor, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.55, 0.62, 0.7, 1],
                                            "metallicFactor": 0.6, "roughnessFactor": 0.4}}],
    "animations": [animation],
    "accessors": accessors,
    "bufferViews": views,
    "buffers": [{"byteLength": len(buffer),
                 "uri": "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()}],
}
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "robot.gltf"), "w") as out:
    json.dump(gltf, out, separators=(",", ":"))
    out.write("\n")
