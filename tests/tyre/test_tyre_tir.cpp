/// @file test_tyre_tir.cpp
/// The `.tir` reader: every public TNO sample file, the motomu default tyres, syntax variants,
/// and broken files whose error messages must name file, line, key and the expectation.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

std::string sharedTyre(const std::string& name) {
  return (fs::path(MOTOMU_SHARED_TYRES_DIR) / name).string();
}
std::string brokenTir(const std::string& name) {
  return (fs::path(MOTOMU_TEST_DATA_DIR) / "tir_broken" / name).string();
}

TEST(TirReader, ReadsEveryPublicSampleFile) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(MOTOMU_SHARED_TYRES_DIR)) {
    if (entry.path().extension() != ".tir") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    const TirFile tir = readTirFile(entry.path().string());
    EXPECT_TRUE(tir.has("FNOMIN"));
    EXPECT_TRUE(tir.has("PCX1"));
    EXPECT_EQ(tir.sections.at("PCX1"), "LONGITUDINAL_COEFFICIENTS");
    EXPECT_EQ(tir.strings.at("UNITS.FORCE"), "newton");
    const MfTyre t = MfTyre::fromTir(tir);
    EXPECT_GT(t.pcx1, 1.0);
    EXPECT_GT(t.pdx1, 0.5);
    EXPECT_GT(t.pkx1, 10.0);
    EXPECT_EQ(t.lmux, 1.0);
    EXPECT_EQ(t.source, entry.path().string());
  }
  EXPECT_EQ(files, 6);
}

TEST(TirReader, VersionsAndValuesOfThePublicFiles) {
  const MfTyre m52 = MfTyre::fromFile(sharedTyre("MagicFormula52_Parameters.tir"));
  EXPECT_EQ(m52.version, MfVersion::kMf52);  // FITTYP = 6
  EXPECT_DOUBLE_EQ(m52.fnomin, 9416.6);
  EXPECT_DOUBLE_EQ(m52.unloaded_radius, 0.4);
  EXPECT_DOUBLE_EQ(m52.phx1, 8.731e-5);  // exponent notation
  EXPECT_DOUBLE_EQ(m52.pdx3, -8.768);
  EXPECT_EQ(m52.nompres, 0.0);  // no pressure terms in MF 5.2
  EXPECT_EQ(m52.ppx1, 0.0);
  EXPECT_DOUBLE_EQ(m52.longvl, 15.0);

  const MfTyre m61 = MfTyre::fromFile(sharedTyre("MagicFormula61_Parameters.tir"));  // tabs
  EXPECT_EQ(m61.version, MfVersion::kMf61);
  EXPECT_DOUBLE_EQ(m61.fnomin, 6752);
  EXPECT_DOUBLE_EQ(m61.nompres, 260000);
  EXPECT_DOUBLE_EQ(m61.inflpres, 260000);
  EXPECT_DOUBLE_EQ(m61.ppx4, 0.5164408);
  EXPECT_DOUBLE_EQ(m61.pkx2, -27.08501);

  const MfTyre m62 = MfTyre::fromFile(sharedTyre("TNO_car205_60R15_MF62.tir"));
  EXPECT_EQ(m62.version, MfVersion::kMf62);
  EXPECT_DOUBLE_EQ(m62.pvx1, 1.5973e-5);
  EXPECT_DOUBLE_EQ(m62.pkx3, -0.4119);

  const TirFile tvd3 = readTirFile(sharedTyre("reference_tire_tvd3.tir"));
  EXPECT_EQ(tvd3.strings.at("TYRESIDE"), "LEFT");
  EXPECT_EQ(tvd3.lineOf("FNOMIN"), 46);
  EXPECT_EQ(tvd3.lineOf("PCX1"), 157);
  EXPECT_FALSE(tvd3.has("MC_CONTOUR_A"));  // commented out with '!'

  // MASS is a unit name in [UNITS] and the tyre mass in [INERTIA]: separate namespaces.
  const TirFile m61tir = readTirFile(sharedTyre("MagicFormula61_Parameters.tir"));
  EXPECT_EQ(m61tir.strings.at("UNITS.MASS"), "kg");
  EXPECT_DOUBLE_EQ(m61tir.numbers.at("MASS"), 10.0);
  EXPECT_EQ(m61tir.strings.at("FILE_TYPE"), "tir");

  const TirFile shape = readTirFile(sharedTyre("MagicFormula52_Parameters.tir"));
  ASSERT_EQ(shape.tables.count("SHAPE"), 1u);
  ASSERT_EQ(shape.tables.at("SHAPE").size(), 4u);
  EXPECT_DOUBLE_EQ(shape.tables.at("SHAPE")[3][0], 0.9);
}

TEST(TirReader, DefaultMotorcycleTyres) {
  const std::string dir = std::string(MOTOMU_DATA_DIR) + "/data/tyres/";
  const MfTyre f = MfTyre::fromFile(dir + "front_120_70_ZR17.tir");
  const MfTyre r = MfTyre::fromFile(dir + "rear_180_55_ZR17.tir");
  for (const MfTyre* t : {&f, &r}) {
    EXPECT_EQ(t->version, MfVersion::kMf61);
    EXPECT_DOUBLE_EQ(t->pcx1, 1.6064);
    EXPECT_DOUBLE_EQ(t->pex1, 0.0263);
    EXPECT_DOUBLE_EQ(t->pex2, 0.27056);
    EXPECT_DOUBLE_EQ(t->pex3, -0.076882);
    EXPECT_DOUBLE_EQ(t->pex4, 1.1268);
    EXPECT_DOUBLE_EQ(t->pkx1, 25.939);
    EXPECT_DOUBLE_EQ(t->pkx2, -4.2327);
    EXPECT_DOUBLE_EQ(t->pkx3, 0.33686);
    EXPECT_FALSE(t->hasPressureTerms());
    EXPECT_EQ(t->phx1, 0.0);
    EXPECT_EQ(t->pvx1, 0.0);
  }
  EXPECT_DOUBLE_EQ(f.pdx1, 1.3806);
  EXPECT_DOUBLE_EQ(f.pdx2, -0.041429);
  EXPECT_DOUBLE_EQ(r.pdx1, 1.3548);
  EXPECT_DOUBLE_EQ(r.pdx2, -0.060295);
  EXPECT_DOUBLE_EQ(f.unloaded_radius, 0.294);
  EXPECT_DOUBLE_EQ(r.unloaded_radius, 0.299);
  EXPECT_DOUBLE_EQ(f.fnomin, 1100);
  EXPECT_DOUBLE_EQ(r.fnomin, 1600);
}

TEST(TirReader, SyntaxVariants) {
  // Tabs, no spaces around '=', double quotes, '!' and '$' trailing comments, CRLF and LF mixed,
  // lower-case keys, comment-only and blank lines, a comment after a section header.
  const std::string text =
      "[MDI_HEADER]\r\n"
      "FILE_TYPE\t=\t\"tir\"   $ double quotes\r\n"
      "$ comment line\n"
      "! another comment = with an equals sign\n"
      "\n"
      "[MODEL] $ trailing comment\r\n"
      "  fittyp=62!inline bang comment\n"
      "NAME = 'a $ inside quotes'  ! ok\n"
      "[DIMENSION]\n"
      "UNLOADED_RADIUS =3.0E-1\n"
      "[VERTICAL]\n"
      "FNOMIN=+4.5e3\r\n";
  const TirFile tir = parseTirText(text, "variants.tir");
  EXPECT_EQ(tir.strings.at("FILE_TYPE"), "tir");
  EXPECT_EQ(tir.strings.at("NAME"), "a $ inside quotes");
  EXPECT_EQ(tir.numbers.at("FITTYP"), 62);
  EXPECT_EQ(tir.lineOf("FITTYP"), 7);
  EXPECT_EQ(tir.sections.at("FITTYP"), "MODEL");
  EXPECT_DOUBLE_EQ(tir.numbers.at("UNLOADED_RADIUS"), 0.3);
  EXPECT_DOUBLE_EQ(tir.numbers.at("FNOMIN"), 4500);
  const MfTyre t = MfTyre::fromTir(tir);
  EXPECT_EQ(t.version, MfVersion::kMf62);
  // Missing coefficients are 0, scaling factors 1, no NOMPRES needed without PPX terms.
  EXPECT_EQ(t.pcx1, 0.0);
  EXPECT_EQ(t.pkx3, 0.0);
  EXPECT_EQ(t.lfzo, 1.0);
  EXPECT_EQ(t.lkx, 1.0);
  EXPECT_EQ(t.nompres, 0.0);
  EXPECT_EQ(pressureIncrement(t, 250000), 0.0);
}

TEST(TirReader, MoreSyntaxEdgeCases) {
  // UTF-8 byte-order mark, whitespace-only lines, a tab before '=', number forms .5, 1., 1E+03,
  // -.25e-1, '$' and '!' directly after a number, '!' and '=' inside a quoted string, a last
  // line without a newline, CR-LF after a comment.
  const std::string text =
      "\xEF\xBB\xBF[MDI_HEADER]\r\n"
      "   \t \r\n"
      "FILE_TYPE\t= 'tir' \t\r\n"
      "$ comment with CR-LF\r\n"
      "[MODEL]\n"
      "FITTYP\t\t=61$no space before the comment\n"
      "TYRESIDE = 'a ! b = c'\n"
      "[DIMENSION]\n"
      "UNLOADED_RADIUS = .5\n"
      "[VERTICAL]\n"
      "FNOMIN = 1E+03!bang\n"
      "[LONGITUDINAL_COEFFICIENTS]\n"
      "PCX1 = 1.\n"
      "PDX2 = -.25e-1";
  const TirFile tir = parseTirText(text, "edge.tir");
  EXPECT_EQ(tir.strings.at("FILE_TYPE"), "tir");
  EXPECT_EQ(tir.sections.at("FILE_TYPE"), "MDI_HEADER");
  EXPECT_EQ(tir.strings.at("TYRESIDE"), "a ! b = c");
  EXPECT_EQ(tir.numbers.at("FITTYP"), 61);
  EXPECT_EQ(tir.numbers.at("UNLOADED_RADIUS"), 0.5);
  EXPECT_EQ(tir.numbers.at("FNOMIN"), 1000);
  EXPECT_EQ(tir.numbers.at("PCX1"), 1.0);
  EXPECT_EQ(tir.numbers.at("PDX2"), -0.025);
  EXPECT_EQ(tir.lineOf("PDX2"), 14);
  const MfTyre t = MfTyre::fromTir(tir);
  EXPECT_EQ(t.version, MfVersion::kMf61);
  EXPECT_EQ(t.pdx2, -0.025);
  // Hex floats, inf and nan are not .tir numbers; a BOM in the middle is not skipped.
  for (const char* bad : {"0x1p3", "inf", "nan", "1e999", "1,5"}) {
    EXPECT_THROW(parseTirText(std::string("[A]\nK = ") + bad + "\n", "bad.tir"), InputError) << bad;
  }
  EXPECT_THROW(parseTirText("[A]\n\xEF\xBB\xBF[B]\n", "bom.tir"), InputError);
}

TEST(TirReader, FittypCodesAndPac2002) {
  auto version = [](const std::string& model_lines) {
    return MfTyre::fromTir(parseTirText("[MODEL]\n" + model_lines +
                                            "\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n"
                                            "[VERTICAL]\nFNOMIN = 3000\nNOMPRES = 2e5\n",
                                        "v.tir"))
        .version;
  };
  EXPECT_EQ(version("FITTYP = 6"), MfVersion::kMf52);
  EXPECT_EQ(version("FITTYP = 21"), MfVersion::kMf52);
  EXPECT_EQ(version("FITTYP = 61"), MfVersion::kMf61);
  EXPECT_EQ(version("FITTYP = 62"), MfVersion::kMf62);
  EXPECT_EQ(version("PROPERTY_FILE_FORMAT = 'PAC2002'"), MfVersion::kMf52);
  EXPECT_EQ(version("PROPERTY_FILE_FORMAT = 'pac2002'"), MfVersion::kMf52);
  // FITTYP wins over the format name.
  EXPECT_EQ(version("PROPERTY_FILE_FORMAT = 'PAC2002'\nFITTYP = 61"), MfVersion::kMf61);
  // A PAC2002 file keeps no pressure terms even if it lists PPX values.
  const MfTyre pac = MfTyre::fromTir(
      parseTirText("[MODEL]\nPROPERTY_FILE_FORMAT='PAC2002'\n[DIMENSION]\nUNLOADED_RADIUS=0.3\n"
                   "[VERTICAL]\nFNOMIN=3000\n[LONGITUDINAL_COEFFICIENTS]\nPPX1=0.5\nPCX1=1.5\n",
                   "pac.tir"));
  EXPECT_EQ(pac.ppx1, 0.0);
  EXPECT_EQ(pac.pcx1, 1.5);
  EXPECT_EQ(pressureIncrement(pac, 3e5), 0.0);
}

TEST(TirReader, ScalingOverrides) {
  MfTyre t = MfTyre::fromFile(sharedTyre("PacejkaBook_Defaults.tir"));
  t.setScaling("LMUX", 0.7);
  EXPECT_EQ(t.lmux, 0.7);
  t.setScaling("lkx", 1.3);
  EXPECT_EQ(t.lkx, 1.3);
  EXPECT_EQ(t.scaling("LKX"), 1.3);
  for (const char* name : {"LFZO", "LCX", "LEX", "LHX", "LVX"}) {
    t.setScaling(name, 0.9);
    EXPECT_EQ(t.scaling(name), 0.9) << name;
  }
  try {
    t.setScaling("LMUY", 0.5);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LMUY"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("LMUX"), std::string::npos);  // lists the choices
  }
  EXPECT_THROW(t.setScaling("LMUX", std::nan("")), std::invalid_argument);
  EXPECT_THROW(t.setScaling("LFZO", 0.0), std::invalid_argument);
}

struct BrokenCase {
  const char* file;
  int line;          ///< expected line in the message, 0 = no line
  const char* key;   ///< expected key in the message, "" = none
  const char* what;  ///< expected part of the explanation
};

class TirBroken : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(TirBroken, MessageNamesFileLineKeyAndExpectation) {
  const BrokenCase c = GetParam();
  const std::string path = brokenTir(c.file);
  try {
    MfTyre::fromFile(path);
    FAIL() << "no error for " << c.file;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    SCOPED_TRACE(msg);
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(msg.rfind(path, 0), 0u);  // starts with the file name
    EXPECT_EQ(e.line(), c.line);
    if (c.line > 0) {
      EXPECT_NE(msg.find(path + ":" + std::to_string(c.line) + ":"), std::string::npos);
    }
    EXPECT_EQ(e.key(), c.key);
    if (*c.key) {
      EXPECT_NE(msg.find(std::string("key '") + c.key + "'"), std::string::npos);
    }
    EXPECT_NE(msg.find(c.what), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, TirBroken,
    ::testing::Values(
        BrokenCase{"missing_equals.tir", 14, "PDX1",
                   "expected 'KEY = value', got 'PDX1   1.0' (no '=')"},
        BrokenCase{"duplicate_key.tir", 14, "PCX1", "defined twice (first at line 13)"},
        BrokenCase{"bad_number.tir", 14, "PDX1",
                   "expected a number or a quoted string, got '1.0.3'"},
        BrokenCase{"unquoted_word.tir", 14, "PDX1",
                   "expected a number or a quoted string, got 'high'"},
        BrokenCase{"unterminated_string.tir", 2, "FILE_TYPE", "unterminated string"},
        BrokenCase{"bad_fittyp.tir", 7, "FITTYP", "expected 6 or 21 (MF 5.2), 61 (MF 6.1) or 62"},
        BrokenCase{"missing_fittyp.tir", 0, "FITTYP", "PAC2002"},
        BrokenCase{"missing_fnomin.tir", 0, "FNOMIN", "missing: expected FNOMIN > 0"},
        BrokenCase{"string_for_number.tir", 11, "FNOMIN", "expected a number, got a string"},
        BrokenCase{"bad_units.tir", 5, "FORCE", "expected SI unit 'newton', got 'kilonewton'"},
        BrokenCase{"key_before_section.tir", 1, "PCX1", "expected a [SECTION] header"},
        BrokenCase{"bad_table_row.tir", 13, "", "expected 2 numbers in the table row of [SHAPE]"},
        BrokenCase{"negative_radius.tir", 9, "UNLOADED_RADIUS", "expected a value > 0, got -0.3"},
        BrokenCase{"pressure_without_nompres.tir", 0, "NOMPRES", "PPX1-PPX4 are not all 0"},
        BrokenCase{"nonzero_lmuv.tir", 8, "LMUV", "expected 0"},
        BrokenCase{"bad_section.tir", 10, "", "missing ']'"}),
    [](const ::testing::TestParamInfo<BrokenCase>& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(TirReader, DuplicateAcrossSectionsAndMissingFile) {
  try {
    parseTirText("[MODEL]\nFNOMIN = 1\n[VERTICAL]\nFNOMIN = 2\n", "dup.tir");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "dup.tir:4: key 'FNOMIN': defined twice (first at line 2): expected each key once "
              "per file");
  }
  try {
    readTirFile("/nonexistent/x.tir");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/x.tir: cannot open the tyre property file");
  }
}

}  // namespace
}  // namespace motomu
