#pragma once
// The resolver: the syntax trees of all files of a scene to one compiled Scene. It interns
// every name, resolves every reference (reporting unknown names with a suggestion), checks the
// rules the paper implies (a member in one group only, parts that the actor's model has, ...)
// and compiles expressions to programs.

#include <vector>

#include "base/diagnostics.h"
#include "lang/ast.h"
#include "lang/motion_source.h"
#include "lang/scene.h"

namespace improv::lang {

// Compiles `files` (in load order; declarations may refer to each other across files) into a
// scene. Errors go to `diagnostics`; the scene is complete only when none were reported.
// `natives` (optional) names the commands, conditions and signals a C++ program added;
// `motion` (optional) reads the files that actions import motion from.
Scene resolve(const std::vector<ast::File>& files, Diagnostics& diagnostics,
              const Natives* natives = nullptr, MotionSource* motion = nullptr);

// Compiles directive commands against a resolved scene, as they would run for `actor`. Their
// commands are appended to scene.commands; returns the clause that holds them, or nothing when
// an error was reported.
std::optional<Clause> resolve_commands(Scene& scene, const std::vector<ast::CommandPtr>& commands,
                                       Diagnostics& diagnostics, const Natives* natives = nullptr);

// The closest of `candidates` to `name` (case-insensitive edit distance), or "" when none is
// close enough to be a likely typo.
std::string closest_name(std::string_view name, const std::vector<std::string_view>& candidates);

}  // namespace improv::lang
