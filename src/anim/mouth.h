#pragma once
// The mouth while an actor speaks (lip sync): how open it is from moments of its utterance on,
// which the body plays on its MOUTH deformation (docs/LANGUAGE.md, "The built-in body").

namespace improv::anim {

// How open the mouth is (0 closed … 1 wide) from `t` seconds into the utterance on.
struct MouthShape {
  double t = 0;
  float open = 0;
};

}  // namespace improv::anim
