// The programs' option helpers (tools/cli.hpp): lists and pairs of numbers, and errors that name the
// option and repeat the text given.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"

using namespace trav_costmap;

namespace {

template <class F>
std::string message(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(CliNumberList, CommaSeparatedNumbers) {
  EXPECT_EQ(cli::parseNumberList("0.5,0.8,1", "climb-speeds"), (std::vector<double>{0.5, 0.8, 1.0}));
  EXPECT_EQ(cli::parseNumberList("10", "climb-slopes"), (std::vector<double>{10.0}));
  EXPECT_EQ(cli::parseNumberList("-1e1,2.5", "x"), (std::vector<double>{-10.0, 2.5}));
}

TEST(CliNumberList, BadTextNamesTheOption) {
  for (const std::string bad : {"", ",", "0.5,", ",1", "1,,2", "0.5,fast", "1x", "1 2", "1;2", "nan", "inf,1"})
    EXPECT_EQ(message([&] { cli::parseNumberList(bad, "climb-speeds"); }),
              "--climb-speeds needs comma-separated numbers, got '" + bad + "'")
        << bad;
}

TEST(CliPair, TwoNumbers) {
  EXPECT_EQ(cli::parsePair("0.5,7", "view-distance", "metres"), std::make_pair(0.5, 7.0));
  EXPECT_EQ(cli::parsePair("1,30", "hdif-band", "Hz"), std::make_pair(1.0, 30.0));
}

TEST(CliPair, BadTextNamesTheOptionAndUnit) {
  for (const std::string bad : {"", "1", "1,", ",2", "a,b", "1,2,3", "1x,2", "1,2x"})
    EXPECT_EQ(message([&] { cli::parsePair(bad, "hdif-band", "Hz"); }), "--hdif-band: '" + bad + "' is not MIN,MAX in Hz")
        << bad;
}
