// A user's additions through a user's program: examples/ (the system "pendulum" and the strategy
// "scaled-lqr" registered before tcbench::main) is the full CLI. Its names are listed where the
// stock list is unchanged; they run in a suite beside built-ins with the same results at 1 and 2
// threads and appear in certificates.csv, horizons.csv, report.md and its plots; a trained cost kept
// in a file runs in a suite like the trained one, sharded and merged too.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::example_binary;
using test::run_command;

// What the user's program's messages start with: the file name it runs as.
std::string example_name() { return fs::path(example_binary()).filename().string(); }

// The lines of `text` without the entry of `name` in `tcbench list` (its line and its parameter lines).
std::string without_entry(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string out, line;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (line.rfind("  " + name + " ", 0) == 0) {
      skipping = true;
      continue;
    }
    if (skipping && line.rfind("                     ", 0) == 0) continue;  // its parameters or options
    skipping = false;
    out += line + "\n";
  }
  return out;
}

TEST(Extension, TheUserProgramListsItsAdditionsAndTheStockListIsUnchanged) {
  const auto stock = run_command(test::tcbench_binary() + " list");
  const auto user = run_command(example_binary() + " list");
  ASSERT_EQ(stock.exit_code, 0);
  ASSERT_EQ(user.exit_code, 0);
  EXPECT_NE(user.out.find("  pendulum           inverted pendulum"), std::string::npos) << user.out;
  EXPECT_NE(user.out.find("mass=1 (bob mass, kg)"), std::string::npos);
  EXPECT_NE(user.out.find("theta_max=0.8 (state box"), std::string::npos);
  EXPECT_NE(user.out.find("  scaled-lqr         V_f = alpha x'Px"), std::string::npos);
  EXPECT_NE(user.out.find("alpha=2 (factor on the LQR cost"), std::string::npos);
  EXPECT_EQ(stock.out.find("pendulum"), std::string::npos);
  EXPECT_EQ(without_entry(without_entry(user.out, "pendulum"), "scaled-lqr"), stock.out);
}

TEST(Extension, TheUserProgramChecksTheUserSystemsParameters) {
  const auto r =
      run_command(example_binary() +
                      " simulate --system pendulum --param theta_max=2 --terminal lqr --horizon 5 --x0 0.1,0",
                  true);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out.rfind(example_name() + ": system 'pendulum': parameter 'theta_max' must be < pi/2", 0), 0u)
      << r.out;
}

const char* kSuite = R"(
[suite]
name = "extension-test"
steps = 100

[[system]]
name = "pendulum"
initial_states = [[0.6, 0.0]]

[[system]]
name = "double-integrator"
initial_states = [[1.0, 0.0]]

[[terminal]]
name = "lqr"
options = { samples = 100, check_samples = 100 }

[[terminal]]
name = "scaled-lqr"
options = { alpha = 1.5, samples = 100 }

[horizons]
list = [2, 6]
)";

class ExtensionSuite : public ::testing::Test {
 protected:
  // `example_tcbench ARGS`, expecting `exit`; output with stderr.
  std::string run(const std::string& args, int exit = 0) {
    const auto r = run_command(example_binary() + " " + args, /*merge_stderr=*/true);
    EXPECT_EQ(r.exit_code, exit) << args << "\n" << r.out;
    return r.out;
  }
  std::string text(const std::string& path) const { return read_file_text(dir_ / path).value_or(""); }

  test::TempDir dir_{"tcbench-extension-test"};
};

TEST_F(ExtensionSuite, UserAdditionsRunBesideBuiltInsAndAppearEverywhere) {
  const std::string suite = dir_.write("suite.toml", kSuite);
  run("run " + suite + " -q --jobs 1 --out " + (dir_ / "j1"));
  run("run " + suite + " -q --jobs 2 --out " + (dir_ / "j2"));
  const auto rows = test::results_without_timings(dir_ / "j1");
  EXPECT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows, test::results_without_timings(dir_ / "j2"));

  const CsvTable certificates = read_csv_file(dir_ / "j1/certificates.csv");
  ASSERT_EQ(certificates.rows.size(), 4u);  // (pendulum, double-integrator) x (lqr, scaled-lqr)
  const auto column = [&](const std::string& name) {
    return std::find(certificates.header.begin(), certificates.header.end(), name) -
           certificates.header.begin();
  };
  EXPECT_EQ(certificates.rows[1][0], "pendulum");
  EXPECT_EQ(certificates.rows[1][2], "scaled-lqr");
  EXPECT_EQ(certificates.rows[1][column("alpha")], "1.5");
  EXPECT_EQ(certificates.rows[1][column("checks_passed")], "true");
  EXPECT_FALSE(certificates.rows[1][column("horizon")].empty());
  EXPECT_NE(text("j1/horizons.csv").find("pendulum,scaled-lqr,scaled-lqr,default,0,converges,grid,2;6,"),
            std::string::npos)
      << text("j1/horizons.csv");
  EXPECT_NE(
      text("j1/horizons.csv").find("double-integrator,scaled-lqr,scaled-lqr,default,0,converges,grid,2;6,"),
      std::string::npos);

  const std::string report = text("j1/report.md");
  EXPECT_NE(report.find("## System `pendulum`"), std::string::npos);
  EXPECT_NE(report.find("| `scaled-lqr` | `scaled-lqr` |"),
            std::string::npos);  // strategies, quadratic parts
  EXPECT_NE(report.find("|   N |   `lqr` | `scaled-lqr` |"), std::string::npos) << report;  // cost ratios
  for (const char* plot : {"cost-ratio", "min-horizon", "states", "inputs"}) {
    EXPECT_NE(text(std::string("j1/plots/") + plot + "_pendulum.gp").find("scaled-lqr"), std::string::npos)
        << plot;
  }
}

TEST_F(ExtensionSuite, ASavedCostRunsInASuiteLikeTheTrainedOne) {
  run("train --system pendulum --terminal scaled-lqr --set alpha=1.5 --set samples=100 --save " +
      (dir_ / "scaled.json"));
  std::string suite = kSuite;
  suite += "\n[[terminal]]\nfile = \"scaled.json\"\nlabel = \"scaled-file\"\n";
  const std::string path = dir_.write("suite.toml", suite);
  run("run " + path + " -q --out " + (dir_ / "all"));

  // The file's scenarios: on the pendulum only (the system it was trained for), with the trained
  // terminal's results but ids of their own.
  const CsvTable results = read_csv_file(dir_ / "all/results.csv");
  std::vector<std::vector<std::string>> trained, loaded;
  for (const auto& row : results.rows) {
    if (row[2] == "scaled-file") {
      EXPECT_EQ(row[1], "pendulum");
      loaded.push_back(row);
    } else if (row[1] == "pendulum" && row[2] == "scaled-lqr") {
      trained.push_back(row);
    }
  }
  ASSERT_EQ(loaded.size(), 2u);
  ASSERT_EQ(trained.size(), 2u);
  for (std::size_t c = 0; c < results.header.size(); ++c) {
    const std::string& name = results.header[c];
    if (name.ends_with("_s") || name == "terminal") continue;
    for (std::size_t i = 0; i < 2; ++i) {
      if (name == "scenario_id") {
        EXPECT_NE(loaded[i][c], trained[i][c]);
      } else {
        EXPECT_EQ(loaded[i][c], trained[i][c]) << name;
      }
    }
  }
  // Its certificate is the training's; the output keeps the file for the report and merge.
  const CsvTable certificates = read_csv_file(dir_ / "all/certificates.csv");
  ASSERT_EQ(certificates.rows.size(), 5u);  // in the order of first use: pendulum's three, then two
  std::vector<std::string> from_file = certificates.rows[2], from_training = certificates.rows[1];
  EXPECT_EQ(from_file[1], "scaled-file");
  EXPECT_EQ(from_training[1], "scaled-lqr");
  from_file[1] = from_training[1] = "";
  from_file.resize(from_file.size() - 2);  // offline_time_s, offline_cpu_s: of two trainings
  from_training.resize(from_training.size() - 2);
  EXPECT_EQ(from_file, from_training);
  EXPECT_EQ(text("all/terminal_files/terminal-2.json"), text("scaled.json"));
  EXPECT_NE(text("all/report.md").find("`scaled-file`"), std::string::npos);

  // Sharded and merged, as an unsharded run.
  run("run " + path + " -q --shard 1/2 --out " + (dir_ / "s1"));
  run("run " + path + " -q --shard 2/2 --out " + (dir_ / "s2"));
  run("merge " + (dir_ / "s1") + " " + (dir_ / "s2") + " --out " + (dir_ / "merged"));
  EXPECT_EQ(test::results_without_timings(dir_ / "merged"), test::results_without_timings(dir_ / "all"));
  EXPECT_NE(text("merged/report.md").find("`scaled-file`"), std::string::npos);
  EXPECT_EQ(text("merged/report.md").find("does not parse"), std::string::npos);
}

TEST_F(ExtensionSuite, AFileTerminalIsCheckedWithTheSuite) {
  run("train --system pendulum --terminal scaled-lqr --set samples=10 --save " + (dir_ / "p.json"));
  const auto suite_error = [&](const std::string& terminal_entry) {
    const std::string path =
        dir_.write("bad.toml", std::string("[suite]\nname = \"bad\"\n[[system]]\nname = \"orbital\"\n"
                                           "initial_states = [[0.1, 0, 0, 0]]\n[horizons]\nlist = [5]\n") +
                                   terminal_entry);
    return run("run " + path + " --out " + (dir_ / "never"), 2);
  };
  const std::string prefix = example_name() + ": " + (dir_ / "bad.toml");
  EXPECT_EQ(
      suite_error("[[terminal]]\nfile = \"p.json\"\n"),
      prefix +
          ":9:8: 'terminal[0].file' runs on no system of the suite (a terminal file runs on the systems "
          "it was trained for, with the same parameters); system[0] ('orbital'): " +
          (dir_ / "p.json") + ": field 'system.name': the file is for system 'pendulum', not 'orbital'\n");
  EXPECT_EQ(suite_error("[[terminal]]\nfile = \"p.json\"\noptions = { alpha = 3 }\n"),
            prefix +
                ":10:11: 'terminal[0].options': a terminal read from a file has the options it was trained "
                "with (the file's strategy.options)\n");
  EXPECT_EQ(suite_error("[[terminal]]\nfile = \"missing.json\"\n"),
            prefix + ":9:8: " + (dir_ / "missing.json") + ": cannot read file\n");
  EXPECT_EQ(suite_error("[[terminal]]\nfile = \"p.json\"\nname = \"lqr\"\n"),
            prefix + ":10:8: 'terminal[0].name' must be the file's strategy 'scaled-lqr' (or left out)\n");
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

}  // namespace
}  // namespace tcbench
