#pragma once
// The joint names of the common motion-capture conventions and the built-in humanoid's parts
// they move by default (docs/LANGUAGE.md §4.5): BVH as CMU's motion-capture library writes it,
// Mixamo's (with or without its "mixamorig:" prefix, or any other "PREFIX:"), and the
// Poser/Second Life style (hip, abdomen, lShldr, rThigh, ...).

#include <string_view>

namespace improv::lang {

// The humanoid part a joint named `joint` moves by default (case-insensitive), or "" for none.
// Several joints of one file may name one part (Spine, Spine1, Spine2 are all CHEST): the
// resolver gives the part to the last of them in the file, the one nearest the part's end.
std::string_view default_part(std::string_view joint);

}  // namespace improv::lang
