// The report side: Markdown tables, the environment manifest, gnuplot plots and write_report on a
// small fixture directory written by the test.
#include "tcbench/report/report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "tcbench/error.hpp"
#include "tcbench/io/csv.hpp"
#include "tcbench/report/environment.hpp"
#include "tcbench/report/markdown.hpp"
#include "tcbench/report/plots.hpp"

namespace tcbench {
namespace {

namespace fs = std::filesystem;

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// Runs of spaces collapsed to one, so that table rows can be matched without their padding.
std::string squash(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == ' ' && !out.empty() && out.back() == ' ') continue;
    out.push_back(c);
  }
  return out;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::temp_directory_path() / ("tcbench_report_test_" + tag + "_" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// --- Markdown -------------------------------------------------------------------------------

TEST(MarkdownTable, PadsAlignsAndEscapes) {
  MarkdownTable t({{"name"}, {"value", Align::kRight}});
  t.add_row({"a", "1"});
  t.add_row({"‖x‖ long", "12345"});
  t.add_row({"pipe|here", "2"});
  EXPECT_EQ(t.render(),
            "| name       | value |\n"
            "| ---------- | ----: |\n"
            "| a          |     1 |\n"
            "| ‖x‖ long   | 12345 |\n"
            "| pipe\\|here |     2 |\n");
  EXPECT_THROW(t.add_row({"only one"}), Error);
}

TEST(MarkdownTable, MinWidthKeepsColumnsStable) {
  MarkdownTable a({{"t", Align::kRight, 8}});
  a.add_row({"1.5"});
  MarkdownTable b({{"t", Align::kRight, 8}});
  b.add_row({"1234.5"});
  EXPECT_EQ(lines_of(a.render())[0], lines_of(b.render())[0]);
  EXPECT_EQ(lines_of(a.render())[2], "|      1.5 |");
  EXPECT_EQ(lines_of(b.render())[2], "|   1234.5 |");
}

TEST(MarkdownFormat, SignificantDigitsPerKind) {
  EXPECT_EQ(format_cell(12.0, NumberKind::kInteger), "12");
  EXPECT_EQ(format_cell(1e7, NumberKind::kInteger), "10000000");
  EXPECT_EQ(format_cell(2.5, NumberKind::kInteger), "2.5");
  EXPECT_EQ(format_cell(1.234567, NumberKind::kRatio), "1.235");
  EXPECT_EQ(format_cell(3.14159265, NumberKind::kValue), "3.14159");
  EXPECT_EQ(format_cell(0.0123456, NumberKind::kTime), "0.0123");
  EXPECT_EQ(format_cell(123456.0, NumberKind::kTime), "1.23e+05");
  EXPECT_EQ(format_cell(std::nullopt, NumberKind::kValue), "n/a");
  EXPECT_EQ(format_cell(std::nan(""), NumberKind::kRatio), "n/a");
}

TEST(MarkdownText, EscapeAndCode) {
  EXPECT_EQ(markdown_escape("a_b*c|d\ne"), "a\\_b\\*c\\|d e");
  EXPECT_EQ(markdown_code("lqr"), "`lqr`");
  EXPECT_EQ(markdown_code("a`b"), "`` a`b ``");
  EXPECT_EQ(markdown_code(""), "");
  EXPECT_EQ(display_width("‖x‖"), 3u);
}

// --- Environment ----------------------------------------------------------------------------

TEST(Environment, CollectsAndRoundTrips) {
  EnvironmentOptions options;
  options.source_dir = TCBENCH_SOURCE_DIR;
  options.build_type = "Debug";
  Environment e = collect_environment(3, "parallel", options);
  EXPECT_TRUE(e.backends.empty()) << "the sweeper sets them";
  e.backends = {"ipopt", "riccati"};
  EXPECT_EQ(e.threads, 3);
  EXPECT_EQ(e.timing_mode, "parallel");
  EXPECT_EQ(e.build_type, "Debug");
  EXPECT_FALSE(e.compiler.empty());
  EXPECT_FALSE(e.compiler_version.empty());
  EXPECT_TRUE(std::regex_match(e.eigen_version, std::regex(R"(\d+\.\d+\.\d+)"))) << e.eigen_version;
  EXPECT_TRUE(std::regex_match(e.fmt_version, std::regex(R"(\d+\.\d+\.\d+)"))) << e.fmt_version;
  EXPECT_FALSE(e.tbb_version.empty());
  EXPECT_GT(e.hardware_threads, 0u);
  EXPECT_FALSE(e.os.empty());
  if (std::system("git --version >/dev/null 2>&1") == 0 &&
      fs::exists(fs::path(TCBENCH_SOURCE_DIR) / ".git")) {
    EXPECT_TRUE(std::regex_match(e.git_commit, std::regex("[0-9a-f]{40}"))) << e.git_commit;
  }
  if (std::system("dpkg-query -W coinor-libipopt1v5 >/dev/null 2>&1") == 0) {
    EXPECT_EQ(e.ipopt_version.rfind("3.", 0), 0u) << e.ipopt_version;
  }

  const nlohmann::json j = e;
  EXPECT_EQ(j.at("threads"), 3);
  EXPECT_EQ(j.at("backends"), nlohmann::json::array({"ipopt", "riccati"}));
  EXPECT_EQ(j.get<Environment>(), e);

  TempDir dir("env");
  const std::string path = (dir.path() / "environment.json").string();
  write_environment_file(path, e);
  EXPECT_EQ(read_environment_file(path), e);
}

TEST(Environment, NeverFailsOutsideAGitTree) {
  TempDir dir("nogit");
  EnvironmentOptions options;
  options.source_dir = dir.path().string();
  const Environment e = collect_environment(1, "single", options);
  EXPECT_EQ(e.git_commit, "");
  EXPECT_FALSE(e.git_dirty);
  options.source_dir = (dir.path() / "does-not-exist").string();
  EXPECT_EQ(collect_environment(1, "single", options).git_commit, "");
}

TEST(Environment, FromJsonIsTolerantButTyped) {
  const auto e =
      nlohmann::json::parse(R"({"threads": 2, "cpu_model": "X", "future_key": [1]})").get<Environment>();
  EXPECT_EQ(e.threads, 2);
  EXPECT_EQ(e.cpu_model, "X");
  EXPECT_EQ(e.compiler, "");
  try {
    (void)nlohmann::json::parse(R"({"threads": "two"})").get<Environment>();
    ADD_FAILURE() << "no error";
  } catch (const Error& err) {
    EXPECT_STREQ(err.what(), "environment: 'threads' must be an integer");
  }
  EXPECT_THROW((void)nlohmann::json::parse("[1]").get<Environment>(), Error);
  EXPECT_THROW((void)nlohmann::json::parse(R"({"backends": "ipopt"})").get<Environment>(), Error);
  TempDir dir("badjson");
  write_file(dir.path() / "environment.json", "{ not json");
  try {
    (void)read_environment_file((dir.path() / "environment.json").string());
    ADD_FAILURE() << "no error";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("environment.json: not valid JSON"), std::string::npos)
        << err.what();
  }
}

// --- Plots ----------------------------------------------------------------------------------

TEST(Plots, MissingGnuplotIsSkippedNotThrown) {
  TempDir dir("plots_missing");
  const Gnuplot g("/nonexistent/bin/gnuplot");
  EXPECT_FALSE(g.available());
  Figure f = cost_ratio_figure("cost-ratio_x", "x", {{"lqr", {1, 2, 3}, {1.5, 1.2, 1.1}}});
  const PlotResult r = g.render(f, (dir.path() / "plots").string());
  EXPECT_EQ(r.status, PlotStatus::kSkipped);
  EXPECT_EQ(r.file, "cost-ratio_x.svg");
  EXPECT_NE(r.message.find("gnuplot not found"), std::string::npos) << r.message;
  // The data and the script are still there, for rendering by hand.
  EXPECT_TRUE(fs::exists(dir.path() / "plots" / "cost-ratio_x.dat"));
  EXPECT_TRUE(fs::exists(dir.path() / "plots" / "cost-ratio_x.gp"));
  EXPECT_FALSE(fs::exists(dir.path() / "plots" / "cost-ratio_x.svg"));
  // No data: skipped without writing anything.
  const PlotResult empty = g.render(cost_ratio_figure("empty", "x", {{"a", {1.0}, {std::nan("")}}}),
                                    (dir.path() / "plots").string());
  EXPECT_EQ(empty.status, PlotStatus::kSkipped);
  EXPECT_EQ(empty.message, "no data to plot");
  EXPECT_FALSE(fs::exists(dir.path() / "plots" / "empty.gp"));
}

TEST(Plots, DataFileHasOneBlockPerSeriesAndGaps) {
  TempDir dir("plots_data");
  const Gnuplot g("/nonexistent/bin/gnuplot");
  // The cost-ratio figure plots ratio - 1 (on a log axis): 2 -> 1, 1.5 -> 0.5; a ratio of exactly 1
  // has no place on it and is a gap too.
  Figure f = cost_ratio_figure("gaps", "x",
                               {{"a", {1, 2, 3, 4}, {2.0, std::nan(""), 1.0, 1.5}},
                                {"b", {1, 2}, {3.0, 4.0}},
                                {"nothing", {1}, {std::nan("")}}});
  EXPECT_TRUE(f.panels.at(0).log_y);
  (void)g.render(f, dir.path().string());
  const std::string data = read_file(dir.path() / "gaps.dat");
  EXPECT_EQ(data,
            "# gaps (tcbench report data; one block per series)\n# series 0: a\n1 1\n\n4 0.5\n\n\n# series "
            "1: b\n1 2\n2 3\n");
  const std::string script = read_file(dir.path() / "gaps.gp");
  EXPECT_NE(script.find("index 0 using 1:2 with linespoints title 'a'"), std::string::npos) << script;
  EXPECT_NE(script.find("index 1 using 1:2 with linespoints title 'b'"), std::string::npos) << script;
  EXPECT_EQ(script.find("nothing"), std::string::npos) << script;
}

TEST(Plots, LogScaleAndStems) {
  EXPECT_TRUE(wants_log_scale({{"a", {0, 1}, {1.0, 1000.0}}}));
  EXPECT_FALSE(wants_log_scale({{"a", {0, 1}, {1.0, 10.0}}}));
  EXPECT_FALSE(wants_log_scale({{"a", {0, 1}, {-1.0, 1000.0}}}));
  EXPECT_EQ(plot_file_stem("cost ratio/orbital"), "cost_ratio_orbital");
  EXPECT_EQ(plot_file_stem(".."), "__");
}

TEST(Plots, CurveFigureChecksColumns) {
  const CsvTable t = read_csv_string("c,A,B\n0.1,10,\n0.2,20,30\n", "curve.csv");
  const Figure f = curve_figure("curve_x", "x", t, "c", {"A", "B"});
  ASSERT_EQ(f.panels.size(), 1u);
  ASSERT_EQ(f.panels[0].series.size(), 2u);
  EXPECT_TRUE(std::isnan(f.panels[0].series[1].y[0]));
  EXPECT_EQ(f.panels[0].series[1].y[1], 30.0);
  EXPECT_THROW((void)curve_figure("c", "x", t, "c", {"missing"}), Error);
  const CsvTable bad = read_csv_string("c,A\n0.1,ten\n", "bad.csv");
  try {
    (void)curve_figure("c", "x", bad, "c", {"A"});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "bad.csv:2: 'A' is not a number: 'ten'");
  }
}

TEST(Plots, RendersSvgWhenGnuplotExists) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir dir("plots_svg");
  const Gnuplot g;
  ASSERT_TRUE(g.available());
  const CsvTable a =
      read_csv_string("k,x1,x2,u1,stage_cost\n0,1,2,0.5,1\n1,0.5,1,0.2,0.3\n2,0.1,0.2,,0\n", "a.csv");
  const CsvTable b =
      read_csv_string("k,x1,x2,u1,stage_cost\n0,1,2,0.4,1\n1,0.6,1.2,0.1,0.3\n2,0.2,0.1,,0\n", "b.csv");
  const Figure states =
      trajectory_figure("states_s", "states", {{"lqr", a}, {"zero", b}}, TrajectoryPart::kStates);
  ASSERT_EQ(states.panels.size(), 2u);
  const Figure inputs =
      trajectory_figure("inputs_s", "inputs", {{"lqr", a}, {"zero", b}}, TrajectoryPart::kInputs);
  ASSERT_EQ(inputs.panels.size(), 1u);
  EXPECT_EQ(inputs.panels[0].style, PlotStyle::kSteps);
  // The last input is held until the final k, then the line ends.
  const Series& u = inputs.panels[0].series[0];
  EXPECT_EQ(u.x, (std::vector<double>{0, 1, 2, 2}));
  ASSERT_EQ(u.y.size(), 4u);
  EXPECT_EQ(u.y[2], 0.2);
  EXPECT_TRUE(std::isnan(u.y[3]));
  for (const Figure* f : {&states, &inputs}) {
    const PlotResult r = g.render(*f, dir.path().string());
    EXPECT_EQ(r.status, PlotStatus::kRendered) << r.message;
    const std::string svg = read_file(dir.path() / r.file);
    EXPECT_NE(svg.find("<svg"), std::string::npos);
  }
  // A panel without data still renders (as an empty frame).
  Figure partly = states;
  partly.name = "partly_empty";
  for (auto& series : partly.panels[1].series) std::fill(series.y.begin(), series.y.end(), std::nan(""));
  const PlotResult pe = g.render(partly, dir.path().string());
  EXPECT_EQ(pe.status, PlotStatus::kRendered) << pe.message;
  // A broken script fails with gnuplot's message instead of throwing.
  const Gnuplot fails("false");
  ASSERT_TRUE(fails.available());
  const PlotResult r = fails.render(states, dir.path().string());
  EXPECT_EQ(r.status, PlotStatus::kFailed);
  EXPECT_NE(r.message.find("exited with status 1"), std::string::npos) << r.message;
}

// --- write_report ---------------------------------------------------------------------------

constexpr const char* kResultsHeader =
    "scenario_id,system,terminal,strategy,solver_profile,backend,horizon,x0_index,x0_1,x0_2,steps,status,"
    "converged,"
    "closed_loop_cost,v_inf,v_inf_status,cost_ratio,first_converged_step,final_state_norm,"
    "max_constraint_violation,solver_failures,ipopt_iterations_median,message,solve_time_median_s,"
    "solve_time_p95_s,solve_cpu_median_s,mumps_wait_s,scenario_wall_s\n";

struct Fixture {
  std::vector<std::string> result_rows;
};

std::string result_row(const std::string& id, const std::string& terminal, int n, int x0,
                       const std::string& status, const std::string& ratio, const std::string& message,
                       const std::string& t_median = "0.002", const std::string& t_p95 = "0.004",
                       const std::string& backend = "ipopt") {
  const bool ok = status == "converged";
  return csv_line({id,
                   "lin",
                   terminal,
                   terminal == "lqr" ? "lqr" : "zero",
                   "default",
                   backend,
                   std::to_string(n),
                   std::to_string(x0),
                   x0 == 0 ? "1" : "-1",
                   "0.5",
                   "50",
                   status,
                   ok ? "true" : "false",
                   "2.5",
                   "2",
                   "succeeded",
                   ratio,
                   ok ? "12" : "",
                   "0.0001",
                   "0",
                   "0",
                   "7",
                   message,
                   t_median,
                   t_p95,
                   "0.0019",
                   "0",
                   "0.2"});
}

std::vector<std::string> fixture_rows() {
  return {
      result_row("00000000000000a1", "lqr", 5, 0, "converged", "1.25", ""),
      result_row("00000000000000a2", "lqr", 5, 1, "converged", "1.35", ""),
      result_row("00000000000000a3", "lqr", 10, 0, "converged", "1.05", ""),
      result_row("00000000000000a4", "lqr", 10, 1, "converged", "1.07", ""),
      result_row("00000000000000b1", "zero", 5, 0, "not_converged", "", ""),
      result_row("00000000000000b2", "zero", 5, 1, "error", "", "Ipopt said: bad, \"really\" | bad"),
      result_row("00000000000000b3", "zero", 10, 0, "converged", "1.5", ""),
      result_row("00000000000000b4", "zero", 10, 1, "converged", "1.7", ""),
  };
}

void write_fixture(const fs::path& dir, const std::vector<std::string>& rows) {
  std::string results = kResultsHeader;
  for (const auto& r : rows) results += r;
  write_file(dir / "results.csv", results);
  write_file(dir / "certificates.csv",
             "system,terminal,strategy,horizon,horizon_source,checks_passed,C,rho,gamma,offline_time_s,"
             "offline_cpu_s\n"
             "lin,zero,zero,,,true,,,,0.0001,0.0001\n"
             "lin,lqr,lqr,4,ka finite tail,true,3.66,0.91,1.23456789,0.5,0.49\n");
  write_file(
      dir / "horizons.csv",
      "system,terminal,strategy,solver_profile,x0_index,goal,method,horizons_tested,closed_loops,min_horizon,"
      "bound,monotonicity,violated_at,theoretical_horizon,conservatism\n"
      "lin,lqr,lqr,default,0,converges,grid,5;10,2,5,at_most,verified,,4,0.8\n"
      "lin,lqr,lqr,default,1,converges,grid,5;10,2,5,at_most,verified,,4,0.8\n"
      "lin,zero,zero,default,0,converges,grid,5;10,2,10,at_most,not_checked,,,\n"
      "lin,zero,zero,default,1,converges,grid,5;10,2,10,at_most,not_checked,,,\n");
  write_file(
      dir / "suite.toml",
      "[suite]\nname = \"fixture\"\ndescription = \"A small suite\"\n\n"
      "[[system]]\nname = \"linear-scalar\"\nlabel = \"lin\"\ninitial_states = [[0.5], [-0.5]]\nhorizons = "
      "[5, 10, 20]\n\n[[terminal]]\nname = \"none\"\nlabel = \"zero\"\n\n[[terminal]]\nname = \"lqr\"\n");
  Environment env;
  env.git_commit = "0123456789abcdef0123456789abcdef01234567";
  env.compiler = "gcc 12.2.0";
  env.build_type = "Release";
  env.optimized = true;
  env.ipopt_version = "3.11.9-2.3+b1";
  env.mumps_version = "5.5.1-1";
  env.cpu_model = "Test CPU";
  env.hardware_threads = 8;
  env.threads = 2;
  env.timing_mode = "parallel";
  write_environment_file((dir / "environment.json").string(), env);
  write_file(dir / "trajectories" / "00000000000000a3.csv",
             "k,x1,x2,u1,stage_cost\n0,1,0.5,-0.3,1.2\n1,0.4,0.2,-0.1,0.2\n2,0.1,0.05,,0\n");
  write_file(dir / "trajectories" / "00000000000000b3.csv",
             "k,x1,x2,u1,stage_cost\n0,1,0.5,0,1.2\n1,0.7,0.3,0,0.6\n2,0.2,0.1,,0\n");
  write_file(dir / "curves" / "seed_fig1.csv", "c,N_A,N_B\n0.1,12,15\n0.5,30,\n0.9,400,900\n");
}

ReportOptions no_plots() {
  ReportOptions o;
  o.plots = false;
  return o;
}

// Rows solved by another back end than Ipopt: the strategies and failures tables name it, and the
// environment lists the run's back ends. (The Ipopt rows above show neither column.)
TEST(Report, NamesTheBackEndOfRowsNotSolvedByIpopt) {
  TempDir dir("backend");
  std::vector<std::string> rows;
  for (const auto& [id, terminal, status] : {std::tuple{"00000000000000c1", "lqr", "converged"},
                                             std::tuple{"00000000000000c2", "zero", "not_converged"}}) {
    rows.push_back(result_row(id, terminal, 5, 0, status, "1.25", "", "0.002", "0.004", "riccati"));
  }
  write_fixture(dir.path(), rows);
  Environment env = read_environment_file((dir.path() / "environment.json").string());
  env.backends = {"riccati"};
  write_environment_file((dir.path() / "environment.json").string(), env);
  write_report(dir.path().string(), no_plots());
  const std::string s = squash(read_file(dir.path() / "report.md"));
  EXPECT_NE(s.find("| terminal | strategy | back end | theoretical N |"), std::string::npos) << s;
  EXPECT_NE(s.find("| `lqr` | `lqr` | `riccati` | 4 |"), std::string::npos) << s;
  EXPECT_NE(s.find("| `00000000000000c2` | `zero` | `riccati` | 5 | 0 | `not_converged` |"),
            std::string::npos);
  EXPECT_NE(s.find("| OCP back ends | `riccati` |"), std::string::npos);
}

// A sweep whose Ipopt scenarios ran in worker processes says so, and that no solve waited for the
// MUMPS lock; environment.json keeps the count.
TEST(Report, WorkerProcessesAreNamedInTheEnvironment) {
  TempDir dir("workers");
  write_fixture(dir.path(), fixture_rows());
  Environment env = read_environment_file((dir.path() / "environment.json").string());
  env.worker_processes = 2;
  write_environment_file((dir.path() / "environment.json").string(), env);
  EXPECT_EQ(read_environment_file((dir.path() / "environment.json").string()).worker_processes, 2);
  write_report(dir.path().string(), no_plots());
  const std::string s = squash(read_file(dir.path() / "report.md"));
  EXPECT_NE(s.find("| worker processes | 2 |"), std::string::npos) << s;
  EXPECT_NE(s.find("measured with 2 worker processes in parallel: Ipopt solved in processes of their own, so "
                   "no scenario waited for the MUMPS lock."),
            std::string::npos)
      << s;
  EXPECT_EQ(s.find("threads in parallel"), std::string::npos);
}

TEST(Report, TablesFailuresAndEnvironment) {
  TempDir dir("tables");
  write_fixture(dir.path(), fixture_rows());
  const ReportResult r = write_report(dir.path().string(), no_plots());
  EXPECT_EQ(r.report_path, (dir.path() / "report.md").string());
  EXPECT_EQ(r.scenarios, 8u);
  EXPECT_EQ(r.failures, 2u);
  ASSERT_EQ(r.status_counts.size(), 9u);
  EXPECT_EQ(r.status_counts[0], (std::pair<std::string, std::size_t>{"converged", 6}));
  EXPECT_EQ(r.status_counts[1], (std::pair<std::string, std::size_t>{"not_converged", 1}));
  EXPECT_EQ(r.status_counts[6], (std::pair<std::string, std::size_t>{"time_limit", 0}));
  EXPECT_EQ(r.status_counts[7], (std::pair<std::string, std::size_t>{"error", 1}));
  EXPECT_TRUE(r.plots.empty());
  EXPECT_TRUE(r.notes.empty()) << r.notes.front();

  const std::string md = read_file(dir.path() / "report.md");
  const std::string s = squash(md);
  EXPECT_EQ(md.rfind("# tcbench report: fixture\n\nA small suite\n", 0), 0u) << md.substr(0, 200);
  EXPECT_NE(s.find("| `converged` | 6 |"), std::string::npos);
  EXPECT_NE(s.find("| `not_converged` | 1 |"), std::string::npos);
  EXPECT_NE(s.find("| `diverged` | 0 |"), std::string::npos);
  EXPECT_NE(s.find("| total | 8 |"), std::string::npos);
  // Environment, with the timing explanation.
  EXPECT_NE(s.find("| git commit | `0123456789abcdef0123456789abcdef01234567` |"), std::string::npos);
  EXPECT_NE(s.find("| Ipopt | 3.11.9-2.3+b1 |"), std::string::npos);
  EXPECT_NE(s.find("| MUMPS | 5.5.1-1 |"), std::string::npos);
  EXPECT_NE(s.find("| CPU | Test CPU |"), std::string::npos);
  EXPECT_NE(s.find("| timing mode | `parallel` |"), std::string::npos);
  EXPECT_NE(s.find("MUMPS lock"), std::string::npos);
  EXPECT_NE(s.find("`tcbench run --timing`"), std::string::npos);
  EXPECT_NE(s.find("measured with 2 threads in parallel"), std::string::npos);
  // The suite echoed.
  EXPECT_NE(md.find("```toml\n[suite]\nname = \"fixture\""), std::string::npos);
  // Strategies in suite order (zero before lqr); N = 10 is the largest horizon where all converged.
  // Only grid horizons at and above 5 were tested, so the empirical N is an upper bound.
  // The bound column keys lqr's horizon; the fixture's certificates do not say what it rests on.
  const auto zero_row = s.find("| `zero` | `zero` | n/a | n/a | ≤ 10 | n/a | 1.6 | 2/2 | 2 | 4 |");
  const auto lqr_row = s.find("| `lqr` | `lqr` | 4 | [1] | ≤ 5 | 0.8 | 1.06 | 2/2 | 2 | 4 |");
  EXPECT_NE(zero_row, std::string::npos) << s;
  EXPECT_NE(lqr_row, std::string::npos) << s;
  EXPECT_LT(zero_row, lqr_row);
  EXPECT_NE(s.find("cost ratio (N = 10)"), std::string::npos);
  EXPECT_NE(
      s.find("Bound: every theoretical N rests on [1] bound not stated, constants on a set not stated."),
      std::string::npos)
      << s;
  EXPECT_NE(s.find("| `bound` | n/a | n/a |"), std::string::npos) << s;
  // Certificates: every constant, 6 significant digits, the horizon as an integer.
  EXPECT_NE(s.find("| `gamma` | n/a | 1.23457 |"), std::string::npos) << s;
  EXPECT_NE(s.find("| `horizon` | n/a | 4 |"), std::string::npos);
  // Prose goes below the table, the cell names its note.
  EXPECT_NE(s.find("| `horizon_source` | n/a | note 1 |"), std::string::npos);
  EXPECT_NE(s.find("1. `lqr` `horizon_source`: ka finite tail"), std::string::npos) << s;
  EXPECT_NE(s.find("| `offline_time_s` | 0.0001 | 0.5 |"), std::string::npos);
  // Failures: every non-converged row, sorted, with its message escaped.
  EXPECT_NE(s.find("| `00000000000000b1` | `zero` | 5 | 0 | `not_converged` | 0/50 | |"), std::string::npos)
      << s;
  EXPECT_NE(
      s.find(
          "| `00000000000000b2` | `zero` | 5 | 1 | `error` | 0/50 | Ipopt said: bad, \"really\" \\| bad |"),
      std::string::npos)
      << s;
  EXPECT_EQ(s.find("| `00000000000000a1` |"), std::string::npos);
  EXPECT_EQ(s.find("back end"), std::string::npos) << "Ipopt rows need no back-end column";
  // Plots disabled: said once, nothing embedded, nothing written.
  EXPECT_NE(md.find("Plots: not rendered (plotting disabled); the report is otherwise complete."),
            std::string::npos);
  EXPECT_EQ(md.find("!["), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "plots"));
  // Every table line is aligned: within a table all lines have the same width.
  const auto lines = lines_of(md);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].rfind("|", 0) == 0 && lines[i - 1].rfind("|", 0) == 0) {
      EXPECT_EQ(display_width(lines[i]), display_width(lines[i - 1])) << lines[i - 1] << "\n" << lines[i];
    }
  }
}

TEST(Report, DeterministicAndTimingsStayOnTheirOwnLines) {
  TempDir a("det_a");
  TempDir b("det_b");
  auto rows = fixture_rows();
  write_fixture(a.path(), rows);
  std::reverse(rows.begin(), rows.end());  // a merge may concatenate shards in any order
  write_fixture(b.path(), rows);
  (void)write_report(a.path().string(), no_plots());
  (void)write_report(b.path().string(), no_plots());
  const std::string first = read_file(a.path() / "report.md");
  EXPECT_EQ(first, read_file(b.path() / "report.md"));
  (void)write_report(a.path().string(), no_plots());
  EXPECT_EQ(first, read_file(a.path() / "report.md"));

  // Slower solves for one strategy: only that strategy's table line changes.
  rows = fixture_rows();
  for (auto& r : rows) {
    if (r.find(",lqr,") != std::string::npos) {
      const auto pos = r.find(",0.002,0.004,");
      ASSERT_NE(pos, std::string::npos);
      r.replace(pos, 13, ",0.0123,0.0456,");
    }
  }
  write_fixture(b.path(), rows);
  (void)write_report(b.path().string(), no_plots());
  const auto x = lines_of(first);
  const auto y = lines_of(read_file(b.path() / "report.md"));
  ASSERT_EQ(x.size(), y.size());
  std::vector<std::string> changed;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] != y[i]) changed.push_back(y[i]);
  }
  ASSERT_EQ(changed.size(), 1u);
  EXPECT_NE(squash(changed[0]).find("| `lqr` | `lqr` |"), std::string::npos);
  EXPECT_NE(squash(changed[0]).find("| 12.3 | 45.6 |"), std::string::npos) << changed[0];
}

TEST(Report, SaysPlotsWereSkippedWithoutGnuplot) {
  TempDir dir("nognuplot");
  write_fixture(dir.path(), fixture_rows());
  ReportOptions o;
  o.gnuplot = "/nonexistent/bin/gnuplot";
  const ReportResult r = write_report(dir.path().string(), o);
  ASSERT_FALSE(r.plots.empty());
  for (const auto& p : r.plots) EXPECT_EQ(p.status, PlotStatus::kSkipped) << p.file << ": " << p.message;
  const std::string md = read_file(dir.path() / "report.md");
  EXPECT_NE(
      md.find("Plots: skipped, gnuplot was not found (`/nonexistent/bin/gnuplot`); the report is otherwise "
              "complete."),
      std::string::npos);
  EXPECT_EQ(md.find("!["), std::string::npos);
  EXPECT_NE(squash(md).find("| `zero` | `zero` | n/a | n/a | ≤ 10 |"), std::string::npos);  // still complete
  EXPECT_TRUE(fs::exists(dir.path() / "plots" / "cost-ratio_lin.gp"));
  EXPECT_FALSE(fs::exists(dir.path() / "plots" / "cost-ratio_lin.svg"));
}

TEST(Report, EmbedsPlotsWhenGnuplotExists) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  TempDir dir("withplots");
  write_fixture(dir.path(), fixture_rows());
  const ReportResult r = write_report(dir.path().string());
  const std::vector<std::string> expected{"cost-ratio_lin.svg", "min-horizon_lin.svg", "states_lin.svg",
                                          "inputs_lin.svg", "curve_seed_fig1.svg"};
  ASSERT_EQ(r.plots.size(), expected.size());
  const std::string md = read_file(dir.path() / "report.md");
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(r.plots[i].file, expected[i]);
    EXPECT_EQ(r.plots[i].status, PlotStatus::kRendered) << r.plots[i].message;
    EXPECT_NE(md.find("](plots/" + expected[i] + ")"), std::string::npos) << expected[i];
    EXPECT_NE(read_file(dir.path() / "plots" / expected[i]).find("<svg"), std::string::npos) << expected[i];
  }
  EXPECT_NE(md.find("Plots: 5 rendered with gnuplot."), std::string::npos);
  EXPECT_NE(md.find("closed-loop states, N = 10, initial state 0"), std::string::npos);
  // The trajectory data holds one block per terminal, in suite order.
  const std::string data = read_file(dir.path() / "plots" / "states_lin.dat");
  EXPECT_LT(data.find("# series 0: zero"), data.find("# series 1: lqr"));
}

TEST(Report, TrajectorySelectionAndMissingFiles) {
  TempDir dir("traj");
  write_fixture(dir.path(), fixture_rows());
  ReportOptions o;
  o.gnuplot = "/nonexistent/bin/gnuplot";
  o.trajectory_horizon = 5;
  const ReportResult r = write_report(dir.path().string(), o);
  const std::string md = read_file(dir.path() / "report.md");
  EXPECT_NE(md.find("No trajectory file at N = 5, initial state 0 for: `zero`, `lqr`."), std::string::npos)
      << md;
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("no trajectory file"), std::string::npos);
  for (const auto& p : r.plots) EXPECT_EQ(p.file.find("states_"), std::string::npos);
}

TEST(Report, ACertificateThatDoesNotHoldIsSaidInWords) {
  TempDir dir("invalid_certificate");
  write_fixture(dir.path(), fixture_rows());
  write_file(dir.path() / "certificates.csv",
             "system,terminal,strategy,horizon,horizon_source,checks_passed,failed_checks,x_box_vf_min,"
             "x_box_below_stage_fraction\n"
             "lin,zero,zero,,seed formula does not apply (c = 2.6),false,horizon_bound_applies; "
             "vf_nonnegative_on_x,-980.5,0.4345\n"
             "lin,lqr,lqr,4,ka finite tail,false,vf_nonnegative_on_x,0.25,0\n");
  write_report(dir.path().string(), no_plots());
  const std::string md = read_file(dir.path() / "report.md");
  EXPECT_NE(md.find("* The certificate of `zero` does not hold: its horizon bound does not apply (see its "
                    "horizon_source); V_f is negative on part of the state box X (min -980.5; below l(x, 0) "
                    "on 43.5 % of it)"),
            std::string::npos)
      << md;
  // A finite, non-negative minimum with the check failed: V_f was not finite somewhere.
  EXPECT_NE(
      md.find("* The certificate of `lqr` does not hold: V_f is not finite at some samples of the state "
              "box X."),
      std::string::npos)
      << md;
  EXPECT_NE(squash(md).find("| `failed_checks` | note "), std::string::npos) << md;
}

// Horizons of different bounds, or of one bound on different sets, get different keys, and the table
// says they are not ranked against each other; a gamma that does not bound the values is said in words.
TEST(Report, TheoreticalHorizonsSayWhatTheyRestOn) {
  TempDir dir("bounds");
  write_fixture(dir.path(), fixture_rows());
  write_file(dir.path() / "certificates.csv",
             "system,terminal,strategy,horizon,horizon_source,checks_passed,failed_checks,bound,bound_set,"
             "auto_options,horizon_audit,gamma,value_ratio_max,value_ratio_horizon\n"
             "lin,zero,zero,3,grune,true,,Grune sharp alpha_N,linearisation at the origin (local),,"
             "not checked,,,\n"
             "lin,lqr,lqr,4,seed,true,,\"seed Thm 5, reading B\","
             "\"Omega = [-0.5, 0.5]^1\",omega = 0.5; vbar = 1,failed,1.5,2.25,8\n");
  write_report(dir.path().string(), no_plots());
  const std::string md = read_file(dir.path() / "report.md");
  const std::string s = squash(md);
  // The theoretical N comes from the fixture's horizons.csv (none for zero), the key from its certificate.
  EXPECT_NE(s.find("| `zero` | `zero` | n/a | [1] |"), std::string::npos) << s;
  EXPECT_NE(s.find("| `lqr` | `lqr` | 4 | [2] not backed |"), std::string::npos) << s;
  EXPECT_NE(
      s.find("Bound: [1] Grune sharp alpha\\_N, constants on linearisation at the origin (local) (`zero`); "
             "[2] seed Thm 5, reading B, constants on Omega = \\[-0.5, 0.5\\]^1 (`lqr`). Theoretical N and "
             "conservatism compare only within one bound"),
      std::string::npos)
      << s;
  EXPECT_NE(s.find("are not ranked against each other"), std::string::npos);
  EXPECT_NE(s.find("| `bound_set` | linearisation at the origin (local) | Omega = \\[-0.5, 0.5\\]^1 |"),
            std::string::npos)
      << s;
  EXPECT_NE(md.find("`lqr` `auto_options`: omega = 0.5; vbar = 1"), std::string::npos) << md;
  // The audit judges the horizon, not the cost: the certificate holds, its horizon is not backed.
  EXPECT_EQ(md.find("The certificate of `lqr` does not hold"), std::string::npos) << md;
  EXPECT_NE(
      md.find("* The theoretical N = 4 of `lqr` is not backed: its gamma (1.5) does not bound the value "
              "functions V_N' / l(x, 0) on B_eps that its horizon formula needs (largest ratio 2.25 at "
              "N' = 8)."),
      std::string::npos)
      << md;
  EXPECT_NE(s.find("`not backed`: tcbench's audit found"), std::string::npos) << s;
  EXPECT_NE(s.find("| `horizon_audit` | not checked | failed |"), std::string::npos) << s;
}

TEST(Report, OptionalFilesMayBeMissing) {
  TempDir dir("minimal");
  write_file(dir.path() / "results.csv", std::string(kResultsHeader) + fixture_rows()[0]);
  const ReportResult r = write_report(dir.path().string(), no_plots());
  EXPECT_EQ(r.scenarios, 1u);
  EXPECT_EQ(r.notes.size(), 4u);  // suite.toml, horizons.csv, certificates.csv, environment.json
  const std::string md = read_file(dir.path() / "report.md");
  EXPECT_NE(md.find("# tcbench report: tcbench\\_report\\_test\\_minimal\\_"), std::string::npos);
  EXPECT_NE(md.find("environment.json not found"), std::string::npos);
  EXPECT_NE(md.find("certificates.csv not found"), std::string::npos);
  EXPECT_NE(squash(md).find("| `lqr` | `lqr` | n/a | n/a | n/a | n/a | 1.25 | 1/1 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("None: every grid scenario converged."), std::string::npos);
}

TEST(Report, MalformedInputsNameFileAndLine) {
  TempDir dir("malformed");
  write_fixture(dir.path(), fixture_rows());
  const std::string results = (dir.path() / "results.csv").string();
  write_file(results, std::string(kResultsHeader) + fixture_rows()[0] + "truncated,row\n");
  try {
    (void)write_report(dir.path().string(), no_plots());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), results + ":3: row has 2 fields, header has 28");
  }
  write_file(results, "scenario_id,system,terminal,horizon,x0_index\n");
  try {
    (void)write_report(dir.path().string(), no_plots());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), results + ":1: missing column 'status'");
  }
  write_file(results, std::string(kResultsHeader) + result_row("x", "lqr", 5, 0, "converged", "fast", ""));
  try {
    (void)write_report(dir.path().string(), no_plots());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), results + ":2: 'cost_ratio' must be a number, got 'fast'");
  }
  fs::remove(results);
  EXPECT_THROW((void)write_report(dir.path().string(), no_plots()), Error);
  // A broken trajectory or curve file fails only its plot.
  write_fixture(dir.path(), fixture_rows());
  write_file(dir.path() / "curves" / "seed_fig1.csv", "c,N\n0.1,\"open\n");
  ReportOptions o;
  o.gnuplot = "/nonexistent/bin/gnuplot";
  const ReportResult r = write_report(dir.path().string(), o);
  ASSERT_FALSE(r.plots.empty());
  EXPECT_EQ(r.plots.back().status, PlotStatus::kFailed);
  EXPECT_NE(r.plots.back().message.find("seed_fig1.csv:2: unterminated quoted field"), std::string::npos)
      << r.plots.back().message;
}

TEST(Report, CostRatioByHorizonCurveTableNotesAndQuadraticParts) {
  TempDir dir("paper_parts");
  write_fixture(dir.path(), fixture_rows());
  // P of lqr = diag(2, 1); zero has P = 0, so its distance to P_lqr is exactly 1.
  write_file(dir.path() / "quadratic_parts.csv",
             "system,terminal,strategy,row,p1,p2\n"
             "lin,zero,zero,1,0,0\nlin,zero,zero,2,0,0\nlin,lqr,lqr,2,0,1\nlin,lqr,lqr,1,2,0\n");
  write_file(dir.path() / "notes.md", "## Where we differ\n\nVerbatim *text*.\n");
  (void)write_report(dir.path().string(), no_plots());
  const std::string md = read_file(dir.path() / "report.md");
  const std::string s = squash(md);
  // Cost ratio by horizon: medians over the converged initial states; zero at N = 5 converged nowhere.
  EXPECT_NE(s.find("| 5 | none of 2 | 1.3 |"), std::string::npos) << s;
  EXPECT_NE(s.find("| 10 | 1.6 | 1.06 |"), std::string::npos) << s;
  // Curve table: all three points (few rows), empty field as n/a.
  EXPECT_NE(s.find("| 0.5 | 30 | n/a |"), std::string::npos) << s;
  // Quadratic parts against the lqr terminal's P; eigenvalues ascending.
  EXPECT_NE(s.find("| `zero` | `zero` | 1 | 0, 0 |"), std::string::npos) << s;
  EXPECT_NE(s.find("| `lqr` | `lqr` | 0 | 1, 2 |"), std::string::npos) << s;
  // The notes file, verbatim, last.
  EXPECT_NE(md.find("## Where we differ\n\nVerbatim *text*.\n"), std::string::npos);
  EXPECT_EQ(md.substr(md.size() - 17), "Verbatim *text*.\n");
}

TEST(Report, SeedTheorem5BoundAgainstHandComputedValues) {
  TempDir dir("theorem5");
  // gamma = 2, epsilon = 1, vbar = 1: N_0 = 0, rho_gamma = 1/2; c_e = c_delta = 0.1: c_N = 0.25, so
  // c_V = 1 - 0.25 * 2 * 0.5^N and alpha = c_V / 1.1: N = 1: 0.75 / 1.1 = 0.6818, bound 1.467;
  // N = 2: 0.875 / 1.1 = 0.7955, bound 1.257. N_vbar: 0 (reading B), 1 (reading A).
  std::vector<std::string> rows = {
      result_row("00000000000000c1", "avi", 1, 0, "converged", "1.1", ""),
      result_row("00000000000000c2", "avi", 1, 1, "converged", "1.2", ""),
      result_row("00000000000000c3", "avi", 2, 0, "converged", "1.05", ""),
      result_row("00000000000000c4", "avi", 2, 1, "not_converged", "", ""),
  };
  write_fixture(dir.path(), rows);
  write_file(dir.path() / "certificates.csv",
             "system,terminal,strategy,horizon,horizon_source,checks_passed,c_e,c_delta,gamma,epsilon,vbar,"
             "horizon_a,horizon_b,offline_time_s,offline_cpu_s\n"
             "lin,avi,zero,0,seed,true,0.1,0.1,2,1,1,1,0,0.1,0.1\n");
  (void)write_report(dir.path().string(), no_plots());
  const std::string s = squash(read_file(dir.path() / "report.md"));
  EXPECT_NE(s.find("### Performance bound of the seed's Theorem 5"), std::string::npos) << s;
  // V_inf = 2 in every fixture row, above vbar = 1: no initial state is inside X_vbar.
  EXPECT_NE(s.find("| 1 | 0.6818 | 1.467 | yes | no | 1.2 | 2/2 | 0/2 |"), std::string::npos) << s;
  EXPECT_NE(s.find("| 2 | 0.7955 | 1.257 | yes | yes | 1.05 | 1/2 | 0/2 |"), std::string::npos) << s;
}

TEST(Report, TrajectoryFiguresFromTheSuite) {
  TempDir dir("figures");
  write_fixture(dir.path(), fixture_rows());
  write_file(dir.path() / "suite.toml",
             "[suite]\nname = \"fixture\"\n\n[[system]]\nname = \"linear-scalar\"\nlabel = "
             "\"lin\"\ninitial_states = [[0.5], [-0.5]]\nhorizons = [5, 10, 20]\n\n"
             "[[terminal]]\nname = \"none\"\nlabel = \"zero\"\n\n[[terminal]]\nname = "
             "\"lqr\"\n\n[[report.trajectories]]\nlabel = \"fig3\"\ntitle = \"Fig. 3\"\n"
             "system = \"lin\"\nhorizon = 10\nterminals = [\"lqr\", \"zero\"]\n\n"
             "[[report.trajectories]]\nlabel = \"other\"\nsystem = \"lin\"\nhorizon = 5\n");
  ReportOptions o;
  o.gnuplot = "/nonexistent/bin/gnuplot";
  const ReportResult r = write_report(dir.path().string(), o);
  const std::string md = read_file(dir.path() / "report.md");
  const std::string s = squash(md);
  EXPECT_NE(s.find("### Figure `fig3`\n\nFig. 3\n"), std::string::npos) << s;
  // In the figure's order, with the scenario of each line.
  const auto lqr = s.find("| `lqr` | `converged` | 1.05 | `00000000000000a3` |");
  const auto zero = s.find("| `zero` | `converged` | 1.5 | `00000000000000b3` |");
  EXPECT_NE(lqr, std::string::npos) << s;
  EXPECT_LT(lqr, zero);
  // N = 5 has no trajectory files: said, and no plot attempted for it.
  EXPECT_NE(s.find("No trajectory file at N = 5, initial state 0 for: `zero`, `lqr`."), std::string::npos)
      << s;
  bool found = false;
  for (const auto& p : r.plots) found = found || p.file.find("figure-fig3_states") != std::string::npos;
  EXPECT_TRUE(found);
}

TEST(Report, HorizonMatchAgainstAReferenceClosedLoop) {
  TempDir dir("match");
  std::vector<std::string> rows = fixture_rows();
  // zero at N = 20 is at least as good as lqr at N = 10 from both initial states (1.04 <= 1.05, 1.07
  // <= 1.07); at N = 10 it is not (1.5 > 1.05), and at N = 5 it did not converge.
  rows.push_back(result_row("00000000000000b5", "zero", 20, 0, "converged", "1.04", ""));
  rows.push_back(result_row("00000000000000b6", "zero", 20, 1, "converged", "1.07", ""));
  write_fixture(dir.path(), rows);
  write_file(dir.path() / "suite.toml",
             "[suite]\nname = \"fixture\"\n\n[[system]]\nname = \"linear-scalar\"\nlabel = "
             "\"lin\"\ninitial_states = [[0.5], [-0.5]]\nhorizons = [5, 10, 20]\n\n"
             "[[terminal]]\nname = \"none\"\nlabel = \"zero\"\n\n[[terminal]]\nname = "
             "\"lqr\"\n\n[[report.horizon_match]]\nsystem = \"lin\"\nterminal = \"lqr\"\n"
             "horizon = 10\n");
  (void)write_report(dir.path().string(), no_plots());
  const std::string s = squash(read_file(dir.path() / "report.md"));
  EXPECT_NE(s.find("### Horizon needed to match a reference closed loop"), std::string::npos) << s;
  EXPECT_NE(s.find("Reference: cost ratio at most 1.07 over the 2 initial states."), std::string::npos) << s;
  EXPECT_NE(s.find("| `zero` | 20 | 20 | 1.07 | 5..20 (3) |"), std::string::npos) << s;
}

}  // namespace
}  // namespace tcbench
