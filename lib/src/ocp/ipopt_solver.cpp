// The only translation unit that includes Ipopt headers.
#include "tcbench/ocp/ipopt_solver.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <IpIpoptApplication.hpp>
#include <IpRegOptions.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <charconv>
#include <cmath>
#include <mutex>
#include <sstream>

#include "ocp/non_finite_probe.hpp"
#include "ocp/ocp_layout.hpp"
#include "tcbench/error.hpp"
#include "tcbench/ocp/mumps_lock.hpp"
#include "tcbench/spelling.hpp"
#include "tcbench/stopwatch.hpp"

namespace tcbench {
namespace {

using Ipopt::Index;
using Ipopt::Number;

constexpr double kIpoptInfinity = 2e19;  // Ipopt treats |bound| >= 1e19 as no bound

double finite_or_inf(double v) { return std::isfinite(v) ? v : (v > 0 ? kIpoptInfinity : -kIpoptInfinity); }

SolveStatus map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return SolveStatus::kSuccess;
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::kAcceptable;
    case Ipopt::Infeasible_Problem_Detected:
      return SolveStatus::kInfeasible;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return SolveStatus::kSearchDirectionTooSmall;
    case Ipopt::Diverging_Iterates:
      return SolveStatus::kDivergingIterates;
    case Ipopt::User_Requested_Stop:
      return SolveStatus::kUserStop;
    case Ipopt::Feasible_Point_Found:
      return SolveStatus::kFeasiblePointFound;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolveStatus::kMaxIterations;
    case Ipopt::Restoration_Failed:
      return SolveStatus::kRestorationFailed;
    case Ipopt::Error_In_Step_Computation:
      return SolveStatus::kStepComputationError;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolveStatus::kMaxCpuTime;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return SolveStatus::kNotEnoughDegreesOfFreedom;
    case Ipopt::Invalid_Problem_Definition:
      return SolveStatus::kInvalidProblemDefinition;
    case Ipopt::Invalid_Option:
      return SolveStatus::kInvalidOption;
    case Ipopt::Invalid_Number_Detected:
      return SolveStatus::kInvalidNumberDetected;
    case Ipopt::Unrecoverable_Exception:
      return SolveStatus::kUnrecoverableException;
    case Ipopt::NonIpopt_Exception_Thrown:
      return SolveStatus::kNonIpoptException;
    case Ipopt::Insufficient_Memory:
      return SolveStatus::kInsufficientMemory;
    case Ipopt::Internal_Error:
      return SolveStatus::kInternalError;
  }
  return SolveStatus::kInternalError;
}

// Multiple-shooting NLP in the layout of ocp/ocp_layout.hpp: every Hessian block of the Lagrangian is a
// dense lower triangle over consecutive indices. Constraints g_k = f(x_k, u_k) - x_{k+1} = 0.
class OcpTnlp final : public Ipopt::TNLP {
 public:
  OcpTnlp(int nx, int nu, int horizon)
      : lay_{nx, nu, horizon},
        x_next_(nx),
        A_(nx, nx),
        B_(nx, nu),
        H_(nx + nu, nx + nu),
        Hf_(nx, nx),
        grad_x_(nx),
        grad_u_(nu),
        x0_(nx) {}

  void set_request(const Problem* problem, const TerminalCost* terminal, const VectorView& x0,
                   const PrimalDual* warm) {
    problem_ = problem;
    terminal_ = terminal;
    x0_ = x0;
    warm_ = warm;
    non_finite_.reset();
  }

  [[nodiscard]] const detail::OcpLayout& layout() const { return lay_; }
  [[nodiscard]] const PrimalDual& result() const { return result_; }
  [[nodiscard]] double objective() const { return objective_; }
  /// The first non-finite value an evaluation of this solve met (tcbench/non_finite.hpp).
  [[nodiscard]] const std::optional<NonFiniteValue>& non_finite() const { return non_finite_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = lay_.num_variables();
    m = lay_.num_constraints();
    nnz_jac_g = lay_.horizon * (lay_.nx * lay_.nu + lay_.nx) + (lay_.horizon - 1) * lay_.nx * lay_.nx;
    nnz_h_lag = tri(lay_.nu) + (lay_.horizon - 1) * tri(lay_.nb()) + tri(lay_.nx);
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* z_l, Number* z_u, Index m, Number* g_l, Number* g_u) override {
    Eigen::Map<Vector> lower(z_l, n), upper(z_u, n);
    detail::box_bounds(lay_, *problem_->system, lower, upper);
    const auto ipopt_bound = [](double b) { return finite_or_inf(b); };
    lower = lower.unaryExpr(ipopt_bound);
    upper = upper.unaryExpr(ipopt_bound);
    for (int j = 0; j < m; ++j) g_l[j] = g_u[j] = 0.0;
    return true;
  }

  bool get_starting_point(Index n, bool init_z, Number* z, bool init_bound_mult, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (warm_ != nullptr) {
      if (init_z) Eigen::Map<Vector>(z, n) = warm_->z;
      if (init_bound_mult) {
        Eigen::Map<Vector>(z_L, n) = warm_->z_lower;
        Eigen::Map<Vector>(z_U, n) = warm_->z_upper;
      }
      if (init_lambda) Eigen::Map<Vector>(lambda, m) = warm_->lambda;
      return true;
    }
    // The cold start of ocp/ocp_layout.hpp, written through Ipopt's flags of what it asks for.
    if (init_z) detail::cold_start_primal(lay_, x0_, Eigen::Map<Vector>(z, n));
    if (init_bound_mult) {
      Eigen::Map<Vector>(z_L, n).setZero();
      Eigen::Map<Vector>(z_U, n).setZero();
    }
    if (init_lambda) Eigen::Map<Vector>(lambda, m).setZero();
    return true;
  }

  bool eval_f(Index, const Number* z, bool, Number& obj) override {
    const StageCost& cost = problem_->cost;
    double total = cost.value(x0_, u_at(z, 0));
    for (int k = 1; k < lay_.horizon; ++k) total += cost.value(x_at(z, k), u_at(z, k));
    total += terminal_->value(x_at(z, lay_.horizon));
    obj = total;
    return finite_or_noted(std::isfinite(obj), z, nullptr,
                           bit(ModelFunction::kStageCost) | bit(ModelFunction::kTerminalCost));
  }

  bool eval_grad_f(Index n, const Number* z, bool, Number* grad) override {
    const StageCost& cost = problem_->cost;
    Eigen::Map<Vector> g(grad, n);
    cost.gradient(x0_, u_at(z, 0), grad_x_, g.segment(lay_.u_index(0), lay_.nu));
    for (int k = 1; k < lay_.horizon; ++k) {
      cost.gradient(x_at(z, k), u_at(z, k), g.segment(lay_.x_index(k), lay_.nx),
                    g.segment(lay_.u_index(k), lay_.nu));
    }
    terminal_->gradient(x_at(z, lay_.horizon), g.segment(lay_.x_index(lay_.horizon), lay_.nx));
    return finite_or_noted(g.allFinite(), z, nullptr,
                           bit(ModelFunction::kStageCost) | bit(ModelFunction::kTerminalGradient));
  }

  bool eval_g(Index, const Number* z, bool, Index m, Number* g) override {
    const System& sys = *problem_->system;
    Eigen::Map<Vector> out(g, m);
    for (int k = 0; k < lay_.horizon; ++k) {
      sys.step(k == 0 ? VectorView(x0_) : VectorView(x_at(z, k)), u_at(z, k), x_next_);
      out.segment(lay_.g_index(k), lay_.nx) = x_next_ - x_at(z, k + 1);
    }
    return finite_or_noted(out.allFinite(), z, nullptr, bit(ModelFunction::kDynamics));
  }

  bool eval_jac_g(Index, const Number* z, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    Index e = 0;
    if (values == nullptr) {
      for (int k = 0; k < lay_.horizon; ++k) {
        const int r0 = lay_.g_index(k);
        for (int r = 0; r < lay_.nx; ++r) {
          if (k > 0) {
            for (int c = 0; c < lay_.nx; ++c, ++e) set_entry(rows, cols, e, r0 + r, lay_.x_index(k) + c);
          }
          for (int c = 0; c < lay_.nu; ++c, ++e) set_entry(rows, cols, e, r0 + r, lay_.u_index(k) + c);
          set_entry(rows, cols, e++, r0 + r, lay_.x_index(k + 1) + r);
        }
      }
      return true;
    }
    const System& sys = *problem_->system;
    for (int k = 0; k < lay_.horizon; ++k) {
      sys.linearize(k == 0 ? VectorView(x0_) : VectorView(x_at(z, k)), u_at(z, k), x_next_, A_, B_);
      for (int r = 0; r < lay_.nx; ++r) {
        if (k > 0) {
          for (int c = 0; c < lay_.nx; ++c) values[e++] = A_(r, c);
        }
        for (int c = 0; c < lay_.nu; ++c) values[e++] = B_(r, c);
        values[e++] = -1.0;
      }
    }
    // Ipopt does not test derivatives itself (check_derivatives_for_naninf is off): a non-finite one
    // shows up later as a failed step. Noted only; the return value stays what Ipopt always got.
    (void)finite_or_noted(Eigen::Map<const Vector>(values, e).allFinite(), z, nullptr,
                          bit(ModelFunction::kJacobian));
    return true;
  }

  bool eval_h(Index, const Number* z, bool, Number sigma, Index, const Number* lambda, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    Index e = 0;
    if (values == nullptr) {
      lower_triangle_structure(lay_.u_index(0), lay_.nu, rows, cols, e);
      for (int k = 1; k < lay_.horizon; ++k)
        lower_triangle_structure(lay_.x_index(k), lay_.nb(), rows, cols, e);
      lower_triangle_structure(lay_.x_index(lay_.horizon), lay_.nx, rows, cols, e);
      return true;
    }
    const System& sys = *problem_->system;
    const Matrix& Q = problem_->cost.Q();
    const Matrix& R = problem_->cost.R();
    for (int k = 0; k < lay_.horizon; ++k) {
      const Eigen::Map<const Vector> lam(lambda + lay_.g_index(k), lay_.nx);
      sys.lambda_hessian(k == 0 ? VectorView(x0_) : VectorView(x_at(z, k)), u_at(z, k), lam, H_);
      H_.topLeftCorner(lay_.nx, lay_.nx) += (2.0 * sigma) * Q;
      H_.bottomRightCorner(lay_.nu, lay_.nu) += (2.0 * sigma) * R;
      if (k == 0) {
        lower_triangle_values(H_.bottomRightCorner(lay_.nu, lay_.nu), values, e);
      } else {
        lower_triangle_values(H_, values, e);
      }
    }
    terminal_->hessian(x_at(z, lay_.horizon), Hf_);
    Hf_ *= sigma;
    lower_triangle_values(Hf_, values, e);
    (void)finite_or_noted(Eigen::Map<const Vector>(values, e).allFinite(), z, lambda,
                          bit(ModelFunction::kLambdaHessian) | bit(ModelFunction::kTerminalHessian));
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* z, const Number* z_L, const Number* z_U,
                         Index m, const Number*, const Number* lambda, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result_.z = Eigen::Map<const Vector>(z, n);
    result_.z_lower = Eigen::Map<const Vector>(z_L, n);
    result_.z_upper = Eigen::Map<const Vector>(z_U, n);
    result_.lambda = Eigen::Map<const Vector>(lambda, m);
    objective_ = obj_value;
  }

 private:
  static int tri(int d) { return d * (d + 1) / 2; }
  static void set_entry(Index* rows, Index* cols, Index e, int r, int c) {
    rows[e] = r;
    cols[e] = c;
  }
  static void lower_triangle_structure(int start, int dim, Index* rows, Index* cols, Index& e) {
    for (int r = 0; r < dim; ++r) {
      for (int c = 0; c <= r; ++c, ++e) set_entry(rows, cols, e, start + r, start + c);
    }
  }
  template <class M>
  static void lower_triangle_values(const M& block, Number* values, Index& e) {
    for (int r = 0; r < block.rows(); ++r) {
      for (int c = 0; c <= r; ++c) values[e++] = block(r, c);
    }
  }
  Eigen::Map<const Vector> u_at(const Number* z, int k) const { return {z + lay_.u_index(k), lay_.nu}; }
  Eigen::Map<const Vector> x_at(const Number* z, int k) const { return {z + lay_.x_index(k), lay_.nx}; }

  // `finite`; when false, remembers the first non-finite value among `which` at z (and the multipliers
  // `lambda` of the dynamics, for the Hessian), unless this solve met one before.
  bool finite_or_noted(bool finite, const Number* z, const Number* lambda, ModelFunctions which) {
    if (finite || non_finite_) return finite;
    non_finite_ = detail::first_non_finite_in_ocp(
        *problem_, *terminal_, lay_.horizon,
        [&](int k) {
          detail::OcpPoint p;
          p.x = k == 0 ? x0_ : Vector(x_at(z, k));
          if (k == lay_.horizon) return p;
          p.u = u_at(z, k);
          if (lambda != nullptr) p.lambda = Eigen::Map<const Vector>(lambda + lay_.g_index(k), lay_.nx);
          return p;
        },
        which);
    return finite;
  }

  detail::OcpLayout lay_;
  const Problem* problem_ = nullptr;
  const TerminalCost* terminal_ = nullptr;
  const PrimalDual* warm_ = nullptr;
  // Workspace, allocated once per structure so that callbacks never allocate.
  Vector x_next_;
  Matrix A_, B_, H_, Hf_;
  Vector grad_x_, grad_u_;
  Vector x0_;
  PrimalDual result_;
  double objective_ = 0.0;
  std::optional<NonFiniteValue> non_finite_;
};

}  // namespace

namespace {

// `text` as a T when the whole of it parses as one.
template <typename T>
std::optional<T> parse_whole(const std::string& text) {
  T v{};
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || p != end) return std::nullopt;
  return v;
}

// A numeric option's value: it must parse as a T (`kind` names it) and lie in the option's range.
template <typename T, typename InRange>
std::optional<std::string> numeric_value_problem(const std::string& name, const std::string& value,
                                                 std::string_view kind, const InRange& in_range) {
  const auto v = parse_whole<T>(value);
  if (!v) return fmt::format("Ipopt option '{}' takes {}, got '{}'", name, kind, value);
  if (!in_range(*v)) return fmt::format("Ipopt option '{}' = {} is outside its valid range", name, value);
  return std::nullopt;
}

std::optional<std::string> option_value_problem(const Ipopt::RegisteredOption& option,
                                                const std::string& name, const std::string& value) {
  switch (option.Type()) {
    case Ipopt::OT_Number:
      return numeric_value_problem<double>(name, value, "a number",
                                           [&](double d) { return option.IsValidNumberSetting(d); });
    case Ipopt::OT_Integer:
      return numeric_value_problem<int>(name, value, "an integer",
                                        [&](int i) { return option.IsValidIntegerSetting(i); });
    case Ipopt::OT_String: {
      if (option.IsValidStringSetting(value)) return std::nullopt;
      std::vector<std::string> valid;
      for (const auto& entry : option.GetValidStrings()) valid.push_back(entry.value_);
      return fmt::format("Ipopt option '{}' must be one of {}, got '{}'", name, fmt::join(valid, ", "),
                         value);
    }
    case Ipopt::OT_Unknown:
      break;
  }
  return fmt::format("Ipopt option '{}' has a type tcbench does not know", name);
}

}  // namespace

std::optional<std::string> ipopt_option_problem(const std::string& name, const std::string& value) {
  // A private application only for its registry of options, which its constructor fills. Ipopt's
  // reference counts are not atomic, so every use of it is under one lock.
  static std::mutex registry_mutex;
  const std::lock_guard lock(registry_mutex);
  static const Ipopt::SmartPtr<Ipopt::IpoptApplication> registry_owner =
      new Ipopt::IpoptApplication(/*create_console_out=*/false);
  const Ipopt::SmartPtr<Ipopt::RegisteredOptions> registry = registry_owner->RegOptions();
  const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = registry->GetOption(name);
  if (!Ipopt::IsValid(option)) {
    std::vector<std::string> names;
    for (const auto& entry : registry->RegisteredOptionsList()) names.push_back(entry.first);
    if (auto best = closest_name(name, names)) {
      return fmt::format("unknown Ipopt option '{}' (did you mean '{}'?)", name, *best);
    }
    return fmt::format("unknown Ipopt option '{}' (see Ipopt's list of options)", name);
  }
  return option_value_problem(*option, name, value);
}

struct IpoptOcpSolver::Impl {
  SolverSettings settings;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<OcpTnlp> tnlp;
  bool structure_ready = false;  // a previous solve of this shape succeeded, so ReOptimize may reuse it

  // Ipopt's structures are per shape: a new (nx, nu, N) starts from a new TNLP.
  void ensure_shape(const detail::OcpLayout& layout) {
    if (Ipopt::IsValid(tnlp) && tnlp->layout() == layout) return;
    tnlp = new OcpTnlp(layout.nx, layout.nu, layout.horizon);
    structure_ready = false;
  }

  // The options of a warm or a cold start; true when Ipopt may reuse its structures.
  bool set_start_options(bool warm) {
    auto opt = app->Options();
    if (warm) {
      opt->SetStringValue("warm_start_init_point", "yes");
      opt->SetNumericValue("mu_init", settings.warm_start_mu_init);
      opt->SetNumericValue("warm_start_bound_push", settings.warm_start_bound_push);
      opt->SetNumericValue("warm_start_mult_bound_push", settings.warm_start_bound_push);
    } else {
      opt->SetStringValue("warm_start_init_point", "no");
      opt->SetNumericValue("mu_init", 0.1);
    }
    // Reuse Ipopt's structures only within a warm-started sequence (a closed loop). A cold solve always
    // starts from fresh structures: MUMPS keeps state such as a raised pivot tolerance in its symbolic
    // data, so reusing across unrelated solves would make results depend on what this thread solved
    // before, and sweeps would differ between thread counts (seen: 2e-9 in u on 1 of 200 solves).
    const bool reuse = settings.reuse_structure && structure_ready && warm;
    opt->SetStringValue("warm_start_same_structure", reuse ? "yes" : "no");
    apply_user_options();
    return reuse;
  }

  void set_common_options() {
    auto opt = app->Options();
    opt->SetNumericValue("tol", settings.tol);
    opt->SetNumericValue("acceptable_tol", settings.acceptable_tol);
    opt->SetIntegerValue("max_iter", settings.max_iter);
    opt->SetNumericValue("max_cpu_time", settings.max_cpu_time);
    opt->SetStringValue("mu_strategy", settings.mu_strategy);
    opt->SetIntegerValue("print_level", settings.print_level);
    opt->SetStringValue("sb", "yes");
    opt->SetStringValue("hessian_approximation", "exact");
    opt->SetIntegerValue("min_refinement_steps", settings.min_refinement_steps);
    if (!settings.mumps_scaling) {
      opt->SetIntegerValue("mumps_scaling", 0);
      opt->SetIntegerValue("mumps_permuting_scaling", 0);
    }
    apply_user_options();
  }

  void apply_user_options() {
    for (const auto& [key, value] : settings.ipopt_options) set_typed_option(key, value);
  }

  // By the option's registered type (validate() has checked name and value against the same
  // registry, so a refusal here would be a tcbench bug, not bad input).
  void set_typed_option(const std::string& key, const std::string& value) {
    auto opt = app->Options();
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option = app->RegOptions()->GetOption(key);
    bool accepted = false;
    if (Ipopt::IsValid(option) && option->Type() == Ipopt::OT_Number) {
      accepted = opt->SetNumericValue(key, parse_whole<double>(value).value_or(std::nan("")));
    } else if (Ipopt::IsValid(option) && option->Type() == Ipopt::OT_Integer) {
      accepted = opt->SetIntegerValue(key, parse_whole<int>(value).value_or(-1));
    } else {
      accepted = opt->SetStringValue(key, value);
    }
    if (!accepted) throw Error(fmt::format("Ipopt refused option {} = '{}'", key, value));
  }
};

IpoptOcpSolver::IpoptOcpSolver(SolverSettings settings) : impl_(std::make_unique<Impl>()) {
  if (auto problem = settings.validate()) throw Error("solver settings: " + *problem);
  impl_->settings = std::move(settings);
  impl_->app = new Ipopt::IpoptApplication(impl_->settings.print_level > 0);
  std::istringstream no_options_file;  // never read a stray ipopt.opt from the working directory
  if (impl_->app->Initialize(no_options_file) != Ipopt::Solve_Succeeded) {
    throw Error("Ipopt failed to initialise");
  }
  impl_->set_common_options();
}

IpoptOcpSolver::~IpoptOcpSolver() = default;

const SolverSettings& IpoptOcpSolver::settings() const { return impl_->settings; }

OcpSolution IpoptOcpSolver::solve(const Problem& problem, const TerminalCost& terminal, const VectorView& x0,
                                  int horizon, const PrimalDual* warm_start) {
  OcpSolution out;
  out.horizon = horizon;
  const int nx = problem.nx(), nu = problem.nu();
  if (horizon < 1) throw Error(fmt::format("OCP horizon must be >= 1, got {}", horizon));
  if (x0.size() != nx || !x0.allFinite()) {
    out.status = SolveStatus::kInvalidInput;
    return out;
  }
  Impl& s = *impl_;
  const detail::OcpLayout layout{nx, nu, horizon};
  s.ensure_shape(layout);
  if (warm_start != nullptr && !detail::has_layout_shape(layout, *warm_start)) {
    warm_start = nullptr;  // a warm start of another shape is useless, not an error
  }
  s.tnlp->set_request(&problem, &terminal, x0, warm_start);

  const bool reuse = s.set_start_options(warm_start != nullptr);

  const MumpsLockStats lock_before = mumps_lock_stats_thread();
  const Stopwatch watch;
  Ipopt::ApplicationReturnStatus status;
  try {
    status = reuse ? s.app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(s.tnlp)))
                   : s.app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(s.tnlp)));
  } catch (...) {
    status = Ipopt::NonIpopt_Exception_Thrown;
  }
  out.wall_time_s = watch.wall_s();
  out.cpu_time_s = watch.cpu_s();
  out.mumps_wait_s = mumps_lock_stats_thread().wait_s - lock_before.wait_s;
  out.status = map_status(status);
  out.warm_started = warm_start != nullptr;
  out.non_finite = s.tnlp->non_finite();
  // Only a clean finish leaves Ipopt's internal structures in a state worth reusing.
  s.structure_ready = is_usable(out.status) || out.status == SolveStatus::kMaxIterations;
  if (auto stats = s.app->Statistics(); Ipopt::IsValid(stats)) out.iterations = stats->IterationCount();

  const PrimalDual& r = s.tnlp->result();
  if (r.z.size() != layout.num_variables()) return out;  // Ipopt stopped before producing an iterate
  out.iterate = r;
  out.objective = s.tnlp->objective();
  detail::unpack_trajectories(layout, x0, out);
  return out;
}

}  // namespace tcbench
