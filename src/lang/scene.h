#pragma once
// The compiled scene: every declaration of every file, names resolved to indices, expressions
// compiled to programs. This is what the animation and behavior engines run; nothing in it is
// looked up by string after load.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "base/names.h"
#include "base/source.h"
#include "lang/natives.h"
#include "lang/opcodes.h"
#include "motion/clip.h"
#include "motion/model.h"

namespace improv::lang {

using Id = std::uint32_t;
inline constexpr Id kNoId = 0xffffffffu;

// Positions and sizes in metres, y up (the motion layer's).
using Vec3 = motion::Vec3;

enum class ObjectKind : std::uint8_t {
  none,
  action,
  script,
  group,
  rule,
  subset,
  actor,
  place,
  model
};

struct ObjectRef {
  ObjectKind kind = ObjectKind::none;
  Id id = kNoId;
  friend bool operator==(ObjectRef, ObjectRef) = default;
};

// Who an expression is about, resolved.
enum class SubjectKind : std::uint8_t {
  me,       // the actor running the script or making the decision
  it,       // the target (`do X to T`), or the candidate in a decision rule
  player,   // the actor controlled by the user
  object,   // a named actor, place, action or script
  current,  // the script running now in a group (Subject::group) of the actor
};

struct Subject {
  SubjectKind kind = SubjectKind::me;
  ObjectRef object;  // for object; for current, the group
};

// --- programs ----------------------------------------------------------------------------------
// An expression compiled for the stack machine whose instructions lang/opcodes.h defines.

struct PropertyRef {
  Subject owner;
  Symbol name;
  std::optional<Subject> argument;   // my "sympathy toward" player
  std::uint32_t slot = 0xffffffffu;  // Scene::slot_of(name), resolved once
};

struct Program {
  std::vector<Instruction> code;
  std::vector<double> constants;
  std::vector<Symbol> texts;
  std::vector<Subject> subjects;
  std::vector<PropertyRef> properties;
  std::vector<Id> choices;            // into Scene::choices
  std::vector<NativeSignal> natives;  // native signals this program calls
  std::vector<SourcePos> places;      // where its divisions are written (OpOperand::place)
  std::uint32_t max_stack = 0;        // the deepest the value stack gets while it runs
  bool empty() const { return code.empty(); }
};

// How many values `instruction` of `program` takes off the stack (it puts one back): its row of
// kOpcodes says, or for a native signal, the signal.
inline std::size_t arity_of(const Program& program, const Instruction& instruction) {
  const std::uint8_t arity = info(instruction.op).arity;
  return arity == kNativeArity ? program.natives[instruction.index].arity : arity;
}

// How deep the value stack of `program` gets while it runs.
std::uint32_t stack_depth(const Program& program);

// Interpolants run on a fixed stack of this many values; the resolver rejects deeper ones.
inline constexpr std::uint32_t kMaxInterpolantStack = 32;

// --- values --------------------------------------------------------------------------------------

// A property's value as declared: a number, a string, or a truth (stored as 0 or 1).
struct Value {
  enum class Kind : std::uint8_t { number, text, truth, object } kind = Kind::number;
  double number = 0;
  Symbol text;
  ObjectRef object;
};

struct PropertyInit {
  Symbol name;
  std::optional<ObjectRef> argument;
  Value value;
  SourcePos pos;
};

// --- conditions (Appendix B) ---------------------------------------------------------------

// How a comparison judges its input against its target (Appendix B).
enum class Comparison : std::uint8_t { equals, greater_than, less_than, between };

// A program that is a single number or a single read of a property without an argument, kept
// flat so decision rules can judge a candidate without running a program (the hot path).
struct Operand {
  enum class Kind : std::uint8_t { other, number, property, subject } kind = Kind::other;
  double number = 0;
  Subject owner;                     // property; subject: the subject itself
  std::uint32_t slot = 0xffffffffu;  // property: Scene::slot_of its name
  Symbol name;                       // property
};

// The operand form of `program` (Kind::other when it is anything else).
Operand operand_of(const Program& program);

// A condition, compiled: one struct per kind. mind::truth judges any of them; decision rules
// compile theirs flat as well (RuleCode), from the Compare and Tag conditions' operands.
struct Condition {
  // A plain value used as a condition: its number, unclamped (so that a property can be a
  // decision factor); 0 for nothing, 1 for a text or an object.
  struct Plain {
    Program value;
  };
  // `L equals R`, `L is greater than R`, `L is less than R`, `L is between R and H`, each
  // `to within S` or not.
  struct Compare {
    Comparison comparison = Comparison::equals;
    bool negated = false;  // not equals, is not greater than, ...
    Program left;          // the input
    Program right;         // the target value (between: the range's low end)
    Program right_high;    // between: the range's high end
    Program spread_below;  // empty: the default of Appendix B for this comparison
    Program spread_above;
    Operand fast_left, fast_right, fast_below, fast_above;  // left, right, spreads as operands
  };
  // `S is "tag"`: the truth of S's property of that name.
  struct Tag {
    bool negated = false;  // is not "tag"
    Program subject;
    Operand fast_subject;  // subject as an operand
    Symbol tag;
    std::uint32_t slot = 0xffffffffu;  // Scene::slot_of(tag)
  };
  // `X is done`: the actor's latest instance of X has ended.
  struct Done {
    bool negated = false;  // is not done
    ObjectRef what;        // an action or script
  };
  // `A and B`: the lesser truth; operands in Scene::conditions.
  struct Both {
    Id a = kNoId, b = kNoId;
  };
  // `A or B`: the greater truth.
  struct Either {
    Id a = kNoId, b = kNoId;
  };
  // `not A`: 1 - its truth.
  struct Not {
    Id operand = kNoId;
  };
  // A condition a C++ program added (lang::Natives), by name.
  struct Native {
    Id index = kNoId;  // in Natives::conditions
  };

  std::variant<Plain, Compare, Tag, Done, Both, Either, Not, Native> what;
};
static_assert(std::is_default_constructible_v<Condition>, "Scene::truncate resizes the conditions");

// --- choices -------------------------------------------------------------------------------

enum class CandidateKind : std::uint8_t { object, entire_set, others, everyone, subject };

struct Candidate {
  CandidateKind kind = CandidateKind::object;
  ObjectRef object;             // object; entire_set: the group
  Subject subject;              // subject
  std::vector<Subject> except;  // others / everyone except ...
  double weight = 1;
};

struct Choice {
  std::vector<Candidate> candidates;
  bool weighted = false;  // the author gave weights
  Id rule = kNoId;        // based on
  SourcePos pos;
};

// --- scripts -------------------------------------------------------------------------------

// `steer`: forward, back and stop set how the actor walks; left, right and straight how it
// turns (docs/LANGUAGE.md, "Steering").
enum class Steer : std::uint8_t { forward, back, stop, left, right, straight };

struct DurationSpec {
  Program seconds;       // empty: no duration
  Program seconds_high;  // between A and B
  double unit = 1;       // 60 for minutes
};

// The widgets `show` puts on the page. What one sends back is directive text for its actor
// (the viewer sends it as `"Actor" TEXT`).

// `show button "L" to { commands }`: the viewer sends `text`, the commands as written.
struct ButtonWidget {
  std::string text;
  std::uint32_t first = 0, count = 0;  // the commands, compiled (so checked) in Scene::commands
};
// `show slider "L" for P [from LOW to HIGH]`: the viewer sends `set P to V`.
struct SliderWidget {
  std::optional<PropertyRef> property;
  std::string text;   // P as written (`my "mood"`)
  Program low, high;  // empty: 0 to 1
};
// `show choice "L" from { X Y … }`: the viewer sends the option picked.
struct ChoiceWidget {
  std::vector<ObjectRef> options;  // actions or scripts
};
using Widget = std::variant<ButtonWidget, SliderWidget, ChoiceWidget>;

// One command of a clause, compiled: where it was written, and one struct per kind of command,
// so that no code reads what belongs to another kind.
struct Command {
  // `do X [to T] [for D]`: runs an action or script.
  struct Run {
    ObjectRef what;         // the action or script
    Program target;         // to T (empty: none)
    DurationSpec duration;  // for D (empty: none)
  };
  // `choose from … [to T] [for D]`: runs what the choice picks, as Run would.
  struct Choose {
    Id choice = kNoId;  // in Scene::choices
    Program target;
    DurationSpec duration;
  };
  // `wait for D`, `continue for D`: the clause holds that long.
  struct HoldFor {
    DurationSpec duration;
  };
  // `wait until C`, `continue until C`: the clause holds until condition C holds.
  struct HoldUntil {
    Id condition = kNoId;  // in Scene::conditions
  };
  // `repeat`: once this clause is over, the script goes back to its first.
  struct Repeat {};
  // `set P to V`.
  struct Set {
    std::optional<PropertyRef> property;  // empty: no single property (the command does nothing)
    Program value;
  };
  // `cue WHO to X [to T]`: each recipient that is an actor runs X.
  struct Cue {
    std::vector<Candidate> recipients;
    ObjectRef what;  // the action or script
    Program target;  // the recipients' `it` (empty: the actor that cues)
  };
  // `say "text"`.
  struct Say {
    Symbol text;
  };
  // `show button|slider|choice "label" …`: a widget on the page (ButtonWidget, SliderWidget,
  // ChoiceWidget).
  struct Show {
    Symbol label;
    Widget widget;
  };
  // `hide "label"`.
  struct Hide {
    Symbol label;
  };
  // A command a C++ program added (lang::Natives), `[do] "name" [to T]`.
  struct Native {
    Id index = kNoId;  // in Natives::commands
    Program target;    // to T (empty: the script's own target)
  };
  // The user's steering: `steer forward`, `steer left`, ...
  struct Steer {
    lang::Steer how = lang::Steer::stop;
  };
  // `take P [otherwise …]`: asks prop (or actor) P to be held by this actor. The clause holds
  // until P answers; when it refuses, the `otherwise` commands run as though they stood in the
  // clause.
  struct Take {
    Program prop;                                            // an actor or prop, at run time
    std::uint32_t otherwise_first = 0, otherwise_count = 0;  // in Scene::commands
  };
  // `drop P`: this actor no longer holds P.
  struct Drop {
    Program prop;
  };

  SourcePos pos;
  std::variant<Run, Choose, HoldFor, HoldUntil, Repeat, Set, Cue, Say, Show, Hide, Native, Steer,
               Take, Drop>
      what;
};
static_assert(std::is_default_constructible_v<Command>, "Scene::truncate resizes the commands");

struct Clause {
  std::uint32_t first = 0, count = 0;  // commands in Scene::commands
  SourcePos pos;
};

// --- declarations --------------------------------------------------------------------------

enum class DofKind : std::uint8_t { pitch, roll, yaw, x, y, z, deform };

// One DOF of one action: value = low + (high - low) * interpolant.
struct Channel {
  Symbol part;  // the part, or the deformation (SMILE) for DofKind::deform
  DofKind dof = DofKind::pitch;
  double low = 0, high = 0;
  Program interpolant;
  SourcePos pos;
};

// A joint of an imported clip and the part it moves.
struct JointPart {
  std::uint32_t joint = 0;  // index into motion::Clip::joints
  Symbol part;
  bool plays = true;  // false: left out by `only`, though its turn carries to the parts below
};

// The keyframed motion of an action (`define ACTION "X" from "FILE"`): the file's clip, which of
// its joints move which parts, and how it plays. The body turns it into one curve a DOF for
// each model that plays it (rig/retarget.h), when its action library is built.
struct ImportedMotion {
  std::shared_ptr<const motion::Clip> clip;  // shared by every action that imports the file
  SourcePos pos;                             // where the file is named
  std::vector<JointPart> joints;             // at most one joint a part, in the clip's order
  double first = 0, last = 0;                // the seconds of the file played, first < last
  double speed = 1;                          // > 0: times as fast as the file
  bool loops = true;                         // else it plays once and holds its last frame
  bool in_place = false;                     // the root's travel across the floor is held
  // The parts the author named (`joint "X" is PART`, `only PART`), checked against the model
  // of each actor that plays the action.
  std::vector<std::pair<Symbol, SourcePos>> named_parts;
};

struct Action {
  Symbol name;
  SourcePos pos;
  Id group = kNoId;
  std::optional<ImportedMotion> motion;  // its keyframed motion, beside its channels
  std::vector<Channel> channels;
  std::vector<PropertyInit> properties;
  double tempo = 0;                 // cycles per second of its master clock; 0: none declared
  double transition = -1;           // seconds; < 0: the group's
  double lasts = -1;                // seconds until it is done; < 0: it loops until replaced
  std::optional<Program> moves_to;  // locomotion target
  double speed = 1.2;               // metres per second
  std::optional<Program> turns_toward;
  // `weighted by { EXPR }`: an interpolant (it may read t, noise and the actor's properties),
  // clamped to [0, 1] each step, that scales the action's selection weight in its group.
  std::optional<Program> weighted_by;
  Id buffer = kNoId;  // the action every transition into or out of this one passes
};

struct Script {
  Symbol name;
  SourcePos pos;
  Id group = kNoId;
  std::vector<Clause> clauses;
  std::vector<PropertyInit> properties;
};

enum class GroupKind : std::uint8_t { actions, scripts };

struct Group {
  Symbol name;
  SourcePos pos;
  GroupKind kind = GroupKind::actions;
  std::vector<Id> members;  // actions or scripts, in order; the first is the rest member
  bool implicit = false;    // made for an action or script that the author put in no group
  double transition = 0.5;  // seconds, for action groups
};

struct RuleSection {
  Id subset = kNoId;  // kNoId: the factors before any subset, shared by every candidate
  double scale = 1;
  std::vector<std::pair<Id, double>> factors;  // (condition, influence)
};

// What a flat node of a compiled rule reads: a number, or the property in `slot` of `me` (the
// judge), `it` (the candidate) or a named object, owners resolved at load so that judging a
// candidate reads the dense property table straight away.
struct RuleOperand {
  enum class Kind : std::uint8_t { number, mine, its, object } kind = Kind::number;
  ObjectRef object;                  // object
  std::uint32_t slot = 0xffffffffu;  // mine, its, object: Scene::slot_of the property's name
  double number = 0;                 // number
};

// One node of a compiled rule: the conditions of a factor or a subset in postfix order, run on
// a small stack of truths. A leaf that finds a value it cannot judge flat (a property that is
// not a number, or not in the table) judges `condition` the general way instead, so the result
// is always that of truth(condition).
struct RuleNode {
  enum class Kind : std::uint8_t {
    compare,    // equals, greater_than or less_than of four flat operands: left, right, spreads
    is_tag,     // left (mine, its, object) names the owner and the tag's slot
    condition,  // any other condition: judged by truth(condition), with whatever it reads
    both,       // the lesser of the two truths on top of the stack
    either,     // the greater of the two
    negation,   // 1 - the truth on top, clamped to [0, 1] first
  };
  Kind kind = Kind::condition;
  Comparison comparison = Comparison::equals;  // compare
  bool negated = false;                        // compare, is_tag
  Id condition = kNoId;                        // the condition this node judges
  RuleOperand left, right, below, above;       // compare; is_tag: left. Absent spreads are 0
};

// The stack of truths a compiled condition needs at most; deeper conditions are one
// Kind::condition node.
inline constexpr std::uint32_t kMaxRuleStack = 8;

// A decision rule compiled flat at load (compile_rule), for the behavior engine's hot path:
// every factor's and subset's condition as a run of RuleNodes. Conditions whose parts have
// effects (a `choose` inside, a native condition) stay whole, one Kind::condition node, so that
// they run exactly as truth() runs them.
struct RuleCode {
  struct Run {
    std::uint32_t first = 0, count = 0;  // in nodes; count 0: none
  };
  struct Factor {
    Run condition;
    double influence = 1;
  };
  struct Section {
    bool shared = true;  // RuleSection::subset is kNoId
    Run subset;          // the subset's condition (none: the subset has no condition)
    double scale = 1;
    std::uint32_t factors_first = 0, factors_count = 0;  // in factors
  };
  std::vector<RuleNode> nodes;
  std::vector<Factor> factors;
  std::vector<Section> sections;  // as Rule::sections
  std::uint32_t slots = 0;        // 1 + the highest slot a node reads of `me` or `it`; 0: none
  bool effects = false;           // some condition has effects: judge candidates one by one
  bool compiled = false;          // false: judge by Rule::sections (a rule built by hand)
};

struct Rule {
  Symbol name;
  SourcePos pos;
  std::vector<RuleSection> sections;
  bool has_subsets = false;
  RuleCode code;  // the same rule compiled flat, once every condition of the scene is resolved
};

struct SubsetDef {
  Symbol name;
  SourcePos pos;
  Id condition = kNoId;
};

// A model (`define MODEL`, the prelude's humanoid, or one read from a file): its name and its
// body, the runtime data (motion/model.h) that the resolver and the importers both make.
struct Model {
  Symbol name;
  SourcePos pos;
  bool builtin = false;  // from the prelude, such as "humanoid"
  // Every part's and deformation's name is interned in the scene's Names (the actions' lines
  // name them by Symbol).
  motion::Model body;
};

struct Actor {
  Symbol name;
  SourcePos pos;
  bool prop = false;
  Id model = kNoId;  // kNoId: no body
  bool controlled_by_user = false;
  Vec3 position;
  std::vector<Id> groups;        // action and script groups, in scene order
  bool explicit_groups = false;  // written `uses { ... }` (else every group of the scene)
  std::vector<PropertyInit> properties;
  std::uint32_t starts_first = 0, starts_count = 0;  // commands in Scene::commands
};

struct Place {
  Symbol name;
  SourcePos pos;
  bool builtin = false;  // from the prelude, such as "Camera"
  Vec3 at;
};

struct Scene {
  Names names;
  std::vector<Action> actions;
  std::vector<Script> scripts;
  std::vector<Group> groups;  // back to front: the order of definition
  std::vector<Rule> rules;
  std::vector<SubsetDef> subsets;
  std::vector<Actor> actors;
  std::vector<Place> places;
  std::vector<Model> models;
  std::vector<Command> commands;
  std::vector<Condition> conditions;
  std::vector<Choice> choices;
  Id player = kNoId;  // the actor controlled by the user, if any
  // The property every actor and prop has: who holds it (`take`, `drop`), an actor or nothing.
  // Interned in every scene; it has a slot only when the scene names it or takes anything.
  Symbol holder;

  // Every name used as a property gets a slot, so that the blackboard can keep properties in
  // dense tables: property_slot[symbol.id] is the slot of that name, or kNoSlot.
  static constexpr std::uint32_t kNoSlot = 0xffffffffu;
  std::vector<std::uint32_t> property_slot;
  std::uint32_t property_slots = 0;
  std::uint32_t slot_of(Symbol name) const {
    return name.id < property_slot.size() ? property_slot[name.id] : kNoSlot;
  }

  // One line saying what the scene holds, as `improv check` prints it.
  std::string summary() const;
  // The actor (or prop) named `name`, or kNoId.
  Id actor_named(std::string_view name) const;

  // How many compiled commands, conditions and choices, names and property slots the scene
  // holds. Directives append theirs (resolve_commands); truncate() takes their commands back
  // once they have run, so that a long-running stage does not keep every directive it was
  // ever sent, and truncate_names() their names when nothing can hold them (a directive that
  // was refused).
  struct Extent {
    std::size_t commands = 0, conditions = 0, choices = 0;
    std::uint32_t names = 0, property_slots = 0;
  };
  Extent extent() const {
    return {commands.size(), conditions.size(), choices.size(), names.size(), property_slots};
  }
  void truncate(Extent to);
  void truncate_names(Extent to);
};

// `rule` compiled flat (RuleCode), from the scene's conditions and subsets.
RuleCode compile_rule(const Scene& scene, const Rule& rule);

}  // namespace improv::lang
