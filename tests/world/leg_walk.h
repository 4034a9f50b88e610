#pragma once
// A BVH file's hierarchy for the tests of imported walks: hips with their six channels and one
// leg (hip, knee, ankle), in centimetres, y up, facing +z; then MOTION and 31 frames 1/30 s
// apart, a second a lap, whose lines the test writes.

#include <string>

namespace improv::test_stage {

inline std::string leg_walk_hierarchy() {
  return R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 95 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg
  {
    OFFSET 10 -5 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftLeg
    {
      OFFSET 0 -42 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftFoot
      {
        OFFSET 0 -43 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 -5 12
        }
      }
    }
  }
}
MOTION
Frames: 31
Frame Time: 0.0333333333
)";
}

}  // namespace improv::test_stage
