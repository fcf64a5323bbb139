// Terminal files (tcbench/io/terminal_file.hpp) through the library: every built-in strategy's trained
// cost survives the file bit for bit (value, gradient, Hessian and the closed loop it gives), the
// certificate comes back whole, and the codecs refuse what they cannot use, naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "tcbench/closed_loop.hpp"
#include "tcbench/io/terminal_file.hpp"
#include "tcbench/ocp/ipopt_solver.hpp"
#include "tcbench/random.hpp"
#include "tcbench/systems/catalog.hpp"
#include "tcbench/terminal/cost_codec.hpp"
#include "test_support.hpp"

namespace tcbench {
namespace {

struct Case {
  std::string strategy;
  StrategyOptions options;  // cheap settings: the test is about the file, not the training
};

// The text of a file for `trained` on orbital with the defaults.
std::string file_text(const TrainedTerminal& trained, const Problem& problem,
                      const StrategyOptions& options) {
  return terminal_file_text(trained, "orbital", resolve_parameters("orbital"), problem,
                            resolve_strategy_options(trained.strategy, options));
}

class RoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(RoundTrip, TheLoadedCostIsTheTrainedOneBitForBit) {
  const Problem problem = make_problem("orbital");
  const TrainedTerminal trained = make_strategy(GetParam().strategy, GetParam().options)->train(problem);
  const std::string text = file_text(trained, problem, GetParam().options);
  const TerminalFile file = parse_terminal_file(text, "cost.json");
  check_terminal_file_fits(file, "orbital", resolve_parameters("orbital"), problem);
  const TrainedTerminal loaded = restore_trained_terminal(file, problem);
  EXPECT_EQ(loaded.strategy, trained.strategy);
  EXPECT_EQ(file.options, resolve_strategy_options(trained.strategy, GetParam().options));

  // The same numbers at random points of the state box, compared as doubles with ==.
  SeededGenerator generator(7);
  const Matrix points = uniform_points(generator, problem.system->state_box(), 20);
  for (Eigen::Index j = 0; j < points.cols(); ++j) {
    const Vector x = points.col(j);
    EXPECT_EQ(loaded.cost->value(x), trained.cost->value(x));
    Vector g1(4), g2(4);
    Matrix H1(4, 4), H2(4, 4);
    trained.cost->gradient(x, g1);
    loaded.cost->gradient(x, g2);
    trained.cost->hessian(x, H1);
    loaded.cost->hessian(x, H2);
    EXPECT_EQ(g1, g2);
    EXPECT_EQ(H1, H2);
  }
  // The closed loop with either cost is the same, bit for bit.
  ClosedLoopSettings loop;
  loop.steps = 40;
  const Vector x0 = (Vector(4) << 0.4, -0.4, 0.0, 0.0).finished();
  IpoptOcpSolver s1, s2;
  const ClosedLoopResult a = simulate_closed_loop(problem, *trained.cost, s1, x0, 8, loop);
  const ClosedLoopResult b = simulate_closed_loop(problem, *loaded.cost, s2, x0, 8, loop);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.u, b.u);

  // The certificate, offline times and the text itself survive a second round.
  EXPECT_EQ(loaded.certificate.horizon, trained.certificate.horizon);
  EXPECT_EQ(loaded.certificate.horizon_source, trained.certificate.horizon_source);
  EXPECT_FALSE(trained.certificate.bound.empty());
  EXPECT_EQ(loaded.certificate.bound, trained.certificate.bound);
  EXPECT_EQ(loaded.certificate.bound_set, trained.certificate.bound_set);
  EXPECT_EQ(loaded.certificate.auto_options_text(), trained.certificate.auto_options_text());
  ASSERT_EQ(loaded.certificate.constants.size(), trained.certificate.constants.size());
  for (std::size_t i = 0; i < trained.certificate.constants.size(); ++i) {
    const double v = trained.certificate.constants[i].value, w = loaded.certificate.constants[i].value;
    EXPECT_TRUE(v == w || (std::isnan(v) && std::isnan(w))) << trained.certificate.constants[i].name;
  }
  EXPECT_EQ(loaded.certificate.checks.size(), trained.certificate.checks.size());
  EXPECT_EQ(loaded.offline_time_s, trained.offline_time_s);
  EXPECT_EQ(file_text(loaded, problem, GetParam().options), text);
}

INSTANTIATE_TEST_SUITE_P(
    EveryBuiltIn, RoundTrip,
    ::testing::Values(Case{"none", {}}, Case{"lqr", {{"samples", "50"}, {"check_samples", "50"}}},
                      Case{"lqr-tail", {{"tail", "6"}, {"samples", "50"}, {"check_samples", "50"}}},
                      Case{"avi",
                           {{"train_samples", "40"},
                            {"eval_samples", "50"},
                            {"epsilon_directions", "20"},
                            {"rollout_steps", "10"},
                            {"tolerance", "0.2"}}},
                      Case{"adp-pi",
                           {{"train_samples", "40"},
                            {"eval_samples", "50"},
                            {"epsilon_directions", "20"},
                            {"rollout_steps", "10"}}}),
    [](const auto& p) { return test::test_name(p.param.strategy); });

// A file of lqr on orbital as text, with `edit` applied to its JSON.
template <class Edit>
std::string edited_lqr_file(Edit edit) {
  const Problem problem = make_problem("orbital");
  const TrainedTerminal t =
      make_strategy("lqr", {{"samples", "10"}, {"check_samples", "10"}})->train(problem);
  nlohmann::json j =
      nlohmann::json::parse(file_text(t, problem, {{"samples", "10"}, {"check_samples", "10"}}));
  edit(j);
  return j.dump();
}

// The message reading and restoring the edited file gives.
template <class Edit>
std::string error_of(Edit edit) {
  const Problem problem = make_problem("orbital");
  try {
    const TerminalFile f = parse_terminal_file(edited_lqr_file(edit), "f.json");
    check_terminal_file_fits(f, "orbital", resolve_parameters("orbital"), problem);
    (void)restore_trained_terminal(f, problem);
  } catch (const TerminalFileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TerminalFile, EveryFieldIsCheckedAndNamed) {
  using J = nlohmann::json;
  EXPECT_EQ(error_of([](J& j) { j["format"] = "other"; }),
            "f.json: field 'format': must be \"tcbench-terminal-cost\", got \"other\"");
  EXPECT_EQ(error_of([](J& j) { j["system"].erase("nu"); }), "f.json: field 'system.nu': missing");
  EXPECT_EQ(error_of([](J& j) { j["system"]["parameters"]["dt"] = "0.05"; }),
            "f.json: field 'system.parameters.dt': must be a number, got string");
  EXPECT_EQ(error_of([](J& j) { j["system"]["parameters"]["mass"] = 1.0; }),
            "f.json: field 'system.parameters.mass': system 'orbital' has no parameter 'mass'");
  EXPECT_EQ(error_of([](J& j) { j["strategy"]["name"] = "lqrr"; }),
            "f.json: field 'strategy.name': unknown terminal strategy 'lqrr' (did you mean 'lqr'?)");
  // Files written before a certificate named its bound, its set and its auto options still load.
  EXPECT_EQ(error_of([](J& j) {
              for (const char* key : {"bound", "bound_set", "auto_options"}) j["certificate"].erase(key);
            }),
            "no error");
  EXPECT_EQ(error_of([](J& j) { j["strategy"]["options"].erase("omega"); }),
            "f.json: field 'strategy.options.omega': missing");
  EXPECT_EQ(error_of([](J& j) { j["strategy"]["options"]["omega"] = "-1"; }),
            "f.json: field 'strategy.options': strategy 'lqr': option 'omega' must be positive, got -1");
  const std::string asymmetric = error_of([](J& j) { j["cost"]["P"][1][0] = 0.5; });
  EXPECT_TRUE(
      asymmetric.starts_with("f.json: field 'cost.P': must be symmetric, but P[1][0] = 0.5 and P[0][1] = "))
      << asymmetric;
  EXPECT_EQ(error_of([](J& j) {
              j["cost"]["P"][3] = {1.0, 2.0};
            }),
            "f.json: field 'cost.P[3]': must have 4 entries, got 2");
  EXPECT_EQ(error_of([](J& j) { j["certificate"]["constants"][0].erase("how"); }),
            "f.json: field 'certificate.constants[0].how': missing");
  EXPECT_EQ(error_of([](J& j) { j["offline_time_s"] = -1.0; }),
            "f.json: field 'offline_time_s': must be >= 0, got -1");
  EXPECT_EQ(error_of([](J&) {}), "no error");
}

TEST(TerminalFile, NotJsonAndUnreadableFilesNameTheFile) {
  EXPECT_THROW((void)parse_terminal_file("{\"format\": ", "f.json"), TerminalFileError);
  try {
    (void)read_terminal_file("/nonexistent/cost.json");
    FAIL();
  } catch (const TerminalFileError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/cost.json: cannot read file");
  }
}

TEST(TerminalFile, CertificateValuesThatAreNotFiniteAreKept) {
  const Problem problem = make_problem("orbital");
  TrainedTerminal t = make_strategy("none")->train(problem);
  t.certificate.set("minus", -std::numeric_limits<double>::infinity());
  t.certificate.set("unknown", std::numeric_limits<double>::quiet_NaN());
  const TerminalFile f = parse_terminal_file(file_text(t, problem, {}), "f.json");
  EXPECT_EQ(f.certificate.get("minus"), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(f.certificate.get("unknown").value_or(0.0)));
}

// A strategy without a codec trains, but its costs cannot be saved.
class NoCodecStrategy final : public Strategy {
 public:
  [[nodiscard]] std::string name() const override { return "test-no-codec"; }
  [[nodiscard]] TrainedTerminal train(const Problem&) const override {
    TrainedTerminal t;
    t.strategy = name();
    t.cost = std::make_shared<ZeroTerminalCost>();
    return t;
  }
};

TEST(TerminalFile, AStrategyWithoutACodecCannotSave) {
  register_strategy({"test-no-codec", "no codec", {}},
                    [](const StrategyOptions&) -> std::unique_ptr<Strategy> {
                      return std::make_unique<NoCodecStrategy>();
                    });
  EXPECT_FALSE(cost_codec("test-no-codec"));
  EXPECT_TRUE(cost_codec("lqr"));
  const Problem problem = make_problem("orbital");
  const TrainedTerminal t = make_strategy("test-no-codec")->train(problem);
  try {
    (void)file_text(t, problem, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "strategy 'test-no-codec' registers no cost codec, so its trained costs cannot be saved");
  }
}

TEST(CostFields, ReadsWhatIsThereAndNamesWhatIsNot) {
  const nlohmann::json j = {{"n", 2}, {"x", 0.5}, {"v", {1.0, 2.0}}, {"bad", {1.0, nullptr}}, {"s", "text"}};
  const CostFields f(j, "cost");
  EXPECT_EQ(f.integer("n", 1, 3), 2);
  EXPECT_EQ(f.number("x"), 0.5);
  EXPECT_EQ(f.vector("v", 2), (Vector(2) << 1.0, 2.0).finished());
  EXPECT_EQ(f.text("s"), "text");
  const auto message = [&](auto read) -> std::string {
    try {
      read();
    } catch (const CostFieldError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(message([&] { (void)f.integer("n", 3, 4); }), "field 'cost.n': must lie in [3, 4], got 2");
  EXPECT_EQ(message([&] { (void)f.integer("x"); }), "field 'cost.x': must be an integer, got 0.5");
  EXPECT_EQ(message([&] { (void)f.vector("v", 3); }), "field 'cost.v': must have 3 entries, got 2");
  EXPECT_EQ(message([&] { (void)f.vector("bad"); }),
            "field 'cost.bad[1]': must be a finite number, got null");
  EXPECT_EQ(message([&] { (void)f.matrix("v", 2, 1); }), "field 'cost.v[0]': must be an array, got number");
  EXPECT_EQ(message([&] { (void)f.number("missing"); }), "field 'cost.missing': missing");
  EXPECT_EQ(message([&] { (void)f.flag("s"); }), "field 'cost.s': must be true or false, got string");
}

}  // namespace
}  // namespace tcbench
