#include "world/trace.h"

#include <fmt/format.h>

#include <cerrno>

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

}  // namespace

std::string Trace::line(const Stage& stage, const mind::Event& e) {
  const lang::Scene& scene = stage.scene();
  std::string out;
  using K = mind::Event::Kind;
  lang::ObjectRef group{lang::ObjectKind::group, e.group};
  switch (e.kind) {
    case K::script_start:
      begin(out, stage, e.actor, "script.start");
      field(out, "group");
      quote(out, name_of(scene, group));
      field(out, "script");
      quote(out, name_of(scene, e.what));
      if (e.by != lang::kNoId) {
        field(out, "by");
        quote(out, name_of(scene, {lang::ObjectKind::actor, e.by}));
      }
      break;
    case K::script_stop:
      begin(out, stage, e.actor, "script.stop");
      field(out, "group");
      quote(out, name_of(scene, group));
      field(out, "script");
      quote(out, name_of(scene, e.what));
      field(out, "reason");
      quote(out, e.replaced ? "replaced" : "finished");
      break;
    case K::action_select:
      begin(out, stage, e.actor, "action.select");
      field(out, "group");
      quote(out, name_of(scene, group));
      field(out, "action");
      quote(out, name_of(scene, e.what));
      if (e.seconds >= 0) {
        field(out, "for");
        number(out, e.seconds);
      }
      break;
    case K::action_release:
      begin(out, stage, e.actor, "action.release");
      field(out, "group");
      quote(out, name_of(scene, group));
      field(out, "action");
      quote(out, name_of(scene, e.what));
      break;
    case K::action_done:
      begin(out, stage, e.actor, "action.done");
      field(out, "action");
      quote(out, name_of(scene, e.what));
      break;
    case K::choice:
      begin(out, stage, e.actor, "choice");
      if (e.rule != lang::kNoId) {
        field(out, "rule");
        quote(out, name_of(scene, {lang::ObjectKind::rule, e.rule}));
      }
      field(out, "candidates");
      out += '[';
      for (std::size_t i = 0; i < e.candidates.size(); ++i) {
        if (i) out += ',';
        quote(out, name_of(scene, e.candidates[i]));
      }
      out += ']';
      field(out, "weights");
      out += '[';
      for (std::size_t i = 0; i < e.weights.size(); ++i) {
        if (i) out += ',';
        number(out, e.weights[i]);
      }
      out += ']';
      field(out, "picked");
      quote(out, name_of(scene, e.picked));
      break;
    case K::property_set:
      begin(out, stage, e.actor, "property.set");
      field(out, "owner");
      quote(out, name_of(scene, e.property.owner));
      field(out, "property");
      quote(out, scene.names.text(e.property.name));
      if (e.property.argument.kind != lang::ObjectKind::none) {
        field(out, "argument");
        quote(out, name_of(scene, e.property.argument));
      }
      field(out, "value");
      value(out, scene, e.value);
      break;
    case K::cue:
      begin(out, stage, e.actor, "cue");
      field(out, "to");
      out += '[';
      for (std::size_t i = 0; i < e.recipients.size(); ++i) {
        if (i) out += ',';
        quote(out, name_of(scene, e.recipients[i]));
      }
      out += ']';
      field(out, "script");
      quote(out, name_of(scene, e.what));
      break;
    case K::say:
      begin(out, stage, e.actor, "say");
      field(out, "text");
      quote(out, e.text);
      field(out, "seconds");
      number(out, e.seconds);
      break;
    case K::steer:
      begin(out, stage, e.actor, "steer");
      field(out, "speed");
      number(out, e.speed);
      field(out, "turning");
      number(out, e.turning);
      break;
    case K::warning:
      begin(out, stage, e.actor, "warning");
      field(out, "message");
      quote(out, e.text);
      break;
    case K::widget_show:
    case K::widget_hide:
      begin(out, stage, e.actor, e.kind == K::widget_show ? "widget.show" : "widget.hide");
      field(out, "label");
      quote(out, e.text);
      if (e.kind == K::widget_show && e.widget) {
        static constexpr const char* kKinds[] = {"button", "slider", "choice"};
        const lang::Command& w = *e.widget;
        field(out, "widget");
        quote(out, kKinds[static_cast<int>(w.widget)]);
        if (w.widget == lang::WidgetKind::button) {
          field(out, "command");
          quote(out, w.widget_text);
        } else if (w.widget == lang::WidgetKind::slider) {
          field(out, "property");
          quote(out, w.widget_text);
          auto constant = [](const lang::Program& p, double otherwise) {
            return p.code.size() == 1 && p.code[0].op == lang::Op::number
                       ? p.constants[p.code[0].index]
                       : otherwise;
          };
          field(out, "low");
          number(out, constant(w.low, 0));
          field(out, "high");
          number(out, constant(w.high, 1));
        } else {
          field(out, "options");
          out += '[';
          for (std::size_t i = 0; i < w.options.size(); ++i) {
            if (i) out += ',';
            quote(out, name_of(scene, w.options[i]));
          }
          out += ']';
        }
      }
      break;
  }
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
