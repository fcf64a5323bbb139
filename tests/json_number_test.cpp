// Doubles in JSON (lib/src/io/json_number.hpp): JSON for people writes null for what is not finite;
// JSON tcbench reads back writes "nan" / "inf" / "-inf" and gives every double back, bit for bit
// when finite, through the text a file or a worker message holds.
#include "io/json_number.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace tcbench {
namespace {

using OrderedJson = nlohmann::ordered_json;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(JsonNumberOrNull, FiniteIsANumber) {
  EXPECT_EQ(json_number_or_null(0.1).dump(), "0.1");
  EXPECT_EQ(json_number_or_null(-2.5).dump(), "-2.5");
  EXPECT_EQ(json_number_or_null<OrderedJson>(1e-300).dump(), "1e-300");
}

TEST(JsonNumberOrNull, NonFiniteIsNull) {
  for (const double v : {kInf, -kInf, kNaN, -kNaN}) {
    EXPECT_TRUE(json_number_or_null(v).is_null()) << v;
    EXPECT_TRUE(json_number_or_null<OrderedJson>(v).is_null()) << v;
  }
}

TEST(JsonNumberLossless, FiniteIsANumber) {
  EXPECT_EQ(json_number_lossless(0.1).dump(), "0.1");
  EXPECT_EQ(json_number_lossless<OrderedJson>(-2.5).dump(), "-2.5");
}

TEST(JsonNumberLossless, NonFiniteIsAString) {
  EXPECT_EQ(json_number_lossless(kInf).dump(), R"("inf")");
  EXPECT_EQ(json_number_lossless(-kInf).dump(), R"("-inf")");
  EXPECT_EQ(json_number_lossless(kNaN).dump(), R"("nan")");
  // std::sqrt(-1) is -nan on x86: still "nan", the sign of a NaN means nothing here.
  EXPECT_EQ(json_number_lossless(-kNaN).dump(), R"("nan")");
  EXPECT_EQ(json_number_lossless<OrderedJson>(-kInf).dump(), R"("-inf")");
}

// Through text, as a terminal file (ordered_json written, json read) and a worker message hold it.
TEST(JsonNumberLossless, ReadsBackThroughText) {
  const std::vector<double> values = {0.0,
                                      -0.0,
                                      0.1,
                                      1.0 / 3.0,
                                      -123456.789e-7,
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::lowest(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::denorm_min(),
                                      std::nextafter(1.0, 2.0)};
  for (const double v : values) {
    const auto back =
        json_number_lossless_value(nlohmann::json::parse(json_number_lossless<OrderedJson>(v).dump()));
    ASSERT_TRUE(back.has_value()) << v;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*back), std::bit_cast<std::uint64_t>(v)) << v;
  }
  for (const double v : {kInf, -kInf}) {
    const auto back = json_number_lossless_value(nlohmann::json::parse(json_number_lossless(v).dump()));
    ASSERT_TRUE(back.has_value()) << v;
    EXPECT_EQ(*back, v);
  }
  const auto nan = json_number_lossless_value(nlohmann::json::parse(json_number_lossless(kNaN).dump()));
  ASSERT_TRUE(nan.has_value());
  EXPECT_TRUE(std::isnan(*nan));
}

TEST(JsonNumberLossless, ReadsIntegersAsNumbers) {
  EXPECT_EQ(json_number_lossless_value(nlohmann::json::parse("3")), 3.0);
  EXPECT_EQ(json_number_lossless_value(nlohmann::json::parse("-7")), -7.0);
}

// Only what json_number_lossless writes: a reader reports anything else in its own terms.
TEST(JsonNumberLossless, RefusesOtherValues) {
  for (const char* text : {"null", "true", R"("Inf")", R"("NaN")", R"("infinity")", R"("")", R"(" inf")",
                           "[1]", R"({"v": 1})"}) {
    EXPECT_FALSE(json_number_lossless_value(nlohmann::json::parse(text)).has_value()) << text;
  }
}

}  // namespace
}  // namespace tcbench
