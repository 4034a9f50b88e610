#include "anim/action_library.h"

#include <algorithm>
#include <bit>

#include "rig/retarget.h"

namespace improv::anim {

namespace {

// The action groups scene.actors[actor] plays, in scene order, which is back to front.
std::vector<lang::Id> played_groups(const lang::Scene& scene, lang::Id actor) {
  std::vector<lang::Id> ids;
  for (lang::Id g : scene.actors.at(actor).groups) {
    if (g < scene.groups.size() && scene.groups[g].kind == lang::GroupKind::actions) {
      ids.push_back(g);
    }
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

// A channel of a model's action, resolved to its DOF; its `dof` is kNone when the model lacks
// the part (the resolver warns). Sets the octaves it reads in `octaves`.
CompiledChannel compile_channel(const rig::Skeleton& skeleton, const lang::Channel& channel,
                                std::uint16_t& octaves) {
  CompiledChannel c;
  c.dof = skeleton.find_dof(channel.part, channel.dof);
  if (c.dof == rig::kNoIndex) return c;
  c.low = static_cast<float>(channel.low);
  c.span = static_cast<float>(channel.high - channel.low);
  const lang::Program& program = channel.interpolant;
  if (program.empty()) {
    c.constant = 0;
  } else if (program.code.size() == 1 && program.code[0].op == lang::Op::number) {
    c.constant = static_cast<float>(program.constants[program.code[0].index]);
  } else if (program.code.size() == 1 && program.code[0].op == lang::Op::noise) {
    c.source = CompiledChannel::Source::noise;
    c.octave = static_cast<std::uint8_t>(std::min<std::uint32_t>(program.code[0].index, 9));
  } else {
    c.source = CompiledChannel::Source::program;
    c.program = &program;
  }
  if (c.span == 0 && c.source != CompiledChannel::Source::constant) {
    c.source = CompiledChannel::Source::constant;  // a constant angle needs no signal
  }
  if (c.source != CompiledChannel::Source::constant) {
    for (const lang::Instruction& instruction : program.code) {
      if (instruction.op == lang::Op::noise) {
        octaves |= static_cast<std::uint16_t>(1u << std::min<std::uint32_t>(instruction.index, 9));
      }
    }
  }
  return c;
}

}  // namespace

ActionLibrary::ActionLibrary(const lang::Scene& scene, lang::Id actor, const ActionLibrary* like)
    : model(scene.actors.at(actor).model), scene_groups(played_groups(scene, actor)) {
  if (like && like->model == model) {
    skeleton = like->skeleton;
  } else {
    skeleton = std::make_shared<const rig::Skeleton>(scene, scene.models.at(model));
  }
  const std::size_t dof_count = skeleton->dof_count(), part_count = skeleton->part_count();
  if (Symbol name = scene.names.find("MOUTH"); name.valid()) {
    mouth = skeleton->find_dof(name, lang::DofKind::deform);
  }

  slot_of_action.assign(scene.actions.size(), kNone);
  std::size_t members_at_most = 0;
  for (lang::Id g : scene_groups) members_at_most += scene.groups[g].members.size();
  actions.reserve(members_at_most);
  members.reserve(members_at_most);
  groups.reserve(scene_groups.size());
  touched.reserve(dof_count * scene_groups.size());
  ik.reserve(part_count);
  std::vector<std::uint8_t> marked(dof_count, 0);
  std::vector<std::uint8_t> positional_part(part_count, 0);
  for (lang::Id g : scene_groups) {
    const lang::Group& group = scene.groups[g];
    LibraryGroup slot;
    slot.member_first = static_cast<std::uint32_t>(members.size());
    slot.dof_first = static_cast<std::uint32_t>(touched.size());
    const std::uint32_t group_index = static_cast<std::uint32_t>(groups.size());
    for (lang::Id a : group.members) {
      if (a >= scene.actions.size() || slot_of_action[a] != kNone) continue;
      const lang::Action& action = scene.actions[a];
      LibraryAction as;
      as.action = a;
      as.group = group_index;
      as.tempo = action.tempo;
      as.transition = action.transition >= 0 ? action.transition : group.transition;
      as.lasts = action.lasts;
      as.speed = action.speed;
      as.moves = action.moves_to.has_value();
      as.turns = action.turns_toward.has_value();
      if (action.weighted_by) {
        as.weight = &*action.weighted_by;
        max_properties = std::max(max_properties, as.weight->properties.size());
        for (const lang::Instruction& instruction : as.weight->code) {
          if (instruction.op == lang::Op::noise) {
            as.octaves |=
                static_cast<std::uint16_t>(1u << std::min<std::uint32_t>(instruction.index, 9));
          }
        }
      }
      as.channel_first = static_cast<std::uint32_t>(channels.size());
      std::vector<CompiledChannel> lines;
      for (const lang::Channel& channel : action.channels) {
        CompiledChannel c = compile_channel(*skeleton, channel, as.octaves);
        if (c.dof == rig::kNoIndex) continue;  // a part this model lacks: the resolver warns
        if (c.source == CompiledChannel::Source::program) {
          max_properties = std::max(max_properties, c.program->properties.size());
        }
        lines.push_back(c);
      }
      // An imported action's curves come first, in DOF order (a part's three angles of its
      // rotation, then the root's positions), each followed by the lines on its DOF, which
      // add to it; then the lines on DOFs the file does not move.
      std::vector<CompiledChannel> ordered;
      auto add_imported = [&](CompiledChannel c) {
        ordered.push_back(c);
        for (CompiledChannel& line : lines) {
          if (line.dof != c.dof) continue;
          line.adds = true;
          ordered.push_back(line);
        }
      };
      if (action.motion) {
        rig::RetargetedMotion imported = rig::retarget(*skeleton, *action.motion);
        // A walk that `moves to` a place goes where it says, not where the file went.
        if (!imported.travel.empty() && !as.moves) {
          as.travel = static_cast<std::uint32_t>(travels.size());
          travels.push_back(std::move(imported.travel));
        }
        std::size_t next_position = 0;
        for (rig::PartRotation& part : imported.rotations) {
          for (std::uint8_t axis = 0; axis < rig::kFirstPositionAxis; ++axis) {
            CompiledChannel c;
            c.dof = rig::rotation_dof(part.part) + axis;
            c.span = 1;
            c.source = CompiledChannel::Source::rotation;
            c.axis = axis;
            c.curve = static_cast<std::uint32_t>(rotations.size());
            add_imported(c);
          }
          rotations.push_back(std::move(part.curve));
          for (; next_position < imported.positions.size() &&
                 rig::part_of_dof(imported.positions[next_position].dof) == part.part;
               ++next_position) {
            CompiledChannel c;
            c.dof = imported.positions[next_position].dof;
            c.span = 1;
            c.source = CompiledChannel::Source::curve;
            c.curve = static_cast<std::uint32_t>(curves.size());
            curves.push_back(std::move(imported.positions[next_position].curve));
            add_imported(c);
          }
        }
      }
      for (const CompiledChannel& line : lines) {
        if (!line.adds) ordered.push_back(line);
      }
      for (const CompiledChannel& c : ordered) {
        if (!marked[c.dof]) {
          marked[c.dof] = 1;
          touched.push_back(c.dof);
        }
        if (skeleton->is_position_dof(c.dof)) positional_part[rig::part_of_dof(c.dof)] = 1;
        channels.push_back(c);
      }
      as.channel_count = static_cast<std::uint32_t>(channels.size()) - as.channel_first;
      noise_points += static_cast<std::size_t>(std::popcount(as.octaves));
      if (as.tempo > 0) slot.rhythmic = true;
      slot_of_action[a] = static_cast<std::uint32_t>(actions.size());
      members.push_back(static_cast<std::uint32_t>(actions.size()));
      actions.push_back(as);
    }
    for (std::uint32_t i = slot.dof_first; i < touched.size(); ++i) marked[touched[i]] = 0;
    slot.member_count = static_cast<std::uint32_t>(members.size()) - slot.member_first;
    slot.dof_count = static_cast<std::uint32_t>(touched.size()) - slot.dof_first;
    if (!group.implicit && slot.member_count > 0) slot.rest = members[slot.member_first];
    groups.push_back(slot);
  }
  for (LibraryAction& as : actions) {
    lang::Id buffer = scene.actions[as.action].buffer;
    if (buffer != lang::kNoId && buffer < slot_of_action.size()) {
      std::uint32_t b = slot_of_action[buffer];
      if (b != kNone && actions[b].group == as.group) as.buffer = b;
    }
  }

  for (std::uint32_t p = 1; p < part_count; ++p) {
    if (positional_part[p]) ik.push_back({p, rig::make_chain(*skeleton, p)});
  }
  for (LibraryGroup& group : groups) {
    group.cover_first = static_cast<std::uint32_t>(chain_covers.size());
    for (std::uint32_t i = group.dof_first; i < group.dof_first + group.dof_count; ++i) {
      marked[touched[i]] = 1;
    }
    for (std::uint32_t e = 0; e < ik.size(); ++e) {
      const rig::IkChain& chain = ik[e].chain;
      for (std::uint32_t j = 0; j < chain.joint_count; ++j) {
        for (std::uint32_t axis = 0; axis < rig::kFirstPositionAxis; ++axis) {
          std::uint32_t d = rig::part_dof(chain.joints[j], axis);
          if (marked[d]) chain_covers.push_back({e, d});
        }
      }
    }
    for (std::uint32_t i = group.dof_first; i < group.dof_first + group.dof_count; ++i) {
      marked[touched[i]] = 0;
    }
    group.cover_count = static_cast<std::uint32_t>(chain_covers.size()) - group.cover_first;
  }
}

bool ActionLibrary::fits(const lang::Scene& scene, lang::Id actor) const {
  return scene.actors.at(actor).model == model && played_groups(scene, actor) == scene_groups;
}

}  // namespace improv::anim
