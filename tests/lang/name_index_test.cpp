#include "lang/name_index.h"

#include <gtest/gtest.h>

#include "lang/loader.h"

namespace improv::lang {
namespace {

struct Indexed {
  SourceSet sources;
  Diagnostics diagnostics;
  LoadedFiles loaded;
  NameIndex index;
  std::uint32_t file = 0;
};

std::unique_ptr<Indexed> index(std::string text) {
  auto out = std::make_unique<Indexed>();
  out->loaded = parse_texts({{"t.improv", std::move(text)}}, out->sources, out->diagnostics);
  out->file = out->loaded.files.back().file_id;
  out->index = NameIndex::build(out->loaded.files, out->sources);
  return out;
}

constexpr std::string_view kScene = R"(define ACTION "Wave" { R_UP_ARM -10:10 0 0 { N0 0 0 } }
define GROUP "Gestures" of actions { "Wave" }
define SCRIPT "Greet" { { do "Wave" } { wait until { "Wave" is done } } }
define ACTOR "Ann" { "mood" is .5 starts with { "Greet" } }
define SCRIPT "Cheer" { { set my "mood" to 1 } { choose from { entire set of "Gestures" } } }
)";

TEST(NameIndex, FindsTheNameUnderAColumnAndItsSpelling) {
  auto i = index(std::string(kScene));
  const NameSite* site = i->index.at(i->file, 3, 31);  // inside `"Wave"` of `do "Wave"`
  ASSERT_NE(site, nullptr);
  EXPECT_EQ(site->text, "Wave");
  EXPECT_FALSE(site->declaration);
  EXPECT_EQ(site->pos.column, 30u);
  EXPECT_EQ(site->end_column, 36u);                 // past the closing quote
  EXPECT_EQ(i->index.at(i->file, 3, 27), nullptr);  // `do`
}

TEST(NameIndex, AUseLeadsToItsDeclaration) {
  auto i = index(std::string(kScene));
  const NameSite* use = i->index.at(i->file, 3, 31);
  ASSERT_NE(use, nullptr);
  auto declarations = i->index.declarations_of(*use);
  ASSERT_EQ(declarations.size(), 1u);
  EXPECT_EQ(declarations[0]->pos.line, 1u);
  EXPECT_EQ(declarations[0]->kinds, kind_bit(NameKind::action));
}

TEST(NameIndex, FindsEveryReferenceOfAName) {
  auto i = index(std::string(kScene));
  const NameSite* declaration = i->index.at(i->file, 1, 16);
  ASSERT_NE(declaration, nullptr);
  ASSERT_TRUE(declaration->declaration);
  auto references = i->index.references_of(*declaration);
  // the declaration, the group's member, `do "Wave"`, `"Wave" is done`
  ASSERT_EQ(references.size(), 4u);
  EXPECT_TRUE(references[0]->declaration);
  EXPECT_EQ(references[1]->pos.line, 2u);
  EXPECT_EQ(references[3]->pos.line, 3u);
}

TEST(NameIndex, APropertyIsDeclaredWhereItIsGivenAndUsedWhereItIsRead) {
  auto i = index(std::string(kScene));
  const NameSite* set = i->index.at(i->file, 5, 35);  // `my "mood"` in set
  ASSERT_NE(set, nullptr);
  EXPECT_EQ(set->text, "mood");
  auto declarations = i->index.declarations_of(*set);
  ASSERT_EQ(declarations.size(), 1u);
  EXPECT_EQ(declarations[0]->pos.line, 4u);
}

TEST(NameIndex, AGroupIsFoundFromEntireSetOf) {
  auto i = index(std::string(kScene));
  const NameSite* group = nullptr;
  for (const NameSite& site : i->index.sites()) {
    if (site.text == "Gestures" && !site.declaration) group = &site;
  }
  ASSERT_NE(group, nullptr);
  EXPECT_EQ(group->kinds, kind_bit(NameKind::group));
  EXPECT_EQ(i->index.references_of(*group).size(), 2u);
}

TEST(NameIndex, ColumnsOfQuotedNamesCountBytes) {
  auto i = index("define PLACE \"Café\" at 0 0 0\ndefine ACTOR \"A\" { at \"Café\" }\n");
  const NameSite* use = i->index.at(i->file, 2, 25);
  ASSERT_NE(use, nullptr);
  EXPECT_EQ(use->text, "Café");
  EXPECT_EQ(use->end_column, use->pos.column + 7);  // two quotes, four letters, é in two bytes
}

}  // namespace
}  // namespace improv::lang
