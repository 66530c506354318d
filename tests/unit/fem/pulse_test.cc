#include <kolsky/core/input_error.h>
#include <kolsky/fem/pulse.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace kolsky::fem;

namespace
{
  // ∫σ by composite Simpson, to check each pulse's closed-form integral
  double simpson(const Pulse &p, double a, double b, int n = 20000)
  {
    const double h = (b - a) / n;
    double s = p.value(a) + p.value(b);
    for (int i = 1; i < n; ++i)
      s += (i % 2 ? 4.0 : 2.0) * p.value(a + i * h);
    return s * h / 3.0;
  }

  std::string write(const std::string &name, const std::string &text)
  {
    const auto path = std::filesystem::temp_directory_path() / ("kolsky_pulse_" + name + ".csv");
    std::ofstream(path) << text;
    return path.string();
  }

  std::string error_of(const std::string &path)
  {
    try
    {
      read_pulse_table(path);
    }
    catch (const kolsky::core::InputError &e)
    {
      return e.what();
    }
    return "";
  }
} // namespace

TEST(Pulse, ShapesAndExactIntegrals)
{
  const auto hs = make_half_sine(100e6, 100e-6, 5e-6);
  EXPECT_NEAR(hs->value(55e-6), 100e6, 1e-6);
  EXPECT_EQ(hs->value(1e-6), 0.0);
  EXPECT_NEAR(hs->integral(1.0), 2.0 / M_PI * 100e6 * 100e-6, 1e-9);
  EXPECT_DOUBLE_EQ(hs->end_time(), 105e-6);

  const auto tr = make_trapezoid(50e6, 20e-6, 60e-6, 30e-6);
  EXPECT_NEAR(tr->value(10e-6), 25e6, 1e-3);
  EXPECT_NEAR(tr->value(50e-6), 50e6, 1e-3);
  EXPECT_NEAR(tr->integral(1.0), 50e6 * (10e-6 + 60e-6 + 15e-6), 1e-6);

  const auto sm = make_smooth_ramp(80e6, 40e-6, 0.0, 40e-6, 2e-6);
  EXPECT_NEAR(sm->value(42e-6), 80e6, 1e-3); // the sin² pulse peaks mid-way
  EXPECT_NEAR(sm->integral(1.0), 0.5 * 80e6 * 80e-6, 1e-6);

  for (const Pulse *p : {hs.get(), tr.get(), sm.get()})
    for (double t : {13e-6, 47e-6, 71e-6, 90e-6})
      EXPECT_NEAR(p->integral(t), simpson(*p, -1e-6, t), 1e-9 * p->integral(1.0)) << p->describe();
}

TEST(Pulse, CsvTable)
{
  const std::string path =
    write("good", "# a shaped pulse\ntime [s],stress [Pa]\n0,0\n1e-5,1e8\n3e-5, 5e7\n4e-5,0\n");
  const auto p = read_pulse_table(path);
  EXPECT_NEAR(p->value(0.5e-5), 0.5e8, 1e-3);
  EXPECT_NEAR(p->value(2e-5), 0.75e8, 1e-3);
  EXPECT_NEAR(p->integral(1.0), 0.5e8 * 1e-5 + 0.75e8 * 2e-5 + 0.25e8 * 1e-5, 1e-6);
  EXPECT_DOUBLE_EQ(p->end_time(), 4e-5);
}

TEST(Pulse, BadTablesGiveOneLineErrorsWithFileAndLine)
{
  const std::string unsorted = write("unsorted", "t,s\n0,0\n2e-5,1e8\n1e-5,2e8\n");
  std::string e = error_of(unsorted);
  EXPECT_NE(e.find(unsorted + ":4:"), std::string::npos) << e;
  EXPECT_NE(e.find("does not increase"), std::string::npos) << e;

  const std::string missing = write("missing", "0,0\n1e-5\n");
  e = error_of(missing);
  EXPECT_NE(e.find(missing + ":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("two columns"), std::string::npos) << e;

  const std::string nonnum = write("nonnum", "0,0\n1e-5,abc\n");
  e = error_of(nonnum);
  EXPECT_NE(e.find(nonnum + ":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("'abc' is not a number"), std::string::npos) << e;

  const std::string short_table = write("short", "time,stress\n0,1\n");
  EXPECT_NE(error_of(short_table).find("at least two rows"), std::string::npos);

  EXPECT_NE(error_of("/nonexistent/pulse.csv").find("cannot open"), std::string::npos);
  for (const std::string &msg : {error_of(unsorted), error_of(missing), error_of(nonnum)})
    EXPECT_EQ(msg.find('\n'), std::string::npos);
}
