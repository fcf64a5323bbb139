// The declared tables of a sweep (io/results_schema.hpp): their columns as documented, rows that read
// back as written, mistakes that name file, line and column, and the timing rule by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "io/stored_record.hpp"
#include "tcbench/error.hpp"
#include "tcbench/io/results_schema.hpp"
#include "tcbench/sweep/minimal_horizons.hpp"

namespace tcbench {
namespace {

ResultRecord sample_record() {
  ResultRecord r;
  r.scenario_id = "00000000000000a1";
  r.system = "orbital";
  r.terminal = "lqr, tuned";  // a comma: quoted in the file
  r.strategy = "lqr";
  r.solver_profile = "default";
  r.backend = "riccati";
  r.horizon = 10;
  r.x0_index = 1;
  r.x0 = {0.4, -0.4};
  r.steps = 150;
  r.status = ScenarioStatus::kConverged;
  r.converged = true;
  r.closed_loop_cost = 437.161754652126;
  r.v_inf = 437.14140680233373;
  r.v_inf_status = "success";
  r.cost_ratio = 1.0000465475232398;
  r.first_converged_step = 141;
  r.final_state_norm = 6.424e-4;
  r.max_constraint_violation = 0.0;
  r.solver_failures = 0;
  r.ipopt_iterations_median = 2.0;
  r.solve_time_median_s = 0.0026;
  r.solve_time_p95_s = 0.011;
  r.solve_cpu_median_s = 0.0024;
  r.mumps_wait_s = 0.0;
  r.scenario_wall_s = 0.6;
  return r;
}

std::string table_text(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  std::string text = csv_line(header);
  for (const auto& r : rows) text += csv_line(r);
  return text;
}

TEST(ResultsSchema, ColumnsAreTheDocumentedOnes) {
  const std::vector<std::string> expected{"scenario_id",
                                          "system",
                                          "terminal",
                                          "strategy",
                                          "solver_profile",
                                          "backend",
                                          "horizon",
                                          "x0_index",
                                          "x0_1",
                                          "x0_2",
                                          "x0_3",
                                          "steps",
                                          "steps_run",
                                          "origin",
                                          "status",
                                          "converged",
                                          "closed_loop_cost",
                                          "v_inf",
                                          "v_inf_status",
                                          "cost_ratio",
                                          "first_converged_step",
                                          "final_state_norm",
                                          "max_constraint_violation",
                                          "solver_failures",
                                          "ipopt_iterations_median",
                                          "slow",
                                          "more_steps",
                                          "message",
                                          "solve_time_median_s",
                                          "solve_time_p95_s",
                                          "solve_cpu_median_s",
                                          "mumps_wait_s",
                                          "scenario_wall_s"};
  EXPECT_EQ(results_header(3), expected);
  EXPECT_EQ(results_header(3).front(), kScenarioIdColumn);
  EXPECT_EQ(horizons_header(),
            (std::vector<std::string>{"system", "terminal", "strategy", "solver_profile", "x0_index", "goal",
                                      "method", "horizons_tested", "closed_loops", "min_horizon", "bound",
                                      "monotonicity", "violated_at", "steps_limited", "theoretical_horizon",
                                      "conservatism"}));
}

TEST(ResultsSchema, OnlyTimingsEndInSeconds) {
  std::set<std::string> timings;
  for (const auto& name : results_header(4)) {
    if (is_timing_column(name)) timings.insert(name);
  }
  EXPECT_EQ(timings, (std::set<std::string>{"solve_time_median_s", "solve_time_p95_s", "solve_cpu_median_s",
                                            "mumps_wait_s", "scenario_wall_s"}));
  for (const auto& name : horizons_header()) EXPECT_FALSE(is_timing_column(name)) << name;
  EXPECT_FALSE(is_timing_column("_s"));
  EXPECT_FALSE(is_timing_column("steps"));
}

TEST(ResultsSchema, StatusesAreTheEnumsNames) {
  for (const auto s : kScenarioStatuses) EXPECT_EQ(parse_scenario_status(to_string(s)), s);
  for (const auto s :
       {ClosedLoopStatus::kConverged, ClosedLoopStatus::kNotConverged, ClosedLoopStatus::kConstraintViolated,
        ClosedLoopStatus::kSolverFailed, ClosedLoopStatus::kStopped, ClosedLoopStatus::kDiverged,
        ClosedLoopStatus::kTimeLimit}) {
    EXPECT_EQ(to_string(scenario_status(s)), to_string(s));
  }
  EXPECT_EQ(to_string(ScenarioStatus::kError), "error");
  EXPECT_FALSE(parse_scenario_status("Converged"));
}

TEST(ResultsSchema, RecordsReadBackAsWritten) {
  ResultRecord error = sample_record();
  error = ResultRecord{};
  error.scenario_id = "00000000000000a2";
  error.system = "chen-allgower";
  error.terminal = "avi";
  error.x0 = {0.1};  // a smaller system: x0_2 stays empty
  error.message = "training failed: \"bad\"\nsecond line";
  error.scenario_wall_s = 0.0;
  const auto records = std::vector<ResultRecord>{sample_record(), error};
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : records) rows.push_back(result_fields(r, 2));
  const std::string text = table_text(results_header(2), rows);
  const auto back = read_result_records(read_csv_string(text, "results.csv"));
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(result_fields(back[i], 2), rows[i]) << i;
  EXPECT_EQ(back[0].terminal, "lqr, tuned");
  EXPECT_EQ(back[0].first_converged_step, 141);
  EXPECT_EQ(back[0].status, ScenarioStatus::kConverged);
  EXPECT_EQ(back[1].status, ScenarioStatus::kError);
  EXPECT_EQ(back[1].x0, std::vector<double>{0.1});
  EXPECT_FALSE(back[1].solver_failures);
  EXPECT_TRUE(std::isnan(back[1].cost_ratio));
  // Not available is an empty field, also for infinities.
  ResultRecord inf = sample_record();
  inf.cost_ratio = std::numeric_limits<double>::infinity();
  const auto header = results_header(2);
  const auto ratio_at = std::find(header.begin(), header.end(), "cost_ratio") - header.begin();
  EXPECT_EQ(result_fields(inf, 2)[static_cast<std::size_t>(ratio_at)], "");
}

// A row handed over as its fields (a worker's answer, a row just written) decodes to the record
// results.csv gives back: an infinity is missing there, as in the file.
TEST(ResultsSchema, OneRowReadsFromItsFieldsAsFromTheFile) {
  ResultRecord inf = sample_record();
  inf.cost_ratio = std::numeric_limits<double>::infinity();
  const std::vector<std::string> fields = result_fields(inf, 2);
  const ResultRecord back = read_result_fields(fields, 2, "worker answer");
  EXPECT_EQ(result_fields(back, 2), fields);
  EXPECT_TRUE(std::isnan(back.cost_ratio));
  const auto file = read_result_records(read_csv_string(table_text(results_header(2), {fields}), "r.csv"));
  EXPECT_EQ(result_fields(file.at(0), 2), result_fields(back, 2));
  std::vector<std::string> short_row = fields;
  short_row.pop_back();
  EXPECT_THROW((void)read_result_fields(short_row, 2, "worker answer"), Error);
}

// What the sweep keeps of a row it wrote, without reading it back, is what reading it back gives.
TEST(ResultsSchema, AStoredRowIsTheRowReadBack) {
  ResultRecord r = sample_record();
  r.cost_ratio = std::numeric_limits<double>::infinity();
  r.v_inf = -std::numeric_limits<double>::infinity();
  r.final_state_norm = -0.0;
  r.x0 = {0.4, std::numeric_limits<double>::quiet_NaN(), 0.1};  // read up to the empty x0_2
  const ResultRecord stored = detail::stored_result(r, 2);
  const ResultRecord back = read_result_fields(result_fields(r, 2), 2, "row");
  EXPECT_EQ(result_fields(stored, 2), result_fields(back, 2));
  EXPECT_EQ(stored.x0, back.x0);
  EXPECT_TRUE(std::isnan(stored.cost_ratio) && std::isnan(stored.v_inf));
  EXPECT_TRUE(std::signbit(stored.final_state_norm));
  ResultRecord wide = sample_record();  // more states than the table has columns for
  wide.x0 = {1.0, 2.0, 3.0};
  EXPECT_EQ(detail::stored_result(wide, 2).x0, (std::vector<double>{1.0, 2.0}));
}

TEST(ResultsSchema, BadFieldsNameFileLineAndColumn) {
  auto error_of = [](const std::string& text) {
    try {
      (void)read_result_records(read_csv_string(text, "r.csv"));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "scenario_id,system,terminal,horizon,x0_index,status,cost_ratio\n";
  EXPECT_EQ(error_of(head + "a,s,t,5,0,converged,fast\n"),
            "r.csv:2: 'cost_ratio' must be a number, got 'fast'");
  EXPECT_EQ(error_of(head + "a,s,t,-5,0,converged,1\n"),
            "r.csv:2: 'horizon' must be a non-negative integer, got '-5'");
  EXPECT_EQ(error_of(head + "a,s,t,5,0,done,1\n"),
            "r.csv:2: 'status' must be one of converged, not_converged, constraint_violated, solver_failed, "
            "stopped, diverged, time_limit, error, crashed, got 'done'");
  EXPECT_EQ(error_of("scenario_id,system,terminal,horizon,x0_index\n"), "r.csv:1: missing column 'status'");
  EXPECT_EQ(error_of(head + "a,s,t,5,0,converged,\n"), "no error");  // optional columns may be absent
}

TEST(ResultsSchema, CertificatesJoinTheirConstantsInFirstSeenOrder) {
  const CertificateRecord lqr{"orbital",
                              "lqr",
                              "lqr",
                              138,
                              "seed B",
                              true,
                              "",
                              "seed Thm 5, reading B",
                              "Omega = [-0.12, 0.12]^4",
                              "",
                              "passed",
                              {{"gamma", 29.1}, {"epsilon", 0.72}},
                              "",
                              0.001,
                              0.001};
  const CertificateRecord tail{"orbital",
                               "tail",
                               "lqr-tail",
                               145,
                               "KA",
                               false,
                               "decay_bound",
                               "",
                               "B_eps = {x'Qx <= 1.468}",
                               "tail = 14; vbar = 50",
                               "failed",
                               {{"C", 3.7}, {"gamma", 40.7}},
                               "",
                               0.2,
                               0.2};
  const CertificateRecord failed{
      "orbital",        "avi",          "avi",         std::nullopt, "", false, "", "", "", "", "", {},
      "no convergence", kMissingNumber, kMissingNumber};
  const std::string text = certificates_text({lqr, tail, failed});
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "system,terminal,strategy,horizon,horizon_source,checks_passed,failed_checks,bound,bound_set,"
            "auto_options,horizon_audit,gamma,epsilon,C,error,offline_time_s,offline_cpu_s");
  const auto back = read_certificate_records(read_csv_string(text, "certificates.csv"));
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(certificates_text(back), text);
  EXPECT_EQ(back[1].constant("C"), 3.7);
  EXPECT_FALSE(back[0].constant("C"));  // an empty field is no constant
  EXPECT_EQ(back[2].error, "no convergence");
  EXPECT_FALSE(back[2].horizon);
  EXPECT_EQ(back[0].bound, "seed Thm 5, reading B");
  EXPECT_EQ(back[0].bound_set, "Omega = [-0.12, 0.12]^4");
  EXPECT_EQ(back[1].bound_set, "B_eps = {x'Qx <= 1.468}");
  EXPECT_EQ(back[1].auto_options, "tail = 14; vbar = 50");
  EXPECT_EQ(back[1].horizon_audit, "failed");
  // A file of an older tcbench has none of the four columns: they read as empty.
  const auto old = read_certificate_records(
      read_csv_string("system,terminal,strategy,horizon,horizon_source,checks_passed,failed_checks,gamma\n"
                      "orbital,lqr,lqr,138,seed B,true,,29.1\n",
                      "certificates.csv"));
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].bound, "");
  EXPECT_EQ(old[0].horizon_audit, "");
  EXPECT_EQ(old[0].constant("gamma"), 29.1);
  EXPECT_EQ(old[0].constants.size(), 1u);
}

ResultRecord loop(const std::string& terminal, int n, std::size_t x0, bool converged) {
  ResultRecord r;
  r.system = "s";
  r.terminal = terminal;
  r.strategy = terminal;
  r.horizon = n;
  r.x0_index = x0;
  r.converged = converged;
  r.status = converged ? ScenarioStatus::kConverged : ScenarioStatus::kNotConverged;
  return r;
}

TEST(MinimalHorizons, ReadOffTheGridPerInitialState) {
  // From state 0, t converges at every tested horizon: at most 5 (nothing below was tested). From
  // state 1 it fails at 10 and converges again from 20 on: 20, and the success at 5 below a failure is
  // a goal that is not monotone in N. u never converges: above the range.
  std::vector<ResultRecord> rows{loop("t", 5, 0, true),   loop("t", 5, 1, true),  loop("t", 10, 0, true),
                                 loop("t", 10, 1, false), loop("t", 20, 0, true), loop("t", 20, 1, true),
                                 loop("t", 40, 1, true),  loop("t", 40, 0, true), loop("u", 40, 0, false)};
  const CertificateRecord cert{"s", "t", "t", 60, "", true, "", "", "", "", "", {}, "", 0.0, 0.0};
  const auto h = grid_minimal_horizons(rows, {cert});
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].terminal, "t");
  EXPECT_EQ(h[0].x0_index, 0u);
  EXPECT_EQ(h[0].method, "grid");
  EXPECT_EQ(h[0].goal, "converges");
  EXPECT_EQ(h[0].horizons_tested, (std::vector<int>{5, 10, 20, 40}));
  EXPECT_EQ(h[0].min_horizon, 5);
  EXPECT_EQ(h[0].bound, "at_most");
  EXPECT_EQ(h[0].monotonicity, "verified");
  EXPECT_EQ(h[0].theoretical_horizon, 60);
  EXPECT_DOUBLE_EQ(h[0].conservatism, 12.0);
  EXPECT_EQ(h[1].x0_index, 1u);
  EXPECT_EQ(h[1].min_horizon, 20);
  EXPECT_EQ(h[1].bound, "at_most");  // 19 was not tested
  EXPECT_EQ(h[1].monotonicity, "violated");
  EXPECT_EQ(h[1].violated_at, 10);
  EXPECT_EQ(h[2].terminal, "u");
  EXPECT_FALSE(h[2].min_horizon);
  EXPECT_EQ(h[2].bound, "above_range");
  // The row reads back from its text.
  const std::string text = csv_line(horizons_header()) + csv_line(horizon_fields(h[1]));
  EXPECT_EQ(horizon_fields(read_horizon_records(read_csv_string(text, "h.csv"))[0]), horizon_fields(h[1]));
  EXPECT_EQ(horizon_fields(h[1])[7], "5;10;20;40");
}

}  // namespace
}  // namespace tcbench
