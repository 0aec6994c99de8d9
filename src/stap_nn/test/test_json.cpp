#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "stap_nn/json.hpp"

namespace stap::nn {
namespace {

TEST(Json, ParsesEveryKindOfValue) {
  const Json j = Json::parse(R"( {"a": [1, -2, 3.5, 1e3, true, false, null], "b": {"c": "x\"y\\z\n\u00e9\ud83d\ude00"},
                                  "big": 9007199254740993, "neg": -0.0} )");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.at("a").size(), 7u);
  EXPECT_EQ(j.at("a")[0].as_int(), 1);
  EXPECT_EQ(j.at("a")[1].as_int(), -2);
  EXPECT_DOUBLE_EQ(j.at("a")[2].as_double(), 3.5);
  EXPECT_TRUE(j.at("a")[3].type() == Json::Type::kDouble);
  EXPECT_EQ(j.at("a")[3].as_int(), 1000);
  EXPECT_TRUE(j.at("a")[4].as_bool());
  EXPECT_TRUE(j.at("a")[6].is_null());
  EXPECT_EQ(j.at("b").at("c").as_string(), "x\"y\\z\n\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_EQ(j.at("big").as_int(), 9007199254740993LL);  // exact beyond 2^53
  EXPECT_TRUE(std::signbit(j.at("neg").as_double()));
}

TEST(Json, RoundTripsThroughText) {
  Json j = Json::object();
  j["name"] = "critic.0.0.weight";
  j["shape"] = Json::array_of(std::vector<int>{256, 100});
  j["offsets"] = Json::array_of(std::vector<long long>{0, 102400});
  j["pi"] = 3.141592653589793;
  j["tiny"] = 5e-324;
  j["float"] = 0.1f;
  j["one"] = 1.0;
  j["nested"]["deeper"]["list"].push_back(Json::object());
  j["control"] = std::string("tab\there\x01");
  for (int indent : {-1, 2}) {
    const Json back = Json::parse(j.dump(indent));
    EXPECT_EQ(back, j) << j.dump(indent);
    EXPECT_EQ(back.dump(), j.dump());
    // Doubles keep their bits, and stay doubles.
    EXPECT_EQ(back.at("pi").as_double(), 3.141592653589793);
    EXPECT_EQ(back.at("float").as_double(), static_cast<double>(0.1f));
    EXPECT_EQ(back.at("one").type(), Json::Type::kDouble);
    EXPECT_EQ(back.at("tiny").as_double(), 5e-324);
  }
  // Insertion order is kept.
  EXPECT_EQ(j.as_object().front().first, "name");
  EXPECT_EQ(j.dump().substr(0, 9), "{\"name\":\"");
}

TEST(Json, NonFiniteNumbersBecomeNull) {
  Json j = Json::object();
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(j.dump(), "{\"nan\":null}");
  EXPECT_TRUE(std::isnan(Json::parse(j.dump()).at("nan").as_double()));
}

TEST(Json, RejectsMalformedTextWithAPosition) {
  for (const char* bad : {"", "{", "[1,]", "{\"a\":1,}", "{\"a\" 1}", "01", "1.", "-", "\"abc", "tru", "[1] 2",
                          "{\"a\":1,\"a\":2}", "\"\\x\"", "\"\\ud800\"", "nan", "{1:2}", "\"a\nb\""}) {
    EXPECT_THROW(Json::parse(bad), JsonError) << bad;
  }
  try {
    Json::parse("[1, 2, x]");
    FAIL();
  } catch (const JsonError& e) {
    EXPECT_NE(std::string(e.what()).find("byte 7"), std::string::npos) << e.what();
  }
}

TEST(Json, TypedAccessNamesTheTypes) {
  const Json j = Json::parse(R"({"s": "x", "d": 1.5})");
  EXPECT_THROW(j.at("s").as_int(), JsonError);
  EXPECT_THROW(j.at("d").as_int(), JsonError);
  EXPECT_THROW(j.at("missing"), JsonError);
  try {
    j.at("s").as_double();
    FAIL();
  } catch (const JsonError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a number, got a string"), std::string::npos);
  }
  EXPECT_EQ(j.find("nope"), nullptr);
  EXPECT_THROW(Json(static_cast<unsigned long long>(-1)), JsonError);
}

}  // namespace
}  // namespace stap::nn
