#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "stap_nn/json_config.hpp"
#include "stap_nn/json_values.hpp"

namespace stap::nn {
namespace {

TEST(JsonValues, IntegersStayExactUpToInt64) {
  // 2^53 + 1 is the first integer a double cannot hold: it must come back exactly.
  EXPECT_EQ(json_int(Json::parse("9007199254740993")), 9007199254740993LL);
  EXPECT_EQ(json_int(Json::parse("9223372036854775807")), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(json_int(Json::parse("-9223372036854775808")), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(Json::parse(Json(9007199254740993LL).dump()), Json(9007199254740993LL));
  EXPECT_EQ(json_int(Json::parse("3.0")), 3);  // an integral double is accepted
}

TEST(JsonValues, IntegersRefuseWhatNlohmannWouldConvert) {
  EXPECT_THROW(json_int(Json::parse("9223372036854775808")), Json::type_error);  // 2^63 does not fit
  EXPECT_THROW(json_int(Json::parse("2.5")), Json::type_error);
  EXPECT_THROW(json_int(Json::parse("true")), Json::type_error);
  EXPECT_THROW(json_int(Json::parse("\"3\"")), Json::type_error);
  EXPECT_THROW(json_int(Json::parse("null")), Json::type_error);
  EXPECT_THROW(json_int(Json::parse("1e300")), Json::type_error);
}

TEST(JsonValues, NonFiniteDoublesAreWrittenAsNullAndReadAsNan) {
  Json j = Json::object();
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(j.dump(), R"({"nan":null,"inf":null})");
  const Json back = Json::parse(j.dump());
  EXPECT_TRUE(std::isnan(json_double(back.at("nan"))));
  EXPECT_EQ(json_double(Json::parse("7")), 7.0);
  EXPECT_THROW(json_double(Json::parse("\"1.5\"")), Json::type_error);
  EXPECT_THROW(json_double(Json::parse("false")), Json::type_error);
}

TEST(JsonValues, DoublesRoundTripBitForBit) {
  for (double d : {0.1, 1.0 / 3.0, 3.141592653589793, 1e-300, 5e-324, 1.7976931348623157e308, -0.0,
                   static_cast<double>(3e-4f), 123456789.123456789}) {
    const double back = json_double(Json::parse(Json(d).dump()));
    EXPECT_EQ(std::signbit(back), std::signbit(d)) << d;
    EXPECT_EQ(back, d) << Json(d).dump();
  }
  EXPECT_EQ(Json(1.0).dump(), "1.0") << "a double stays a double on the way back";
  EXPECT_TRUE(Json::parse(Json(1.0).dump()).is_number_float());
}

TEST(JsonValues, ObjectsKeepTheirOrder) {
  const std::string text = R"({"zeta":1,"alpha":[1,2],"mid":{"b":true,"a":null}})";
  EXPECT_EQ(Json::parse(text).dump(), text);
}

TEST(JsonValues, ArrayAndObjectChecks) {
  EXPECT_NO_THROW(json_array(Json::parse("[]")));
  EXPECT_THROW(json_array(Json::parse("{}")), Json::type_error);
  EXPECT_NO_THROW(json_object(Json::parse("{}")));
  EXPECT_THROW(json_object(Json::parse("[1]")), Json::type_error);
}

TEST(JsonValues, MalformedTextIsAParseErrorWithItsPosition) {
  for (const char* bad : {"", "{", "[1,]", "{\"a\":1,}", "{\"a\" 1}", "01", "1.", "-", "\"abc", "tru", "[1] 2",
                          "\"\\x\"", "nan", "{1:2}", "\"a\nb\""}) {
    // A named result: GCC reports an ignored [[nodiscard]] value even through a cast to void.
    EXPECT_THROW(const Json parsed = Json::parse(bad), Json::parse_error) << bad;
  }
  try {
    const Json parsed = Json::parse("[1, 2,, 3]");
    FAIL();
  } catch (const Json::parse_error& e) {
    EXPECT_EQ(e.byte, 7u);
  }
}

struct Inner {
  int count = 3;
  std::vector<double> weights = {0.5, 0.25};
  template <class Archive>
  void serialize(Archive& a) {
    a.field("count", count, "a count");
    a.field("weights", weights, "some weights");
  }
};

struct Outer {
  double rate = 3e-4;
  bool enabled = true;
  std::string name = "pick";
  std::int64_t steps = 9007199254740993LL;
  std::array<float, 2> range = {-5.0f, 2.0f};
  Inner inner;
  template <class Archive>
  void serialize(Archive& a) {
    a.field("rate", rate, "a rate", config::Range{0.0, 1.0});
    a.field("enabled", enabled, "a flag");
    a.field("name", name, "a name", config::Choices{"pick", "place"});
    a.field("steps", steps, "steps");
    a.field("range", range, "a range");
    a.field("inner", inner, "nested");
  }
};

TEST(JsonConfig, EveryFieldInOrderThroughTheSerializeVisitor) {
  const Json j = config_to_json(Outer{});
  EXPECT_EQ(j.dump(), R"({"rate":0.0003,"enabled":true,"name":"pick","steps":9007199254740993,"range":[-5.0,2.0],)"
                      R"("inner":{"count":3,"weights":[0.5,0.25]}})");
  EXPECT_TRUE(j.at("steps").is_number_integer());
  EXPECT_TRUE(j.at("rate").is_number_float());
}

}  // namespace
}  // namespace stap::nn
