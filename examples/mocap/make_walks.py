#!/usr/bin/env python3
"""Writes the two walk styles examples/walk-styles.improv blends: strut.bvh (a proud walk:
long strides, chest up, arms swinging wide) and shuffle.bvh (a sad one: short steps, head
down, arms hanging). Each is one stride of a walk cycle, a second long at 30 frames a second,
its last frame the first again a stride ahead, so that it loops without a hitch. The joints
have the common CMU/Mixamo names, in centimetres, y up, facing +z, in a T-pose at rest.

Run it from anywhere: python3 examples/mocap/make_walks.py (it writes beside itself).
"""

import math
import os

# name, parent, offset from the parent at rest (cm), channels ("root" has position too)
JOINTS = [
    ("Hips", None, (0, 95, 0)),
    ("Spine", "Hips", (0, 10, 0)),
    ("Neck", "Spine", (0, 40, 0)),
    ("Head", "Neck", (0, 8, 0)),
    ("LeftArm", "Spine", (20, 35, 0)),
    ("LeftForeArm", "LeftArm", (30, 0, 0)),
    ("LeftHand", "LeftForeArm", (27, 0, 0)),
    ("RightArm", "Spine", (-20, 35, 0)),
    ("RightForeArm", "RightArm", (-30, 0, 0)),
    ("RightHand", "RightForeArm", (-27, 0, 0)),
    ("LeftUpLeg", "Hips", (10, -5, 0)),
    ("LeftLeg", "LeftUpLeg", (0, -42, 0)),
    ("LeftFoot", "LeftLeg", (0, -43, 0)),
    ("RightUpLeg", "Hips", (-10, -5, 0)),
    ("RightLeg", "RightUpLeg", (0, -42, 0)),
    ("RightFoot", "RightLeg", (0, -43, 0)),
]
END_SITES = {"Head": (0, 12, 0), "LeftHand": (10, 0, 0), "RightHand": (-10, 0, 0),
             "LeftFoot": (0, -5, 12), "RightFoot": (0, -5, 12)}

FRAMES = 31  # one stride: frame 30 is frame 0 a stride on
FRAME_TIME = 1 / 30


def hierarchy():
    lines = ["HIERARCHY"]
    children = {}
    for name, parent, _ in JOINTS:
        children.setdefault(parent, []).append(name)
    offsets = {name: offset for name, _, offset in JOINTS}

    def write(name, depth):
        pad = "  " * depth
        lines.append(pad + ("ROOT " if depth == 0 else "JOINT ") + name)
        lines.append(pad + "{")
        lines.append(pad + "  OFFSET %g %g %g" % offsets[name])
        if depth == 0:
            lines.append(pad + "  CHANNELS 6 Xposition Yposition Zposition "
                         "Zrotation Xrotation Yrotation")
        else:
            lines.append(pad + "  CHANNELS 3 Zrotation Xrotation Yrotation")
        for child in children.get(name, []):
            write(child, depth + 1)
        if name in END_SITES:
            lines.extend([pad + "  End Site", pad + "  {",
                          pad + "    OFFSET %g %g %g" % END_SITES[name], pad + "  }"])
        lines.append(pad + "}")

    write("Hips", 0)
    return lines


def walk(style):
    """Frames of one stride in `style`: a dict of the style's sizes."""
    rows = []
    for f in range(FRAMES):
        phase = 2 * math.pi * f / (FRAMES - 1)  # one stride: both legs step once
        swing = math.sin(phase)
        pose = {name: (0.0, 0.0, 0.0) for name, _, _ in JOINTS}  # (z, x, y) degrees, BVH order
        # Legs swing opposite each other about x (forward is a negative x turn for a leg that
        # hangs down and faces +z), knees bend as each leg passes under the body.
        for side, sign in (("Left", 1), ("Right", -1)):
            leg = style["stride"] * sign * swing
            knee = style["knee"] * max(0.0, math.cos(phase + (0 if sign > 0 else math.pi))) ** 2
            pose[side + "UpLeg"] = (0.0, -leg, 0.0)
            pose[side + "Leg"] = (0.0, knee, 0.0)
            pose[side + "Foot"] = (0.0, -0.3 * knee, 0.0)
            # Arms hang from the T-pose (a turn about z of ±(90 - spread)) and swing against
            # the leg of their side, about the bone's own forward axis.
            hang = -sign * (90 - style["arm_spread"])
            arm = style["arm_swing"] * sign * swing
            pose[side + "Arm"] = (hang, 0.0, sign * arm)
            pose[side + "ForeArm"] = (0.0, 0.0, sign * style["elbow"])
        pose["Spine"] = (style["sway"] * swing, style["lean"], style["twist"] * swing)
        pose["Neck"] = (0.0, style["head"] * 0.5, 0.0)
        pose["Head"] = (0.0, style["head"] * 0.5 + style["nod"] * math.sin(2 * phase), 0.0)
        bob = style["bob"] * math.cos(2 * phase)  # two steps a stride: two bobs
        x = style["sway_cm"] * swing
        z = style["stride_cm"] * f / (FRAMES - 1)
        values = [x, 95 - style["bob"] + bob, z]
        for name, _, _ in JOINTS:
            values += pose[name]
        rows.append(" ".join("%.4f" % v for v in values))
    return rows


STYLES = {
    # Proud: long strides, chest up (a backward lean), arms swinging wide, a spring in the step.
    "strut": dict(stride=32, knee=45, arm_spread=12, arm_swing=30, elbow=20, sway=3, lean=-6,
                  twist=8, head=-8, nod=1.5, bob=3, sway_cm=1.5, stride_cm=150),
    # Sad: short steps, slumped forward, head down, arms hanging still, a flat step.
    "shuffle": dict(stride=14, knee=25, arm_spread=4, arm_swing=8, elbow=8, sway=1.5, lean=14,
                    twist=3, head=25, nod=0.5, bob=1, sway_cm=3, stride_cm=70),
}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for name, style in STYLES.items():
        text = hierarchy() + ["MOTION", "Frames: %d" % FRAMES, "Frame Time: %.10f" % FRAME_TIME]
        text += walk(style)
        with open(os.path.join(here, name + ".bvh"), "w") as out:
            out.write("\n".join(text) + "\n")


if __name__ == "__main__":
    main()
