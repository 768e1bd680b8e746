// Gravity file readers: the bundle's GMAT .cof, a SHADR and an ICGEM file written from it,
// and malformed/truncated files that must fail with the line number.
#include <gtest/gtest.h>

#include <fstream>

#include "io/gravity_readers.hpp"
#include "io/sha256.hpp"
#include "test_support.hpp"

namespace {

using perilune::io::GravityFileError;
namespace fs = std::filesystem;

TEST(GravityReaders, Lp165pCofHeaderAndKnownCoefficients) {
  const auto& f = perilune::testing::lp165p();
  EXPECT_EQ(f.degree, 165);
  EXPECT_EQ(f.order, 165);
  EXPECT_DOUBLE_EQ(f.mu_km3s2, 4902.801056);
  EXPECT_DOUBLE_EQ(f.radius_km, 1738.0);
  // Values as printed in the file (RECOEF lines 2 0, 2 1, 165 165).
  EXPECT_DOUBLE_EQ(f.c(2, 0), -9.08901807506000e-05);
  EXPECT_DOUBLE_EQ(f.c(2, 1), -2.72203236159000e-09);
  EXPECT_DOUBLE_EQ(f.s(2, 1), -7.57518292083000e-10);
  EXPECT_DOUBLE_EQ(f.c(165, 165), 4.41278012287000e-08);
  EXPECT_DOUBLE_EQ(f.s(165, 165), -1.46436247594000e-08);
  EXPECT_EQ(f.sha256, "11bf11588a344cc618c8afc3c112d73a4ad319870b44527ea0c4ee73e1c7d5e0");
}

TEST(GravityReaders, ShadrWrittenFromCofReadsBackIdentical) {
  const auto& f = perilune::testing::lp165p();
  const fs::path dir = perilune::testing::temp_dir("shadr");
  perilune::io::write_shadr(f, dir / "lp165p_copy.sha");
  const auto g = perilune::io::read_shadr(dir / "lp165p_copy.sha");
  EXPECT_EQ(g.degree, f.degree);
  EXPECT_EQ(g.mu_km3s2, f.mu_km3s2);
  EXPECT_EQ(g.radius_km, f.radius_km);
  ASSERT_EQ(g.C.size(), f.C.size());
  for (std::size_t k = 0; k < f.C.size(); ++k) {
    ASSERT_EQ(g.C[k], f.C[k]) << k;  // %.16E round-trips doubles exactly
    ASSERT_EQ(g.S[k], f.S[k]) << k;
  }
}

TEST(GravityReaders, IcgemGfc) {
  const fs::path dir = perilune::testing::temp_dir("gfc");
  std::ofstream(dir / "small.gfc") << "product_type gravity_field\nmodelname tiny\n"
                                      "earth_gravity_constant 4.902801056e12\nradius 1.738e6\n"
                                      "max_degree 2\nnorm fully_normalized\nend_of_head\n"
                                      "gfc 0 0 1.0 0.0\ngfc 2 0 -9.0e-05 0.0 1e-9 0\n"
                                      "gfc 2 1 1.0e-9 2.0e-9\ngfc 2 2 3.4e-05 1.6e-08\n";
  const auto f = perilune::io::read_icgem_gfc(dir / "small.gfc");
  EXPECT_EQ(f.name, "tiny");
  EXPECT_EQ(f.degree, 2);
  EXPECT_DOUBLE_EQ(f.mu_km3s2, 4902.801056);
  EXPECT_DOUBLE_EQ(f.s(2, 1), 2.0e-9);
}

std::string error_of(const fs::path& p) {
  try {
    perilune::io::read_gravity_file(p);
  } catch (const GravityFileError& e) {
    return e.what();
  }
  return "";
}

TEST(GravityReaders, MalformedAndTruncatedFilesNameTheLine) {
  const fs::path dir = perilune::testing::temp_dir("badgrav");
  std::ofstream(dir / "bad.cof") << "POTFIELD  2  2  0 4.9e12 1.738e6 1.0\n"
                                    "RECOEF    2  0   -9.08901807506000e-05\n"
                                    "RECOEF    2  1   -2.7220x236159000e-09 1.0e-10\n";
  EXPECT_NE(error_of(dir / "bad.cof").find("bad.cof:3"), std::string::npos) << error_of(dir / "bad.cof");

  std::ofstream(dir / "short.cof") << "POTFIELD  3  3  0 4.9e12 1.738e6 1.0\n"
                                      "RECOEF    2  0   -9.08901807506000e-05\nEND\n";
  EXPECT_NE(error_of(dir / "short.cof").find("missing"), std::string::npos);

  std::ofstream(dir / "noend.cof") << "POTFIELD  2  2  0 4.9e12 1.738e6 1.0\n"
                                      "RECOEF    2  0   -9.08901807506000e-05\n";
  EXPECT_NE(error_of(dir / "noend.cof").find("END"), std::string::npos);

  std::ofstream(dir / "bad.sha") << "1738.0, 4902.8, 0.0, 2, 2, 1, 0, 0\n2, 0, -9e-5, 0, 0, 0\n2, 1, oops, 0, 0, 0\n";
  EXPECT_NE(error_of(dir / "bad.sha").find("bad.sha:3"), std::string::npos) << error_of(dir / "bad.sha");

  std::ofstream(dir / "x.txt") << "whatever\n";
  EXPECT_NE(error_of(dir / "x.txt").find(".cof"), std::string::npos);
}

// Found by scripts/fuzz (fuzz_gravity_sha, fuzz_gravity_gfc): a header declaring a huge
// degree made the reader allocate gigabytes before reading a record. Now one error names
// the line and the supported maximum.
TEST(GravityReaders, HugeHeaderDegreeIsRefusedBeforeAllocating) {
  const fs::path dir = perilune::testing::temp_dir("hugedeg");
  std::ofstream(dir / "huge.sha") << "110,76.0, 173.0, 42473, 21  1 ,1067,.20991110,.7-, 0\n";
  const std::string sha = error_of(dir / "huge.sha");
  EXPECT_NE(sha.find("huge.sha:1"), std::string::npos) << sha;
  EXPECT_NE(sha.find("at most 3000"), std::string::npos) << sha;
  std::ofstream(dir / "huge.gfc") << "product_type gravity_field\nmax_degree 28000\nearth_gravity_constant 3.9e12\n"
                                     "radius 1738000.0\nnorm fully_normalized\nend_of_head\ngfc 0 0 1.0 0.0\n";
  const std::string gfc = error_of(dir / "huge.gfc");
  EXPECT_NE(gfc.find("huge.gfc:6"), std::string::npos) << gfc;
  EXPECT_NE(gfc.find("at most 3000"), std::string::npos) << gfc;
}

TEST(DataPath, MissingFileSaysWhereItLooked) {
  perilune::io::DataPath dp(fs::path("/nonexistent-dir"));
  try {
    dp.require({"nothing.cof"}, "gravity model 'nothing'", "How to get it.");
    FAIL();
  } catch (const perilune::io::DataNotFound& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/nonexistent-dir"), std::string::npos);
    EXPECT_NE(msg.find("shared/data"), std::string::npos);
    EXPECT_NE(msg.find("How to get it."), std::string::npos);
  }
}

}  // namespace

// A NaN, an infinity or an absurd magnitude in a coefficient (from_chars reads "nan" and
// "inf") is refused with the record's line, in each format; a degree of 10^6 in a header too.
TEST(GravityReaders, NonFiniteAndAbsurdCoefficientsAreRefusedWithTheirLine) {
  const fs::path dir = perilune::testing::temp_dir("absurdgrav");
  const std::string head = "POTFIELD  2  2  0 4.9e12 1.738e6 1.0\nRECOEF    2  0   -9.08901807506000e-05\n";
  std::ofstream(dir / "nan.cof") << head << "RECOEF    2  1   nan                    1.0e-10\nEND\n";
  std::ofstream(dir / "big.cof") << head << "RECOEF    2  1   1.0e300                1.0e-10\nEND\n";
  for (const char* f : {"nan.cof", "big.cof"}) {
    const std::string e = error_of(dir / f);
    EXPECT_NE(e.find(std::string(f) + ":3"), std::string::npos) << e;
  }
  EXPECT_NE(error_of(dir / "big.cof").find("magnitude above 1"), std::string::npos) << error_of(dir / "big.cof");
  std::ofstream(dir / "inf.sha") << "1738.0, 4902.8, 0.0, 2, 2, 1, 0, 0\n2, 0, -9e-5, 0, 0, 0\n2, 1, inf, 0, 0, 0\n";
  EXPECT_NE(error_of(dir / "inf.sha").find("inf.sha:3"), std::string::npos) << error_of(dir / "inf.sha");
  std::ofstream(dir / "nangm.sha") << "1738.0, nan, 0.0, 2, 2, 1, 0, 0\n2, 0, -9e-5, 0, 0, 0\n2, 1, 0, 0, 0, 0\n";
  EXPECT_NE(error_of(dir / "nangm.sha").find("nangm.sha:1"), std::string::npos) << error_of(dir / "nangm.sha");
  std::ofstream(dir / "nan.gfc") << "product_type gravity_field\nmax_degree 2\nearth_gravity_constant 3.9e12\n"
                                    "radius 1738000.0\nnorm fully_normalized\nend_of_head\ngfc 2 0 -9e-5 0.0\ngfc 2 1 0.0 NaN\n";
  EXPECT_NE(error_of(dir / "nan.gfc").find("nan.gfc:8"), std::string::npos) << error_of(dir / "nan.gfc");
  std::ofstream(dir / "million.sha") << "1738.0, 4902.8, 0.0, 1000000, 1000000, 1, 0, 0\n";
  EXPECT_NE(error_of(dir / "million.sha").find("at most 3000"), std::string::npos) << error_of(dir / "million.sha");
}
