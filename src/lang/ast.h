#pragma once
// The syntax tree of an Improv file, as the author wrote it, every node with its source
// position. The parser builds it, the printer writes it back as canonical text, and the
// resolver compiles it into a Scene.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/source.h"

namespace improv::lang::ast {

// A name as written: "Talk Gesture1" (quoted) or Walk (bare).
struct Name {
  std::string text;
  SourcePos pos;
  bool quoted = true;
};

// ---------------------------------------------------------------------------------------------
// Expressions: values in conditions and `set`, interpolants in actions.

struct Expr;
using ExprPtr = std::unique_ptr<Expr>;
struct Choice;

// Who a pronoun or reference points at.
enum class Subject {
  me,       // my, me: the actor running the script or making the decision
  it,       // its, it: the target of `do X to T`, or the candidate in a decision rule
  his_her,  // his/her, his, her, their: the candidate in a decision rule (same as `it` there)
  player,   // player: the actor the user controls
  named,    // an actor, place, action or script by name
  current,  // current "Group": the script running now in a group of the actor
};

enum class ExprKind {
  number,    // 25, .5
  text,      // "Male": a string value, or an object named in the scene
  truth,     // true, false, yes, no
  subject,   // me, it, player, center, "Camera", current "Joke"
  property,  // my "Courage", its "mood", my "sympathy toward" player, "mood" of "Otto"
  location,  // my location, location of "Otto"
  noise,     // N0 .. N9
  time,      // t: seconds since the action started
  negate,    // -a
  add,
  subtract,
  multiply,
  divide,
  call,    // sin(a), cos(a), min(a, b), max(a, b), clamp(a, lo, hi), abs(a)
  choose,  // choose from { ... } [based on "rule"], as a target
};

struct Expr {
  ExprKind kind = ExprKind::number;
  SourcePos pos;
  double number = 0;               // number; truth (0 or 1); noise octave
  Name name;                       // text; subject (named/current); property; call function
  Subject subject = Subject::me;   // subject; owner of property and location
  Name owner;                      // the owner's name when subject is named or current
  std::vector<ExprPtr> operands;   // negate, binary ops, call arguments; property argument [0]
  std::shared_ptr<Choice> choice;  // choose
  bool of_form = false;            // property/location written `"mood" of X` (for printing)
};

// ---------------------------------------------------------------------------------------------
// Conditions (fuzzy: each yields a truth value in [0, 1], Appendix B).

struct Condition;
using ConditionPtr = std::unique_ptr<Condition>;

enum class ConditionKind {
  compare,   // a equals b [to within s], a is greater than b, a is between x and y, ...
  is_tag,    // it is "reactive", current "Joke" is "completed"
  is_done,   // "turn to camera" is done
  is_held,   // "Tray" is held [by me], "Tray" is not held: who holds a prop (take, drop)
  value,     // a plain value: his/her "Charisma" (its value is the truth)
  both,      // a and b
  either,    // a or b
  negation,  // not a
};

enum class Comparison { equals, greater_than, less_than, between };

// How a comparison was worded, so the printer writes it back the same way.
enum class Wording { plain, does_not, doesnt, is_not, not_ };

struct Spread {
  ExprPtr both;   // to within s
  ExprPtr below;  // to within s below
  ExprPtr above;  // to within s above
};

struct Condition {
  ConditionKind kind = ConditionKind::value;
  SourcePos pos;
  Comparison comparison = Comparison::equals;
  bool negated = false;  // compare / is_tag: not equals, is not greater than, is not "x"
  Wording wording = Wording::plain;
  ExprPtr left;        // compare, is_tag subject, value; is_held: the prop
  ExprPtr right;       // compare target (or range low for between); is_held: by whom, if said
  ExprPtr right_high;  // between: range high
  Spread spread;
  Name tag;                            // is_tag; is_done names the action
  std::vector<ConditionPtr> operands;  // both, either, negation
};

// ---------------------------------------------------------------------------------------------
// Sets of candidates: choose from { ... }, cue { ... }.

enum class ItemKind {
  name,        // "Rock" [.5]
  entire_set,  // entire set of "Stances"
  others,      // others [except player "Elli"]
  everyone,    // everyone [except ...]
  subject,     // me, it, player
};

struct Item {
  ItemKind kind = ItemKind::name;
  SourcePos pos;
  Name name;                      // name; entire_set group
  Subject subject = Subject::me;  // subject
  std::vector<ExprPtr> except;    // others/everyone except ...
  std::optional<double> weight;   // "Rock" .5
};

struct ItemList {
  std::vector<Item> items;
  bool parenthesized = false;  // written ( ... ) instead of { ... }
};

struct Choice {
  SourcePos pos;
  ItemList from;
  std::optional<Name> rule;  // based on "rule"
};

// ---------------------------------------------------------------------------------------------
// Script commands and clauses.

struct Duration {
  ExprPtr seconds;        // for N seconds; or the low end of between A and B
  ExprPtr seconds_high;   // between A and B seconds
  bool minutes = false;   // written in minutes (values are still in the author's unit)
  bool singular = false;  // written `second` / `minute`
};

enum class CommandKind {
  run,     // "X", do "X", "X" for 2 seconds, "X" toward "Camera", do "X" to T
  choose,  // choose from { ... } [based on "rule"] (runs what it picks)
  hold,    // wait / continue: for N seconds, for between A and B seconds, until { ... }
  repeat,  // repeat
  set,     // set my "Appetite" to 0
  cue,     // cue { others except player } to "Listen To Joke" [to me]
  say,     // say "text"
  show,    // show button "Label" to COMMAND; show slider "Label" for my "mood" [from A to B]
  hide,    // hide "Label"
  steer,   // steer forward | back | stop | left | right | straight
  take,    // take "Tray" [otherwise COMMAND | otherwise { COMMANDS }]
  drop,    // drop "Tray"
};

enum class HoldWord { wait, continue_ };
enum class WidgetKind { button, slider, choice };
// How `steer` sets the user's steering: walking (forward, back, stop) or turning (left, right,
// straight).
enum class Steer { forward, back, stop, left, right, straight };

struct Command;
using CommandPtr = std::unique_ptr<Command>;

struct Command {
  CommandKind kind = CommandKind::run;
  SourcePos pos;
  // run / cue: the action or script; show/hide: the widget label; say: the text
  Name name;
  bool explicit_do = false;        // run: written `do "X"`
  std::shared_ptr<Choice> choice;  // choose
  ExprPtr target;                  // run/choose: to T; cue: to T (the cuees' `it`);
                                   // take/drop: the prop

  bool toward = false;                     // run: written `toward T`
  std::optional<Duration> duration;        // run/choose: for N seconds; hold: for ...
  HoldWord hold_word = HoldWord::wait;     // hold
  ConditionPtr until;                      // hold: until { ... }
  ExprPtr property;                        // set: the property; slider: what it sets
  ExprPtr value;                           // set: the new value
  ItemList recipients;                     // cue
  WidgetKind widget = WidgetKind::button;  // show
  std::vector<CommandPtr> body;            // show button: the command(s) it runs; take: what
                                           // it does when refused (`otherwise`)
  ExprPtr low, high;                       // slider range
  std::vector<Name> options;               // choice list options
  Steer steer = Steer::stop;               // steer
};

struct Clause {
  SourcePos pos;
  std::vector<CommandPtr> commands;
  bool braced = true;  // false for commands written straight inside the script's braces
};

// ---------------------------------------------------------------------------------------------
// Declarations.

// A property given in a definition: "Courage" is .7, "sympathy toward" "Elli" is .2.
struct PropertyDecl {
  SourcePos pos;
  Name name;
  std::optional<Name> argument;
  ExprPtr value;
};

// Tags: is "reactive" and "conversational" (each becomes a true property).
struct TagsDecl {
  SourcePos pos;
  std::vector<Name> tags;
};

// One line of an action: a part (or a single DOF) with angle intervals and interpolants.
struct Range {
  double low = 0;
  double high = 0;
  bool interval = false;  // written a:b (else a constant)
};

struct ActionLine {
  SourcePos pos;
  Name target;  // R_UP_ARM (three rotations), R_HAND.x, R_UP_ARM.pitch, SMILE
  std::vector<Range> ranges;
  std::vector<ExprPtr> interpolants;
};

// `define ACTION "Pirouette" from "pirouette.bvh" { ... }`: keyframed motion from a file, and
// the options that say how the action plays it (docs/LANGUAGE.md §4.5).
struct JointMapping {
  Name joint;  // the file's joint, as it spells it ("mixamorig:LeftArm")
  Name part;   // the model's part (L_UP_ARM)
};

struct OnlyPart {
  Name name;         // a part (L_UP_ARM), or a set's name (arms) when `set`
  bool set = false;  // written `the arms`, `the legs`, `the head`, `the torso`
};

struct MotionImport {
  SourcePos pos;                      // of the path
  std::string path;                   // as written: relative to the file that says it
  std::optional<double> first, last;  // from A to B seconds: the part of the file played
  std::optional<double> speed;        // at speed N: N times as fast as the file
  std::optional<bool> loops;          // `loops` (true) or `once` (false)
  bool in_place = false;              // `in place`: the root's travel is held
  std::vector<OnlyPart> only;         // only ...: the parts it moves; empty: all
  std::vector<JointMapping> joints;   // joint "X" is PART
  std::optional<Name> clip;           // clip "NAME": which of the file's animations (a glTF's)
};

struct ActionDecl {
  SourcePos pos;
  Name name;
  std::optional<MotionImport> motion;  // from "FILE": the action plays the file's motion
  std::vector<ActionLine> lines;
  std::vector<PropertyDecl> properties;
  std::vector<TagsDecl> tags;
  std::optional<double> tempo;         // tempo N: cycles per second of its master clock
  std::optional<Duration> transition;  // transition N seconds
  std::optional<Duration> lasts;       // lasts N seconds: the action ends and reports done
  ExprPtr moves_to;                    // moves to T [speed S]: locomotion of the root
  std::optional<double> speed;         // metres per second
  ExprPtr turns_toward;                // turns toward T
  ExprPtr weighted_by;                 // weighted by { EXPR }: scales its weight in its group
};

struct ScriptDecl {
  SourcePos pos;
  Name name;
  bool defined = true;  // written `define SCRIPT` (else plain `SCRIPT`)
  std::vector<PropertyDecl> properties;
  std::vector<TagsDecl> tags;
  std::vector<Clause> clauses;
};

enum class GroupKind { actions, scripts };

struct GroupDecl {
  SourcePos pos;
  Name name;
  GroupKind kind = GroupKind::actions;
  bool table_form = false;  // GROUP Stances ACTION Stand ACTION Walk
  std::vector<Name> members;
  std::optional<Duration> transition;
};

struct Factor {
  SourcePos pos;
  ConditionPtr condition;
  std::optional<double> influence;
};

struct RuleSection {
  std::optional<Name> subset;  // none: factors before the first subset, shared by all
  std::optional<double> scale;
  SourcePos pos;
  std::vector<Factor> factors;
};

enum class RuleSpelling { underscore, hyphen };

struct RuleDecl {
  SourcePos pos;
  Name name;
  RuleSpelling spelling = RuleSpelling::underscore;
  bool colon = false;
  bool braced = true;
  std::vector<RuleSection> sections;
};

struct SubsetDecl {
  SourcePos pos;
  Name name;
  bool colon = false;
  ConditionPtr condition;
};

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

struct ActorDecl {
  SourcePos pos;
  Name name;
  bool prop = false;  // define PROP: a light-weight actor, usually without a mind
  std::optional<Name> model;
  bool controlled_by_user = false;
  std::optional<Name> place;              // at "center"
  std::optional<Vec3> position;           // at 1 0 2
  std::optional<std::vector<Name>> uses;  // uses { "Stances" "BEHAVIOR" }: its groups
  std::vector<PropertyDecl> properties;
  std::vector<TagsDecl> tags;
  std::vector<CommandPtr> starts_with;
  SourcePos starts_with_pos;
};

struct PlaceDecl {
  SourcePos pos;
  Name name;
  Vec3 at;
};

struct BufferDecl {
  SourcePos pos;
  Name buffer;
  Name buffered;
};

struct PartDecl {
  SourcePos pos;
  Name name;
  std::optional<Name> parent;
  Vec3 at;                     // joint position in the parent's frame, metres
  std::optional<Vec3> size;    // box extents, metres
  std::optional<Vec3> center;  // the shape's centre relative to the joint, metres
  bool flip_pitch = false;     // `flip pitch`: a positive pitch turns this part the other way
  std::optional<Name> shape;   // box (default), sphere, cylinder, face
  std::optional<Name> color;   // "#c08040" or a colour name
};

struct DeformDecl {
  SourcePos pos;
  Name name;  // SMILE
  std::optional<Name> part;
};

struct ModelDecl {
  SourcePos pos;
  Name name;
  std::optional<Name> from;  // from "FILE": the parts are the skeleton of a glTF file
  std::vector<PartDecl> parts;
  std::vector<DeformDecl> deforms;
};

struct IncludeDecl {
  SourcePos pos;
  Name path;
};

// A whole file: its declarations in order.
struct File {
  std::uint32_t file_id = SourcePos::kNoFile;
  std::vector<IncludeDecl> includes;
  std::vector<ActionDecl> actions;
  std::vector<ScriptDecl> scripts;
  std::vector<GroupDecl> groups;
  std::vector<RuleDecl> rules;
  std::vector<SubsetDecl> subsets;
  std::vector<ActorDecl> actors;
  std::vector<PlaceDecl> places;
  std::vector<BufferDecl> buffers;
  std::vector<ModelDecl> models;
  // The names of declarations dropped for a syntax error in them (`define SCRIPT "Play" {` …),
  // so that their uses are not also reported as unknown.
  std::vector<Name> broken;
  // The order of declarations as written: (kind, index into its vector), for printing.
  enum class Kind { include, action, script, group, rule, subset, actor, place, buffer, model };
  std::vector<std::pair<Kind, std::uint32_t>> order;
};

}  // namespace improv::lang::ast
