#include "lang/prelude.h"

namespace improv::lang {

// Axes: y up, the actor faces +z, so its left is +x (L_ parts) and its right is -x (R_ parts).
// Lengths are metres; a part's `at` is its joint in the parent's frame. Rotations are applied
// as Pitch (about x), Roll (about z), Yaw (about y); see docs/LANGUAGE.md. A positive pitch
// tips the chest and head forward and swings the legs back (so knees bend the right way); the
// arms are declared with `flip pitch`, so that a positive pitch swings them forward and bends
// the elbows, as the paper's talking gestures (R_LO_ARM 55:95) expect.
std::string_view prelude_text() {
  return R"improv(
define MODEL "humanoid"
{
  part "PELVIS" at 0 .95 0 size .3 .14 .18 color "#4a5a78"
  part "CHEST" on "PELVIS" at 0 .07 0 size .34 .4 .2 center 0 .2 0 color "#6f8fb8"
  part "NECK" on "CHEST" at 0 .42 0 size .08 .08 .08 center 0 .04 0 color "#e0b890"
  part "HEAD" on "NECK" at 0 .08 0 size .2 .24 .22 center 0 .12 .01 shape face color "#e8c098"
  part "R_UP_ARM" on "CHEST" at -.21 .37 0 size .09 .3 .09 center 0 -.15 0 flip pitch color "#6f8fb8"
  part "R_LO_ARM" on "R_UP_ARM" at 0 -.3 0 size .08 .27 .08 center 0 -.135 0 flip pitch color "#e0b890"
  part "R_HAND" on "R_LO_ARM" at 0 -.27 0 size .07 .16 .04 center 0 -.08 0 flip pitch color "#e8c098"
  part "L_UP_ARM" on "CHEST" at .21 .37 0 size .09 .3 .09 center 0 -.15 0 flip pitch color "#6f8fb8"
  part "L_LO_ARM" on "L_UP_ARM" at 0 -.3 0 size .08 .27 .08 center 0 -.135 0 flip pitch color "#e0b890"
  part "L_HAND" on "L_LO_ARM" at 0 -.27 0 size .07 .16 .04 center 0 -.08 0 flip pitch color "#e8c098"
  part "R_UP_LEG" on "PELVIS" at -.1 -.05 0 size .13 .42 .13 center 0 -.21 0 color "#4a5a78"
  part "R_LO_LEG" on "R_UP_LEG" at 0 -.42 0 size .11 .42 .11 center 0 -.21 0 color "#4a5a78"
  part "R_FOOT" on "R_LO_LEG" at 0 -.43 0 size .1 .06 .24 center 0 -.03 .06 color "#302820"
  part "L_UP_LEG" on "PELVIS" at .1 -.05 0 size .13 .42 .13 center 0 -.21 0 color "#4a5a78"
  part "L_LO_LEG" on "L_UP_LEG" at 0 -.42 0 size .11 .42 .11 center 0 -.21 0 color "#4a5a78"
  part "L_FOOT" on "L_LO_LEG" at 0 -.43 0 size .1 .06 .24 center 0 -.03 .06 color "#302820"
  deform "SMILE" on "HEAD"
  deform "BLINK" on "HEAD"
  deform "MOUTH" on "HEAD"
}

define PLACE "Camera" at 0 1.6 6
)improv";
}

}  // namespace improv::lang
