#include "core/strings.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace posebench::core {
namespace {

TEST(StrSplit, KeepsEmptyPieces) {
  EXPECT_EQ(StrSplit("a::b:", ':'), (std::vector<std::string>{"a", "", "b", ""}));
}

TEST(ShellQuote, WrapsInSingleQuotesAndEscapesThem) {
  EXPECT_EQ(ShellQuote("plain"), "'plain'");
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(ShellQuote("it's"), "'it'\\''s'");
}

TEST(ShellQuote, SurvivesTheShellUnchanged) {
  const std::string text = "a b $HOME `x` \"q\" it's \\ *";
  FILE* pipe = popen(StrCat("printf %s ", ShellQuote(text)).c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string echoed;
  char buffer[256];
  while (fgets(buffer, sizeof buffer, pipe) != nullptr) echoed += buffer;
  EXPECT_EQ(pclose(pipe), 0);
  EXPECT_EQ(echoed, text);
}

}  // namespace
}  // namespace posebench::core
