#include <kolsky/io/summary.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using kolsky::io::Summary;

TEST(Summary, NestsDottedKeysInInsertionOrder)
{
  Summary s;
  s.set("run.scene", "bar_wave");
  s.set("peak_stress_Pa", 29.5e6);
  s.set("run.steps", std::size_t(42));
  s.set("gauge.A.ok", true);
  s.set("window_s", std::vector<double>{50e-6, 106e-6});
  s.set("bad", std::nan(""));
  EXPECT_EQ(s.to_json(), "{\n"
                         "  \"run\": {\n"
                         "    \"scene\": \"bar_wave\",\n"
                         "    \"steps\": 42\n"
                         "  },\n"
                         "  \"peak_stress_Pa\": 29500000,\n"
                         "  \"gauge\": {\n"
                         "    \"A\": {\n"
                         "      \"ok\": true\n"
                         "    }\n"
                         "  },\n"
                         "  \"window_s\": [5e-05, 0.000106],\n"
                         "  \"bad\": null\n"
                         "}\n");
  EXPECT_DOUBLE_EQ(s.number("run.steps"), 42.0);
  EXPECT_THROW(s.number("missing"), std::out_of_range);
  s.set("peak_stress_Pa.x", 1.0);
  EXPECT_THROW(s.to_json(), std::logic_error);
}

TEST(Summary, EscapesStringsAndWritesAtomically)
{
  Summary s;
  s.set("reason", "NaN in \"x\"\n");
  const auto path = (std::filesystem::temp_directory_path() / "kolsky_summary_test.json").string();
  s.write(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "{\n  \"reason\": \"NaN in \\\"x\\\"\\n\"\n}\n");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}
