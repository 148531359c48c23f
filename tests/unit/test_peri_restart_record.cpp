// Unit tests of the named restart records (no LAMMPS): fields survive serialisation, a
// reader finds them by name, and older positional records are told apart.
#include "peri_restart_record.h"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

using namespace PeriShpb;

TEST(RestartRecord, RoundTripByName)
{
  RestartRecord rec;
  rec.add("thickness", 5e-3);
  rec.add("gc 1 2", {27.13, 43.80}, {"linear"});
  rec.add("rate", std::vector<double>{}, {"variable", "myrate"});
  const std::string bytes = rec.serialise();
  ASSERT_TRUE(RestartRecord::recognise(bytes.data(), bytes.size()));
  EXPECT_EQ(RestartRecord::length(bytes.data()), bytes.size());
  const RestartRecord back = RestartRecord::parse(bytes.data(), bytes.size());
  EXPECT_DOUBLE_EQ(back.number("thickness"), 5e-3);
  const auto &gc = back.get("gc 1 2");
  ASSERT_EQ(gc.words.size(), 1u);
  EXPECT_EQ(gc.words[0], "linear");
  ASSERT_EQ(gc.numbers.size(), 2u);
  EXPECT_DOUBLE_EQ(gc.numbers[1], 43.80);
  EXPECT_EQ(back.get("rate").words[1], "myrate");
  EXPECT_EQ(back.find("spacing"), nullptr);
  EXPECT_THROW(back.get("spacing"), std::invalid_argument);
  EXPECT_THROW(back.number("gc 1 2"), std::invalid_argument);    // two numbers, not one
}

TEST(RestartRecord, OlderPositionalRecordsAreNotRecognised)
{
  // the old pair record began with the compat flag (int 0 or 1); the old fix record with
  // 'first' as a double (0.0 or 1.0)
  for (int flag : {0, 1}) {
    char buf[8];
    std::memcpy(buf, &flag, sizeof(flag));
    EXPECT_FALSE(RestartRecord::recognise(buf, sizeof(buf)));
  }
  for (double first : {0.0, 1.0}) {
    char buf[8];
    std::memcpy(buf, &first, sizeof(first));
    EXPECT_FALSE(RestartRecord::recognise(buf, sizeof(buf)));
  }
}

TEST(RestartRecord, TruncatedRecordIsRefused)
{
  RestartRecord rec;
  rec.add("gc 1 1", {43.8}, {"constant"});
  const std::string bytes = rec.serialise();
  EXPECT_THROW(RestartRecord::parse(bytes.data(), bytes.size() - 3), std::invalid_argument);
}
