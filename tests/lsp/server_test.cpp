#include "lsp/server.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/motion_files.h"

namespace improv::lsp {
namespace {

using json = nlohmann::json;

json request(int id, std::string method, json params = json::object()) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"method", std::move(method)}, {"params", params}};
}

json notification(std::string method, json params) {
  return {{"jsonrpc", "2.0"}, {"method", std::move(method)}, {"params", params}};
}

// The one message the server answers `message` with.
json one(Server& server, const json& message) {
  auto out = server.receive(message.dump());
  EXPECT_EQ(out.size(), 1u) << message.dump();
  return out.empty() ? json() : json::parse(out[0]);
}

Server initialized() {
  Server server;
  one(server, request(1, "initialize", {{"capabilities", json::object()}}));
  server.receive(notification("initialized", json::object()).dump());
  return server;
}

TEST(LanguageServer, AnswersWhatIsNotJsonRpcWithAnError) {
  Server server;
  EXPECT_EQ(json::parse(server.receive("{not json")[0])["error"]["code"], -32700);
  EXPECT_EQ(json::parse(server.receive("[1,2]")[0])["error"]["code"], -32600);
  EXPECT_EQ(json::parse(server.receive("{\"id\":{},\"method\":\"x\"}")[0])["error"]["code"],
            -32600);
  EXPECT_EQ(one(server, request(2, "textDocument/hover"))["error"]["code"], -32002);
}

TEST(LanguageServer, AnswersAnUnknownMethodAndBadParams) {
  Server server = initialized();
  EXPECT_EQ(one(server, request(2, "no/such"))["error"]["code"], -32601);
  EXPECT_EQ(one(server, request(3, "textDocument/hover", {{"textDocument", 5}}))["error"]["code"],
            -32602);
  EXPECT_TRUE(server.receive(notification("no/such", json::object()).dump()).empty());
}

TEST(LanguageServer, PublishesTheDiagnosticsOfAnOpenedDocument) {
  Server server = initialized();
  std::string text =
      "define ACTION \"Wave\" { R_UP_ARM -10:10 0 0 { N0 0 0 } }\n"
      "define SCRIPT \"Greet\" { { do \"Wavе\" } }\n";  // a Cyrillic е
  json published =
      one(server, notification("textDocument/didOpen", {{"textDocument",
                                                         {{"uri", "file:///nowhere/t.improv"},
                                                          {"languageId", "improv"},
                                                          {"version", 1},
                                                          {"text", text}}}}));
  EXPECT_EQ(published["method"], "textDocument/publishDiagnostics");
  const json& diagnostics = published["params"]["diagnostics"];
  ASSERT_EQ(diagnostics.size(), 1u) << published.dump();
  EXPECT_EQ(diagnostics[0]["range"]["start"], json({{"line", 1}, {"character", 29}}));
  // "Wavе" is six UTF-16 units with its quotes, seven bytes
  EXPECT_EQ(diagnostics[0]["range"]["end"], json({{"line", 1}, {"character", 35}}));
  EXPECT_NE(diagnostics[0]["message"].get<std::string>().find("did you mean \"Wave\""),
            std::string::npos);
}

// Hover over `weighted` says what the option means; over the action's name, its weight.
TEST(LanguageServer, HoverTellsWhatAWeightedActionIsWeightedBy) {
  Server server = initialized();
  const std::string uri = "file:///nowhere/t.improv";
  std::string text =
      "define ACTION \"Strut\" { CHEST 0:5 0 0 { N0 0 0 } weighted by { clamp(my \"mood\", 0, 1) "
      "} }\n";
  server.receive(
      notification("textDocument/didOpen",
                   {{"textDocument",
                     {{"uri", uri}, {"languageId", "improv"}, {"version", 1}, {"text", text}}}})
          .dump());
  auto hover = [&](int character) {
    json answer = one(server, request(2, "textDocument/hover",
                                      {{"textDocument", {{"uri", uri}}},
                                       {"position", {{"line", 0}, {"character", character}}}}));
    return answer["result"].is_null() ? std::string() : answer["result"].dump();
  };
  const int weighted = static_cast<int>(text.find("weighted")) + 2;
  EXPECT_NE(hover(weighted).find("selection weight times EXPR"), std::string::npos)
      << hover(weighted);
  EXPECT_NE(hover(16).find("weighted by { clamp(my \\\"mood\\\", 0, 1) }"), std::string::npos)
      << hover(16);
}

TEST(LanguageServer, ReadsTheMotionFilesAScenesActionsImportWithTheReaderItIsGiven) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "improv-lsp-motion";
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "nod.bvh")
      << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 90 0\n  CHANNELS 3 "
         "Zrotation Xrotation Yrotation\n  End Site\n  {\n    OFFSET "
         "0 10 0\n  }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
  const std::string uri = path_to_uri((folder / "t.improv").string());
  auto open = [&](Server& server, const std::string& text) {
    return one(
        server,
        notification("textDocument/didOpen",
                     {{"textDocument",
                       {{"uri", uri}, {"languageId", "improv"}, {"version", 1}, {"text", text}}}}));
  };
  const std::string scene = "define ACTION \"Nod\" from \"nod.bvh\"\ndefine ACTOR \"Otto\" { }\n";
  Server without = initialized();
  json published = open(without, scene);
  ASSERT_EQ(published["params"]["diagnostics"].size(), 1u) << published.dump();
  EXPECT_EQ(published["params"]["diagnostics"][0]["message"],
            "this program does not import motion files");

  Server with([](SourceSet& sources) -> std::unique_ptr<lang::MotionSource> {
    return std::make_unique<io::MotionFiles>(sources);
  });
  one(with, request(1, "initialize", {{"capabilities", json::object()}}));
  published = open(with, scene);
  EXPECT_TRUE(published["params"]["diagnostics"].empty()) << published.dump();
  std::filesystem::remove_all(folder);
}

TEST(LanguageServer, ShutsDownAndExits) {
  Server server = initialized();
  EXPECT_TRUE(one(server, request(2, "shutdown"))["result"].is_null());
  EXPECT_FALSE(server.exited());
  EXPECT_TRUE(server.receive(notification("exit", json::object()).dump()).empty());
  EXPECT_TRUE(server.exited());
  EXPECT_EQ(server.exit_code(), 0);
}

TEST(LanguageServer, ConvertsFileUris) {
  EXPECT_EQ(uri_to_path("file:///home/a%20b/x.improv"), "/home/a b/x.improv");
  EXPECT_EQ(path_to_uri("/home/a b/é.improv"), "file:///home/a%20b/%C3%A9.improv");
  EXPECT_EQ(uri_to_path(path_to_uri("/tmp/#1?.improv")), "/tmp/#1?.improv");
}

}  // namespace
}  // namespace improv::lsp
