// Bad input through the tcbench binary (docs/robustness.md, "Bad input"): every case exits with
// status 2 and prints exactly one line, `tcbench: FILE:LINE:COL: message` for a suite file and
// `tcbench: message` for a flag; no output directory is created, and existing results stay byte
// for byte as they were.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tcbench/io/csv.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {
namespace fs = std::filesystem;
using test::run_command;
using test::tcbench_binary;

// One scenario, 20 steps: the smallest real sweep, used for the "existing results" checks.
const std::string kGood = R"([suite]
name = "probe"
steps = 20

[[system]]
name = "orbital"
initial_states = [[0.4, -0.4, 0, 0]]

[[terminal]]
name = "lqr"

[horizons]
list = [5]
)";

std::string replaced(const std::string& from, const std::string& to, std::string text = kGood) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::logic_error("test suite has no '" + from + "'");
  return text.replace(pos, from.size(), to);
}

const std::string kState = "initial_states = [[0.4, -0.4, 0, 0]]";

std::string grid(const std::string& lower, const std::string& upper, const std::string& points) {
  return "initial_states = { grid = { lower = " + lower + ", upper = " + upper + ", points = " + points +
         " } }";
}

struct BadFile {
  std::string name;      // the suite file is NAME.toml
  std::string contents;  // written as is (binary allowed)
  std::string expected;  // the whole line after "tcbench: NAME.toml:"
};

std::string binary_bytes() {
  std::string s;
  for (int i = 0; i < 512; ++i) s.push_back(static_cast<char>((i * 73 + 41) % 256));
  return s;
}

std::vector<BadFile> bad_files() {
  return {
      {"syntax", "[suite]\nname = \"probe\"\nsteps = [1, 2\n",
       "3:15: syntax error while parsing array: encountered end-of-file"},
      {"truncated", kGood.substr(0, 60), "6:15: syntax error while parsing string: encountered end-of-file"},
      {"binary", binary_bytes(), "1:2: syntax error: Encountered invalid utf-8 sequence"},
      {"nul", std::string("[suite]\nname = \"b\"\0\n", 20),
       "2:11: syntax error while parsing key-value pair: expected a comment or whitespace, saw '\\u0000'"},
      {"empty", "", "1:1: missing required table [suite]"},
      {"quoted-line-break", "[suite]\nname = \"probe\"\nwarm_start = t\n",
       "3:15: syntax error while parsing boolean: expected 'true', saw 't\\n'"},
      {"bad-utf8", "[suite]\nname = \"\xff\xfe\"\n", "2:8: syntax error: Encountered invalid utf-8 sequence"},
      {"huge-integer", replaced("steps = 20", "steps = 99999999999999999999"),
       "3:29: syntax error while parsing decimal integer: '99999999999999999999' is not representable in 64 "
       "bits"},
      {"wrong-type", replaced("steps = 20", "steps = \"20\""),
       "3:9: 'suite.steps' must be an integer, got string"},
      {"float-steps", replaced("steps = 20", "steps = 20.0"),
       "3:9: 'suite.steps' must be an integer, got float"},
      {"unknown-key", replaced("steps = 20", "stpes = 20"),
       "3:1: unknown key 'stpes' in [suite] (did you mean 'steps'?)"},
      {"empty-states", replaced(kState, "initial_states = []"),
       "7:18: 'system[0].initial_states' must not be empty"},
      {"empty-horizons", replaced("list = [5]", "list = []"), "13:8: 'horizons.list' must not be empty"},
      {"empty-terminals", "terminal = []\n" + replaced("[[terminal]]\nname = \"lqr\"\n", ""),
       "1:12: 'terminal' must not be empty"},
      {"empty-systems", "system = []\n" + replaced("[[system]]\nname = \"orbital\"\n" + kState + "\n", ""),
       "1:10: 'system' must not be empty"},
      {"zero-horizon", replaced("list = [5]", "list = [0]"), "13:9: 'horizons.list[0]' must be >= 1, got 0"},
      {"negative-horizon", replaced("list = [5]", "list = [-5]"),
       "13:9: 'horizons.list[0]' must be >= 1, got -5"},
      {"zero-steps", replaced("steps = 20", "steps = 0"), "3:9: 'suite.steps' must be >= 1, got 0"},
      {"negative-steps", replaced("steps = 20", "steps = -3"), "3:9: 'suite.steps' must be >= 1, got -3"},
      {"nan-state", replaced("[0.4, -0.4, 0, 0]", "[0.4, nan, 0, 0]"),
       "7:25: 'system[0].initial_states[0][1]' must be finite, got nan"},
      {"inf-tolerance", replaced("steps = 20", "steps = 20\nconvergence_tol = inf"),
       "4:19: 'suite.convergence_tol' must be finite, got inf"},
      {"nan-parameter", replaced("name = \"orbital\"", "name = \"orbital\"\nparams = { dt = nan }"),
       "7:17: 'system[0].params.dt' must be finite, got nan"},
      {"x0-outside-X", replaced("[0.4, -0.4, 0, 0]", "[0.9, -0.4, 0, 0]"),
       "7:20: 'system[0].initial_states[0][0]' = 0.9 is outside the state box X of system 'orbital' "
       "(x1 must lie in [-0.5, 0.5])"},
      {"x0-wrong-length", replaced("[0.4, -0.4, 0, 0]", "[0.4, -0.4, 0]"),
       "7:19: 'system[0].initial_states[0]' has 3 entries, but system 'orbital' has 4 states"},
      {"x0-one-entry", replaced("[0.4, -0.4, 0, 0]", "[0.4]"),
       "7:19: 'system[0].initial_states[0]' has 1 entry, but system 'orbital' has 4 states"},
      {"R-not-positive-definite", replaced("name = \"orbital\"", "name = \"orbital\"\nparams = { r = -1 }"),
       "7:16: system 'orbital': parameter 'r' must be positive, got -1"},
      {"Q-not-positive-definite", replaced("name = \"orbital\"", "name = \"orbital\"\nparams = { q = 0 }"),
       "7:16: system 'orbital': parameter 'q' must be positive, got 0"},
      {"grid-bound-dimension", replaced(kState, grid("[-0.4, -0.4, 0]", "[0.4, 0.4, 0, 0]", "[3, 3, 1, 1]")),
       "7:37: 'system[0].initial_states.grid.lower' has 3 entries, but system 'orbital' has 4 states"},
      {"grid-points-dimension", replaced(kState, grid("[-0.4, -0.4, 0, 0]", "[0.4, 0.4, 0, 0]", "[3, 3, 1]")),
       "7:92: 'system[0].initial_states.grid.points' has 3 entries, but system 'orbital' has 4 states"},
      {"grid-over-parse-limit",
       replaced(kState, grid("[-0.4, -0.4, -0.4, -0.4]", "[0.4, 0.4, 0.4, 0.4]", "[100, 100, 100, 100]")),
       "7:102: 'system[0].initial_states.grid.points' makes more than 1000000 grid points (the per-system "
       "limit)"},
      {"grid-over-max-scenarios",
       replaced(kState, grid("[-0.4, -0.4, 0, 0]", "[0.4, 0.4, 0, 0]", "[200, 200, 1, 1]")),
       "1:1: suite 'probe' expands to 40000 scenarios, more than max_scenarios = 20000 (raise max_scenarios "
       "or "
       "force the expansion)"},
      {"unknown-system", replaced("name = \"orbital\"", "name = \"orbitl\""),
       "6:8: unknown system 'orbitl' (did you mean 'orbital'?)"},
      {"unknown-strategy", replaced("name = \"lqr\"", "name = \"lqrr\""),
       "10:8: unknown terminal strategy 'lqrr' (did you mean 'lqr'?)"},
      {"bad-strategy-option", replaced("name = \"lqr\"", "name = \"avi\"\noptions = { train_samples = -3 }"),
       "11:29: strategy 'avi': option 'train_samples' must be >= 1, got -3"},
      {"negative-solver-tol", replaced("steps = 20", "steps = 20\n\n[solver.default]\ntol = -1.0\n"),
       "6:7: solver profile 'default': tol must be positive, got -1"},
      {"zero-time-limit", replaced("steps = 20", "steps = 20\nscenario_time_limit = 0"),
       "4:23: 'suite.scenario_time_limit' must be positive, got 0"},
      {"repeated-state", replaced(kState, "initial_states = [[0.1, 0, 0, 0], [0.1, -0.0, 0, 0]]"),
       "7:35: 'system[0].initial_states[1]' repeats system[0].initial_states[0]"},
  };
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("tcbench-bad-input-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  void write(const std::string& name, const std::string& contents) const {
    std::ofstream(root_ / name, std::ios::binary) << contents;
  }
  // Runs tcbench in root_ (so that messages name files relatively), stderr merged.
  [[nodiscard]] test::CommandResult tcbench(const std::string& args) const {
    return run_command("cd '" + root_.string() + "' && " + tcbench_binary() + " " + args, true);
  }
  // Every file under DIR with its contents.
  [[nodiscard]] std::map<std::string, std::string> snapshot(const std::string& dir) const {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(root_ / dir)) {
      if (!e.is_regular_file()) continue;
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream text;
      text << in.rdbuf();
      files[fs::relative(e.path(), root_).string()] = text.str();
    }
    return files;
  }

  fs::path root_;
};

// Status 2, exactly the expected single line.
void expect_refused(const test::CommandResult& r, const std::string& line) {
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, line + "\n");
}

TEST_F(BadInput, EverySuiteMistakeIsOneLineWithItsPositionAndCreatesNothing) {
  for (const auto& c : bad_files()) {
    SCOPED_TRACE(c.name);
    write(c.name + ".toml", c.contents);
    expect_refused(tcbench("run " + c.name + ".toml --out out -q"),
                   "tcbench: " + c.name + ".toml:" + c.expected);
    EXPECT_FALSE(fs::exists(root_ / "out"));
  }
}

TEST_F(BadInput, MissingFilesAndDirectories) {
  expect_refused(tcbench("run nosuchfile.toml --out out -q"),
                 "tcbench: nosuchfile.toml:1:1: cannot open the suite file");
  fs::create_directories(root_ / "adir.toml");
  expect_refused(tcbench("run adir.toml --out out -q"),
                 "tcbench: adir.toml:1:1: cannot open the suite file: it is a directory");
  expect_refused(tcbench("merge nosuchdir --out out"), "tcbench: nosuchdir: no results.csv here");
  EXPECT_FALSE(fs::exists(root_ / "out"));
}

TEST_F(BadInput, AnOutputDirectoryThatCannotBeWritten) {
  write("good.toml", kGood);
  write("afile", "not a directory");
  expect_refused(tcbench("run good.toml --out afile/sub -q"),
                 "tcbench: cannot create output directory afile/sub: Not a directory");
  expect_refused(tcbench("run good.toml --out afile -q"),
                 "tcbench: cannot create output directory afile: Not a directory");
  // Root may write anywhere an ordinary file system allows, but not into /proc.
  expect_refused(tcbench("run good.toml --out /proc/tcbench-out -q"),
                 "tcbench: cannot create output directory /proc/tcbench-out: No such file or directory");
  EXPECT_EQ(snapshot("."),
            (std::map<std::string, std::string>{{"afile", "not a directory"}, {"good.toml", kGood}}));
}

TEST_F(BadInput, BadFlags) {
  write("good.toml", kGood);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run good.toml --out out -q --jobs -1", "--jobs must be >= 0, got -1"},
      {"run good.toml --out out -q --jobs many", "Could not convert: --jobs = many"},
      {"run good.toml --out out -q --shard 0/2", "--shard: expected K/N with 1 <= K <= N, got '0/2'"},
      {"run good.toml --out out -q --shard 3/2", "--shard: expected K/N with 1 <= K <= N, got '3/2'"},
      {"run good.toml --out out -q --shard half", "--shard: expected K/N with 1 <= K <= N, got 'half'"},
      {"run good.toml --out out -q --timing-repeats 0", "--timing-repeats must be >= 1, got 0"},
      {"run good.toml --out out -q --keep-failed", "--keep-failed requires --resume"},
      {"run good.toml --out out -q --frobnicate", "The following argument was not expected: --frobnicate"},
      {"run", "suite is required"},
      {"merge nosuchdir", "--out is required"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    expect_refused(tcbench(args), "tcbench: " + message);
  }
  EXPECT_FALSE(fs::exists(root_ / "out"));
}

// The other verbs: each flag is checked before any work (training, solving) starts.
TEST_F(BadInput, EveryVerbRefusesBadFlags) {
  const std::string sim = "simulate --system orbital --terminal lqr --horizon 10 --steps 2 ";
  const std::string x0 = "--x0=0.4,-0.4,0,0";
  const std::string ka = "horizon --method ka --C 3 --rho 0.9 --eps 0.5 --vbar 50 ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"simulate --system orbital --terminal lqr --horizon 0 " + x0, "--horizon must be >= 1, got 0"},
      {sim + "--x0=0.4,-0.4,0", "--x0 has 3 entries, system 'orbital' has 4 states"},
      {sim + "--x0=0.4", "--x0 has 1 entry, system 'orbital' has 4 states"},
      {sim + "--x0=0.4,-0.4,0,0.7",
       "--x0 [0.4,-0.4,0,0.7] is outside the state box X: x4 = 0.7 must lie in [-0.5, 0.5]"},
      {"simulate --terminal lqr --horizon 10 " + x0, "--system or --terminal-file is required"},
      {sim + "--x0=nan,-0.4,0,0", "--x0: entries must be finite, got 'nan'"},
      {sim + "--x0=0.4,,0,0",
       "--x0: '' is not a number (expected comma-separated numbers, e.g. 0.4,-0.4,0,0)"},
      {"simulate --system orbital --terminal lqr --horizon 10", "--x0 is required"},
      {"simulate --system orbitl --terminal lqr --horizon 10 " + x0,
       "unknown system 'orbitl' (did you mean 'orbital'?)"},
      {"simulate --system pendulum --terminal lqr --horizon 10 " + x0,
       "unknown system 'pendulum' (valid: orbital, chen-allgower, nevistic-primbs, quadruple-tank, "
       "linear-scalar, double-integrator, linear-orbital)"},
      {"simulate --system orbital --terminal lqr --horizon 10 --steps 0 " + x0,
       "--steps must be >= 1, got 0"},
      {sim + "--reference-horizon 0 " + x0, "--reference-horizon must be >= 1, got 0"},
      {sim + "--convergence-tol -1 " + x0, "convergence tolerance must be positive and finite, got -1"},
      {sim + "--param q=0 " + x0, "system 'orbital': parameter 'q' must be positive, got 0"},
      {sim + "--param zz=1 " + x0, "system 'orbital' has no parameter 'zz' (valid: dt, x_max, u_max, q, r)"},
      {sim + "--param dtt=1 " + x0, "system 'orbital' has no parameter 'dtt' (did you mean 'dt'?)"},
      {sim + "--param q " + x0, "--param: expected key=value, got 'q'"},
      {sim + "--ipopt max_itr=3 " + x0, "--ipopt: unknown Ipopt option 'max_itr' (did you mean 'max_iter'?)"},
      {sim + "--ipopt max_iter=0.5 " + x0, "--ipopt: Ipopt option 'max_iter' takes an integer, got '0.5'"},
      {"simulate --system orbital --terminal avi --horizon 10 --set nope=1 " + x0,
       "strategy 'avi' has no option 'nope' (valid: degrees, scale_features, omega, train_samples, "
       "eval_samples, sphere_samples, seed, tolerance, max_iterations, rollout_steps, epsilon_directions, "
       "vbar, newton_max_iterations, newton_tol)"},
      {"train --system orbital --terminal avi --set omgea=0.3",
       "strategy 'avi' has no option 'omgea' (did you mean 'omega'?)"},
      {"train --system orbital --terminal avi --set train_samples=-1",
       "strategy 'avi': option 'train_samples' must be >= 1, got -1"},
      {"train --system orbital --terminal avi --set omega=abc",
       "strategy 'avi': option 'omega' must be 'auto' or a finite number, got 'abc'"},
      {"train --system orbital --terminal lqrr", "unknown terminal strategy 'lqrr' (did you mean 'lqr'?)"},
      {"train --system orbital --terminal mpc",
       "unknown terminal strategy 'mpc' (valid: none, lqr, lqr-tail, adp-pi, avi)"},
      {"train --system orbitla --terminal lqr", "unknown system 'orbitla' (did you mean 'orbital'?)"},
      {"train --system orbital", "--terminal is required"},
      {"train --system orbital --terminal lqr --param dt=inf",
       "--param dt: entries must be finite, got 'inf'"},
      {"horizon --method seed", "--method must be one of ka, avi, grune, got 'seed'"},
      {"horizon --method avii", "--method must be one of ka, avi, grune, got 'avii' (did you mean 'avi'?)"},
      {"run " + std::string(TCBENCH_SOURCE_DIR) + "/suites/quick.toml --backend ricati",
       "--backend must be one of ipopt, riccati, got 'ricati' (did you mean 'riccati'?)"},
      {"horizon --method ka", "--C is required for --method ka"},
      {ka + "--tail -1", "--tail must be >= 0, got -1"},
      {"horizon --method ka --C 0.5 --rho 0.9 --eps 0.5 --vbar 50 --tail 0", "--C must be >= 1, got 0.5"},
      {"horizon --method ka --C 3 --rho 1.5 --eps 0.5 --vbar 50 --tail 0",
       "--rho must be in (0, 1), got 1.5"},
      {"horizon --method ka --C 3 --rho 0.9 --eps nan --vbar 50 --tail 0", "--eps must be > 0, got nan"},
      {"horizon --method avi --c 1.2 --gamma 2 --eps 0.1 --vbar 50",
       "--c must be in [0, 1) (c = c_e + c_delta), got 1.2"},
      {"horizon --method avi --c 0.1 --gamma 0.5 --eps 0.1 --vbar 50", "--gamma must be > 1, got 0.5"},
      {"list --frob", "The following argument was not expected: --frob"},
      {"merge", "inputs is required"},
      {"compare nosuch.json other.json", "nosuch.json: cannot read file"},
      {"compare /dev/null /dev/null", "/dev/null:1: empty file: no header row"},
      {"frobnicate",
       "unknown command 'frobnicate' (commands: list, simulate, horizon, train, run, merge, "
       "compare, slurm)"},
      {"slurm", "suite is required"},
      {"slurm suites/quick.toml --shards 0", "--shards must be >= 1, got 0"},
      {"simulat --system orbital", "unknown command 'simulat' (did you mean 'simulate'?)"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    expect_refused(tcbench(args), "tcbench: " + message);
  }
}

// Not an error, but not silent either: a study that is parsed but not implemented says so.
TEST_F(BadInput, TheMinimalHorizonSearchRunsAndSaysWhatItFound) {
  // 20 steps are too few for orbital to converge at any N: every search ends above its range.
  write("mh.toml", kGood + "\n[studies]\nmin_horizon = { n_min = 1, n_max = 4, verify = 1 }\n");
  const auto r = tcbench("run mh.toml --out out -q");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out, "");
  const CsvTable h = read_csv_file((root_ / "out" / "horizons.csv").string());
  ASSERT_EQ(h.rows.size(), 1u);
  EXPECT_EQ(h.rows[0][*h.column("method")], "search");
  EXPECT_EQ(h.rows[0][*h.column("bound")], "above_range");
  EXPECT_EQ(h.rows[0][*h.column("horizons_tested")], "1;2;4");
  const CsvTable results = read_csv_file((root_ / "out" / "results.csv").string());
  std::size_t search_rows = 0;
  for (const auto& row : results.rows) {
    if (row[*results.column("origin")] != "search") continue;
    ++search_rows;
    EXPECT_NE(row[*results.column("message")], "");  // not converged, so it says why
    EXPECT_EQ(row[*results.column("cost_ratio")], "");
  }
  EXPECT_EQ(search_rows, 3u);  // 1, 2, 4; N = 5 is the grid's
  std::ifstream report(root_ / "out" / "report.md");
  const std::string md((std::istreambuf_iterator<char>(report)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find(" > 4 |"), std::string::npos) << md;
}

TEST_F(BadInput, TheGridLimitIsLiftedOnlyByForce) {
  write("two.toml", replaced("steps = 20", "steps = 20\nmax_scenarios = 1",
                             replaced("[[0.4, -0.4, 0, 0]]", "[[0.4, -0.4, 0, 0], [0.2, 0.3, 0, 0]]")));
  expect_refused(tcbench("run two.toml --out out -q"),
                 "tcbench: two.toml:4:17: suite 'probe' expands to 2 scenarios, more than max_scenarios = 1 "
                 "(raise max_scenarios or force the expansion)");
  EXPECT_FALSE(fs::exists(root_ / "out"));
  const auto forced = tcbench("run two.toml --out out -q --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.out;
  EXPECT_TRUE(fs::exists(root_ / "out" / "results.csv"));
}

TEST_F(BadInput, ExistingResultsAreNeverTouchedByARefusedRun) {
  write("good.toml", kGood);
  ASSERT_EQ(tcbench("run good.toml --out keep -q").exit_code, 0);
  const auto before = snapshot("keep");
  ASSERT_TRUE(before.contains("keep/results.csv"));
  write("other.toml", replaced("steps = 20", "steps = 30"));
  write("other-dimension.toml", replaced("name = \"orbital\"\n" + kState,
                                         "name = \"chen-allgower\"\ninitial_states = [[0.4, -0.4]]"));
  for (const auto& c : bad_files()) write(c.name + ".toml", c.contents);

  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run good.toml --out keep -q",
       "keep/results.csv already holds results; pass --resume to continue it or choose another --out"},
      {"run syntax.toml --out keep -q --resume",
       "syntax.toml:3:15: syntax error while parsing array: encountered end-of-file"},
      {"run nan-state.toml --out keep -q --resume",
       "nan-state.toml:7:25: 'system[0].initial_states[0][1]' must be finite, got nan"},
      {"run other.toml --out keep -q --resume",
       "keep/results.csv:2: scenario " +
           before.at("keep/results.csv").substr(before.at("keep/results.csv").find('\n') + 1, 16) +
           " is not in this suite (the suite changed or the directory belongs to another one); choose "
           "another "
           "--out"},
      {"run other-dimension.toml --out keep -q --resume",
       "keep/results.csv: its columns differ from this suite's results (written by another suite or tcbench "
       "version?); choose another --out"},
      {"run good.toml --out keep -q --resume --jobs -1", "--jobs must be >= 0, got -1"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    expect_refused(tcbench(args), "tcbench: " + message);
    EXPECT_EQ(snapshot("keep"), before);
  }

  // A results.csv damaged in the middle (not just a cut-off last row) is refused, and left as it is.
  std::ofstream(root_ / "keep" / "results.csv", std::ios::app | std::ios::binary)
      << std::string("\0\1x\n", 4) << "more\n";
  const auto damaged = snapshot("keep");
  expect_refused(tcbench("run good.toml --out keep -q --resume"),
                 "tcbench: keep/results.csv:3: NUL byte (binary data?)");
  EXPECT_EQ(snapshot("keep"), damaged);
}

}  // namespace
}  // namespace tcbench
