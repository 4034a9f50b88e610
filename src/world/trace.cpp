#include "world/trace.h"

#include <fmt/format.h>

#include <cerrno>

#include "base/overloaded.h"
#include "world/json.h"

namespace improv::world {
namespace {

using json::name_of;
using json::number;
using json::quote;
using json::value;

void begin(std::string& out, const Stage& stage, lang::Id actor, std::string_view event) {
  const lang::Scene& scene = stage.scene();
  out += "{\"t\":";
  number(out, stage.time());
  out += ",\"actor\":";
  quote(out, actor == lang::kNoId ? "" : scene.names.text(scene.actors[actor].name));
  out += ",\"event\":";
  quote(out, event);
}

void field(std::string& out, std::string_view name) {
  out += ",\"";
  out += name;
  out += "\":";
}

// What a `show` command shows: the widget's kind and what it sends back.
void widget(std::string& out, const lang::Scene& scene, const lang::Command::Show& show) {
  auto constant = [](const lang::Program& p, double otherwise) {
    return p.code.size() == 1 && p.code[0].op == lang::Op::number ? p.constants[p.code[0].index]
                                                                  : otherwise;
  };
  field(out, "widget");
  std::visit(Overloaded{
                 [&](const lang::ButtonWidget& button) {
                   quote(out, "button");
                   field(out, "command");
                   quote(out, button.text);
                 },
                 [&](const lang::SliderWidget& slider) {
                   quote(out, "slider");
                   field(out, "property");
                   quote(out, slider.text);
                   field(out, "low");
                   number(out, constant(slider.low, 0));
                   field(out, "high");
                   number(out, constant(slider.high, 1));
                 },
                 [&](const lang::ChoiceWidget& choice) {
                   quote(out, "choice");
                   field(out, "options");
                   out += '[';
                   for (std::size_t i = 0; i < choice.options.size(); ++i) {
                     if (i) out += ',';
                     quote(out, name_of(scene, choice.options[i]));
                   }
                   out += ']';
                 },
             },
             show.widget);
}

}  // namespace

std::string Trace::line(const Stage& stage, const mind::Event& e) {
  const lang::Scene& scene = stage.scene();
  std::string out;
  using E = mind::Event;
  auto group = [&](Id id) {
    field(out, "group");
    quote(out, name_of(scene, {lang::ObjectKind::group, id}));
  };
  auto named = [&](std::string_view name, lang::ObjectKind kind, Id id) {
    field(out, name);
    quote(out, name_of(scene, {kind, id}));
  };
  std::visit(Overloaded{
                 [&](const E::ScriptStart& start) {
                   begin(out, stage, e.actor, "script.start");
                   group(start.group);
                   named("script", lang::ObjectKind::script, start.script);
                   if (start.by != lang::kNoId) named("by", lang::ObjectKind::actor, start.by);
                 },
                 [&](const E::ScriptStop& stop) {
                   begin(out, stage, e.actor, "script.stop");
                   group(stop.group);
                   named("script", lang::ObjectKind::script, stop.script);
                   field(out, "reason");
                   quote(out, stop.replaced ? "replaced" : "finished");
                 },
                 [&](const E::ActionSelect& select) {
                   begin(out, stage, e.actor, "action.select");
                   group(select.group);
                   named("action", lang::ObjectKind::action, select.action);
                   if (select.seconds >= 0) {
                     field(out, "for");
                     number(out, select.seconds);
                   }
                 },
                 [&](const E::ActionRelease& release) {
                   begin(out, stage, e.actor, "action.release");
                   group(release.group);
                   named("action", lang::ObjectKind::action, release.action);
                 },
                 [&](const E::ActionDone& done) {
                   begin(out, stage, e.actor, "action.done");
                   named("action", lang::ObjectKind::action, done.action);
                 },
                 [&](const E::Choice& choice) {
                   begin(out, stage, e.actor, "choice");
                   if (choice.rule != lang::kNoId)
                     named("rule", lang::ObjectKind::rule, choice.rule);
                   field(out, "candidates");
                   out += '[';
                   for (std::size_t i = 0; i < choice.candidates.size(); ++i) {
                     if (i) out += ',';
                     quote(out, name_of(scene, choice.candidates[i]));
                   }
                   out += ']';
                   field(out, "weights");
                   out += '[';
                   for (std::size_t i = 0; i < choice.weights.size(); ++i) {
                     if (i) out += ',';
                     number(out, choice.weights[i]);
                   }
                   out += ']';
                   field(out, "picked");
                   quote(out, name_of(scene, choice.picked));
                 },
                 [&](const E::PropertySet& set) {
                   begin(out, stage, e.actor, "property.set");
                   field(out, "owner");
                   quote(out, name_of(scene, set.property.owner));
                   field(out, "property");
                   quote(out, scene.names.text(set.property.name));
                   if (set.property.argument.kind != lang::ObjectKind::none) {
                     field(out, "argument");
                     quote(out, name_of(scene, set.property.argument));
                   }
                   field(out, "value");
                   value(out, scene, set.value);
                 },
                 [&](const E::Cue& cue) {
                   begin(out, stage, e.actor, "cue");
                   field(out, "to");
                   out += '[';
                   for (std::size_t i = 0; i < cue.recipients.size(); ++i) {
                     if (i) out += ',';
                     quote(out, name_of(scene, cue.recipients[i]));
                   }
                   out += ']';
                   field(out, "script");
                   quote(out, name_of(scene, cue.what));
                 },
                 [&](const E::Say& say) {
                   begin(out, stage, e.actor, "say");
                   field(out, "text");
                   quote(out, say.text);
                   field(out, "seconds");
                   number(out, say.seconds);
                 },
                 [&](const E::Steer& steer) {
                   begin(out, stage, e.actor, "steer");
                   field(out, "speed");
                   number(out, steer.speed);
                   field(out, "turning");
                   number(out, steer.degrees_per_second);
                 },
                 [&](const E::SceneReload& reload) {
                   begin(out, stage, e.actor, "scene.reload");
                   auto declarations = [&](const char* name, const auto& all) {
                     field(out, name);
                     out += '[';
                     for (std::size_t i = 0; i < all.size(); ++i) {
                       if (i) out += ',';
                       out += "{\"kind\":";
                       quote(out, all[i].kind);
                       out += ",\"name\":";
                       quote(out, all[i].name);
                       out += '}';
                     }
                     out += ']';
                   };
                   declarations("added", reload.added);
                   declarations("removed", reload.removed);
                   declarations("changed", reload.changed);
                 },
                 [&](const E::Warning& warning) {
                   begin(out, stage, e.actor, "warning");
                   field(out, "message");
                   quote(out, warning.text);
                 },
                 [&](const E::WidgetShow& show) {
                   begin(out, stage, e.actor, "widget.show");
                   field(out, "label");
                   quote(out, show.label);
                   if (show.widget) widget(out, scene, *show.widget);
                 },
                 [&](const E::WidgetHide& hide) {
                   begin(out, stage, e.actor, "widget.hide");
                   field(out, "label");
                   quote(out, hide.label);
                 },
                 [&](const E::Take& take) {
                   begin(out, stage, e.actor, "take");
                   named("prop", lang::ObjectKind::actor, take.prop);
                   field(out, "granted");
                   out += take.granted ? "true" : "false";
                 },
                 [&](const E::Drop& drop) {
                   begin(out, stage, e.actor, "drop");
                   named("prop", lang::ObjectKind::actor, drop.prop);
                 },
             },
             e.what);
  out += '}';
  return out;
}

void Trace::write(std::string_view text) {
  if (write_error_ != 0) return;
  errno = 0;
  if (std::fwrite(text.data(), 1, text.size(), out_) != text.size() || std::ferror(out_)) {
    write_error_ = errno != 0 ? errno : EIO;
  }
}

int Trace::flush() {
  if (write_error_ == 0) {
    errno = 0;
    if (std::fflush(out_) != 0 || std::ferror(out_)) write_error_ = errno != 0 ? errno : EIO;
  }
  return write_error_;
}

void Trace::on_event(const Stage& stage, const mind::Event& event) {
  std::string text = line(stage, event);
  text += '\n';
  write(text);
}

void Trace::on_step(const Stage& stage) {
  if (!poses_) return;
  const lang::Scene& scene = stage.scene();
  for (lang::Id a = 0; a < scene.actors.size(); ++a) {
    const anim::Body* body = stage.body(a);
    if (!body) continue;
    buffer_.clear();
    begin(buffer_, stage, a, "pose");
    field(buffer_, "dofs");
    buffer_ += '{';
    bool first = true;
    for (std::size_t i = 0; i < body->dof_count(); ++i) {
      if (!body->dof_driven(i)) continue;
      if (!first) buffer_ += ',';
      first = false;
      quote(buffer_, body->dof_name(i));
      buffer_ += ':';
      number(buffer_, std::round(static_cast<double>(body->dof(i)) * 1e4) / 1e4);
    }
    buffer_ += '}';
    field(buffer_, "weights");
    buffer_ += '{';
    bool first_group = true;
    for (lang::Id g : scene.actors[a].groups) {
      const lang::Group& group = scene.groups[g];
      if (group.kind != lang::GroupKind::actions) continue;
      if (!first_group) buffer_ += ',';
      first_group = false;
      quote(buffer_, scene.names.text(group.name));
      buffer_ += ":{";
      bool first_member = true;
      for (lang::Id member : group.members) {
        if (!first_member) buffer_ += ',';
        first_member = false;
        quote(buffer_, scene.names.text(scene.actions[member].name));
        buffer_ += ':';
        number(buffer_, std::round(static_cast<double>(body->weight(member)) * 1e4) / 1e4);
      }
      buffer_ += '}';
    }
    buffer_ += "}}\n";
    write(buffer_);
  }
}

}  // namespace improv::world
