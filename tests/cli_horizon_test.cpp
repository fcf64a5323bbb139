// `tcbench horizon` end to end: runs the built binary (TCBENCH_BINARY) and checks its output and exit
// status (0 ok, 2 usage error).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct RunResult {
  int status = -1;  // exit status of the binary
  std::string output;
};

// Runs `tcbench <arguments>`; stdout and stderr are captured together unless `merge_stderr` is false
// (then stderr is discarded, so the output is exactly what a JSON consumer would read).
RunResult run_tcbench(const std::string& arguments, bool merge_stderr = true) {
  const std::string command =
      std::string("'") + TCBENCH_BINARY + "' " + arguments + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  RunResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), n);
  const int wait_status = pclose(pipe);
  r.status = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
  return r;
}

const std::string kKa210 = "horizon --method ka --C 3.66 --rho 0.91 --eps 0.5 --vbar 50.5 --tail 14";

TEST(CliHorizon, KaJsonGives210) {
  const RunResult r = run_tcbench(kKa210 + " --json", false);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_TRUE(j["horizon"].is_number_integer()) << r.output;
  EXPECT_EQ(j["horizon"].get<int>(), 210);
  EXPECT_EQ(j["n0"].get<int>(), 61);
  EXPECT_EQ(j["method"], "ka");
  EXPECT_DOUBLE_EQ(j["C"].get<double>(), 3.66);
  EXPECT_DOUBLE_EQ(j["rho"].get<double>(), 0.91);
  EXPECT_DOUBLE_EQ(j["eps"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["vbar"].get<double>(), 50.5);
  EXPECT_EQ(j["tail"].get<int>(), 14);
  EXPECT_NEAR(j["gamma"].get<double>(), 40.667, 5e-4);
  EXPECT_NEAR(j["L_gamma"].get<double>(), 0.024898, 5e-7);
}

TEST(CliHorizon, KaTextMentionsTheHorizon) {
  const RunResult r = run_tcbench(kKa210);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("N_KA(M)              210"));
}

TEST(CliHorizon, MissingFlagExitsWith2AndNamesIt) {
  const RunResult r = run_tcbench("horizon --method ka --C 3.66 --rho 0.91 --eps 0.5 --tail 14");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_THAT(r.output, ::testing::HasSubstr("tcbench: --vbar is required for --method ka"));
  const RunResult no_method = run_tcbench("horizon --gamma 29.09");
  EXPECT_EQ(no_method.status, 2) << no_method.output;
  EXPECT_THAT(no_method.output, ::testing::HasSubstr("--method"));
}

TEST(CliHorizon, InvalidOrUnusedFlagsExitWith2) {
  const RunResult bad_rho =
      run_tcbench("horizon --method ka --C 3.66 --rho 1.5 --eps 0.5 --vbar 50.5 --tail 14");
  EXPECT_EQ(bad_rho.status, 2) << bad_rho.output;
  EXPECT_THAT(bad_rho.output, ::testing::HasSubstr("--rho must be in (0, 1)"));
  const RunResult unused = run_tcbench(kKa210 + " --c 0.3");
  EXPECT_EQ(unused.status, 2) << unused.output;
  EXPECT_THAT(unused.output, ::testing::HasSubstr("--c is not used by --method ka"));
  const RunResult bad_method = run_tcbench("horizon --method foo --gamma 2");
  EXPECT_EQ(bad_method.status, 2) << bad_method.output;
  const RunResult bad_reading =
      run_tcbench("horizon --method avi --gamma 24.4 --eps 0.68 --vbar 50.5 --c 0.3 --reading C");
  EXPECT_EQ(bad_reading.status, 2) << bad_reading.output;
}

TEST(CliHorizon, AviBothReadings) {
  // Fitted B row of theory §5.4 at c = 0.97: 210; reading A of the same inputs differs.
  const std::string avi = "horizon --method avi --gamma 24.4 --eps 0.68 --vbar 50.5 --c 0.97";
  const RunResult b = run_tcbench(avi + " --json", false);
  ASSERT_EQ(b.status, 0) << b.output;
  const nlohmann::json jb = nlohmann::json::parse(b.output);
  EXPECT_EQ(jb["horizon"].get<int>(), 210);
  EXPECT_EQ(jb["reading"], "B");
  EXPECT_EQ(jb["n0"].get<int>(), 50);
  EXPECT_EQ(jb["horizon_reading_B"].get<int>(), 210);

  const RunResult a = run_tcbench(
      "horizon --method avi --gamma 28.36 --eps 1.065 --vbar 50 --c 0.64 --reading A --json", false);
  ASSERT_EQ(a.status, 0) << a.output;
  const nlohmann::json ja = nlohmann::json::parse(a.output);
  EXPECT_EQ(ja["horizon"].get<int>(), 129);
  EXPECT_EQ(ja["reading"], "A");
  EXPECT_EQ(ja["n0"].get<int>(), 19);

  const RunResult text = run_tcbench(avi);
  ASSERT_EQ(text.status, 0) << text.output;
  EXPECT_THAT(text.output, ::testing::HasSubstr("reading A"));
  EXPECT_THAT(text.output, ::testing::HasSubstr("reading B"));
  EXPECT_THAT(text.output, ::testing::HasSubstr("N_vbar               210"));
}

TEST(CliHorizon, AviWithCZeroWritesNullForTheAbsentTerm) {
  const RunResult r =
      run_tcbench("horizon --method avi --gamma 24.4 --eps 0.68 --vbar 50.5 --c 0 --json", false);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_TRUE(j["log_decrease"].is_null());
  EXPECT_EQ(j["horizon"].get<int>(), 127);
}

TEST(CliHorizon, GruneConstantGamma) {
  const RunResult r = run_tcbench("horizon --method grune --gamma 29.09 --json", false);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["horizon"].get<int>(), 98);
  EXPECT_GT(j["alpha"].get<double>(), 0.0);
  EXPECT_LE(j["alpha_below"].get<double>(), 0.0);
  const RunResult unused = run_tcbench("horizon --method grune --gamma 29.09 --eps 0.5");
  EXPECT_EQ(unused.status, 2) << unused.output;
}

}  // namespace
