#include "lang/resolver.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cassert>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "lang/joint_names.h"
#include "lang/opcodes.h"
#include "lang/prelude.h"
#include "lang/printer.h"

namespace improv::lang {
namespace {

std::string quoted(std::string_view text) { return fmt::format("\"{}\"", text); }

// Where an expression is compiled decides what it may hold.
enum class Context {
  interpolant,  // inside an action: numbers, N0..N9, t, properties of the actor
  value,        // conditions, set, durations: numbers, texts, objects, properties, locations
};

class Resolver {
 public:
  Resolver(Scene& scene, Diagnostics& diagnostics, const Natives* natives,
           MotionSource* motion = nullptr)
      : scene_(scene), d_(diagnostics), natives_(natives), motion_(motion) {}

  void run(const std::vector<ast::File>& files) {
    scene_.holder = scene_.names.intern("holder");
    for (const ast::File& file : files) {
      broken_.insert(broken_.end(), file.broken.begin(), file.broken.end());
    }
    for (const ast::File& file : files) declare(file);
    for (const ast::File& file : files) {
      for (const auto& decl : file.models) define_model(decl);
    }
    for (const ast::File& file : files) {
      for (const auto& decl : file.groups) define_group(decl);
    }
    make_implicit_groups();
    for (const ast::File& file : files) {
      for (const auto& decl : file.actions) define_action(decl);
      for (const auto& decl : file.buffers) define_buffer(decl);
      for (const auto& decl : file.subsets) define_subset(decl);
      for (const auto& decl : file.rules) define_rule(decl);
      for (const auto& decl : file.scripts) define_script(decl);
    }
    for (const ast::File& file : files) {
      for (const auto& decl : file.actors) define_actor(decl);
    }
    check_parts();
    check_property_reads();
    check_groups_played();
    // Last, when every subset a rule names has its condition, whichever file defined it.
    for (Rule& rule : scene_.rules) rule.code = compile_rule(scene_, rule);
  }

  std::optional<Clause> commands(const std::vector<ast::CommandPtr>& list) {
    rebuild_tables();
    int errors = d_.error_count();
    Clause clause = compile_clause(list, SourcePos{});
    if (d_.error_count() != errors) return std::nullopt;
    return clause;
  }

 private:
  using Table = std::unordered_map<Symbol, Id>;

  Symbol intern(const ast::Name& name) { return scene_.names.intern(name.text); }

  // A name used as a property: interned, and given a slot of the blackboard's tables.
  Symbol property_name(const ast::Name& name) {
    Symbol symbol = intern(name);
    if (scene_.property_slot.size() <= symbol.id) {
      scene_.property_slot.resize(symbol.id + 1, Scene::kNoSlot);
    }
    if (scene_.property_slot[symbol.id] == Scene::kNoSlot) {
      scene_.property_slot[symbol.id] = scene_.property_slots++;
    }
    return symbol;
  }
  std::string_view text(Symbol s) const { return scene_.names.text(s); }

  // --- pass 1: every name ------------------------------------------------------------------

  template <typename List>
  bool add(Table& table, List& list, const ast::Name& name, SourcePos pos, std::string_view what) {
    Symbol symbol = intern(name);
    auto [it, fresh] = table.emplace(symbol, static_cast<Id>(list.size()));
    if (!fresh) {
      d_.error(name.pos, fmt::format("{} {} is defined twice", what, quoted(name.text)));
      d_.note(list[it->second].pos, "the first definition is here");
      return false;
    }
    list.emplace_back();
    list.back().name = symbol;
    list.back().pos = pos;
    return true;
  }

  void declare(const ast::File& file) {
    bool builtin = file.file_id == kPreludeFileId;
    for (const auto& decl : file.actions) {
      if (scripts_.count(scene_.names.find(decl.name.text))) {
        d_.error(decl.name.pos,
                 fmt::format("{} names both a script and an action", quoted(decl.name.text)));
      }
      add(actions_, scene_.actions, decl.name, decl.pos, "action");
    }
    for (const auto& decl : file.scripts) {
      if (actions_.count(scene_.names.find(decl.name.text))) {
        d_.error(decl.name.pos,
                 fmt::format("{} names both an action and a script", quoted(decl.name.text)));
      }
      add(scripts_, scene_.scripts, decl.name, decl.pos, "script");
    }
    for (const auto& decl : file.rules)
      add(rules_, scene_.rules, decl.name, decl.pos, "decision rule");
    for (const auto& decl : file.subsets)
      add(subsets_, scene_.subsets, decl.name, decl.pos, "subset");
    for (const auto& decl : file.actors) {
      add(actors_, scene_.actors, decl.name, decl.pos, decl.prop ? "prop" : "actor");
    }
    for (const auto& decl : file.places) {
      Symbol symbol = intern(decl.name);
      auto found = places_.find(symbol);
      if (found != places_.end() && scene_.places[found->second].builtin) {
        // An author's place replaces a built-in one of the same name ("Camera").
        scene_.places[found->second] = Place{symbol, decl.pos, false, to_vec(decl.at)};
        continue;
      }
      if (add(places_, scene_.places, decl.name, decl.pos, "place")) {
        scene_.places.back().at = to_vec(decl.at);
        scene_.places.back().builtin = builtin;
      }
    }
    for (const auto& decl : file.models) {
      if (add(models_, scene_.models, decl.name, decl.pos, "model"))
        scene_.models.back().builtin = builtin;
    }
    for (const auto& decl : file.groups) {
      if (add(groups_, scene_.groups, decl.name, decl.pos, "group")) {
        scene_.groups.back().kind =
            decl.kind == ast::GroupKind::actions ? GroupKind::actions : GroupKind::scripts;
      }
    }
  }

  static Vec3 to_vec(const ast::Vec3& v) { return Vec3{v.x, v.y, v.z}; }

  // For directives resolved after load: the tables from the scene's own vectors.
  void rebuild_tables() {
    auto fill = [&](Table& table, const auto& list) {
      for (Id i = 0; i < list.size(); ++i) table.emplace(list[i].name, i);
    };
    fill(actions_, scene_.actions);
    fill(scripts_, scene_.scripts);
    fill(groups_, scene_.groups);
    fill(rules_, scene_.rules);
    fill(subsets_, scene_.subsets);
    fill(actors_, scene_.actors);
    fill(places_, scene_.places);
    fill(models_, scene_.models);
  }

  // --- lookups with suggestions ------------------------------------------------------------

  std::vector<std::string_view> names_of(const Table& table) const {
    std::vector<std::string_view> out;
    out.reserve(table.size());
    for (const auto& [symbol, id] : table) out.push_back(text(symbol));
    std::sort(out.begin(), out.end());
    return out;
  }

  // Whether `name` is that of a declaration dropped for a syntax error (already reported): then
  // a note says so where it is used, rather than a second, misleading "unknown".
  bool dropped(const ast::Name& name) {
    for (const ast::Name& broken : broken_) {
      if (broken.text != name.text) continue;
      d_.note(name.pos, fmt::format("{} is used here; its definition at line {} was dropped for "
                                    "the error in it",
                                    quoted(name.text), broken.pos.line));
      return true;
    }
    return false;
  }

  void unknown(const ast::Name& name, std::string_view what,
               std::initializer_list<const Table*> tables) {
    std::vector<std::string_view> candidates;
    for (const Table* table : tables) {
      auto more = names_of(*table);
      candidates.insert(candidates.end(), more.begin(), more.end());
    }
    if (dropped(name)) return;
    std::string suggestion = closest_name(name.text, candidates);
    if (suggestion.empty()) {
      d_.error(name.pos, fmt::format("unknown {} {}", what, quoted(name.text)));
    } else {
      d_.error(name.pos, fmt::format("unknown {} {}; did you mean {}?", what, quoted(name.text),
                                     quoted(suggestion)));
    }
  }

  Id find(const Table& table, const ast::Name& name) const {
    Symbol symbol = scene_.names.find(name.text);
    if (!symbol.valid()) return kNoId;
    auto found = table.find(symbol);
    return found == table.end() ? kNoId : found->second;
  }

  // A native command of this name that no action or script hides, or kNoId.
  Id native_command(const ast::Name& name) const {
    if (!natives_ || find(actions_, name) != kNoId || find(scripts_, name) != kNoId) return kNoId;
    const auto& names = natives_->commands;
    auto found = std::find(names.begin(), names.end(), name.text);
    return found == names.end() ? kNoId : static_cast<Id>(found - names.begin());
  }

  // An action or a script, the things a quoted command runs.
  ObjectRef find_runnable(const ast::Name& name) {
    if (Id id = find(actions_, name); id != kNoId) return {ObjectKind::action, id};
    if (Id id = find(scripts_, name); id != kNoId) return {ObjectKind::script, id};
    if (dropped(name)) return {};
    std::vector<std::string_view> all = names_of(actions_);
    auto scripts = names_of(scripts_);
    all.insert(all.end(), scripts.begin(), scripts.end());
    std::string suggestion = closest_name(name.text, all);
    if (suggestion.empty()) {
      d_.error(name.pos, fmt::format("unknown action or script {}", quoted(name.text)));
    } else {
      bool is_action =
          scene_.names.find(suggestion).valid() && actions_.count(scene_.names.find(suggestion));
      d_.error(name.pos,
               fmt::format("unknown {} {}; did you mean {}?", is_action ? "action" : "script",
                           quoted(name.text), quoted(suggestion)));
    }
    return {};
  }

  // Anything a name may stand for as a value: an actor, a place, an action or a script.
  ObjectRef find_object(const ast::Name& name) const {
    if (Id id = find(actors_, name); id != kNoId) return {ObjectKind::actor, id};
    if (Id id = find(places_, name); id != kNoId) return {ObjectKind::place, id};
    if (Id id = find(actions_, name); id != kNoId) return {ObjectKind::action, id};
    if (Id id = find(scripts_, name); id != kNoId) return {ObjectKind::script, id};
    return {};
  }

  // --- models ------------------------------------------------------------------------------

  void define_model(const ast::ModelDecl& decl) {
    Id id = find(models_, decl.name);
    Model& model = scene_.models[id];
    if (model.pos.line != decl.pos.line || model.pos.file != decl.pos.file) return;  // a duplicate
    if (decl.from) {
      import_model(model, decl);
      return;
    }
    motion::Model& body = model.body;
    std::unordered_map<Symbol, Id> parts;
    for (const auto& part_decl : decl.parts) {
      motion::Part part;
      part.name = part_decl.name.text;
      const Symbol name = intern(part_decl.name);
      if (parts.count(name)) {
        d_.error(part_decl.name.pos,
                 fmt::format("part {} is defined twice in model {}", quoted(part_decl.name.text),
                             quoted(decl.name.text)));
        continue;
      }
      if (part_decl.parent) {
        auto parent = parts.find(intern(*part_decl.parent));
        if (parent == parts.end()) {
          std::vector<std::string_view> known;
          for (const motion::Part& p : body.parts) known.push_back(p.name);
          std::string suggestion = closest_name(part_decl.parent->text, known);
          d_.error(
              part_decl.parent->pos,
              fmt::format(
                  "part {} is on {}, which is not a part defined before it in model {}{}",
                  quoted(part_decl.name.text), quoted(part_decl.parent->text),
                  quoted(decl.name.text),
                  suggestion.empty() ? "" : fmt::format("; did you mean {}?", quoted(suggestion))));
        } else {
          part.parent = parent->second;
        }
      } else if (!body.parts.empty()) {
        d_.error(part_decl.pos,
                 fmt::format("part {} needs 'on' and its parent part: only the first "
                             "part of a model is its root",
                             quoted(part_decl.name.text)));
      }
      part.at = to_vec(part_decl.at);
      if (part_decl.center) part.center = to_vec(*part_decl.center);
      part.flip_pitch = part_decl.flip_pitch;
      if (part_decl.size) {
        part.size = to_vec(*part_decl.size);
        if (part.size.x < 0 || part.size.y < 0 || part.size.z < 0) {
          d_.error(part_decl.pos, "a part's size cannot be negative");
        }
      }
      if (part_decl.shape) {
        static constexpr std::string_view kShapes[] = {"box", "sphere", "cylinder", "face"};
        if (std::find(std::begin(kShapes), std::end(kShapes), lower(part_decl.shape->text)) ==
            std::end(kShapes)) {
          d_.error(part_decl.shape->pos,
                   fmt::format("unknown shape {}: use box, sphere, cylinder or face",
                               quoted(part_decl.shape->text)));
        }
        part.shape = lower(part_decl.shape->text);
      }
      if (part_decl.color) part.color = part_decl.color->text;
      parts.emplace(name, static_cast<Id>(body.parts.size()));
      body.parts.push_back(std::move(part));
    }
    for (const auto& deform_decl : decl.deforms) {
      motion::Deform deform;
      deform.name = deform_decl.name.text;
      intern(deform_decl.name);
      if (deform_decl.part) {
        auto part = parts.find(intern(*deform_decl.part));
        if (part == parts.end()) {
          d_.error(deform_decl.part->pos,
                   fmt::format("model {} has no part {}", quoted(decl.name.text),
                               quoted(deform_decl.part->text)));
        } else {
          deform.part = part->second;
        }
      }
      body.deforms.push_back(std::move(deform));
    }
  }

  // `define MODEL "X" from "FILE"`: the file's skeleton as the model's parts, named as the file
  // names its joints, with its mesh for the page; deformations written with it are the model's.
  void import_model(Model& model, const ast::ModelDecl& decl) {
    if (!motion_) {
      d_.error(decl.from->pos, "this program does not import models");
      return;
    }
    std::shared_ptr<const motion::Imported> file =
        motion_->read(decl.from->text, decl.from->pos, d_);
    if (!file) return;
    if (!file->model) {
      d_.error(decl.from->pos,
               fmt::format("{} holds motion but no model: a model is read from a glTF file "
                           "(.glb or .gltf)",
                           decl.from->text));
      return;
    }
    model.body = *file->model;
    for (const motion::Part& part : model.body.parts) scene_.names.intern(part.name);
    for (const auto& deform_decl : decl.deforms) {
      motion::Deform deform;
      deform.name = deform_decl.name.text;
      intern(deform_decl.name);
      if (deform_decl.part) {
        deform.part = model.body.find_part(deform_decl.part->text);
        if (deform.part == motion::kNoPart) {
          d_.error(deform_decl.part->pos,
                   fmt::format("model {} has no part {}", quoted(decl.name.text),
                               quoted(deform_decl.part->text)));
        }
      }
      model.body.deforms.push_back(std::move(deform));
    }
  }

  // --- groups ------------------------------------------------------------------------------

  void define_group(const ast::GroupDecl& decl) {
    Id id = find(groups_, decl.name);
    Group& group = scene_.groups[id];
    if (group.pos.line != decl.pos.line || group.pos.file != decl.pos.file) return;
    if (decl.transition) {
      group.transition = constant_seconds(*decl.transition, "a transition");
    }
    for (const ast::Name& member : decl.members) {
      bool actions = group.kind == GroupKind::actions;
      Id member_id = find(actions ? actions_ : scripts_, member);
      if (member_id == kNoId) {
        if (find(actions ? scripts_ : actions_, member) != kNoId) {
          d_.error(member.pos,
                   fmt::format("{} is {}, but group {} holds {}", quoted(member.text),
                               actions ? "a script" : "an action", quoted(decl.name.text),
                               actions ? "actions" : "scripts"));
        } else {
          unknown(member, actions ? "action" : "script", {actions ? &actions_ : &scripts_});
        }
        continue;
      }
      Id& owner = actions ? scene_.actions[member_id].group : scene_.scripts[member_id].group;
      if (owner != kNoId) {
        d_.error(member.pos,
                 fmt::format("{} {} is in two groups, {} and {}", actions ? "action" : "script",
                             quoted(member.text), quoted(text(scene_.groups[owner].name)),
                             quoted(decl.name.text)));
        continue;
      }
      owner = id;
      group.members.push_back(member_id);
    }
  }

  // An action or script the author put in no group gets a group of its own, so it can still
  // be selected; such a group has no rest member.
  void make_implicit_groups() {
    auto make = [&](auto& list, GroupKind kind) {
      for (Id i = 0; i < list.size(); ++i) {
        if (list[i].group != kNoId) continue;
        Group group;
        group.name = list[i].name;
        group.pos = list[i].pos;
        group.kind = kind;
        group.implicit = true;
        group.members.push_back(i);
        list[i].group = static_cast<Id>(scene_.groups.size());
        scene_.groups.push_back(group);
      }
    };
    make(scene_.actions, GroupKind::actions);
    make(scene_.scripts, GroupKind::scripts);
  }

  // --- actions -----------------------------------------------------------------------------

  static std::string lower(std::string_view text) {
    std::string out(text);
    for (char& c : out) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    return out;
  }

  static std::optional<DofKind> dof_suffix(std::string_view written) {
    std::string suffix = lower(written);
    if (suffix == "pitch") return DofKind::pitch;
    if (suffix == "roll") return DofKind::roll;
    if (suffix == "yaw") return DofKind::yaw;
    if (suffix == "x") return DofKind::x;
    if (suffix == "y") return DofKind::y;
    if (suffix == "z") return DofKind::z;
    return std::nullopt;
  }

  void define_action(const ast::ActionDecl& decl) {
    Id id = find(actions_, decl.name);
    Action& action = scene_.actions[id];
    if (action.pos.line != decl.pos.line || action.pos.file != decl.pos.file) return;
    for (const ast::ActionLine& line : decl.lines) {
      std::string_view target = line.target.text;
      std::size_t dot = target.find('.');
      if (line.ranges.size() != line.interpolants.size()) {
        // Inside the braces a space separates interpolants, so `sin (t)` is two of them.
        std::string spaced;
        for (const ast::ExprPtr& e : line.interpolants) {
          if (e->kind == ast::ExprKind::subject && function_named(e->owner.text)) {
            spaced = e->owner.text;
          }
        }
        d_.error(line.pos,
                 fmt::format("{} has {} interval{} but {} interpolant{}: each interval "
                             "needs one interpolant in the braces{}",
                             target, line.ranges.size(), line.ranges.size() == 1 ? "" : "s",
                             line.interpolants.size(), line.interpolants.size() == 1 ? "" : "s",
                             spaced.empty()
                                 ? ""
                                 : fmt::format("; `{0} (t)` there is two interpolants, `{0}` and "
                                               "`(t)`: write `{0}(t)`, with no space",
                                               spaced)));
        continue;
      }
      if (dot == std::string_view::npos && line.ranges.size() == 3) {
        static constexpr DofKind kRotations[] = {DofKind::pitch, DofKind::roll, DofKind::yaw};
        for (int axis = 0; axis < 3; ++axis) {
          add_channel(action, line, scene_.names.intern(target), kRotations[axis], axis);
        }
      } else if (dot == std::string_view::npos && line.ranges.size() == 1) {
        add_channel(action, line, scene_.names.intern(target), DofKind::deform, 0);
      } else if (dot != std::string_view::npos && line.ranges.size() == 1) {
        auto dof = dof_suffix(target.substr(dot + 1));
        if (dof && lower(target.substr(dot + 1)) != target.substr(dot + 1)) {
          // Names are case-sensitive everywhere; the six suffixes are written in lower case.
          d_.error(line.pos,
                   fmt::format("write the DOF in lower case: {}.{}, not {}", target.substr(0, dot),
                               lower(target.substr(dot + 1)), target));
          continue;
        }
        if (!dof) {
          d_.error(line.pos,
                   fmt::format("unknown DOF '{}' of part {}: use pitch, roll, yaw, x, y or z",
                               target.substr(dot + 1), target.substr(0, dot)));
          continue;
        }
        add_channel(action, line, scene_.names.intern(target.substr(0, dot)), *dof, 0);
      } else {
        d_.error(line.pos,
                 fmt::format("{} has {} intervals: a part takes three (pitch, roll, yaw), "
                             "and a single DOF such as {}.x or SMILE takes one",
                             target, line.ranges.size(),
                             dot == std::string_view::npos ? target : target.substr(0, dot)));
      }
    }
    if (decl.motion) import_motion(action, *decl.motion);
    action.properties = property_inits(decl.properties, decl.tags);
    if (decl.tempo) {
      if (*decl.tempo <= 0) d_.error(decl.pos, "an action's tempo must be greater than 0");
      action.tempo = *decl.tempo;
    }
    if (decl.transition) action.transition = constant_seconds(*decl.transition, "a transition");
    if (decl.lasts) {
      action.lasts = constant_seconds(*decl.lasts, "an action's length");
    }
    if (decl.moves_to) action.moves_to = compile_target(*decl.moves_to);
    if (decl.speed) {
      if (*decl.speed <= 0) d_.error(decl.pos, "a speed must be greater than 0");
      action.speed = *decl.speed;
    }
    if (decl.turns_toward) action.turns_toward = compile_target(*decl.turns_toward);
    if (decl.weighted_by) {
      Program weight;
      compile_expr(*decl.weighted_by, weight, Context::interpolant);
      weight.max_stack = stack_depth(weight);
      if (weight.max_stack > kMaxInterpolantStack) {
        d_.error(decl.weighted_by->pos, "this weight is too deeply nested; split it up");
      }
      action.weighted_by = std::move(weight);
    }
  }

  // `from "FILE"` and its options (docs/LANGUAGE.md §4.5): the clip, which joint moves which
  // part (the conventions' names by default, then the author's `joint "X" is PART`), `only`,
  // and how it plays.
  void import_motion(Action& action, const ast::MotionImport& decl) {
    if (!motion_) {
      d_.error(decl.pos, "this program does not import motion files");
      return;
    }
    std::shared_ptr<const motion::Imported> file = motion_->read(decl.path, decl.pos, d_);
    if (!file) return;
    std::shared_ptr<const motion::Clip> clip = pick_clip(*file, decl);
    if (!clip) return;
    ImportedMotion m;
    m.clip = clip;
    m.pos = decl.pos;
    const std::size_t joint_count = clip->joints.size();
    // part_of[j]: the part joint j moves; by default the last joint of a convention's name
    // for a part (Spine2 over Spine), and the author's mapping over every default.
    std::vector<std::string> part_of(joint_count);
    std::unordered_map<std::string, std::uint32_t> joint_of;
    for (std::uint32_t j = 0; j < joint_count; ++j) {
      std::string_view part = default_part(clip->joints[j].name);
      if (!part.empty()) joint_of[std::string(part)] = j;
    }
    std::vector<std::string_view> joint_names;
    for (const motion::Joint& joint : clip->joints) joint_names.push_back(joint.name);
    for (const ast::JointMapping& mapping : decl.joints) {
      const std::uint32_t j = clip->find_joint(mapping.joint.text);
      if (j == motion::kNoJoint) {
        std::string suggestion = closest_name(mapping.joint.text, joint_names);
        d_.error(mapping.joint.pos,
                 fmt::format("{} has no joint {}{}", decl.path, quoted(mapping.joint.text),
                             suggestion.empty()
                                 ? fmt::format("; its joints are {}", fmt::join(joint_names, ", "))
                                 : fmt::format("; did you mean {}?", quoted(suggestion))));
        continue;
      }
      for (auto it = joint_of.begin(); it != joint_of.end();) {
        it = it->second == j ? joint_of.erase(it) : std::next(it);
      }
      joint_of[mapping.part.text] = j;
    }
    for (const auto& [part, j] : joint_of) part_of[j] = part;
    // A file with a model of its own (glTF): each joint also moves its model's part of the same
    // name, so the file's animations play on the model it makes as they play in the file.
    const bool own_parts = file->model != nullptr;
    // only ...: the parts named, or those of the sets named.
    auto selected = [&](std::string_view part) {
      if (decl.only.empty()) return true;
      for (const ast::OnlyPart& only : decl.only) {
        if (!only.set) {
          if (only.name.text == part) return true;
          continue;
        }
        auto has = [&](std::string_view piece) {
          return part.find(piece) != std::string_view::npos;
        };
        const std::string& set = only.name.text;
        if ((set == "arms" && (has("ARM") || has("HAND"))) ||
            (set == "legs" && (has("LEG") || has("FOOT"))) ||
            (set == "head" && (has("HEAD") || has("NECK"))) ||
            (set == "torso" && (has("PELVIS") || has("CHEST")))) {
          return true;
        }
      }
      return false;
    };
    for (const ast::OnlyPart& only : decl.only) {
      if (only.set && only.name.text != "arms" && only.name.text != "legs" &&
          only.name.text != "head" && only.name.text != "torso") {
        d_.error(only.name.pos, fmt::format("unknown set of parts 'the {}': write the arms, the "
                                            "legs, the head or the torso, or part names",
                                            only.name.text));
      }
    }
    std::vector<std::string_view> unmapped;
    for (std::uint32_t j = 0; j < joint_count; ++j) {
      const std::string& own = clip->joints[j].name;
      if (!part_of[j].empty()) {
        m.joints.push_back({j, scene_.names.intern(part_of[j]), selected(part_of[j])});
      }
      if (own_parts && own != part_of[j]) {
        // `only the arms` picks the joints whose usual names are arms' (mixamorig:LeftArm).
        std::string_view usual = default_part(own);
        m.joints.push_back({j, scene_.names.intern(own), selected(usual.empty() ? own : usual)});
      }
      if (part_of[j].empty() && !own_parts) unmapped.push_back(own);
    }
    if (!unmapped.empty()) {
      d_.warning(decl.pos,
                 fmt::format("{} of the {} joints of {} move no part: {} (their turns carry over "
                             "to the joints below them; map one with `joint {} is PART`)",
                             unmapped.size(), joint_count, decl.path, fmt::join(unmapped, ", "),
                             quoted(unmapped.front())));
    }
    for (const ast::JointMapping& mapping : decl.joints) {
      m.named_parts.emplace_back(scene_.names.intern(mapping.part.text), mapping.part.pos);
    }
    for (const ast::OnlyPart& only : decl.only) {
      if (!only.set) m.named_parts.emplace_back(scene_.names.intern(only.name.text), only.name.pos);
    }
    const double duration = clip->duration();
    m.first = decl.first.value_or(0);
    m.last = decl.last.value_or(duration);
    if (decl.first && (m.first < 0 || m.last <= m.first || m.last > duration + 1e-9)) {
      d_.error(decl.pos, fmt::format("the times must be from 0 to {} seconds, the first before "
                                     "the last (the file lasts {} seconds)",
                                     duration, duration));
    }
    m.speed = decl.speed.value_or(1);
    if (m.speed <= 0) d_.error(decl.pos, "a speed must be greater than 0");
    m.loops = decl.loops.value_or(true);
    m.in_place = decl.in_place;
    if (!m.loops && m.speed > 0) action.lasts = (m.last - m.first) / m.speed;  // then it is done
    action.motion = std::move(m);
  }

  // The clip an imported action plays: `clip "NAME"`, else the file's first.
  std::shared_ptr<const motion::Clip> pick_clip(const motion::Imported& file,
                                                const ast::MotionImport& decl) {
    std::vector<std::string_view> names;
    for (const auto& clip : file.clips) {
      if (decl.clip && clip->name == decl.clip->text) return clip;
      names.push_back(clip->name);
    }
    if (file.clips.empty()) {
      d_.error(decl.pos, fmt::format("{} holds no animation: its model can be imported with "
                                     "`define MODEL \"NAME\" from {}`",
                                     decl.path, quoted(decl.path)));
      return nullptr;
    }
    if (!decl.clip) return file.clips.front();
    std::string suggestion = closest_name(decl.clip->text, names);
    d_.error(decl.clip->pos,
             fmt::format("{} has no animation {}{}", decl.path, quoted(decl.clip->text),
                         suggestion.empty()
                             ? fmt::format("; its animations are {}", fmt::join(names, ", "))
                             : fmt::format("; did you mean {}?", quoted(suggestion))));
    return nullptr;
  }

  void add_channel(Action& action, const ast::ActionLine& line, Symbol part, DofKind dof,
                   int index) {
    Channel channel;
    channel.part = part;
    channel.dof = dof;
    channel.low = line.ranges[index].low;
    channel.high = line.ranges[index].high;
    channel.pos = line.pos;
    compile_expr(*line.interpolants[index], channel.interpolant, Context::interpolant);
    channel.interpolant.max_stack = stack_depth(channel.interpolant);
    if (channel.interpolant.max_stack > kMaxInterpolantStack) {
      d_.error(line.interpolants[index]->pos, "this interpolant is too deeply nested; split it up");
    }
    action.channels.push_back(std::move(channel));
  }

  double constant_seconds(const ast::Duration& duration, std::string_view what) {
    double unit = duration.minutes ? 60 : 1;
    const ast::Expr& e = *duration.seconds;
    if (duration.seconds_high || e.kind != ast::ExprKind::number) {
      d_.error(e.pos, fmt::format("{} must be a plain number of seconds", what));
      return 0;
    }
    if (e.number < 0) {
      d_.error(e.pos, fmt::format("{} cannot be negative", what));
      return 0;
    }
    return e.number * unit;
  }

  void define_buffer(const ast::BufferDecl& decl) {
    Id buffer = find(actions_, decl.buffer);
    Id buffered = find(actions_, decl.buffered);
    if (buffer == kNoId) unknown(decl.buffer, "action", {&actions_});
    if (buffered == kNoId) unknown(decl.buffered, "action", {&actions_});
    if (buffer == kNoId || buffered == kNoId) return;
    if (buffer == buffered) {
      d_.error(decl.buffer.pos, "an action cannot buffer itself");
      return;
    }
    Action& target = scene_.actions[buffered];
    if (scene_.actions[buffer].group != target.group) {
      d_.error(
          decl.pos,
          fmt::format("a buffering action must be in the same group as the action it "
                      "buffers: {} is in {}, {} in {}",
                      quoted(decl.buffer.text),
                      quoted(text(scene_.groups[scene_.actions[buffer].group].name)),
                      quoted(decl.buffered.text), quoted(text(scene_.groups[target.group].name))));
      return;
    }
    if (target.buffer != kNoId) {
      d_.error(decl.pos, fmt::format("action {} already has a buffering action, {}",
                                     quoted(decl.buffered.text),
                                     quoted(text(scene_.actions[target.buffer].name))));
      return;
    }
    target.buffer = buffer;
  }

  // --- properties --------------------------------------------------------------------------

  std::vector<PropertyInit> property_inits(const std::vector<ast::PropertyDecl>& decls,
                                           const std::vector<ast::TagsDecl>& tags) {
    std::vector<PropertyInit> out;
    for (const auto& decl : decls) {
      PropertyInit init;
      init.name = property_name(decl.name);
      if (init.name == scene_.holder) d_.error(decl.name.pos, holder_is_not_set());
      give(init.name);
      init.pos = decl.pos;
      if (decl.argument) {
        ObjectRef argument = find_object(*decl.argument);
        if (argument.kind == ObjectKind::none && decl.argument->text == "player" &&
            !decl.argument->quoted) {
          // `"sympathy toward" player is .2` is about whoever the user controls.
          argument = ObjectRef{ObjectKind::none, kNoId};
          d_.error(decl.argument->pos,
                   "name the actor here rather than 'player', which is only "
                   "known while the scene runs");
        } else if (argument.kind == ObjectKind::none) {
          unknown(*decl.argument, "actor or place", {&actors_, &places_});
        }
        init.argument = argument;
      }
      const ast::Expr& e = *decl.value;
      switch (e.kind) {
        case ast::ExprKind::number:
          init.value.number = e.number;
          break;
        case ast::ExprKind::truth:
          init.value.kind = Value::Kind::truth;
          init.value.number = e.number;
          break;
        case ast::ExprKind::text:
          init.value.kind = Value::Kind::text;
          init.value.text = intern(e.name);
          break;
        case ast::ExprKind::subject:
          if (e.subject == ast::Subject::named) {
            ObjectRef object = find_object(e.owner);
            if (object.kind != ObjectKind::none) {
              init.value.kind = Value::Kind::object;
              init.value.object = object;
              break;
            }
          }
          [[fallthrough]];
        default:
          d_.error(e.pos, "a property's value here must be a number, a quoted text, or true/false");
      }
      out.push_back(init);
    }
    for (const auto& decl : tags) {
      for (const ast::Name& tag : decl.tags) {
        PropertyInit init;
        init.name = property_name(tag);
        give(init.name);
        init.pos = tag.pos;
        init.value.kind = Value::Kind::truth;
        init.value.number = 1;
        out.push_back(init);
      }
    }
    return out;
  }

  // --- expressions -------------------------------------------------------------------------

  std::optional<Subject> subject_of(ast::Subject kind, const ast::Name& owner) {
    switch (kind) {
      case ast::Subject::me:
        return Subject{SubjectKind::me, {}};
      case ast::Subject::it:
      case ast::Subject::his_her:
        return Subject{SubjectKind::it, {}};
      case ast::Subject::player:
        return Subject{SubjectKind::player, {}};
      case ast::Subject::current: {
        Id group = find(groups_, owner);
        if (group == kNoId) {
          unknown(owner, "group", {&groups_});
          return std::nullopt;
        }
        if (scene_.groups[group].kind != GroupKind::scripts) {
          d_.error(owner.pos,
                   fmt::format("'current' names a group of scripts, and {} holds actions",
                               quoted(owner.text)));
          return std::nullopt;
        }
        return Subject{SubjectKind::current, {ObjectKind::group, group}};
      }
      case ast::Subject::named: {
        ObjectRef object = find_object(owner);
        if (object.kind == ObjectKind::none) {
          unknown(owner, "actor or place", {&actors_, &places_});
          return std::nullopt;
        }
        return Subject{SubjectKind::object, object};
      }
    }
    return std::nullopt;
  }

  // A subject written as an expression (me, player, "Otto", center, current "Joke").
  std::optional<Subject> subject_expr(const ast::Expr& e) {
    if (e.kind == ast::ExprKind::subject) return subject_of(e.subject, e.owner);
    if (e.kind == ast::ExprKind::text) return subject_of(ast::Subject::named, e.name);
    d_.error(e.pos, "expected an actor, a place, me, it or player here");
    return std::nullopt;
  }

  template <typename T>
  static std::uint32_t push(std::vector<T>& list, T value) {
    list.push_back(std::move(value));
    return static_cast<std::uint32_t>(list.size() - 1);
  }

  void compile_expr(const ast::Expr& e, Program& program, Context context) {
    using ast::ExprKind;
    bool interpolant = context == Context::interpolant;
    auto emit = [&](Op op, std::uint32_t index = 0) {
      // What reaches here may run where it is: the cases below report anything else.
      assert(interpolant ? info(op).in_interpolant : info(op).in_value);
      program.code.push_back({op, index});
    };
    switch (e.kind) {
      case ExprKind::number:
      case ExprKind::truth:
        emit(Op::number, push(program.constants, e.number));
        return;
      case ExprKind::text: {
        if (interpolant) {
          d_.error(e.pos, "an interpolant is a number; a quoted name cannot stand in one");
          return;
        }
        ObjectRef object = find_object(e.name);
        if (object.kind != ObjectKind::none) {
          emit(Op::subject, push(program.subjects, Subject{SubjectKind::object, object}));
        } else {
          emit(Op::text, push(program.texts, intern(e.name)));
        }
        return;
      }
      case ExprKind::subject: {
        if (interpolant) {
          const std::string_view word = e.owner.text;
          const bool octave = word.size() > 2 && (word[0] == 'N' || word[0] == 'n') &&
                              std::all_of(word.begin() + 1, word.end(),
                                          [](char c) { return c >= '0' && c <= '9'; });
          d_.error(e.pos, octave
                              ? fmt::format("there is no noise {}: the octaves of noise are N0 "
                                            "to N9, each twice as fast as the one before",
                                            word)
                              : std::string("an interpolant is a number, not an actor or place"));
          return;
        }
        if (auto subject = subject_expr(e)) emit(Op::subject, push(program.subjects, *subject));
        return;
      }
      case ExprKind::property: {
        auto owner = subject_of(e.subject, e.owner);
        if (!owner) return;
        PropertyRef ref{*owner, property_name(e.name), std::nullopt, 0};
        ref.slot = scene_.slot_of(ref.name);
        reads_.push_back({ref.name, e.pos});
        if (!e.operands.empty()) {
          auto argument = subject_expr(*e.operands[0]);
          if (!argument) return;
          ref.argument = *argument;
        }
        emit(Op::property, push(program.properties, ref));
        return;
      }
      case ExprKind::location: {
        if (interpolant) {
          d_.error(e.pos, "an interpolant is a number; a location cannot stand in one");
          return;
        }
        if (auto owner = subject_of(e.subject, e.owner))
          emit(Op::location, push(program.subjects, *owner));
        return;
      }
      case ExprKind::noise:
      case ExprKind::time:
        if (!interpolant) {
          d_.error(
              e.pos,
              fmt::format(
                  "{} is a signal of an action; use it in an action's interpolants",
                  e.kind == ExprKind::time ? "t" : fmt::format("N{}", static_cast<int>(e.number))));
          return;
        }
        emit(e.kind == ExprKind::time ? Op::time : Op::noise, static_cast<std::uint32_t>(e.number));
        return;
      case ExprKind::negate:
        compile_expr(*e.operands[0], program, context);
        emit(Op::negate);
        return;
      case ExprKind::add:
      case ExprKind::subtract:
      case ExprKind::multiply:
      case ExprKind::divide: {
        compile_expr(*e.operands[0], program, context);
        compile_expr(*e.operands[1], program, context);
        static constexpr Op kOps[] = {Op::add, Op::subtract, Op::multiply, Op::divide};
        const Op op = kOps[static_cast<int>(e.kind) - static_cast<int>(ExprKind::add)];
        if (info(op).operand == OpOperand::place) {
          emit(op, static_cast<std::uint32_t>(program.places.size()));
          program.places.push_back(e.pos);
        } else {
          emit(op);
        }
        return;
      }
      case ExprKind::call: {
        if (const OpInfo* f = function_named(e.name.text)) {
          if (e.operands.size() != f->arity) {
            d_.error(e.pos, fmt::format("{} takes {} argument{}, not {}", f->name, f->arity,
                                        f->arity == 1 ? "" : "s", e.operands.size()));
            return;
          }
          for (const auto& operand : e.operands) compile_expr(*operand, program, context);
          emit(f->op);
          return;
        }
        if (natives_) {
          for (const NativeSignal& signal : natives_->signals) {
            if (signal.name != e.name.text) continue;
            if (!interpolant) {
              d_.error(e.pos,
                       fmt::format("{} is a signal of actions; use it in an action's interpolants",
                                   e.name.text));
              return;
            }
            if (e.operands.size() != signal.arity) {
              d_.error(e.pos,
                       fmt::format("{} takes {} argument{}, not {}", signal.name, signal.arity,
                                   signal.arity == 1 ? "" : "s", e.operands.size()));
              return;
            }
            for (const auto& operand : e.operands) compile_expr(*operand, program, context);
            emit(Op::native, push(program.natives, signal));
            return;
          }
        }
        d_.error(e.pos, fmt::format("unknown function {}", e.name.text));
        return;
      }
      case ExprKind::choose:
        if (interpolant) {
          d_.error(e.pos, "an interpolant is a number; 'choose from' cannot stand in one");
          return;
        }
        emit(Op::choose, push(program.choices, compile_choice(*e.choice)));
        return;
    }
  }

  Program compile_value(const ast::Expr& e) {
    Program program;
    compile_expr(e, program, Context::value);
    program.max_stack = stack_depth(program);
    return program;
  }

  Program compile_target(const ast::Expr& e) {
    Program program;
    if (e.kind == ast::ExprKind::choose) {
      compile_expr(e, program, Context::value);
    } else if (auto subject = subject_expr(e)) {
      program.code.push_back({Op::subject, push(program.subjects, *subject)});
    }
    program.max_stack = stack_depth(program);
    return program;
  }

  // --- choices -----------------------------------------------------------------------------

  std::vector<Candidate> compile_items(const ast::ItemList& list, bool* weighted) {
    std::vector<Candidate> out;
    std::size_t with_weight = 0;
    for (const ast::Item& item : list.items) {
      Candidate candidate;
      switch (item.kind) {
        case ast::ItemKind::name: {
          ObjectRef object = find_object(item.name);
          if (object.kind == ObjectKind::none) {
            unknown(item.name, "action, script or actor", {&actions_, &scripts_, &actors_});
            continue;
          }
          candidate.object = object;
          if (item.weight) {
            ++with_weight;
            if (*item.weight < 0) d_.error(item.pos, "a weight cannot be negative");
            candidate.weight = *item.weight;
          }
          break;
        }
        case ast::ItemKind::entire_set: {
          Id group = find(groups_, item.name);
          if (group == kNoId) {
            unknown(item.name, "group", {&groups_});
            continue;
          }
          candidate.kind = CandidateKind::entire_set;
          candidate.object = {ObjectKind::group, group};
          break;
        }
        case ast::ItemKind::others:
        case ast::ItemKind::everyone:
          candidate.kind =
              item.kind == ast::ItemKind::others ? CandidateKind::others : CandidateKind::everyone;
          for (const auto& except : item.except) {
            if (auto subject = subject_expr(*except)) candidate.except.push_back(*subject);
          }
          break;
        case ast::ItemKind::subject: {
          candidate.kind = CandidateKind::subject;
          ast::Name none;
          candidate.subject = *subject_of(item.subject, none);
          break;
        }
      }
      out.push_back(std::move(candidate));
    }
    if (with_weight > 0 && with_weight != list.items.size()) {
      d_.error(list.items.empty() ? SourcePos{} : list.items.front().pos,
               "give every candidate a weight, or none");
    }
    if (weighted) *weighted = with_weight > 0;
    return out;
  }

  Id compile_choice(const ast::Choice& choice) {
    Choice compiled;
    compiled.pos = choice.pos;
    compiled.candidates = compile_items(choice.from, &compiled.weighted);
    if (choice.from.items.empty())
      d_.error(choice.pos, "'choose from' needs at least one candidate");
    if (choice.rule) {
      compiled.rule = find(rules_, *choice.rule);
      if (compiled.rule == kNoId) unknown(*choice.rule, "decision rule", {&rules_});
      if (compiled.weighted) {
        d_.error(choice.rule->pos, "a choice takes weights or a decision rule, not both");
      }
    }
    return push(scene_.choices, std::move(compiled));
  }

  // --- conditions --------------------------------------------------------------------------

  Id compile_condition(const ast::Condition& c) {
    Condition out;
    switch (c.kind) {
      case ast::ConditionKind::both:
      case ast::ConditionKind::either: {
        Id a = compile_condition(*c.operands[0]);
        Id b = compile_condition(*c.operands[1]);
        if (c.kind == ast::ConditionKind::both) {
          out.what = Condition::Both{a, b};
        } else {
          out.what = Condition::Either{a, b};
        }
        break;
      }
      case ast::ConditionKind::negation:
        out.what = Condition::Not{compile_condition(*c.operands[0])};
        break;
      case ast::ConditionKind::value:
        if (c.left->kind == ast::ExprKind::text && natives_) {
          const auto& names = natives_->conditions;
          auto found = std::find(names.begin(), names.end(), c.left->name.text);
          if (found != names.end()) {
            out.what = Condition::Native{static_cast<Id>(found - names.begin())};
            break;
          }
        }
        out.what = Condition::Plain{compile_value(*c.left)};
        break;
      case ast::ConditionKind::is_tag: {
        Condition::Tag tag;
        tag.negated = c.negated;
        tag.subject = compile_value(*c.left);
        tag.fast_subject = operand_of(tag.subject);
        tag.tag = property_name(c.tag);
        tag.slot = scene_.slot_of(tag.tag);
        reads_.push_back({tag.tag, c.tag.pos});
        out.what = std::move(tag);
        break;
      }
      case ast::ConditionKind::is_done:
        out.what = Condition::Done{c.negated, find_runnable(c.tag)};
        break;
      case ast::ConditionKind::is_held: {
        // `P is held by X` is `"holder" of P equals X`; `P is held`, `"holder" of P` as a
        // plain value (an actor is 1, nothing 0).
        Program prop = compile_holdable(*c.left, "held");
        Program holder;
        if (prop.code.size() == 1 && prop.code[0].op == Op::subject) {
          PropertyRef ref{prop.subjects[prop.code[0].index], scene_.holder, std::nullopt,
                          scene_.slot_of(scene_.holder)};
          holder.code.push_back({Op::property, push(holder.properties, ref)});
          holder.max_stack = stack_depth(holder);
        } else if (!prop.code.empty()) {
          d_.error(c.left->pos, "'is held' needs a prop or an actor, such as: \"Tray\" is held");
        }
        if (c.right) {
          Condition::Compare compare;
          compare.negated = c.negated;
          compare.left = std::move(holder);
          compare.right = compile_value(*c.right);
          compare.fast_left = operand_of(compare.left);
          compare.fast_right = operand_of(compare.right);
          out.what = std::move(compare);
        } else if (c.negated) {
          Condition plain;
          plain.what = Condition::Plain{std::move(holder)};
          out.what = Condition::Not{push(scene_.conditions, std::move(plain))};
        } else {
          out.what = Condition::Plain{std::move(holder)};
        }
        break;
      }
      case ast::ConditionKind::compare: {
        Condition::Compare compare;
        compare.negated = c.negated;
        switch (c.comparison) {
          case ast::Comparison::equals:
            compare.comparison = Comparison::equals;
            break;
          case ast::Comparison::greater_than:
            compare.comparison = Comparison::greater_than;
            break;
          case ast::Comparison::less_than:
            compare.comparison = Comparison::less_than;
            break;
          case ast::Comparison::between:
            compare.comparison = Comparison::between;
            break;
        }
        compare.left = compile_value(*c.left);
        compare.right = compile_value(*c.right);
        if (c.right_high) compare.right_high = compile_value(*c.right_high);
        // `to within s` is the spread on the side that the comparison leaves finite.
        if (c.spread.both) {
          if (compare.comparison != Comparison::less_than)
            compare.spread_below = compile_value(*c.spread.both);
          if (compare.comparison != Comparison::greater_than)
            compare.spread_above = compile_value(*c.spread.both);
        }
        if (c.spread.below) compare.spread_below = compile_value(*c.spread.below);
        if (c.spread.above) compare.spread_above = compile_value(*c.spread.above);
        compare.fast_left = operand_of(compare.left);
        compare.fast_right = operand_of(compare.right);
        compare.fast_below = operand_of(compare.spread_below);
        compare.fast_above = operand_of(compare.spread_above);
        out.what = std::move(compare);
        break;
      }
    }
    return push(scene_.conditions, std::move(out));
  }

  // --- rules and subsets -------------------------------------------------------------------

  void define_subset(const ast::SubsetDecl& decl) {
    Id id = find(subsets_, decl.name);
    if (scene_.subsets[id].pos.line != decl.pos.line ||
        scene_.subsets[id].pos.file != decl.pos.file)
      return;
    Id condition = compile_condition(*decl.condition);
    scene_.subsets[id].condition = condition;
  }

  void define_rule(const ast::RuleDecl& decl) {
    Id id = find(rules_, decl.name);
    if (scene_.rules[id].pos.line != decl.pos.line || scene_.rules[id].pos.file != decl.pos.file)
      return;
    std::vector<RuleSection> sections;
    bool has_subsets = false;
    for (const ast::RuleSection& section_decl : decl.sections) {
      RuleSection section;
      if (section_decl.subset) {
        has_subsets = true;
        section.subset = find(subsets_, *section_decl.subset);
        if (section.subset == kNoId) unknown(*section_decl.subset, "subset", {&subsets_});
      }
      if (section_decl.scale) section.scale = *section_decl.scale;
      for (const ast::Factor& factor : section_decl.factors) {
        Id condition = compile_condition(*factor.condition);
        section.factors.emplace_back(condition, factor.influence.value_or(1.0));
      }
      sections.push_back(std::move(section));
    }
    scene_.rules[id].sections = std::move(sections);
    scene_.rules[id].has_subsets = has_subsets;
  }

  // --- scripts -----------------------------------------------------------------------------

  DurationSpec compile_duration(const ast::Duration& d) {
    DurationSpec out;
    out.unit = d.minutes ? 60 : 1;
    out.seconds = compile_value(*d.seconds);
    if (d.seconds->kind == ast::ExprKind::number && d.seconds->number < 0) {
      d_.error(d.seconds->pos, "a duration cannot be negative");
    }
    if (d.seconds_high) {
      out.seconds_high = compile_value(*d.seconds_high);
      if (d.seconds->kind == ast::ExprKind::number &&
          d.seconds_high->kind == ast::ExprKind::number &&
          d.seconds_high->number < d.seconds->number) {
        d_.error(d.seconds_high->pos, "in 'between A and B seconds', B cannot be less than A");
      }
    }
    return out;
  }

  // The property that a `set` or a slider writes.
  std::optional<PropertyRef> property_ref(const ast::Expr& e) {
    Program program;
    compile_expr(e, program, Context::value);
    if (program.properties.size() != 1) return std::nullopt;
    if (program.properties[0].name == scene_.holder) {
      d_.error(e.pos, holder_is_not_set());
      return std::nullopt;
    }
    give(program.properties[0].name);
    return program.properties[0];
  }

  static std::string holder_is_not_set() {
    return "who holds something changes only by 'take' and 'drop': \"holder\" cannot be set";
  }

  // The holder property, with its slot: the scene takes, drops or asks who holds something.
  Symbol holder_property() {
    ast::Name name;
    name.text = "holder";
    return property_name(name);
  }

  // What `take P`, `drop P` and `P is held` name: an actor or a prop, when the scene can tell.
  Program compile_holdable(const ast::Expr& e, std::string_view verb) {
    holder_property();
    Program program = compile_target(e);
    if (program.code.size() == 1 && program.code[0].op == Op::subject) {
      const Subject& subject = program.subjects[program.code[0].index];
      if (subject.kind == SubjectKind::object && subject.object.kind != ObjectKind::actor) {
        static constexpr std::string_view kKinds[] = {"nothing",  "an action", "a script",
                                                      "a group",  "a rule",    "a subset",
                                                      "an actor", "a place",   "a model"};
        d_.error(e.pos, fmt::format("only a prop or an actor can be {}, and {} is {}", verb,
                                    quoted(text(name_of_object(subject.object))),
                                    kKinds[static_cast<int>(subject.object.kind)]));
      }
    }
    return program;
  }

  Symbol name_of_object(ObjectRef object) const {
    switch (object.kind) {
      case ObjectKind::actor:
        return scene_.actors[object.id].name;
      case ObjectKind::place:
        return scene_.places[object.id].name;
      case ObjectKind::action:
        return scene_.actions[object.id].name;
      case ObjectKind::script:
        return scene_.scripts[object.id].name;
      default:
        return {};
    }
  }

  // An actor runs only what is in the groups it plays: a script it plays (or its `starts
  // with`) that runs an action or script of another group, or a cue to a named actor to run
  // what that one does not play, would be refused at run time. Say so now, once for each place.
  void check_groups_played() {
    auto group_of = [&](ObjectRef what) {
      return what.kind == ObjectKind::action ? scene_.actions[what.id].group
                                             : scene_.scripts[what.id].group;
    };
    auto plays = [&](const Actor& actor, ObjectRef what) {
      if (what.kind != ObjectKind::action && what.kind != ObjectKind::script) return true;
      return std::find(actor.groups.begin(), actor.groups.end(), group_of(what)) !=
             actor.groups.end();
    };
    auto warn = [&](SourcePos pos, ObjectRef run, const Actor& who, std::string_view consequence) {
      const std::string_view what =
          text(run.kind == ObjectKind::action ? scene_.actions[run.id].name
                                              : scene_.scripts[run.id].name);
      d_.warning(pos, fmt::format("{} does not play {}'s group ({}), so {}; add the group to its "
                                  "uses {{ … }}",
                                  quoted(text(who.name)), quoted(what),
                                  quoted(text(scene_.groups[group_of(run)].name)), consequence));
    };
    // Cues to named actors: the same whoever cues.
    auto check_cue = [&](const Command& c) {
      const auto* cue = std::get_if<Command::Cue>(&c.what);
      if (!cue) return;
      for (const Candidate& r : cue->recipients) {
        if (r.kind != CandidateKind::object || r.object.kind != ObjectKind::actor) continue;
        const Actor& to = scene_.actors[r.object.id];
        if (!plays(to, cue->what)) warn(c.pos, cue->what, to, "this cue would be refused");
      }
    };
    for (const Command& c : scene_.commands) check_cue(c);
    // Runs: for each actor that lists its groups, in what it plays.
    for (const Actor& actor : scene_.actors) {
      if (!actor.explicit_groups) continue;  // it plays every group
      auto check_run = [&](const Command& c) {
        const auto* run = std::get_if<Command::Run>(&c.what);
        if (run && !plays(actor, run->what)) warn(c.pos, run->what, actor, "it cannot run it");
      };
      for (std::uint32_t i = 0; i < actor.starts_count; ++i) {
        check_run(scene_.commands[actor.starts_first + i]);
      }
      for (Id g : actor.groups) {
        if (scene_.groups[g].kind != GroupKind::scripts) continue;
        for (Id script : scene_.groups[g].members) {
          for (const Clause& clause : scene_.scripts[script].clauses) {
            for (std::uint32_t i = 0; i < clause.count; ++i) {
              check_run(scene_.commands[clause.first + i]);
            }
          }
        }
      }
    }
  }

  // A property name that some declaration gives or some command sets.
  void give(Symbol name) {
    if (given_.size() <= name.id) given_.resize(name.id + 1, false);
    given_[name.id] = true;
  }

  // A read of a property that nothing in the scene gives or sets reads as nothing (0, false)
  // for ever: most likely a typo, so say so, with the closest name that is given. (A C++
  // extension or a directive may still set it: a warning, not an error.)
  void check_property_reads() {
    if (natives_ && !natives_->commands.empty()) return;
    for (std::string_view builtin : {"completed", "steering speed", "steering turn", "holder"}) {
      give(scene_.names.intern(builtin));
    }
    std::vector<std::string_view> known;
    for (std::uint32_t id = 0; id < given_.size(); ++id) {
      if (given_[id]) known.push_back(text(Symbol{id}));
    }
    std::vector<bool> warned(scene_.names.size(), false);
    for (const auto& [name, pos] : reads_) {
      if ((name.id < given_.size() && given_[name.id]) || warned[name.id]) continue;
      warned[name.id] = true;
      std::string suggestion = closest_name(text(name), known);
      d_.warning(pos, fmt::format("nothing gives or sets the property {}, so it is always "
                                  "nothing (0, false){}",
                                  quoted(text(name)),
                                  suggestion.empty()
                                      ? ""
                                      : fmt::format("; did you mean {}?", quoted(suggestion))));
    }
  }

  // Compiles commands into a contiguous run of Scene::commands.
  std::pair<std::uint32_t, std::uint32_t> compile_commands(
      const std::vector<ast::CommandPtr>& list) {
    std::vector<Command> compiled;
    compiled.reserve(list.size());
    for (const auto& command : list) compiled.push_back(compile_command(*command));
    auto first = static_cast<std::uint32_t>(scene_.commands.size());
    for (Command& c : compiled) scene_.commands.push_back(std::move(c));
    return {first, static_cast<std::uint32_t>(compiled.size())};
  }

  Clause compile_clause(const std::vector<ast::CommandPtr>& list, SourcePos pos) {
    auto [first, count] = compile_commands(list);
    return Clause{first, count, pos};
  }

  Command compile_command(const ast::Command& c) {
    // `to T` and `for D` are compiled after what the kind itself names, so that what they
    // report comes in the order the text gives it.
    auto target = [&] { return c.target ? compile_target(*c.target) : Program{}; };
    auto duration = [&] { return c.duration ? compile_duration(*c.duration) : DurationSpec{}; };
    Command out;
    out.pos = c.pos;
    switch (c.kind) {
      case ast::CommandKind::run:
        if (Id index = native_command(c.name); index != kNoId) {
          Command::Native native;
          native.index = index;
          native.target = target();
          duration();  // a native command has no use for `for D`, but D is checked all the same
          out.what = std::move(native);
        } else {
          Command::Run run;
          run.what = find_runnable(c.name);
          run.target = target();
          run.duration = duration();
          out.what = std::move(run);
        }
        break;
      case ast::CommandKind::choose: {
        Command::Choose choose;
        choose.choice = compile_choice(*c.choice);
        choose.target = target();
        choose.duration = duration();
        out.what = std::move(choose);
        break;
      }
      case ast::CommandKind::hold:
        if (c.until) {
          out.what = Command::HoldUntil{compile_condition(*c.until)};
        } else {
          out.what = Command::HoldFor{duration()};
        }
        break;
      case ast::CommandKind::repeat:
        out.what = Command::Repeat{};
        break;
      case ast::CommandKind::set: {
        Command::Set set;
        set.property = property_ref(*c.property);
        set.value = compile_value(*c.value);
        out.what = std::move(set);
        break;
      }
      case ast::CommandKind::cue: {
        Command::Cue cue;
        cue.recipients = compile_items(c.recipients, nullptr);
        cue.what = find_runnable(c.name);
        cue.target = target();
        out.what = std::move(cue);
        break;
      }
      case ast::CommandKind::say:
        out.what = Command::Say{intern(c.name)};
        break;
      case ast::CommandKind::show: {
        Command::Show show;
        show.label = intern(c.name);
        switch (c.widget) {
          case ast::WidgetKind::button: {
            ButtonWidget button;
            for (const auto& command : c.body) {
              if (!button.text.empty()) button.text += ' ';
              button.text += print(*command);
            }
            std::tie(button.first, button.count) = compile_commands(c.body);
            show.widget = std::move(button);
            break;
          }
          case ast::WidgetKind::slider: {
            SliderWidget slider;
            slider.property = property_ref(*c.property);
            slider.text = print(*c.property);
            if (c.low) {
              slider.low = compile_value(*c.low);
              slider.high = compile_value(*c.high);
            }
            show.widget = std::move(slider);
            break;
          }
          case ast::WidgetKind::choice: {
            ChoiceWidget choice;
            for (const ast::Name& option : c.options) {
              choice.options.push_back(find_runnable(option));
            }
            show.widget = std::move(choice);
            break;
          }
        }
        out.what = std::move(show);
        break;
      }
      case ast::CommandKind::hide:
        out.what = Command::Hide{intern(c.name)};
        break;
      case ast::CommandKind::steer:
        out.what = Command::Steer{static_cast<Steer>(c.steer)};
        break;
      case ast::CommandKind::take: {
        Command::Take take;
        take.prop = compile_holdable(*c.target, "taken");
        std::tie(take.otherwise_first, take.otherwise_count) = compile_commands(c.body);
        out.what = std::move(take);
        break;
      }
      case ast::CommandKind::drop:
        out.what = Command::Drop{compile_holdable(*c.target, "dropped")};
        break;
    }
    return out;
  }

  void define_script(const ast::ScriptDecl& decl) {
    Id id = find(scripts_, decl.name);
    if (scene_.scripts[id].pos.line != decl.pos.line ||
        scene_.scripts[id].pos.file != decl.pos.file)
      return;
    std::vector<Clause> clauses;
    for (const ast::Clause& clause : decl.clauses)
      clauses.push_back(compile_clause(clause.commands, clause.pos));
    Script& script = scene_.scripts[id];
    script.clauses = std::move(clauses);
    script.properties = property_inits(decl.properties, decl.tags);
  }

  // --- actors ------------------------------------------------------------------------------

  void define_actor(const ast::ActorDecl& decl) {
    Id id = find(actors_, decl.name);
    if (scene_.actors[id].pos.line != decl.pos.line || scene_.actors[id].pos.file != decl.pos.file)
      return;
    Actor actor = scene_.actors[id];
    actor.prop = decl.prop;
    if (decl.model) {
      actor.model = find(models_, *decl.model);
      if (actor.model == kNoId) unknown(*decl.model, "model", {&models_});
    } else if (!decl.prop) {
      actor.model = find(models_, ast::Name{std::string(kDefaultModel), {}, true});
    }
    actor.controlled_by_user = decl.controlled_by_user;
    if (decl.controlled_by_user) {
      if (scene_.player != kNoId) {
        d_.error(decl.pos,
                 fmt::format("only one actor can be controlled by the user, and {} already is",
                             quoted(text(scene_.actors[scene_.player].name))));
      } else {
        scene_.player = id;
      }
    }
    if (decl.place) {
      Id place = find(places_, *decl.place);
      if (place == kNoId)
        unknown(*decl.place, "place", {&places_});
      else
        actor.position = scene_.places[place].at;
    }
    if (decl.position) actor.position = to_vec(*decl.position);
    if (!decl.place && !decl.position) {
      // Without `at`, each stands on a spot of its own along x, 1.2 m apart, the first at the
      // origin and the others alternately to its left and right: never inside one another.
      const int n = unplaced_++;
      const double step = kDefaultSpacing * ((n + 1) / 2);
      if (n > 0) actor.position.x = n % 2 == 1 ? step : -step;
    }
    actor.explicit_groups = decl.uses.has_value();
    if (decl.uses) {
      std::vector<bool> used(scene_.groups.size(), false);
      for (const ast::Name& name : *decl.uses) {
        Id group = find(groups_, name);
        if (group == kNoId) {
          // An action or script in no group is used by its own name.
          ObjectRef runnable = find_object(name);
          if (runnable.kind == ObjectKind::action)
            group = scene_.actions[runnable.id].group;
          else if (runnable.kind == ObjectKind::script)
            group = scene_.scripts[runnable.id].group;
        }
        if (group == kNoId) {
          unknown(name, "group", {&groups_});
          continue;
        }
        used[group] = true;
      }
      for (Id g = 0; g < used.size(); ++g) {
        if (used[g]) actor.groups.push_back(g);
      }
    } else {
      for (Id g = 0; g < scene_.groups.size(); ++g) actor.groups.push_back(g);
    }
    actor.properties = property_inits(decl.properties, decl.tags);
    auto [first, count] = compile_commands(decl.starts_with);
    actor.starts_first = first;
    actor.starts_count = count;
    scene_.actors[id] = std::move(actor);
  }

  // Every part an actor's actions move must be in the actor's model.
  void check_parts() {
    std::unordered_set<std::uint64_t> checked;  // (action, model) pairs already checked
    for (const Actor& actor : scene_.actors) {
      if (actor.model == kNoId) continue;
      const Model& model = scene_.models[actor.model];
      for (Id g : actor.groups) {
        const Group& group = scene_.groups[g];
        if (group.kind != GroupKind::actions) continue;
        for (Id a : group.members) {
          if (!checked.insert((std::uint64_t{a} << 32) | actor.model).second) continue;
          check_action_parts(scene_.actions[a], model, actor);
        }
      }
    }
  }

  void check_action_parts(const Action& action, const Model& model, const Actor& actor) {
    if (action.motion) {
      for (const auto& [part, pos] : action.motion->named_parts) {
        std::vector<std::string_view> known;
        bool found = false;
        for (const motion::Part& p : model.body.parts) {
          found = found || p.name == text(part);
          known.push_back(p.name);
        }
        if (found) continue;
        std::string suggestion = closest_name(text(part), known);
        d_.error(pos, fmt::format("model {} (of actor {}) has no part {}{}",
                                  quoted(text(model.name)), quoted(text(actor.name)), text(part),
                                  suggestion.empty()
                                      ? fmt::format("; its parts are {}", fmt::join(known, ", "))
                                      : fmt::format("; did you mean {}?", suggestion)));
      }
    }
    Symbol last;
    for (const Channel& channel : action.channels) {
      if (channel.part == last) continue;  // the three rotations of one part line
      last = channel.part;
      bool deform = channel.dof == DofKind::deform;
      bool found = false;
      std::vector<std::string_view> known;
      if (deform) {
        for (const motion::Deform& d : model.body.deforms) {
          found = found || d.name == text(channel.part);
          known.push_back(d.name);
        }
      } else {
        for (const motion::Part& p : model.body.parts) {
          found = found || p.name == text(channel.part);
          known.push_back(p.name);
        }
      }
      if (found) continue;
      std::string suggestion = closest_name(text(channel.part), known);
      std::string hint;
      if (!suggestion.empty()) {
        hint = fmt::format("; did you mean {}?", suggestion);
      } else if (known.empty()) {
        hint = fmt::format("; it has no {}", deform ? "deformations" : "parts");
      } else {
        hint = fmt::format("; its {} are {}", deform ? "deformations" : "parts",
                           fmt::join(known, ", "));
      }
      d_.error(channel.pos, fmt::format("model {} (of actor {}) has no {} {}{}",
                                        quoted(text(model.name)), quoted(text(actor.name)),
                                        deform ? "deformation" : "part", text(channel.part), hint));
      // The note helps only when the action is in a group the actor may not mean to play, and
      // once for the actor is enough.
      if (!actor.explicit_groups && !scene_.groups[action.group].implicit &&
          noted_.insert(actor.name.id).second) {
        d_.note(actor.pos,
                fmt::format("actor {} plays every group of the scene; list the groups it "
                            "plays with uses {{ ... }}",
                            quoted(text(actor.name))));
      }
    }
  }

  Scene& scene_;
  Diagnostics& d_;
  const Natives* natives_;
  MotionSource* motion_;
  std::vector<bool> given_;                          // [name]: some declaration or set gives it
  std::unordered_set<std::uint32_t> noted_;          // actors told that they play every group
  std::vector<ast::Name> broken_;                    // declarations dropped for a syntax error
  int unplaced_ = 0;                                 // actors placed without `at` so far
  static constexpr double kDefaultSpacing = 1.2;     // metres between them
  std::vector<std::pair<Symbol, SourcePos>> reads_;  // every read of a property, where
  Table actions_, scripts_, groups_, rules_, subsets_, actors_, places_, models_;
};

}  // namespace

std::string closest_name(std::string_view name, const std::vector<std::string_view>& candidates) {
  auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
  auto distance = [&](std::string_view a, std::string_view b) {
    if (a.size() > 64 || b.size() > 64) return std::size_t{1000};
    std::size_t row[65];
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        std::size_t above = row[j];
        std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
        diagonal = above;
      }
    }
    return row[b.size()];
  };
  std::string_view best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (std::string_view candidate : candidates) {
    std::size_t d = distance(name, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return std::string(best);
}

Scene resolve(const std::vector<ast::File>& files, Diagnostics& diagnostics, const Natives* natives,
              MotionSource* motion) {
  Scene scene;
  Resolver(scene, diagnostics, natives, motion).run(files);
  return scene;
}

std::optional<Clause> resolve_commands(Scene& scene, const std::vector<ast::CommandPtr>& commands,
                                       Diagnostics& diagnostics, const Natives* natives) {
  return Resolver(scene, diagnostics, natives).commands(commands);
}

}  // namespace improv::lang
