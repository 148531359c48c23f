// Bar records of potentials/SHPB-bars.txt (no LAMMPS).
#include "shpb_bar_properties.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace PeriShpb;

TEST(BarProperties, PaperSteelBar)
{
  const BarProperties b =
      parse_bar_properties({"steel-19mm", "length", "1.2", "diameter", "0.019", "density", "7850",
                            "youngs", "190e9", "poisson", "0.3"});
  EXPECT_EQ(b.name, "steel-19mm");
  EXPECT_DOUBLE_EQ(b.length, 1.2);
  EXPECT_NEAR(b.area(), 2.8353e-4, 1e-8);
  EXPECT_NEAR(b.wave_speed(), std::sqrt(190e9 / 7850.0), 1e-9);
}

TEST(BarProperties, OverridesAndErrors)
{
  BarProperties b = parse_bar_properties(
      {"x", "length", "1", "diameter", "0.02", "density", "8000", "youngs", "200e9"});
  EXPECT_TRUE(set_bar_property(b, "length", 2.0));
  EXPECT_FALSE(set_bar_property(b, "colour", 1.0));
  EXPECT_DOUBLE_EQ(b.length, 2.0);
  EXPECT_THROW(parse_bar_properties({"x", "length", "1"}), std::invalid_argument);    // no E
  EXPECT_THROW(parse_bar_properties({"x", "length"}), std::invalid_argument);
  EXPECT_THROW(parse_bar_properties({"x", "youngs", "big"}), std::invalid_argument);
  EXPECT_THROW(parse_bar_properties({"x", "weight", "3"}), std::invalid_argument);
  b.youngs = -1.0;
  EXPECT_THROW(b.validate(), std::invalid_argument);
}
