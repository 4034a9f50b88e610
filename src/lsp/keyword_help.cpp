#include "lsp/keyword_help.h"

#include <string>

namespace improv::lsp {
namespace {

struct Help {
  std::string_view keyword;
  std::string_view text;
};

// Each from its section of docs/LANGUAGE.md (the section number ends the text).
constexpr Help kHelp[] = {
    {"define",
     "Starts a declaration: `define ACTION`, `SCRIPT`, `GROUP`, `ACTOR`, `PROP`, "
     "`PLACE`, `MODEL`, `BUFFER`, `DECISION RULE`, `SUBSET`. (§2)"},
    {"include",
     "`include \"file.improv\"` reads another file, relative to this one's folder; a "
     "file included twice is read once. (§3)"},
    {"action",
     "`define ACTION \"Name\" { part lines, options }`: how a body moves — part lines "
     "with angle ranges and interpolants. (§4)"},
    {"actions",
     "`define GROUP \"Name\" of actions { … }`: actions of which one shows at a time, "
     "blended during transitions. (§5)"},
    {"script",
     "`define SCRIPT \"Name\" { { clause } … }`: what an actor does, a clause at a "
     "time. (§8)"},
    {"scripts",
     "`define GROUP \"Name\" of scripts { … }`: scripts of which one runs at a time in "
     "an actor. (§9)"},
    {"group",
     "`define GROUP \"Name\" [of actions | of scripts] { members }`: members of which "
     "one is selected at a time; a later group composites over an earlier one. (§5, §9)"},
    {"decision",
     "`define DECISION RULE \"Name\" { factors }`: how a choice weighs its "
     "candidates. (§13)"},
    {"rule",
     "`define DECISION RULE \"Name\" { factors }`: how a choice weighs its candidates. "
     "(§13)"},
    {"decision_rule",
     "`define DECISION_RULE \"Name\" { factors }`: how a choice weighs its "
     "candidates. (§13)"},
    {"subset",
     "A subset of candidates that a decision rule judges by factors of their own. "
     "(§13.1, §13.3)"},
    {"factor",
     "One consideration of a decision rule: a condition about the candidate and its "
     "influence. (§13)"},
    {"influence", "How much a factor of a decision rule counts (default 1). (§13)"},
    {"scale", "Scales the weights a subset of a decision rule gives its candidates. (§13.1)"},
    {"actor",
     "`define ACTOR \"Name\" { … }`: someone on the stage, with a body (a model) and a "
     "mind (scripts). (§15)"},
    {"prop",
     "`define PROP \"Name\" { … }`: a light-weight actor, usually without a mind, that "
     "can be taken and dropped. (§15)"},
    {"place", "`define PLACE \"Name\" at X Y Z`: a named spot on the stage (metres). (§16)"},
    {"buffer",
     "`define BUFFER \"A\" for \"B\"`: an action the body passes through on its way to "
     "another. (§6)"},
    {"model",
     "`define MODEL \"Name\" { part …, deform … }`: a body's parts, joints and "
     "deformations. (§7)"},
    {"part", "A part of a model: its parent, where its joint is, its shape. (§7.2)"},
    {"deform", "A deformation target of a model, such as SMILE. (§7.2)"},
    {"do", "`do \"X\" [to T] [for N seconds]`: runs an action or a script. (§8.1)"},
    {"to", "`do \"X\" to T`: runs X with T as its target (`it`). (§8.1)"},
    {"toward", "`\"X\" toward T`: runs X facing T. (§8.1)"},
    {"towards", "`\"X\" towards T`: runs X facing T. (§8.1)"},
    {"wait", "`wait N seconds`, `wait until { condition }`: stay on this clause. (§8.2)"},
    {"continue", "The same as `wait`: stay on this clause. (§8.2)"},
    {"until", "`wait until { condition }`: until the condition is at least half true. (§8.2)"},
    {"repeat", "Starts the script again from its first clause. (§8.3)"},
    {"set", "`set my \"property\" to VALUE`: changes a property. (§8.4)"},
    {"cue", "`cue { actors } to \"Script\" [to T]`: tells other actors what to do. (§8.5)"},
    {"say", "`say \"text\"`: the actor says it (speech, subtitles). (§8.6)"},
    {"show", "`show button | slider | choice \"Label\" …`: a widget for the user. (§8.7)"},
    {"hide", "`hide \"Label\"`: removes a widget. (§8.7)"},
    {"steer",
     "`steer forward | back | stop | left | right | straight`: the user walks an actor "
     "about. (§8.8)"},
    {"take", "`take \"Prop\" [otherwise …]`: picks up a prop if it agrees. (§8.9)"},
    {"drop", "`drop \"Prop\"`: puts a held prop down. (§8.9)"},
    {"choose",
     "`choose from { … } [based on \"rule\"]`: picks one candidate, weighted or by a "
     "decision rule. (§12)"},
    {"based", "`based on \"rule\"`: the decision rule that weighs a choice's candidates. (§12)"},
    {"entire", "`entire set of \"Group\"`: every member of a group. (§12)"},
    {"others", "`others [except …]`: every actor but me. (§12)"},
    {"everyone", "`everyone [except …]`: every actor. (§12)"},
    {"except", "Leaves actors out of `others` or `everyone`. (§12)"},
    {"player", "The actor the user controls. (§11.2)"},
    {"me", "The actor running the script or making the decision. (§11.2)"},
    {"my", "A property of the actor running the script: `my \"mood\"`. (§11.2)"},
    {"it", "The target of `do X to T`, or the candidate in a decision rule. (§11.2)"},
    {"its", "A property of `it`: `its \"mood\"`. (§11.2)"},
    {"current", "`current \"Group\"`: the script running now in that group. (§14.4)"},
    {"equals", "A fuzzy comparison: `a equals b [to within s]`. (§14.1)"},
    {"greater", "A fuzzy comparison: `a is greater than b`. (§14.1)"},
    {"less", "A fuzzy comparison: `a is less than b`. (§14.1)"},
    {"between",
     "`between A and B`: a random time (wait) or a fuzzy range (conditions). "
     "(§8.2, §14.1)"},
    {"within", "`to within S`: how fuzzy a comparison is. (§14.2)"},
    {"and", "Both conditions (the lesser truth). (§14.3)"},
    {"or", "Either condition (the greater truth). (§14.3)"},
    {"not", "The opposite of a condition (1 − its truth). (§14.3)"},
    {"done", "`\"X\" is done`: the action or script X has ended. (§14.4)"},
    {"held", "`\"Prop\" is held [by T]`: who holds a prop. (§14.4)"},
    {"location", "`my location`, `location of \"X\"`: where an actor or place is. (§14.4)"},
    {"tempo", "`tempo N`: the action's rhythm in cycles per second; `t` counts beats. (§4.4)"},
    {"transition",
     "`transition N seconds`: how long the action (or group's members) take to "
     "fade in. (§4.4, §5)"},
    {"lasts", "`lasts N seconds`: the action ends by itself and reports done. (§4.4)"},
    {"moves", "`moves to PLACE [speed S]`: the body travels to PLACE. (§4.4)"},
    {"turns", "`turns toward T`: the actor turns to face T. (§4.4)"},
    {"speed", "`speed S`: metres per second of `moves to` (default 1.2). (§4.4)"},
    {"weighted",
     "`weighted by { EXPR }`: each step the action's weight in its group is its selection "
     "weight times EXPR (clamped to 0..1), which may read `my \"mood\"`. (§4.4)"},
    {"uses", "`uses { \"Group\" … }`: the groups an actor plays (default: all). (§15)"},
    {"starts", "`starts with { … }`: the scripts an actor runs from the start. (§15)"},
    {"controlled", "`controlled by user`: the user directs this actor (the player). (§15)"},
    {"at", "`at X Y Z` or `at \"place\"`: where an actor, place or joint is. (§15, §16)"},
    {"seconds", "A duration's unit. (§8.2)"},
};

}  // namespace

std::string_view keyword_help(std::string_view keyword) {
  if (keyword.size() > 20) return "";
  std::string lower(keyword);
  for (char& c : lower) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  for (const Help& help : kHelp) {
    if (help.keyword == lower) return help.text;
  }
  return "";
}

}  // namespace improv::lsp
