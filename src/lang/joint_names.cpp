#include "lang/joint_names.h"

#include <array>
#include <utility>

namespace improv::lang {

namespace {

// (joint, part), the joints in lower case.
constexpr std::array<std::pair<std::string_view, std::string_view>, 52> kDefaults{{
    {"hips", "PELVIS"},
    {"hip", "PELVIS"},
    {"pelvis", "PELVIS"},
    {"spine", "CHEST"},
    {"spine1", "CHEST"},
    {"spine2", "CHEST"},
    {"spine3", "CHEST"},
    {"chest", "CHEST"},
    {"chest2", "CHEST"},
    {"abdomen", "CHEST"},
    {"upperchest", "CHEST"},
    {"neck", "NECK"},
    {"neck1", "NECK"},
    {"head", "HEAD"},
    {"leftarm", "L_UP_ARM"},
    {"leftupperarm", "L_UP_ARM"},
    {"lshldr", "L_UP_ARM"},
    {"leftforearm", "L_LO_ARM"},
    {"leftlowerarm", "L_LO_ARM"},
    {"lforearm", "L_LO_ARM"},
    {"lefthand", "L_HAND"},
    {"lhand", "L_HAND"},
    {"leftupleg", "L_UP_LEG"},
    {"leftupperleg", "L_UP_LEG"},
    {"lthigh", "L_UP_LEG"},
    {"leftleg", "L_LO_LEG"},
    {"leftlowerleg", "L_LO_LEG"},
    {"lshin", "L_LO_LEG"},
    {"leftfoot", "L_FOOT"},
    {"lfoot", "L_FOOT"},
    {"rightarm", "R_UP_ARM"},
    {"rightupperarm", "R_UP_ARM"},
    {"rshldr", "R_UP_ARM"},
    {"rightforearm", "R_LO_ARM"},
    {"rightlowerarm", "R_LO_ARM"},
    {"rforearm", "R_LO_ARM"},
    {"righthand", "R_HAND"},
    {"rhand", "R_HAND"},
    {"rightupleg", "R_UP_LEG"},
    {"rightupperleg", "R_UP_LEG"},
    {"rthigh", "R_UP_LEG"},
    {"rightleg", "R_LO_LEG"},
    {"rightlowerleg", "R_LO_LEG"},
    {"rshin", "R_LO_LEG"},
    {"rightfoot", "R_FOOT"},
    {"rfoot", "R_FOOT"},
    {"lowerback", "CHEST"},
    {"torso", "CHEST"},
    {"leftshin", "L_LO_LEG"},
    {"rightshin", "R_LO_LEG"},
    {"leftthigh", "L_UP_LEG"},
    {"rightthigh", "R_UP_LEG"},
}};

bool same_lower(std::string_view text, std::string_view lower) {
  if (text.size() != lower.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c) != lower[i]) return false;
  }
  return true;
}

}  // namespace

std::string_view default_part(std::string_view joint) {
  const std::size_t colon = joint.rfind(':');  // "mixamorig:LeftArm", "Armature:Hips"
  if (colon != std::string_view::npos) joint.remove_prefix(colon + 1);
  for (const auto& [name, part] : kDefaults) {
    if (same_lower(joint, name)) return part;
  }
  return {};
}

}  // namespace improv::lang
