#include "io/gravity_readers.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/sha256.hpp"

namespace perilune::io {
namespace {

namespace fs = std::filesystem;

// The highest degree a reader accepts. Storage is allocated from the header before any
// record is read, so a corrupt header (seen by fuzzing: "degree 28000" in a 50-byte file)
// must not reach the allocator. 3000 covers every published lunar and terrestrial field a
// campaign would fly (GRGM1200A, EGM2008 at 2190) at 72 MB of coefficients.
constexpr int kMaxDegree = 3000;

[[noreturn]] void fail(const fs::path& p, long line, const std::string& what) {
  throw GravityFileError(p.string() + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
}

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

// Parses a Fortran-style real ("1.23E-05", "1.23D-05").
bool parse_real(std::string s, double& out) {
  s = trim(s);
  std::replace(s.begin(), s.end(), 'D', 'E');
  std::replace(s.begin(), s.end(), 'd', 'e');
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, out);
  // from_chars reads "nan" and "inf": no field, header or coefficient may be either.
  return ec == std::errc() && ptr == e && std::isfinite(out);
}

bool parse_int(const std::string& s0, int& out) {
  const std::string s = trim(s0);
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

std::vector<std::string> split_fields(const std::string& line, bool commas) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    const bool sep = std::isspace(static_cast<unsigned char>(ch)) || (commas && ch == ',');
    if (sep) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

std::ifstream open_or_fail(const fs::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot open gravity model file");
  return in;
}

// Checks every (n, m) from 2 (or 1) to the declared degree/order arrived.
void check_complete(const fs::path& path, const std::vector<char>& seen, int degree, int order,
                    long last_line) {
  for (int n = 1; n <= degree; ++n) {
    for (int m = 0; m <= std::min(n, order); ++m) {
      if (n == 1) continue;  // degree 1 is absent from centre-of-mass fields
      if (!seen[models::GravityField::index(n, m)]) {
        fail(path, last_line,
             "truncated or incomplete: coefficient n=" + std::to_string(n) + " m=" +
                 std::to_string(m) + " missing (header declares degree " +
                 std::to_string(degree) + ", order " + std::to_string(order) + ")");
      }
    }
  }
}

// Stores coefficient (n, m), refusing what no gravity field holds: a fully normalized
// coefficient (the only kind read) of a body's field lies far inside [-1, 1] (C00 = 1 is set, not
// read; the Moon's largest, C20, is -9.1e-5), so a magnitude above 1 is a damaged record.
void store(models::GravityField& f, std::vector<char>& seen, const fs::path& path, long ln, int n, int m, double c, double s) {
  if (n > 0 && (std::abs(c) > 1.0 || std::abs(s) > 1.0))
    fail(path, ln, "coefficient n=" + std::to_string(n) + " m=" + std::to_string(m) +
                       " has a magnitude above 1, which no normalized field has (a damaged record?)");
  f.C[models::GravityField::index(n, m)] = c;
  f.S[models::GravityField::index(n, m)] = m == 0 ? 0.0 : s;
  seen[models::GravityField::index(n, m)] = 1;
}

void finish(models::GravityField& f, const fs::path& path) {
  f.source = path.string();
  f.sha256 = sha256_file_hex(path);
  if (f.name.empty()) f.name = path.stem().string();
}

}  // namespace

models::GravityField read_gmat_cof(const fs::path& path) {
  std::ifstream in = open_or_fail(path);
  models::GravityField f;
  std::vector<char> seen;
  std::string line;
  long ln = 0;
  bool header = false, ended = false;
  long comment_lines = 0;  // "COMMENT n": the next n lines are free text (GMAT's format)
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (comment_lines > 0) {
      --comment_lines;
      continue;
    }
    if (line.rfind("COMMENT", 0) == 0) {
      int n = 0;
      if (parse_int(trim(line.substr(7)), n) && n > 0 && n < 100000) comment_lines = n;
      continue;
    }
    if (line.rfind("CC", 0) == 0 || trim(line).empty()) continue;
    if (line.rfind("END", 0) == 0) {
      ended = true;
      break;
    }
    if (line.rfind("POTFIELD", 0) == 0) {
      int deg = 0, ord = 0;
      if (line.size() < 14 || !parse_int(line.substr(8, 3), deg) ||
          !parse_int(line.substr(11, 3), ord)) {
        fail(path, ln, "malformed POTFIELD header: expected degree in columns 9-11, order in 12-14");
      }
      const auto fields = split_fields(line.substr(14), false);
      double gm = 0, radius = 0, norm = 0;
      if (fields.size() < 4 || !parse_real(fields[1], gm) || !parse_real(fields[2], radius) ||
          !parse_real(fields[3], norm)) {
        fail(path, ln, "malformed POTFIELD header: expected '<type> <GM m^3/s^2> <radius m> <normalized flag>'");
      }
      if (gm <= 0 || radius <= 0 || deg < 2 || ord < 0 || ord > deg) {
        fail(path, ln, "POTFIELD header has impossible values (GM, radius > 0; 2 <= degree; 0 <= order <= degree)");
      }
      if (norm != 1.0) fail(path, ln, "only fully normalized .cof files are supported (flag must be 1)");
      f.mu_km3s2 = gm * 1e-9;
      f.radius_km = radius * 1e-3;
      f.resize(deg);
      f.order = ord;
      seen.assign(f.C.size(), 0);
      header = true;
      continue;
    }
    if (line.rfind("RECOEF", 0) == 0) {
      if (!header) fail(path, ln, "RECOEF before the POTFIELD header");
      int n = 0, m = 0;
      double c = 0, s = 0;
      if (line.size() < 15 || !parse_int(line.substr(6, 5), n) || !parse_int(line.substr(11, 3), m)) {
        fail(path, ln, "malformed RECOEF: degree expected in columns 7-11, order in 12-14");
      }
      if (!parse_real(line.substr(14, 24), c)) fail(path, ln, "malformed or non-finite C coefficient in columns 15-38");
      const std::string s_text = line.size() > 38 ? trim(line.substr(38, 21)) : "";
      if (!s_text.empty() && !parse_real(s_text, s)) fail(path, ln, "malformed or non-finite S coefficient in columns 39-59");
      if (n < 0 || m < 0 || m > n || n > f.degree || m > f.order) {
        fail(path, ln, "RECOEF n=" + std::to_string(n) + " m=" + std::to_string(m) +
                           " outside the declared degree/order");
      }
      store(f, seen, path, ln, n, m, c, s);
      continue;
    }
    fail(path, ln, "unrecognized record '" + line.substr(0, std::min<std::size_t>(line.size(), 10)) +
                       "' (expected COMMENT, POTFIELD, RECOEF or END)");
  }
  if (!header) fail(path, ln, "no POTFIELD header found: not a GMAT .cof gravity file");
  if (!ended) fail(path, ln, "file ends without the END record (truncated?)");
  check_complete(path, seen, f.degree, f.order, ln);
  f.C[0] = 1.0;
  finish(f, path);
  return f;
}

models::GravityField read_shadr(const fs::path& path) {
  std::ifstream in = open_or_fail(path);
  models::GravityField f;
  std::string line;
  long ln = 0;
  bool header = false;
  std::vector<char> seen;
  int order = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const auto fields = split_fields(line, true);
    if (!header) {
      double r_km = 0, gm = 0, sig = 0;
      int deg = 0, ord = 0, norm = 0;
      if (fields.size() < 6 || !parse_real(fields[0], r_km) || !parse_real(fields[1], gm) ||
          !parse_real(fields[2], sig) || !parse_int(fields[3], deg) || !parse_int(fields[4], ord) ||
          !parse_int(fields[5], norm)) {
        fail(path, ln, "malformed SHADR header: expected 'R_ref_km, GM_km3s2, sigma_GM, degree, order, normalization, ...'");
      }
      if (r_km <= 0 || gm <= 0 || deg < 2 || ord < 0 || ord > deg) {
        fail(path, ln, "SHADR header has impossible values (R, GM > 0; 2 <= degree; 0 <= order <= degree)");
      }
      if (deg > kMaxDegree)
        fail(path, ln, "SHADR header declares degree " + std::to_string(deg) + "; at most " + std::to_string(kMaxDegree) + " is supported");
      if (norm != 1) fail(path, ln, "only fully normalized SHADR files (normalization = 1) are supported");
      f.radius_km = r_km;
      f.mu_km3s2 = gm;
      f.resize(deg);
      f.order = order = ord;
      seen.assign(f.C.size(), 0);
      header = true;
      continue;
    }
    int n = 0, m = 0;
    double c = 0, s = 0;
    if (fields.size() < 4 || !parse_int(fields[0], n) || !parse_int(fields[1], m) ||
        !parse_real(fields[2], c) || !parse_real(fields[3], s)) {
      fail(path, ln, "malformed SHADR record (or a non-finite value): expected 'n, m, C, S, sigma_C, sigma_S'");
    }
    if (n < 0 || m < 0 || m > n || n > f.degree || m > order) {
      fail(path, ln, "record n=" + std::to_string(n) + " m=" + std::to_string(m) +
                         " outside the header's degree/order");
    }
    store(f, seen, path, ln, n, m, c, s);
  }
  if (!header) fail(path, ln, "empty file: no SHADR header");
  check_complete(path, seen, f.degree, order, ln);
  f.C[0] = 1.0;
  finish(f, path);
  return f;
}

models::GravityField read_icgem_gfc(const fs::path& path) {
  std::ifstream in = open_or_fail(path);
  models::GravityField f;
  std::string line;
  long ln = 0;
  bool in_header = true;
  double gm = 0, radius = 0;
  int max_degree = -1;
  std::string norm = "fully_normalized";
  std::vector<char> seen;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto fields = split_fields(line, false);
    if (fields.empty()) continue;
    if (in_header) {
      const std::string& key = fields[0];
      if (key == "end_of_head") {
        if (gm <= 0 || radius <= 0 || max_degree < 2) {
          fail(path, ln, "ICGEM header lacks earth_gravity_constant, radius or max_degree (>= 2)");
        }
        if (max_degree > kMaxDegree)
          fail(path, ln, "ICGEM header declares max_degree " + std::to_string(max_degree) + "; at most " +
                             std::to_string(kMaxDegree) + " is supported");
        if (norm != "fully_normalized") fail(path, ln, "only norm = fully_normalized is supported (found '" + norm + "')");
        f.mu_km3s2 = gm * 1e-9;
        f.radius_km = radius * 1e-3;
        f.resize(max_degree);
        seen.assign(f.C.size(), 0);
        in_header = false;
        continue;
      }
      if (fields.size() >= 2) {
        if (key == "earth_gravity_constant" || key == "gravity_constant") {
          if (!parse_real(fields[1], gm)) fail(path, ln, "malformed " + key);
        } else if (key == "radius") {
          if (!parse_real(fields[1], radius)) fail(path, ln, "malformed radius");
        } else if (key == "max_degree") {
          if (!parse_int(fields[1], max_degree)) fail(path, ln, "malformed max_degree");
        } else if (key == "norm") {
          norm = fields[1];
        } else if (key == "modelname" || key == "model_name") {
          f.name = fields[1];
        }
      }
      continue;
    }
    if (fields[0] != "gfc") {
      fail(path, ln, "unsupported record '" + fields[0] + "' (only static 'gfc' records are read)");
    }
    int n = 0, m = 0;
    double c = 0, s = 0;
    if (fields.size() < 5 || !parse_int(fields[1], n) || !parse_int(fields[2], m) ||
        !parse_real(fields[3], c) || !parse_real(fields[4], s)) {
      fail(path, ln, "malformed gfc record (or a non-finite value): expected 'gfc n m C S [sigma_C sigma_S]'");
    }
    if (n < 0 || m < 0 || m > n || n > f.degree) {
      fail(path, ln, "record n=" + std::to_string(n) + " m=" + std::to_string(m) + " outside max_degree");
    }
    store(f, seen, path, ln, n, m, c, s);
  }
  if (in_header) fail(path, ln, "no end_of_head: not an ICGEM .gfc file or truncated header");
  check_complete(path, seen, f.degree, f.degree, ln);
  f.C[0] = 1.0;  // ICGEM files may list C00 = 1 explicitly; the central term is always 1 here
  finish(f, path);
  return f;
}

models::GravityField read_gravity_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".cof") return read_gmat_cof(path);
  if (ext == ".sha" || ext == ".tab") return read_shadr(path);
  if (ext == ".gfc") return read_icgem_gfc(path);
  throw GravityFileError(path.string() + ": unknown gravity file type '" + ext +
                         "' (valid: .cof GMAT, .sha/.tab PDS SHADR, .gfc ICGEM)");
}

models::GravityField load_gravity_model(const std::string& model, const DataPath& data) {
  std::vector<std::string> candidates;
  std::string upper = model;
  std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
  if (upper == "LP165P") {
    candidates = {"LP165P.cof", "jgl165p1.sha", "lp165p.cof"};
  } else if (upper == "GRGM1200A") {
    candidates = {"gggrx_1200a_sha.tab", "GRGM1200A.gfc"};
  } else {
    candidates = {model};
  }
  const fs::path p = data.require(
      candidates, "gravity model '" + model + "'",
      "Get LP165P with scripts/fetch-data (NASA PDS jgl165p1.sha), or point --data-dir / "
      "$PERILUNE_DATA at a folder holding it, or give [gravity] model as a path to a "
      ".cof/.sha/.tab/.gfc file.");
  models::GravityField f = read_gravity_file(p);
  if (upper == "LP165P" || upper == "GRGM1200A") f.name = upper;
  return f;
}

void write_shadr(const models::GravityField& f, const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw GravityFileError("cannot write " + path.string());
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.16E,%.16E,%.16E,%5d,%5d,%5d,%.16E,%.16E\n", f.radius_km,
                f.mu_km3s2, 0.0, f.degree, f.order, 1, 0.0, 0.0);
  out << buf;
  for (int n = 1; n <= f.degree; ++n) {
    for (int m = 0; m <= std::min(n, f.order); ++m) {
      std::snprintf(buf, sizeof buf, "%5d,%5d,%.16E,%.16E,%.16E,%.16E\n", n, m, f.c(n, m), f.s(n, m),
                    0.0, 0.0);
      out << buf;
    }
  }
  if (!out) throw GravityFileError("error writing " + path.string());
}

}  // namespace perilune::io
