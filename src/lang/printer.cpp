#include "lang/printer.h"

#include <fmt/format.h>

#include <cmath>

namespace improv::lang {
namespace {

std::string number_text(double value) {
  if (value == 0) return "0";  // also -0
  std::string text = fmt::format("{}", value);
  if (text.find_first_of("eE") == std::string::npos) return text;
  // The language has no exponents: write every digit, then trim trailing zeros.
  text = fmt::format("{:.340f}", value);
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

namespace {

class Printer {
 public:
  std::string out;

  void name(const ast::Name& n) { out += n.quoted ? quoted(n.text) : n.text; }

  void number(double value) { out += number_text(value); }

  // --- expressions -------------------------------------------------------------------------

  static int precedence(const ast::Expr& e) {
    switch (e.kind) {
      case ast::ExprKind::add:
      case ast::ExprKind::subtract:
        return 1;
      case ast::ExprKind::multiply:
      case ast::ExprKind::divide:
        return 2;
      case ast::ExprKind::negate:
        return 3;
      case ast::ExprKind::number:
        return e.number < 0 ? 3 : 4;
      default:
        return 4;
    }
  }

  void owner_suffix(const ast::Expr& e) {
    out += " of ";
    subject(e.subject, e.owner);
  }

  void subject(ast::Subject s, const ast::Name& owner) {
    switch (s) {
      case ast::Subject::me:
        out += "me";
        break;
      case ast::Subject::it:
        out += "it";
        break;
      case ast::Subject::his_her:
        out += "it";
        break;
      case ast::Subject::player:
        out += "player";
        break;
      case ast::Subject::named:
        name(owner);
        break;
      case ast::Subject::current:
        out += "current ";
        name(owner);
        break;
    }
  }

  static const char* pronoun(ast::Subject s) {
    switch (s) {
      case ast::Subject::me:
        return "my";
      case ast::Subject::it:
        return "its";
      case ast::Subject::his_her:
        return "his/her";
      default:
        return nullptr;
    }
  }

  void expr(const ast::Expr& e, bool in_list = false) {
    using ast::ExprKind;
    switch (e.kind) {
      case ExprKind::number:
        if (!e.name.text.empty())
          out += e.name.text;  // pi
        else
          number(e.number);
        return;
      case ExprKind::text:
        name(e.name);
        return;
      case ExprKind::truth:
        out += e.number != 0 ? "true" : "false";
        return;
      case ExprKind::subject:
        subject(e.subject, e.owner);
        return;
      case ExprKind::property: {
        bool parens = in_list && !e.operands.empty();
        if (parens) out += '(';
        if (const char* p = pronoun(e.subject)) {
          out += p;
          out += ' ';
          name(e.name);
        } else {
          name(e.name);
          owner_suffix(e);
        }
        if (!e.operands.empty()) {
          out += ' ';
          expr(*e.operands[0]);
        }
        if (parens) out += ')';
        return;
      }
      case ExprKind::location:
        if (const char* p = pronoun(e.subject)) {
          out += p;
          out += " location";
        } else {
          out += "location";
          owner_suffix(e);
        }
        return;
      case ExprKind::noise:
        out += fmt::format("N{}", static_cast<int>(e.number));
        return;
      case ExprKind::time:
        out += 't';
        return;
      case ExprKind::negate:
        out += '-';
        operand(*e.operands[0], 4, false);  // -(-3), never --3, which starts a comment
        return;
      case ExprKind::add:
      case ExprKind::subtract:
      case ExprKind::multiply:
      case ExprKind::divide: {
        static constexpr const char* kOps[] = {" + ", " - ", " * ", " / "};
        int p = precedence(e);
        operand(*e.operands[0], p, false);
        out += kOps[static_cast<int>(e.kind) - static_cast<int>(ExprKind::add)];
        operand(*e.operands[1], p, true);
        return;
      }
      case ExprKind::call: {
        out += e.name.text;
        out += '(';
        for (std::size_t i = 0; i < e.operands.size(); ++i) {
          if (i) out += ", ";
          expr(*e.operands[i]);
        }
        out += ')';
        return;
      }
      case ExprKind::choose:
        choice(*e.choice);
        return;
    }
  }

  void operand(const ast::Expr& e, int parent, bool right) {
    int p = precedence(e);
    bool parens = p < parent || (right && p == parent && parent < 3);
    if (parens) out += '(';
    expr(e);
    if (parens) out += ')';
  }

  // --- conditions --------------------------------------------------------------------------

  static int precedence(const ast::Condition& c) {
    switch (c.kind) {
      case ast::ConditionKind::either:
        return 1;
      case ast::ConditionKind::both:
        return 2;
      case ast::ConditionKind::negation:
        return 3;
      default:
        return 4;
    }
  }

  void condition_operand(const ast::Condition& c, int parent) {
    bool parens = precedence(c) < parent;
    if (parens) out += '(';
    condition(c);
    if (parens) out += ')';
  }

  void condition(const ast::Condition& c) {
    using ast::ConditionKind;
    switch (c.kind) {
      case ConditionKind::either:
      case ConditionKind::both: {
        int p = precedence(c);
        condition_operand(*c.operands[0], p);
        out += c.kind == ConditionKind::either ? " or " : " and ";
        condition_operand(*c.operands[1], p + 1);
        return;
      }
      case ConditionKind::negation:
        out += "not ";
        condition_operand(*c.operands[0], 3);
        return;
      case ConditionKind::value:
        value_operand(*c.left);
        return;
      case ConditionKind::is_done:
        name(c.tag);
        out += c.negated ? " is not done" : " is done";
        return;
      case ConditionKind::is_held:
        value_operand(*c.left);
        out += c.negated ? " is not held" : " is held";
        if (c.right) {
          out += " by ";
          value_operand(*c.right);
        }
        return;
      case ConditionKind::is_tag:
        value_operand(*c.left);
        out += c.negated ? " is not " : " is ";
        name(c.tag);
        return;
      case ConditionKind::compare:
        compare(c);
        return;
    }
  }

  // A value standing at the start of a condition: parenthesised when it would otherwise read
  // as a condition in parentheses, which it does not need.
  void value_operand(const ast::Expr& e) { expr(e); }

  void compare(const ast::Condition& c) {
    using ast::Comparison;
    value_operand(*c.left);
    const char* is = c.negated ? " is not " : " is ";
    switch (c.comparison) {
      case Comparison::equals:
        if (!c.negated)
          out += " equals ";
        else if (c.wording == ast::Wording::does_not)
          out += " does not equal ";
        else if (c.wording == ast::Wording::is_not)
          out += " is not equal to ";
        else
          out += " doesn't equal ";
        break;
      case Comparison::greater_than:
        out += is;
        out += "greater than ";
        break;
      case Comparison::less_than:
        out += is;
        out += "less than ";
        break;
      case Comparison::between:
        out += is;
        out += "between ";
        expr(*c.right);
        out += " and ";
        expr(*c.right_high);
        spread(c.spread);
        return;
    }
    expr(*c.right);
    spread(c.spread);
  }

  void spread(const ast::Spread& s) {
    if (s.both) {
      out += " to within ";
      expr(*s.both);
      return;
    }
    if (!s.below && !s.above) return;
    out += " to within ";
    if (s.below) {
      expr(*s.below);
      out += " below";
    }
    if (s.above) {
      if (s.below) out += " and ";
      expr(*s.above);
      out += " above";
    }
  }

  // --- commands ----------------------------------------------------------------------------

  void duration(const ast::Duration& d) {
    if (d.seconds_high) {
      out += "between ";
      expr(*d.seconds);
      out += " and ";
      expr(*d.seconds_high);
      out += d.minutes ? " minutes" : " seconds";
      return;
    }
    expr(*d.seconds);
    if (d.minutes)
      out += d.singular ? " minute" : " minutes";
    else
      out += d.singular ? " second" : " seconds";
  }

  void item(const ast::Item& i) {
    switch (i.kind) {
      case ast::ItemKind::name:
        name(i.name);
        if (i.weight) {
          out += ' ';
          number(*i.weight);
        }
        return;
      case ast::ItemKind::entire_set:
        out += "entire set of ";
        name(i.name);
        return;
      case ast::ItemKind::others:
      case ast::ItemKind::everyone:
        out += i.kind == ast::ItemKind::others ? "others" : "everyone";
        if (!i.except.empty()) {
          out += " except";
          for (const auto& e : i.except) {
            out += ' ';
            expr(*e);
          }
        }
        return;
      case ast::ItemKind::subject:
        subject(i.subject, {});
        return;
    }
  }

  void item_list(const ast::ItemList& list) {
    out += list.parenthesized ? "(" : "{";
    for (const ast::Item& i : list.items) {
      out += ' ';
      item(i);
    }
    out += list.parenthesized ? " )" : " }";
  }

  void choice(const ast::Choice& c) {
    out += "choose from ";
    item_list(c.from);
    if (c.rule) {
      out += " based on ";
      name(*c.rule);
    }
  }

  void run_modifiers(const ast::Command& c) {
    if (c.target) {
      out += c.toward ? " toward " : " to ";
      expr(*c.target);
    }
    if (c.duration) {
      out += " for ";
      duration(*c.duration);
    }
  }

  void command(const ast::Command& c) {
    using ast::CommandKind;
    switch (c.kind) {
      case CommandKind::run:
        if (c.explicit_do) out += "do ";
        name(c.name);
        run_modifiers(c);
        return;
      case CommandKind::choose:
        if (c.explicit_do) out += "do ";
        choice(*c.choice);
        run_modifiers(c);
        return;
      case CommandKind::hold:
        out += c.hold_word == ast::HoldWord::wait ? "wait " : "continue ";
        if (c.until) {
          out += "until { ";
          condition(*c.until);
          out += " }";
        } else {
          if (c.hold_word == ast::HoldWord::continue_) out += "for ";
          duration(*c.duration);
        }
        return;
      case CommandKind::repeat:
        out += "repeat";
        return;
      case CommandKind::set:
        out += "set ";
        expr(*c.property);
        out += " to ";
        expr(*c.value);
        return;
      case CommandKind::cue:
        out += "cue ";
        item_list(c.recipients);
        out += " to ";
        name(c.name);
        if (c.target) {
          out += " to ";
          expr(*c.target);
        }
        return;
      case CommandKind::say:
        out += "say ";
        name(c.name);
        return;
      case CommandKind::show:
        show(c);
        return;
      case CommandKind::hide:
        out += "hide ";
        name(c.name);
        return;
      case CommandKind::take:
      case CommandKind::drop:
        out += c.kind == CommandKind::take ? "take " : "drop ";
        expr(*c.target);
        if (!c.body.empty()) {
          // Always braced, so that the commands after it in the clause stay the clause's.
          out += " otherwise {";
          for (const auto& b : c.body) {
            out += ' ';
            command(*b);
          }
          out += " }";
        }
        return;
      case CommandKind::steer: {
        static constexpr std::string_view kWords[] = {"forward", "back",  "stop",
                                                      "left",    "right", "straight"};
        out += "steer ";
        out += kWords[static_cast<int>(c.steer)];
        return;
      }
    }
  }

  void show(const ast::Command& c) {
    switch (c.widget) {
      case ast::WidgetKind::button:
        out += "show button ";
        name(c.name);
        out += " to ";
        if (c.body.size() == 1) {
          command(*c.body[0]);
        } else {
          out += '{';
          for (const auto& b : c.body) {
            out += ' ';
            command(*b);
          }
          out += " }";
        }
        return;
      case ast::WidgetKind::slider:
        out += "show slider ";
        name(c.name);
        out += " for ";
        expr(*c.property);
        if (c.low) {
          out += " from ";
          expr(*c.low);
          out += " to ";
          expr(*c.high);
        }
        return;
      case ast::WidgetKind::choice:
        out += "show choice ";
        name(c.name);
        out += " from {";
        for (const auto& o : c.options) {
          out += ' ';
          name(o);
        }
        out += " }";
        return;
    }
  }

  void clause(const ast::Clause& c) {
    out += "  {";
    for (const auto& command_ptr : c.commands) {
      out += ' ';
      command(*command_ptr);
    }
    out += " }\n";
  }

  // --- declarations ------------------------------------------------------------------------

  void properties(const std::vector<ast::PropertyDecl>& list,
                  const std::vector<ast::TagsDecl>& tags, const char* indent) {
    for (const auto& p : list) {
      out += indent;
      name(p.name);
      if (p.argument) {
        out += ' ';
        name(*p.argument);
      }
      out += " is ";
      expr(*p.value);
      out += '\n';
    }
    for (const auto& t : tags) {
      out += indent;
      out += "is ";
      for (std::size_t i = 0; i < t.tags.size(); ++i) {
        if (i) out += " and ";
        name(t.tags[i]);
      }
      out += '\n';
    }
  }

  void vec3(const ast::Vec3& v) {
    number(v.x);
    out += ' ';
    number(v.y);
    out += ' ';
    number(v.z);
  }

  void action(const ast::ActionDecl& a) {
    out += "define ACTION ";
    name(a.name);
    if (a.motion) {
      const ast::MotionImport& m = *a.motion;
      out += " from ";
      out += quoted(m.path);
      const bool bare = !m.first && !m.speed && !m.loops && !m.in_place && m.only.empty() &&
                        m.joints.empty() && !m.clip && a.properties.empty() && a.tags.empty() &&
                        !a.tempo && !a.transition && !a.lasts && !a.moves_to && !a.turns_toward &&
                        !a.weighted_by && a.lines.empty();
      if (bare) {
        out += '\n';
        return;
      }
      out += "\n{\n";
      if (m.clip) {
        out += "  clip ";
        name(*m.clip);
        out += '\n';
      }
      if (m.first && m.last) {
        out +=
            fmt::format("  from {} to {} seconds\n", number_text(*m.first), number_text(*m.last));
      }
      if (m.speed) out += fmt::format("  at speed {}\n", number_text(*m.speed));
      if (m.loops) out += *m.loops ? "  loops\n" : "  once\n";
      if (m.in_place) out += "  in place\n";
      if (!m.only.empty()) {
        out += "  only";
        for (std::size_t i = 0; i < m.only.size(); ++i) {
          out += i ? " and " : " ";
          if (m.only[i].set) out += "the ";
          out += m.only[i].name.text;
        }
        out += '\n';
      }
      for (const ast::JointMapping& j : m.joints) {
        out += "  joint ";
        name(j.joint);
        out += " is ";
        name(j.part);
        out += '\n';
      }
    } else {
      out += "\n{\n";
    }
    properties(a.properties, a.tags, "  ");
    if (a.tempo) out += fmt::format("  tempo {}\n", number_text(*a.tempo));
    if (a.transition) {
      out += "  transition ";
      duration(*a.transition);
      out += '\n';
    }
    if (a.lasts) {
      out += "  lasts ";
      duration(*a.lasts);
      out += '\n';
    }
    if (a.moves_to) {
      out += "  moves to ";
      expr(*a.moves_to);
      if (a.speed) out += fmt::format(" speed {}", number_text(*a.speed));
      out += '\n';
    }
    if (a.turns_toward) {
      out += "  turns toward ";
      expr(*a.turns_toward);
      out += '\n';
    }
    if (a.weighted_by) {
      out += "  weighted by { ";
      expr(*a.weighted_by, true);
      out += " }\n";
    }
    for (const auto& line : a.lines) {
      out += "  ";
      out += line.target.text;
      for (const auto& r : line.ranges) {
        out += ' ';
        number(r.low);
        if (r.interval) {
          out += ':';
          number(r.high);
        }
      }
      out += " {";
      for (const auto& e : line.interpolants) {
        out += ' ';
        expr(*e, true);
      }
      out += " }\n";
    }
    out += "}\n";
  }

  void script(const ast::ScriptDecl& s) {
    out += s.defined ? "define SCRIPT " : "SCRIPT ";
    name(s.name);
    out += "\n{\n";
    properties(s.properties, s.tags, "  ");
    for (const auto& c : s.clauses) clause(c);
    out += "}\n";
  }

  void group(const ast::GroupDecl& g) {
    if (g.table_form) {
      out += "GROUP ";
      name(g.name);
      out += '\n';
      for (const auto& m : g.members) {
        out += g.kind == ast::GroupKind::actions ? "  ACTION " : "  SCRIPT ";
        name(m);
        out += '\n';
      }
      return;
    }
    out += "define GROUP ";
    name(g.name);
    out += g.kind == ast::GroupKind::actions ? " of actions" : " of scripts";
    if (g.transition) {
      out += " transition ";
      duration(*g.transition);
    }
    out += " {";
    for (const auto& m : g.members) {
      out += ' ';
      name(m);
    }
    out += " }\n";
  }

  void rule(const ast::RuleDecl& r) {
    out +=
        r.spelling == ast::RuleSpelling::hyphen ? "define DECISION-RULE" : "define DECISION_RULE";
    if (r.colon) out += ':';
    out += ' ';
    name(r.name);
    out += "\n{\n";
    for (const auto& section : r.sections) {
      if (section.subset) {
        out += "  subset ";
        name(*section.subset);
        if (section.scale) out += fmt::format(" scale {}", number_text(*section.scale));
        out += '\n';
      }
      for (const auto& f : section.factors) {
        out += "  factor { ";
        condition(*f.condition);
        out += " }";
        if (f.influence) out += fmt::format(" influence {}", number_text(*f.influence));
        out += '\n';
      }
    }
    out += "}\n";
  }

  void subset(const ast::SubsetDecl& s) {
    out += s.colon ? "define SUBSET: " : "define SUBSET ";
    name(s.name);
    out += "\n{ ";
    condition(*s.condition);
    out += " }\n";
  }

  void actor(const ast::ActorDecl& a) {
    out += a.prop ? "define PROP " : "define ACTOR ";
    name(a.name);
    out += "\n{\n";
    if (a.model) {
      out += "  model ";
      name(*a.model);
      out += '\n';
    }
    if (a.controlled_by_user) out += "  controlled by user\n";
    if (a.place) {
      out += "  at ";
      name(*a.place);
      out += '\n';
    }
    if (a.position) {
      out += "  at ";
      vec3(*a.position);
      out += '\n';
    }
    if (a.uses) {
      out += "  uses {";
      for (const auto& g : *a.uses) {
        out += ' ';
        name(g);
      }
      out += " }\n";
    }
    properties(a.properties, a.tags, "  ");
    if (!a.starts_with.empty()) {
      out += "  starts with {";
      for (const auto& c : a.starts_with) {
        out += ' ';
        command(*c);
      }
      out += " }\n";
    }
    out += "}\n";
  }

  void model(const ast::ModelDecl& m) {
    out += "define MODEL ";
    name(m.name);
    if (m.from) {
      out += " from ";
      out += quoted(m.from->text);
      if (m.deforms.empty()) {
        out += '\n';
        return;
      }
    }
    out += "\n{\n";
    for (const auto& p : m.parts) {
      out += "  part ";
      name(p.name);
      if (p.parent) {
        out += " on ";
        name(*p.parent);
      }
      out += " at ";
      vec3(p.at);
      if (p.size) {
        out += " size ";
        vec3(*p.size);
      }
      if (p.center) {
        out += " center ";
        vec3(*p.center);
      }
      if (p.flip_pitch) out += " flip pitch";
      if (p.shape) {
        out += " shape ";
        name(*p.shape);
      }
      if (p.color) {
        out += " color ";
        name(*p.color);
      }
      out += '\n';
    }
    for (const auto& d : m.deforms) {
      out += "  deform ";
      name(d.name);
      if (d.part) {
        out += " on ";
        name(*d.part);
      }
      out += '\n';
    }
    out += "}\n";
  }

  void file(const ast::File& f) {
    bool first = true;
    for (auto [kind, index] : f.order) {
      if (!first) out += '\n';
      first = false;
      declaration(f, kind, index);
    }
  }

  void declaration(const ast::File& f, ast::File::Kind kind, std::uint32_t index) {
    using Kind = ast::File::Kind;
    switch (kind) {
      case Kind::include:
        out += "include ";
        name(f.includes[index].path);
        out += '\n';
        break;
      case Kind::action:
        action(f.actions[index]);
        break;
      case Kind::script:
        script(f.scripts[index]);
        break;
      case Kind::group:
        group(f.groups[index]);
        break;
      case Kind::rule:
        rule(f.rules[index]);
        break;
      case Kind::subset:
        subset(f.subsets[index]);
        break;
      case Kind::actor:
        actor(f.actors[index]);
        break;
      case Kind::place:
        out += "define PLACE ";
        name(f.places[index].name);
        out += " at ";
        vec3(f.places[index].at);
        out += '\n';
        break;
      case Kind::buffer:
        out += "define BUFFER ";
        name(f.buffers[index].buffer);
        out += " for ";
        name(f.buffers[index].buffered);
        out += '\n';
        break;
      case Kind::model:
        model(f.models[index]);
        break;
    }
  }
};

}  // namespace

std::string print(const ast::File& file) {
  Printer p;
  p.file(file);
  return p.out;
}

std::string print(const ast::File& file, ast::File::Kind kind, std::uint32_t index) {
  Printer p;
  p.declaration(file, kind, index);
  return p.out;
}

std::string print(const ast::Command& command) {
  Printer p;
  p.command(command);
  return p.out;
}

std::string print(const ast::Condition& condition) {
  Printer p;
  p.condition(condition);
  return p.out;
}

std::string print(const ast::Expr& expr) {
  Printer p;
  p.expr(expr);
  return p.out;
}

}  // namespace improv::lang
