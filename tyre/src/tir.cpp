/// @file tir.cpp
/// TNO `.tir` property-file reader and the MfTyre coefficients taken from it.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "motomu/core/error.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu {

const char* toString(MfVersion v) {
  switch (v) {
    case MfVersion::kMf52:
      return "MF 5.2";
    case MfVersion::kMf61:
      return "MF 6.1";
    case MfVersion::kMf62:
      return "MF 6.2";
  }
  return "?";
}

int TirFile::lineOf(const std::string& key) const {
  auto it = lines.find(key);
  return it == lines.end() ? 0 : it->second;
}

bool parseDecimalNumber(const std::string& token, double* out) {
  if (token.empty()) return false;
  // strtod accepts hex floats, "inf", "nan": only plain decimal notation is a number here.
  if (token.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

namespace {

std::string trim(const std::string& s) {
  const char* ws = " \t\r\f\v";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool isIdentifier(const std::string& s) {
  if (s.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

bool parseNumber(const std::string& token, double* out) { return parseDecimalNumber(token, out); }

/// True if what follows a value is empty or a `$`/`!` comment.
bool isTrailingComment(const std::string& rest) {
  const std::string t = trim(rest);
  return t.empty() || t[0] == '$' || t[0] == '!';
}

class TirParser {
 public:
  explicit TirParser(std::string name) { tir_.path = std::move(name); }

  TirFile parse(const std::string& text) {
    // A UTF-8 byte-order mark (files saved by Windows editors) is not part of the first line.
    const bool bom = text.compare(0, 3, "\xEF\xBB\xBF") == 0;
    std::istringstream in(bom ? text.substr(3) : text);
    std::string raw;
    int line_no = 0;
    while (std::getline(in, raw)) {
      ++line_no;
      if (!raw.empty() && raw.back() == '\r') raw.pop_back();  // CRLF
      parseLine(trim(raw), line_no);
    }
    return std::move(tir_);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& key, const std::string& what) const {
    throw InputError(tir_.path, line, key, what);
  }

  void parseLine(const std::string& line, int n) {
    if (line.empty() || line[0] == '$' || line[0] == '!') return;
    if (line[0] == '[') return parseSection(line, n);
    if (line[0] == '{') return parseTableHeader(line, n);
    const size_t eq = line.find('=');
    if (eq != std::string::npos) return parseAssignment(line, eq, n);
    if (table_columns_ > 0) return parseTableRow(line, n);
    const std::string first = line.substr(0, line.find_first_of(" \t"));
    if (isIdentifier(first))
      fail(n, upper(first), "expected 'KEY = value', got '" + line + "' (no '=')");
    fail(n, "",
         "expected 'KEY = value', a [SECTION] header or a comment line ($ or !), got '" + line +
             "'");
  }

  void parseSection(const std::string& line, int n) {
    const size_t close = line.find(']');
    if (close == std::string::npos)
      fail(n, "", "expected a section header '[NAME]', got '" + line + "' (missing ']')");
    const std::string name = trim(line.substr(1, close - 1));
    if (!isIdentifier(name))
      fail(n, "", "expected a section name of letters, digits and '_' in '" + line + "'");
    if (!isTrailingComment(line.substr(close + 1)))
      fail(n, "", "expected nothing but a comment after the section header '" + line + "'");
    section_ = upper(name);
    table_columns_ = 0;
  }

  void parseTableHeader(const std::string& line, int n) {
    if (section_.empty())
      fail(n, "", "expected a [SECTION] header before the table '" + line + "'");
    const size_t close = line.find('}');
    if (close == std::string::npos)
      fail(n, "", "expected a table header '{name name ...}', got '" + line + "' (missing '}')");
    std::istringstream names(line.substr(1, close - 1));
    std::string word;
    int count = 0;
    while (names >> word) ++count;
    if (count == 0)
      fail(n, "", "expected at least one column name in the table header '" + line + "'");
    if (!isTrailingComment(line.substr(close + 1)))
      fail(n, "", "expected nothing but a comment after the table header '" + line + "'");
    if (tir_.tables.count(section_))
      fail(n, "", "a second table in section [" + section_ + "]: expected one table per section");
    table_columns_ = count;
    tir_.tables[section_];
  }

  void parseTableRow(const std::string& line, int n) {
    std::string body = line;
    const size_t c = body.find_first_of("$!");
    if (c != std::string::npos) body = body.substr(0, c);
    std::istringstream in(body);
    std::string token;
    std::vector<double> row;
    while (in >> token) {
      double v = 0;
      if (!parseNumber(token, &v))
        fail(n, "", "expected a number in the table of [" + section_ + "], got '" + token + "'");
      row.push_back(v);
    }
    if (static_cast<int>(row.size()) != table_columns_)
      fail(n, "",
           "expected " + std::to_string(table_columns_) + " numbers in the table row of [" +
               section_ + "], got " + std::to_string(row.size()));
    tir_.tables[section_].push_back(std::move(row));
  }

  void parseAssignment(const std::string& line, size_t eq, int n) {
    const std::string raw_key = trim(line.substr(0, eq));
    if (!isIdentifier(raw_key))
      fail(n, raw_key, "expected 'KEY = value' with KEY made of letters, digits and '_'");
    const std::string name = upper(raw_key);
    if (section_.empty()) fail(n, name, "expected a [SECTION] header before the first key");
    table_columns_ = 0;  // a key ends a table
    const std::string key = section_ == "UNITS" ? "UNITS." + name : name;
    if (tir_.has(key))
      fail(n, name,
           "defined twice (first at line " + std::to_string(tir_.lineOf(key)) +
               "): expected each key once per file");
    const std::string value = trim(line.substr(eq + 1));
    if (value.empty() || value[0] == '$' || value[0] == '!')
      fail(n, name, "expected a value (a number or a quoted string) after '='");
    if (value[0] == '\'' || value[0] == '"') {
      const size_t close = value.find(value[0], 1);
      if (close == std::string::npos)
        fail(n, name, std::string("unterminated string: expected a closing ") + value[0]);
      if (!isTrailingComment(value.substr(close + 1)))
        fail(
            n, name,
            "expected nothing but a $ or ! comment after the string " + value.substr(0, close + 1));
      tir_.strings[key] = value.substr(1, close - 1);
    } else {
      const size_t c = value.find_first_of("$!");
      const std::string token = trim(c == std::string::npos ? value : value.substr(0, c));
      double v = 0;
      if (!parseNumber(token, &v))
        fail(n, name, "expected a number or a quoted string, got '" + token + "'");
      tir_.numbers[key] = v;
    }
    tir_.lines[key] = n;
    tir_.sections[key] = section_;
  }

  TirFile tir_;
  std::string section_;
  int table_columns_ = 0;
};

/// Plausible range of a `.tir` number that enters the pure longitudinal force (inclusive).
struct PlausibleRange {
  const char* key;
  double lo, hi;
  const char* what;
};

/// Wide enough for every published car and motorcycle tyre (shipped samples: PCX1 1.36-1.61,
/// PDX1 0.89-1.38, PKX1 16-26), narrow enough that F_x0 stays finite (e.g. 1e308 or 1e-300).
constexpr PlausibleRange kPlausibleRanges[] = {
    {"FNOMIN", 10.0, 1e6, "nominal load, N"},
    {"UNLOADED_RADIUS", 0.05, 5.0, "free radius, m"},
    {"LONGVL", 0.1, 1000.0, "reference speed, m/s"},
    {"NOMPRES", 1e4, 1e7, "nominal pressure, Pa"},
    {"INFLPRES", 1e4, 1e7, "inflation pressure, Pa"},
    {"PCX1", 0.1, 10.0, "shape factor C_x"},
    {"PDX1", 0.0, 10.0, "friction mu_x at F_z0"},
    {"PDX2", -10.0, 10.0, "load dependence of mu_x"},
    {"PDX3", -100.0, 100.0, "camber dependence of mu_x"},
    {"PEX1", -100.0, 100.0, "curvature E_x"},
    {"PEX2", -100.0, 100.0, "load dependence of E_x"},
    {"PEX3", -100.0, 100.0, "load^2 dependence of E_x"},
    {"PEX4", -100.0, 100.0, "slip-sign dependence of E_x"},
    {"PKX1", 0.1, 1000.0, "slip stiffness K_xk/F_z at F_z0"},
    {"PKX2", -1000.0, 1000.0, "load dependence of K_xk/F_z"},
    {"PKX3", -10.0, 10.0, "exponent of the load dependence of K_xk"},
    {"PHX1", -1.0, 1.0, "horizontal shift S_Hx"},
    {"PHX2", -1.0, 1.0, "load dependence of S_Hx"},
    {"PVX1", -1.0, 1.0, "vertical shift S_Vx/F_z"},
    {"PVX2", -1.0, 1.0, "load dependence of S_Vx/F_z"},
    {"PPX1", -10.0, 10.0, "pressure dependence of K_xk"},
    {"PPX2", -10.0, 10.0, "pressure^2 dependence of K_xk"},
    {"PPX3", -10.0, 10.0, "pressure dependence of mu_x"},
    {"PPX4", -10.0, 10.0, "pressure^2 dependence of mu_x"},
    {"LFZO", 0.01, 100.0, "scaling of F_z0"},
    {"LCX", 0.01, 10.0, "scaling of C_x"},
    {"LMUX", 1e-3, 10.0, "scaling of mu_x"},
    {"LEX", 0.0, 100.0, "scaling of E_x"},
    {"LKX", 1e-3, 100.0, "scaling of K_xk"},
    {"LHX", 0.0, 100.0, "scaling of S_Hx"},
    {"LVX", 0.0, 100.0, "scaling of S_Vx"},
};

const PlausibleRange* plausibleRange(const std::string& upper_name) {
  for (const auto& r : kPlausibleRanges) {
    if (upper_name == r.key) return &r;
  }
  return nullptr;
}

std::string rangeText(const PlausibleRange& r) {
  std::ostringstream s;
  s << "expected " << r.what << " in [" << r.lo << ", " << r.hi << "]";
  return s.str();
}

/// Reads MfTyre fields from a TirFile with file/line/key errors.
class TirReader {
 public:
  explicit TirReader(const TirFile& tir) : tir_(tir) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const std::string shown = key.rfind("UNITS.", 0) == 0 ? key.substr(6) : key;
    throw InputError(tir_.path, tir_.lineOf(key), shown, what);
  }

  bool has(const std::string& key) const { return tir_.has(key); }

  /// The number of a present key, not range-checked.
  double raw(const std::string& key) const {
    auto it = tir_.numbers.find(key);
    if (it == tir_.numbers.end()) fail(key, "expected a number, got a string");
    return it->second;
  }

  /// Throws unless `v` is in the plausible range of `key` (keys without one pass).
  double plausible(const std::string& key, double v) const {
    if (const PlausibleRange* r = plausibleRange(key)) {
      if (!(v >= r->lo && v <= r->hi)) {
        std::ostringstream msg;
        msg << rangeText(*r) << ", got " << v;
        fail(key, msg.str());
      }
    }
    return v;
  }

  double number(const std::string& key, double fallback) const {
    if (!tir_.has(key)) return fallback;
    return plausible(key, raw(key));
  }

  double positive(const std::string& key) const {
    if (!tir_.has(key)) fail(key, "missing: expected " + key + " > 0");
    const double v = raw(key);
    if (!(v > 0)) {
      std::ostringstream msg;
      msg << "expected a value > 0, got " << v;
      fail(key, msg.str());
    }
    return plausible(key, v);
  }

  std::string string(const std::string& key) const {
    auto it = tir_.strings.find(key);
    if (it == tir_.strings.end()) {
      if (tir_.has(key)) fail(key, "expected a quoted string, got a number");
      return "";
    }
    return it->second;
  }

  void unit(const std::string& name, std::initializer_list<const char*> accepted) const {
    const std::string key = "UNITS." + name;
    if (!tir_.has(key)) return;
    const std::string v = upper(string(key));
    std::string list;
    for (const char* a : accepted) {
      if (v == upper(a)) return;
      list += (list.empty() ? "'" : ", '") + std::string(a) + "'";
    }
    fail(key, "expected SI unit " + list + ", got '" + string(key) + "'");
  }

 private:
  const TirFile& tir_;
};

}  // namespace

TirFile parseTirText(const std::string& text, const std::string& name) {
  return TirParser(name).parse(text);
}

TirFile readTirFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the tyre property file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return parseTirText(buf.str(), path);
}

MfTyre MfTyre::fromTir(const TirFile& tir) {
  const TirReader r(tir);
  MfTyre t;
  t.source = tir.path;

  r.unit("LENGTH", {"meter", "metre"});
  r.unit("FORCE", {"newton"});
  r.unit("ANGLE", {"radian", "radians"});
  r.unit("MASS", {"kg", "kilogram"});
  r.unit("TIME", {"second"});

  if (r.has("FITTYP")) {
    const double f = r.number("FITTYP", 0);
    if (f == 6 || f == 21) {
      t.version = MfVersion::kMf52;
    } else if (f == 61) {
      t.version = MfVersion::kMf61;
    } else if (f == 62) {
      t.version = MfVersion::kMf62;
    } else {
      std::ostringstream s;
      s << "expected 6 or 21 (MF 5.2), 61 (MF 6.1) or 62 (MF 6.2), got " << f;
      r.fail("FITTYP", s.str());
    }
  } else if (upper(r.string("PROPERTY_FILE_FORMAT")) == "PAC2002") {
    t.version = MfVersion::kMf52;  // PAC2002 = MF-Tyre 5.2
  } else {
    r.fail("FITTYP",
           "missing: expected FITTYP (6 or 21 = MF 5.2, 61, 62) or PROPERTY_FILE_FORMAT = "
           "'PAC2002'");
  }

  t.unloaded_radius = r.positive("UNLOADED_RADIUS");
  t.fnomin = r.positive("FNOMIN");
  t.longvl = r.number("LONGVL", 16.7);

  t.pcx1 = r.number("PCX1", 0);
  t.pdx1 = r.number("PDX1", 0);
  t.pdx2 = r.number("PDX2", 0);
  t.pdx3 = r.number("PDX3", 0);
  t.pex1 = r.number("PEX1", 0);
  t.pex2 = r.number("PEX2", 0);
  t.pex3 = r.number("PEX3", 0);
  t.pex4 = r.number("PEX4", 0);
  t.pkx1 = r.number("PKX1", 0);
  t.pkx2 = r.number("PKX2", 0);
  t.pkx3 = r.number("PKX3", 0);
  t.phx1 = r.number("PHX1", 0);
  t.phx2 = r.number("PHX2", 0);
  t.pvx1 = r.number("PVX1", 0);
  t.pvx2 = r.number("PVX2", 0);

  t.lfzo = r.number("LFZO", 1);
  if (!(t.lfzo > 0)) r.fail("LFZO", "expected a scale factor > 0 (F'_z0 = LFZO FNOMIN)");
  t.lcx = r.number("LCX", 1);
  t.lmux = r.number("LMUX", 1);
  t.lex = r.number("LEX", 1);
  t.lkx = r.number("LKX", 1);
  t.lhx = r.number("LHX", 1);
  t.lvx = r.number("LVX", 1);
  if (r.number("LMUV", 0) != 0)
    r.fail("LMUV", "expected 0: speed-dependent friction decay (LMUV) is not modelled");

  if (t.version == MfVersion::kMf52) {
    // MF 5.2 has no pressure terms; a stray PPX or NOMPRES does not enter (4.E13), (4.E15).
    t.nompres = 0;
    t.inflpres = r.number("INFLPRES", 0);
  } else {
    t.ppx1 = r.number("PPX1", 0);
    t.ppx2 = r.number("PPX2", 0);
    t.ppx3 = r.number("PPX3", 0);
    t.ppx4 = r.number("PPX4", 0);
    if (r.has("NOMPRES")) {
      t.nompres = r.positive("NOMPRES");
    } else if (t.hasPressureTerms()) {
      r.fail("NOMPRES", "missing: expected NOMPRES > 0 because PPX1-PPX4 are not all 0");
    }
    t.inflpres = r.has("INFLPRES") ? r.positive("INFLPRES") : t.nompres;
  }
  const std::string bad = t.firstNonFiniteOutput();
  if (!bad.empty()) {
    throw InputError(tir.path, 0, "", "the Magic Formula is not finite: " + bad);
  }
  return t;
}

namespace {
double* scalingField(MfTyre& t, const std::string& upper_name) {
  if (upper_name == "LFZO") return &t.lfzo;
  if (upper_name == "LCX") return &t.lcx;
  if (upper_name == "LMUX") return &t.lmux;
  if (upper_name == "LEX") return &t.lex;
  if (upper_name == "LKX") return &t.lkx;
  if (upper_name == "LHX") return &t.lhx;
  if (upper_name == "LVX") return &t.lvx;
  return nullptr;
}
}  // namespace

void MfTyre::setScaling(const std::string& name, double value) {
  const std::string u = upper(name);
  double* field = scalingField(*this, u);
  if (!field)
    throw std::invalid_argument("unknown scaling factor '" + name +
                                "': expected one of LFZO, LCX, LMUX, LEX, LKX, LHX, LVX");
  if (!std::isfinite(value))
    throw std::invalid_argument("scaling factor " + u + ": expected a finite value");
  const PlausibleRange& range = *plausibleRange(u);
  if (!(value >= range.lo && value <= range.hi)) {
    std::ostringstream msg;
    msg << "scaling factor " << u << ": " << rangeText(range) << ", got " << value;
    throw std::invalid_argument(msg.str());
  }
  const double old = *field;
  *field = value;
  const std::string bad = firstNonFiniteOutput();
  if (!bad.empty()) {
    *field = old;
    throw std::invalid_argument("scaling factor " + u + " = " + std::to_string(value) +
                                " makes the Magic Formula not finite: " + bad);
  }
}

double MfTyre::scaling(const std::string& name) const {
  MfTyre copy = *this;
  const double* field = scalingField(copy, upper(name));
  if (!field)
    throw std::invalid_argument("unknown scaling factor '" + name +
                                "': expected one of LFZO, LCX, LMUX, LEX, LKX, LHX, LVX");
  return *field;
}

}  // namespace motomu
