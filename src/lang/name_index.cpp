#include "lang/name_index.h"

#include <algorithm>
#include <tuple>

#include "base/diagnostics.h"
#include "lang/lexer.h"

namespace improv::lang {
namespace {

constexpr NameKinds kObjects = kind_bit(NameKind::actor) | kind_bit(NameKind::prop) |
                               kind_bit(NameKind::place) | kind_bit(NameKind::action) |
                               kind_bit(NameKind::script) | kind_bit(NameKind::group);
constexpr NameKinds kActors = kind_bit(NameKind::actor) | kind_bit(NameKind::prop);
constexpr NameKinds kRunnable = kind_bit(NameKind::action) | kind_bit(NameKind::script);

class Indexer {
 public:
  Indexer(std::vector<NameSite>& sites, const SourceSet& sources)
      : sites_(sites), sources_(sources) {}

  void file(const ast::File& f) {
    tokens_.clear();
    if (f.file_id < sources_.size()) {
      Diagnostics ignored;  // the load reported them
      tokens_ = lex(sources_.file(f.file_id), f.file_id, ignored);
    }
    for (const ast::ActionDecl& d : f.actions) action(d);
    for (const ast::ScriptDecl& d : f.scripts) script(d);
    for (const ast::GroupDecl& d : f.groups) {
      add(d.name, kind_bit(NameKind::group), true);
      NameKinds members = d.kind == ast::GroupKind::actions ? kind_bit(NameKind::action)
                                                            : kind_bit(NameKind::script);
      for (const ast::Name& member : d.members) add(member, members);
      duration(d.transition);
    }
    for (const ast::RuleDecl& d : f.rules) {
      add(d.name, kind_bit(NameKind::rule), true);
      for (const ast::RuleSection& section : d.sections) {
        if (section.subset) add(*section.subset, kind_bit(NameKind::subset));
        for (const ast::Factor& factor : section.factors) condition(factor.condition);
      }
    }
    for (const ast::SubsetDecl& d : f.subsets) {
      add(d.name, kind_bit(NameKind::subset), true);
      condition(d.condition);
    }
    for (const ast::ActorDecl& d : f.actors) actor(d);
    for (const ast::PlaceDecl& d : f.places) add(d.name, kind_bit(NameKind::place), true);
    for (const ast::BufferDecl& d : f.buffers) {
      add(d.buffer, kind_bit(NameKind::action));
      add(d.buffered, kind_bit(NameKind::action));
    }
    for (const ast::ModelDecl& d : f.models) {
      add(d.name, kind_bit(NameKind::model), true);
      for (const ast::PartDecl& part : d.parts) {
        add(part.name, kind_bit(NameKind::part), true);
        if (part.parent) add(*part.parent, kind_bit(NameKind::part));
      }
      for (const ast::DeformDecl& deform : d.deforms) {
        add(deform.name, kind_bit(NameKind::deformation), true);
        if (deform.part) add(*deform.part, kind_bit(NameKind::part));
      }
    }
  }

 private:
  // The length in bytes of the token that starts at `pos`, or of `fallback` when none does.
  std::uint32_t spelled_length(SourcePos pos, std::size_t fallback) const {
    auto before = [](const Token& token, SourcePos p) {
      return std::tie(token.pos.line, token.pos.column) < std::tie(p.line, p.column);
    };
    auto found = std::lower_bound(tokens_.begin(), tokens_.end(), pos, before);
    if (found != tokens_.end() && found->kind != TokenKind::end && found->pos.line == pos.line &&
        found->pos.column == pos.column)
      return static_cast<std::uint32_t>(found->text.size());
    return static_cast<std::uint32_t>(fallback);
  }

  void add(const ast::Name& name, NameKinds kinds, bool declaration = false) {
    if (name.text.empty() || name.pos.file == SourcePos::kNoFile) return;
    NameSite site;
    site.text = name.text;
    site.pos = name.pos;
    site.kinds = kinds;
    site.declaration = declaration;
    site.quoted = name.quoted;
    site.end_column = name.pos.column + spelled_length(name.pos, name.text.size());
    sites_.push_back(std::move(site));
  }

  // An action line's target: a part (R_UP_ARM), one of its DOFs (R_HAND.x) or a deformation.
  void target(const ast::Name& name) {
    ast::Name part = name;
    if (!name.quoted) part.text = name.text.substr(0, name.text.find('.'));
    NameKinds kinds = kind_bit(NameKind::part) | kind_bit(NameKind::deformation);
    if (part.text.empty() || part.pos.file == SourcePos::kNoFile) return;
    NameSite site;
    site.text = part.text;
    site.pos = part.pos;
    site.kinds = kinds;
    site.quoted = name.quoted;
    site.end_column =
        name.pos.column + (name.quoted ? spelled_length(name.pos, name.text.size() + 2)
                                       : static_cast<std::uint32_t>(part.text.size()));
    sites_.push_back(std::move(site));
  }

  void properties(const std::vector<ast::PropertyDecl>& list,
                  const std::vector<ast::TagsDecl>& tags) {
    for (const ast::PropertyDecl& p : list) {
      add(p.name, kind_bit(NameKind::property), true);
      if (p.argument) add(*p.argument, kActors);
      expr(p.value);
    }
    for (const ast::TagsDecl& t : tags) {
      for (const ast::Name& tag : t.tags) add(tag, kind_bit(NameKind::property), true);
    }
  }

  void action(const ast::ActionDecl& d) {
    add(d.name, kind_bit(NameKind::action), true);
    for (const ast::ActionLine& line : d.lines) {
      target(line.target);
      for (const ast::ExprPtr& e : line.interpolants) expr(e);
    }
    properties(d.properties, d.tags);
    duration(d.transition);
    duration(d.lasts);
    expr(d.moves_to);
    expr(d.turns_toward);
    expr(d.weighted_by);
  }

  void script(const ast::ScriptDecl& d) {
    add(d.name, kind_bit(NameKind::script), true);
    properties(d.properties, d.tags);
    for (const ast::Clause& clause : d.clauses) commands(clause.commands);
  }

  void actor(const ast::ActorDecl& d) {
    add(d.name, kind_bit(d.prop ? NameKind::prop : NameKind::actor), true);
    if (d.model) add(*d.model, kind_bit(NameKind::model));
    if (d.place) add(*d.place, kind_bit(NameKind::place) | kActors);
    if (d.uses) {
      for (const ast::Name& group : *d.uses) add(group, kind_bit(NameKind::group));
    }
    properties(d.properties, d.tags);
    commands(d.starts_with);
  }

  void duration(const std::optional<ast::Duration>& d) {
    if (!d) return;
    expr(d->seconds);
    expr(d->seconds_high);
  }

  void commands(const std::vector<ast::CommandPtr>& list) {
    for (const ast::CommandPtr& c : list) {
      if (c) command(*c);
    }
  }

  void command(const ast::Command& c) {
    using K = ast::CommandKind;
    switch (c.kind) {
      case K::run:
        add(c.name, kRunnable);
        break;
      case K::cue:
        add(c.name, kRunnable);
        items(c.recipients);
        break;
      case K::choose:
      case K::hold:
      case K::repeat:
      case K::set:
      case K::say:
      case K::show:
      case K::hide:
      case K::steer:
      case K::take:
      case K::drop:
        break;
    }
    if (c.choice) choice(*c.choice);
    expr(c.target);
    duration(c.duration);
    condition(c.until);
    expr(c.property);
    expr(c.value);
    commands(c.body);
    expr(c.low);
    expr(c.high);
  }

  void choice(const ast::Choice& c) {
    items(c.from);
    if (c.rule) add(*c.rule, kind_bit(NameKind::rule));
  }

  void items(const ast::ItemList& list) {
    for (const ast::Item& item : list.items) {
      if (item.kind == ast::ItemKind::name) add(item.name, kObjects);
      if (item.kind == ast::ItemKind::entire_set) add(item.name, kind_bit(NameKind::group));
      for (const ast::ExprPtr& e : item.except) expr(e);
    }
  }

  void condition(const ast::ConditionPtr& c) {
    if (!c) return;
    if (c->kind == ast::ConditionKind::is_tag) add(c->tag, kind_bit(NameKind::property));
    if (c->kind == ast::ConditionKind::is_done) add(c->tag, kRunnable);
    expr(c->left);
    expr(c->right);
    expr(c->right_high);
    expr(c->spread.both);
    expr(c->spread.below);
    expr(c->spread.above);
    for (const ast::ConditionPtr& operand : c->operands) condition(operand);
  }

  void expr(const ast::ExprPtr& e) {
    if (!e) return;
    using K = ast::ExprKind;
    switch (e->kind) {
      case K::text:
        add(e->name, kObjects);
        break;
      case K::subject:
        if (e->subject == ast::Subject::named) add(e->name, kObjects);
        if (e->subject == ast::Subject::current) add(e->name, kind_bit(NameKind::group));
        break;
      case K::property:
        add(e->name, kind_bit(NameKind::property));
        break;
      default:
        break;
    }
    if (e->subject == ast::Subject::named && (e->kind == K::property || e->kind == K::location))
      add(e->owner, kObjects);
    if (e->subject == ast::Subject::current && e->kind == K::property)
      add(e->owner, kind_bit(NameKind::group));
    for (const ast::ExprPtr& operand : e->operands) expr(operand);
    if (e->choice) choice(*e->choice);
  }

  std::vector<NameSite>& sites_;
  const SourceSet& sources_;
  std::vector<Token> tokens_;
};

bool same_site(const NameSite& a, const NameSite& b) {
  return a.pos.file == b.pos.file && a.pos.line == b.pos.line && a.pos.column == b.pos.column;
}

}  // namespace

std::string_view name_kind_text(NameKind kind) {
  switch (kind) {
    case NameKind::actor:
      return "actor";
    case NameKind::prop:
      return "prop";
    case NameKind::action:
      return "action";
    case NameKind::script:
      return "script";
    case NameKind::group:
      return "group";
    case NameKind::property:
      return "property";
    case NameKind::place:
      return "place";
    case NameKind::rule:
      return "decision rule";
    case NameKind::subset:
      return "subset";
    case NameKind::model:
      return "model";
    case NameKind::part:
      return "part";
    case NameKind::deformation:
      return "deformation";
  }
  return "name";
}

NameIndex NameIndex::build(const std::vector<ast::File>& files, const SourceSet& sources) {
  NameIndex index;
  Indexer indexer(index.sites_, sources);
  for (const ast::File& file : files) indexer.file(file);
  std::stable_sort(index.sites_.begin(), index.sites_.end(),
                   [](const NameSite& a, const NameSite& b) {
                     return std::tie(a.pos.file, a.pos.line, a.pos.column) <
                            std::tie(b.pos.file, b.pos.line, b.pos.column);
                   });
  return index;
}

const NameSite* NameIndex::at(std::uint32_t file, std::uint32_t line, std::uint32_t column) const {
  for (const NameSite& site : sites_) {
    if (site.pos.file == file && site.pos.line == line && site.pos.column <= column &&
        column < std::max(site.end_column, site.pos.column + 1))
      return &site;
  }
  return nullptr;
}

std::vector<const NameSite*> NameIndex::declarations_of(const NameSite& site) const {
  std::vector<const NameSite*> found;
  for (const NameSite& other : sites_) {
    if (!other.declaration || other.text != site.text || (other.kinds & site.kinds) == 0) continue;
    if (site.declaration && !same_site(site, other) && site.kinds != kind_bit(NameKind::property))
      continue;
    found.push_back(&other);
  }
  return found;
}

std::vector<const NameSite*> NameIndex::references_of(const NameSite& site) const {
  NameKinds kinds = 0;
  for (const NameSite* declaration : declarations_of(site)) kinds |= declaration->kinds;
  if (kinds == 0) kinds = site.kinds;
  std::vector<const NameSite*> found;
  for (const NameSite& other : sites_) {
    if (other.declaration && other.text == site.text && (other.kinds & kinds) != 0)
      found.push_back(&other);
  }
  for (const NameSite& other : sites_) {
    if (!other.declaration && other.text == site.text && (other.kinds & kinds) != 0)
      found.push_back(&other);
  }
  return found;
}

std::vector<const NameSite*> NameIndex::declarations() const {
  std::vector<const NameSite*> found;
  for (const NameSite& site : sites_) {
    if (site.declaration) found.push_back(&site);
  }
  return found;
}

}  // namespace improv::lang
