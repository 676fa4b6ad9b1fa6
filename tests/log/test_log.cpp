/// @file test_log.cpp
/// Log CSV: round trip at full precision (with and without truth, NaN = missing), header
/// order, and strict reading errors naming file, line and column.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "motomu/core/error.hpp"
#include "motomu/log/log.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

using test_support::tempPath;

MeasurementLog randomLog(std::size_t n, bool truth) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  MeasurementLog log;
  for (std::size_t i = 0; i < n; ++i) {
    Sample s;
    s.t = 1e-3 * static_cast<double>(i) + 1e-17 * static_cast<double>(i % 3);
    s.T1 = u(rng);
    s.T2 = u(rng) * 1e-300;  // tiny and subnormal-ish magnitudes survive %.17g
    s.ax = u(rng) / 3.0;
    s.omega1 = u(rng);
    s.omega2 = i % 5 == 0 ? std::numeric_limits<double>::quiet_NaN() : u(rng);
    log.samples.push_back(s);
    if (truth) {
      TruthSample t;
      t.vx = u(rng);
      t.omega1 = u(rng);
      t.omega2 = u(rng);
      t.mu_max = u(rng);
      t.lambda_mux = 0.4;
      t.kappa1 = u(rng) * 1e-7;
      t.kappa2 = u(rng);
      t.fx1 = u(rng);
      t.fx2 = u(rng);
      t.fz1 = u(rng);
      t.fz2 = u(rng);
      t.mu1 = u(rng);
      t.mu2 = -0.0;
      log.truth.push_back(t);
    }
  }
  return log;
}

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(Log, RoundTripWithTruthIsExact) {
  const MeasurementLog log = randomLog(500, true);
  const std::string path = tempPath("truth.csv");
  writeLogCsv(log, path);
  {
    std::ifstream in(path);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header,
              "t,T1,T2,ax,omega1,omega2,vx,omega1_true,omega2_true,mu_max,lambda_mux,kappa1,"
              "kappa2,Fx1,Fx2,Fz1,Fz2,mu1,mu2");
  }
  const MeasurementLog back = readLogCsv(path);
  ASSERT_TRUE(back.hasTruth());
  ASSERT_EQ(back.samples.size(), log.samples.size());
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    const Sample &a = log.samples[i], &b = back.samples[i];
    for (auto [x, y] : {std::pair{a.t, b.t},
                        {a.T1, b.T1},
                        {a.T2, b.T2},
                        {a.ax, b.ax},
                        {a.omega1, b.omega1},
                        {a.omega2, b.omega2}}) {
      ASSERT_TRUE(same(x, y)) << i << ": " << x << " vs " << y;
    }
    const TruthSample &p = log.truth[i], &q = back.truth[i];
    for (auto [x, y] : {std::pair{p.vx, q.vx},
                        {p.omega1, q.omega1},
                        {p.omega2, q.omega2},
                        {p.mu_max, q.mu_max},
                        {p.lambda_mux, q.lambda_mux},
                        {p.kappa1, q.kappa1},
                        {p.kappa2, q.kappa2},
                        {p.fx1, q.fx1},
                        {p.fx2, q.fx2},
                        {p.fz1, q.fz1},
                        {p.fz2, q.fz2},
                        {p.mu1, q.mu1},
                        {p.mu2, q.mu2}}) {
      ASSERT_TRUE(same(x, y)) << i << ": " << x << " vs " << y;
    }
  }
}

TEST(Log, WithoutTruthAndAnyColumnOrder) {
  const std::string path = tempPath("order.csv");
  {
    std::ofstream(path)
        << "omega2,extra,t,ax,T2,T1,omega1\r\n1,9,0,2,3,4,5\r\n6,9,0.5,,8,9,nan\r\n";
  }
  const MeasurementLog log = readLogCsv(path);
  EXPECT_FALSE(log.hasTruth());
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.samples[0].omega2, 1.0);
  EXPECT_EQ(log.samples[0].T1, 4.0);
  EXPECT_TRUE(std::isnan(log.samples[1].ax));      // empty field = missing
  EXPECT_TRUE(std::isnan(log.samples[1].omega1));  // nan = missing
  EXPECT_EQ(log.samples[1].t, 0.5);
  // Writing a log without truth writes only the six columns.
  writeLogCsv(log, path);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,T1,T2,ax,omega1,omega2");
}

TEST(Log, MismatchedTruthIsRejectedOnWrite) {
  MeasurementLog log = randomLog(3, true);
  log.truth.pop_back();
  EXPECT_THROW(writeLogCsv(log, tempPath("bad.csv")), std::invalid_argument);
}

TEST(Log, WhatTheReaderWouldRefuseIsNeverWritten) {
  for (int spoil = 0; spoil < 3; ++spoil) {
    MeasurementLog log = randomLog(5, false);
    if (spoil == 0) log.samples[2].ax = std::numeric_limits<double>::infinity();
    if (spoil == 1) log.samples[3].t = log.samples[2].t;
    if (spoil == 2) log.samples[4].t = std::numeric_limits<double>::quiet_NaN();
    const std::string path = tempPath("refused.csv");
    fs::remove(path);
    EXPECT_THROW(writeLogCsv(log, path), InputError) << spoil;
    EXPECT_FALSE(fs::exists(path)) << spoil;
  }
  // Written, then read back.
  const MeasurementLog log = randomLog(5, false);
  writeLogCsv(log, tempPath("ok.csv"));
  EXPECT_EQ(readLogCsv(tempPath("ok.csv")).samples.size(), 5u);
}

struct BadLog {
  const char* text;
  const char* location;  ///< ":LINE: key 'COLUMN'" or part of it
  const char* what;
};

class BadLogFile : public ::testing::TestWithParam<BadLog> {};

TEST_P(BadLogFile, MessageNamesFileLineAndColumn) {
  const std::string path = tempPath("broken.csv");
  { std::ofstream(path) << GetParam().text; }
  try {
    readLogCsv(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;  // the file, then the line
    EXPECT_NE(msg.find(GetParam().location), std::string::npos) << msg;
    EXPECT_NE(msg.find(GetParam().what), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadLogFile,
    ::testing::Values(
        BadLog{"t,T1,T2,ax,omega1\n0,0,0,0,0\n", ":1: key 'omega2'", "missing required column"},
        BadLog{"t,T1,T2,ax,omega1,omega2\n0,0,0,0,0,0\n0.1,0,x1,0,0,0\n", ":3: key 'T2'",
               "column 3"},
        BadLog{"t,T1,T2,ax,omega1,omega2\n0,0,0,0,0,0\n0.1,0,0,0,0\n",
               ":3:", "expected 6 comma-separated fields"},
        BadLog{"t,T1,T2,ax,omega1,omega2\n0,0,0,0,0,0\n0,0,0,0,0,0\n", ":3: key 't'",
               "increase strictly"},
        BadLog{"t,T1,T2,ax,omega1,omega2\n,0,0,0,0,0\n", ":2: key 't'", "finite"},
        BadLog{"t,T1,T2,ax,omega1,omega2\n0,inf,0,0,0,0\n", ":2: key 'T1'", "column 2"},
        BadLog{"t,T1,t,ax,omega1,omega2\n", ":1: key 't'", "duplicate"},
        BadLog{"", "", "empty file"}));

TEST(Log, MissingFileNamesIt) {
  try {
    readLogCsv(tempPath("does_not_exist.csv"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace motomu
