// Provenance of an output directory (docs/metrics.md, environment.json and shard.json): the program
// that ran, as it declared itself (tcbench/program.hpp), and the executable file it ran from are
// recorded; `--resume` refuses a directory that another program version wrote; a system's declared
// version enters the ids of its scenarios, so that rows of an older model are not taken for this
// one's, while the built-ins' ids stay. The user's program is tests/support/faulty_tcbench.cpp, whose
// name and versions come from its environment.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "tcbench/io/csv.hpp"
#include "tcbench/io/file_text.hpp"
#include "tcbench/report/environment.hpp"
#include "tcbench/suite/scenario.hpp"
#include "tcbench/sweep/shard_record.hpp"
#include "tcbench/version.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;

std::string faulty_binary() { return TCBENCH_FAULTY_BINARY; }
std::string faulty_name() { return fs::path(faulty_binary()).filename().string(); }

// The user's plant and a built-in, one initial state each, on the Riccati back end (no worker
// processes: what is recorded does not depend on where the solves ran).
const std::string kSuite = R"([suite]
name = "provenance"
steps = 30

[[system]]
name = "faulty-integrator"
initial_states = [[1, 0]]

[[system]]
name = "orbital"
initial_states = [[0.2, -0.2, 0, 0]]

[[terminal]]
name = "lqr"

[horizons]
list = [5]
)";

// The bytes a hex text stands for ("0aff" -> "\x0a\xff").
std::string unhex(const std::string& hex) {
  std::string out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
    out.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

// scenario_id by "system" of DIR/results.csv.
std::map<std::string, std::string> ids_by_system(const std::string& dir) {
  const CsvTable t = read_csv_file(dir + "/results.csv");
  std::map<std::string, std::string> out;
  for (const auto& row : t.rows) out[row[t.require_column("system")]] = row[t.require_column("scenario_id")];
  return out;
}

class Provenance : public ::testing::Test {
 protected:
  Provenance() : suite_(tmp_.write("suite.toml", kSuite)) {}
  // `run -q` of the user's program on the suite into `out`, with `env` before it and `flags` after.
  test::CommandResult run(const std::string& env, const std::string& out, const std::string& flags = "") {
    return run_command(env + " " + faulty_binary() + " run " + suite_ + " -q --backend riccati --out " +
                           dir(out) + " " + flags,
                       /*merge_stderr=*/true);
  }
  [[nodiscard]] std::string dir(const std::string& name) const { return tmp_ / name; }

  test::TempDir tmp_{"tcbench-provenance"};
  std::string suite_;
};

TEST_F(Provenance, TheDeclaredProgramAndItsExecutableAreRecorded) {
  const auto r = run("FAULTY_TCBENCH_VERSION=1.0", "out");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const Environment env = read_environment_file(dir("out") + "/environment.json");
  EXPECT_EQ(env.program, "faulty_tcbench");
  EXPECT_EQ(env.program_version, "1.0");
  // The file that ran, relative to the working directory exactly when it lies under it.
  EXPECT_EQ(fs::canonical(env.executable), fs::canonical(faulty_binary()));
  const fs::path from_cwd = fs::canonical(faulty_binary()).lexically_relative(fs::current_path());
  EXPECT_EQ(fs::path(env.executable).is_relative(), !from_cwd.empty() && *from_cwd.begin() != "..")
      << env.executable;
  EXPECT_EQ(env.executable_size, fs::file_size(faulty_binary()));
  const std::string bytes = read_file_text(faulty_binary()).value();
  EXPECT_EQ(env.executable_fnv1a64, fmt::format("{:016x}", fnv1a64(bytes)));
  // The linker's build-id note is in the file it describes (GCC and Clang write one on Linux).
  ASSERT_FALSE(env.executable_build_id.empty());
  EXPECT_NE(bytes.find(unhex(env.executable_build_id)), std::string::npos) << env.executable_build_id;

  const ShardRecord record = read_shard_record(dir("out"));
  EXPECT_EQ(record.program, "faulty_tcbench");
  EXPECT_EQ(record.program_version, "1.0");
  EXPECT_EQ(record.tcbench_version, kVersion);
  const std::string report = read_file_text(dir("out") + "/report.md").value();
  EXPECT_NE(report.find("| `faulty_tcbench 1.0` "), std::string::npos);
  EXPECT_NE(report.find("build id `" + env.executable_build_id + "`"), std::string::npos);
}

TEST_F(Provenance, ResumeRefusesADirectoryOfAnotherProgramVersion) {
  ASSERT_EQ(run("FAULTY_TCBENCH_VERSION=1.0", "out").exit_code, 0);
  const std::string results = read_file_text(dir("out") + "/results.csv").value();
  const auto other = run("FAULTY_TCBENCH_VERSION=1.1", "out", "--resume");
  EXPECT_EQ(other.exit_code, 2) << other.out;
  EXPECT_EQ(other.out,
            faulty_name() + ": " + dir("out") +
                " was written by faulty_tcbench 1.0, not by this faulty_tcbench 1.1: --resume would "
                "mix their rows; resume it with that program or choose another --out\n");
  const auto undeclared = run("", "out", "--resume");
  EXPECT_EQ(undeclared.exit_code, 2) << undeclared.out;
  EXPECT_EQ(undeclared.out, faulty_name() + ": " + dir("out") +
                                " was written by faulty_tcbench 1.0, not by this tcbench " +
                                std::string(kVersion) +
                                ": --resume would mix their rows; resume it with that program or choose "
                                "another --out\n");
  EXPECT_EQ(read_file_text(dir("out") + "/results.csv").value(), results);
  const auto same = run("FAULTY_TCBENCH_VERSION=1.0", "out", "--resume");
  EXPECT_EQ(same.exit_code, 0) << same.out;
  EXPECT_EQ(read_file_text(dir("out") + "/results.csv").value(), results);
}

// Shards of one suite that two versions of the program ran are not one run: merge refuses them.
TEST_F(Provenance, MergeRefusesShardsOfDifferentProgramVersions) {
  ASSERT_EQ(run("FAULTY_TCBENCH_VERSION=1.0", "a", "--shard 1/2").exit_code, 0);
  ASSERT_EQ(run("FAULTY_TCBENCH_VERSION=1.1", "b", "--shard 2/2").exit_code, 0);
  const auto merged =
      run_command(faulty_binary() + " merge " + dir("a") + " " + dir("b") + " --out " + dir("merged"),
                  /*merge_stderr=*/true);
  EXPECT_EQ(merged.exit_code, 2) << merged.out;
  EXPECT_EQ(merged.out, faulty_name() + ": " + dir("b") + " was written by faulty_tcbench 1.1, " + dir("a") +
                            " by faulty_tcbench 1.0; merge shards of one program version\n");
  EXPECT_FALSE(fs::exists(dir("merged")));
}

TEST_F(Provenance, ASystemsDeclaredVersionEntersTheIdsOfItsScenariosOnly) {
  ASSERT_EQ(run("", "none").exit_code, 0);
  ASSERT_EQ(run("FAULTY_TCBENCH_SYSTEM_VERSION=2", "two").exit_code, 0);
  const auto none = ids_by_system(dir("none")), two = ids_by_system(dir("two"));
  EXPECT_NE(none.at("faulty-integrator"), two.at("faulty-integrator"));
  EXPECT_EQ(none.at("orbital"), two.at("orbital"));
  // Its rows are not rows of another version of the model: --resume refuses them.
  const auto three = run("FAULTY_TCBENCH_SYSTEM_VERSION=3", "two", "--resume");
  EXPECT_EQ(three.exit_code, 2) << three.out;
  EXPECT_EQ(three.out.rfind(faulty_name() + ": " + dir("two") + "/results.csv:2: scenario " +
                                two.at("faulty-integrator") + " is not in this suite",
                            0),
            0u)
      << three.out;
}

TEST(ProvenanceOfTheStockProgram, ItIsRecordedAsTcbenchOfItsVersion) {
  const test::TempDir tmp("tcbench-provenance-stock");
  const std::string suite = tmp.write("suite.toml", R"([suite]
name = "stock"
steps = 10

[[system]]
name = "orbital"
initial_states = [[0.2, -0.2, 0, 0]]

[[terminal]]
name = "lqr"

[horizons]
list = [5]
)");
  const auto r = run_command(
      test::tcbench_binary() + " run " + suite + " -q --backend riccati --out " + (tmp / "out"), true);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const Environment env = read_environment_file(tmp / "out/environment.json");
  EXPECT_EQ(env.program, "tcbench");
  EXPECT_EQ(env.program_version, kVersion);
  EXPECT_EQ(fs::canonical(env.executable), fs::canonical(test::tcbench_binary()));
  const auto version = run_command(test::tcbench_binary() + " --version");
  EXPECT_EQ(version.out, "tcbench " + std::string(kVersion) + "\n");
  const auto declared = run_command("FAULTY_TCBENCH_VERSION=2.5 " + faulty_binary() + " --version");
  EXPECT_EQ(declared.out, "faulty_tcbench 2.5 (tcbench " + std::string(kVersion) + ")\n");
}

}  // namespace
}  // namespace tcbench
