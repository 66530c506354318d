#include <kolsky/core/input_error.h>
#include <kolsky/core/parameters.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace kolsky::core;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using dealii::Patterns::Selection;

namespace
{
  void declare(ParameterSet &prm)
  {
    prm.declare("Scene", "a", Selection("a|b"), "");
    auto specimen = prm.subsection("Specimen");
    prm.declare("Minimum radius", "0.08e-3", Double(0), "m");
    prm.declare("Maximum radius", "0.133e-3", Double(0), "m");
    prm.declare("Seed", "1", Integer(0), "");
    prm.declare("Pulse table", "", dealii::Patterns::Anything(), "");
  }

  std::string error_of(const std::string &text)
  {
    try
      {
        const auto file = ParameterFile::from_text(text, "case.prm");
        ParameterSet prm("scene 'a'");
        declare(prm);
        prm.parse(file);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(ParameterFile, RecordsStatementsWithLines)
{
  const auto file = ParameterFile::from_text("# comment\nset Scene = b\nsubsection Specimen\n  set Seed = 7 # c\nend\n",
                                             "x.prm");
  ASSERT_EQ(file.statements().size(), 2u);
  EXPECT_EQ(file.statements()[1].line, 4u);
  EXPECT_EQ(file.statements()[1].value, "7");
  EXPECT_EQ(file.statements()[1].subsections, std::vector<std::string>{"Specimen"});
  EXPECT_EQ(file.top_level_value("Scene"), "b");
}

TEST(ParameterFile, ContinuationLinesJoin)
{
  const auto file = ParameterFile::from_text("set Scene = \\\n  b\n", "x.prm");
  ASSERT_EQ(file.statements().size(), 1u);
  EXPECT_EQ(file.statements()[0].value, "b");
}

TEST(ParameterFile, StructureErrorsNameTheLine)
{
  EXPECT_EQ(error_of("subsection Specimen\nset Seed = 2\n"),
            "case.prm:1: subsection 'Specimen' is never closed: add 'end' after its entries");
  EXPECT_EQ(error_of("end\n"),
            "case.prm:1: 'end' without an open subsection: remove it or add the 'subsection' it closes");
  EXPECT_EQ(error_of("\nfoo bar\n"),
            "case.prm:2: cannot read 'foo bar': expected 'set ENTRY = VALUE', 'subsection NAME' or 'end'");
  EXPECT_EQ(error_of("set Scene\n"), "case.prm:1: 'set Scene': expected 'set ENTRY = VALUE'");
}

TEST(ParameterSet, UnknownEntryAndSubsectionAreErrorsWithSuggestions)
{
  EXPECT_EQ(error_of("subsection Specimen\n  set Minimum radus = 1\nend\n"),
            "case.prm:2: 'Minimum radus' is not an entry of subsection 'Specimen' in scene 'a'; did you mean "
            "'Minimum radius'?");
  EXPECT_EQ(error_of("subsection Specimn\n  set Seed = 1\nend\n"),
            "case.prm:2: there is no subsection 'Specimn' in scene 'a'; did you mean 'Specimen'? "
            "(`kolsky --print-params` lists them)");
}

TEST(ParameterSet, PatternMismatchNamesEntryValueAndExpectation)
{
  const std::string e = error_of("subsection Specimen\n  set Minimum radius = -1\nend\n");
  EXPECT_EQ(e.rfind("case.prm:2: Specimen/Minimum radius = '-1': expected ", 0), 0u) << e;
  EXPECT_NE(e.find("floating point"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_EQ(error_of("set Scene = c\n").rfind("case.prm:1: Scene = 'c': expected ", 0), 0u);
}

TEST(ParameterSet, DuplicateEntryIsAnError)
{
  EXPECT_EQ(error_of("set Scene = a\nset Scene = b\n"),
            "case.prm:2: Scene is set a second time (first at line 1): keep one of them");
}

TEST(ParameterSet, CrossFieldFailureNamesLineAndValue)
{
  const auto file = ParameterFile::from_text(
    "subsection Specimen\n set Minimum radius = 2e-4\n set Maximum radius = 1e-4\nend\n", "r.prm");
  ParameterSet prm("scene 'a'");
  declare(prm);
  prm.parse(file);
  auto s = prm.subsection("Specimen");
  EXPECT_DOUBLE_EQ(prm.get_double("Maximum radius"), 1e-4);
  try
    {
      prm.require(prm.get_double("Maximum radius") >= prm.get_double("Minimum radius"), "Maximum radius",
                  "expected at least Minimum radius (2e-4 m)");
      FAIL() << "no error";
    }
  catch (const InputError &e)
    {
      EXPECT_STREQ(e.what(), "r.prm:3: Specimen/Maximum radius = '1e-4': expected at least Minimum radius (2e-4 m)");
    }
  // An entry left at its default says so.
  EXPECT_EQ(prm.location("Seed"), "r.prm (Specimen/Seed left at its default)");
}

TEST(ParameterSet, OverridesReplaceFileValuesAndAreChecked)
{
  auto file = ParameterFile::from_text("subsection Specimen\n set Seed = 3\nend\n", "o.prm");
  file.add_override("Specimen/Seed=9");
  ParameterSet prm("scene 'a'");
  declare(prm);
  prm.parse(file);
  {
    auto s = prm.subsection("Specimen");
    EXPECT_EQ(prm.get_integer("Seed"), 9);
    EXPECT_EQ(prm.location("Seed"), "command line (--set Specimen/Seed)");
  }
  auto bad = ParameterFile::from_text("", "o.prm");
  bad.add_override("Specimen/Seed=x");
  ParameterSet prm2("scene 'a'");
  declare(prm2);
  try
    {
      prm2.parse(bad);
      FAIL() << "no error";
    }
  catch (const InputError &e)
    {
      EXPECT_EQ(std::string(e.what()).rfind("command line: --set Specimen/Seed: Specimen/Seed = 'x': expected ", 0), 0u)
        << e.what();
    }
}

TEST(ParameterSet, InputFilesResolveAgainstTheParameterFileFolder)
{
  const auto dir = std::filesystem::temp_directory_path() / "kolsky_param_test";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "pulse.csv") << "0,0\n";
    std::ofstream(dir / "p.prm") << "subsection Specimen\n set Pulse table = pulse.csv\nend\n";
  }
  const auto file = ParameterFile::read((dir / "p.prm").string());
  ParameterSet prm("scene 'a'");
  declare(prm);
  prm.parse(file);
  auto s = prm.subsection("Specimen");
  EXPECT_EQ(std::filesystem::path(prm.get_input_file("Pulse table")), dir / "pulse.csv");
  std::filesystem::remove(dir / "pulse.csv");
  try
    {
      prm.get_input_file("Pulse table");
      FAIL() << "no error";
    }
  catch (const InputError &e)
    {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind((dir / "p.prm").string() + ":2: Specimen/Pulse table = 'pulse.csv': no such file", 0), 0u) << m;
    }
}

TEST(ParameterFile, UnreadableFileIsAnInputError)
{
  EXPECT_THROW(ParameterFile::read("/nonexistent/x.prm"), InputError);
}

TEST(ParameterSet, PrintedDeclarationsParseBack)
{
  ParameterSet prm("scene 'a'");
  declare(prm);
  std::ostringstream out;
  prm.print_declarations(out);
  const auto file = ParameterFile::from_text(out.str(), "printed.prm");
  ParameterSet again("scene 'a'");
  declare(again);
  EXPECT_NO_THROW(again.parse(file)) << out.str();
  EXPECT_EQ(file.statements().size(), 5u) << out.str();
}
