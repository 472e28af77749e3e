// One suite for every registered strategy (iterating strategies(), so a new one is covered and
// must declare its row in the expectation table), in float and double: the same univariate cases
// with analytic answers, built through the registry with default options as a scene would.
//
// Properties checked on every case: the documented outcome (table below); any_root agrees with
// first_root; evaluations are counted; a hit lies in [t0, t1]; the true root lies in
// [t, t + t_err] up to the strategy's stated tolerance; a bracket is no wider than the stated
// tolerance; t is on the side of the surface the ray came from.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "expr/expr.h"
#include "math/dual.h"
#include "roots/root_finder.h"

namespace zs {
namespace {

// ---- the cases ----------------------------------------------------------------------------------

enum CaseId {
  simple,
  simple_nonpolynomial,
  close_pair,
  pair_below_step,
  root_at_t0,
  root_at_t1,
  no_root,
  tangent,
  root_past_t1,
  case_count
};

/// g(t) = f(t, 0, 0) on [t0, t1]: the ray is the x axis. Every equation is written in factored
/// form, so float evaluation near a root is as well conditioned as double (x − r loses nothing
/// by Sterbenz), and has |g′| ≤ 1 on the whole context box, so a Lipschitz bound of 1.1 would
/// hold (both checked in CasesAreWhatTheySay; lipschitz-bisect estimates its own by default).
struct Case {
  const char* name;
  const char* equation;
  double t0, t1;
  std::optional<double> root;  ///< the first root in [t0, t1]
  double slope = 0;            ///< |g′(root)|; 0 at a double root
  double curvature = 0;        ///< k in g ≈ k·(t − root)² at a double root
};

const std::array<Case, case_count>& cases() {
  static const std::array<Case, case_count> all = {{
      {"simple", "(x^2 - 2) / 5", 0, 2, std::sqrt(2.0), 2 * std::sqrt(2.0) / 5},
      {"simple_nonpolynomial", "sin(x) - 0.5", 0, 2, std::asin(0.5), std::sqrt(3.0) / 2},
      // 0.02 apart: wider than every default step (march: diagonal/512 ≈ 0.0074), so every
      // strategy must report the first of the two.
      {"close_pair", "(x - 1.1) * (x - 1.12) / 3", 0, 2, 1.1, 0.02 / 3},
      // 2e-4 apart: narrower than the march step (0.0074) and adaptive-march's min_step
      // (diagonal/8192 ≈ 4.6e-4), wider than every certified tolerance and lipschitz-bisect's
      // accuracy (diagonal × 1e-5 ≈ 3.8e-5), and than sturm's merge radius (~1e-5 of the span).
      {"pair_below_step", "(x - 1.1) * (x - 1.1002) / 3", 0, 2, 1.1, 2e-4 / 3},
      // Exact zeros at the ends, in float and double (0.25 and 2 are exact, so is every
      // product here).
      {"root_at_t0", "(x - 0.25) * (x + 1) / 8", 0.25, 2, 0.25, 1.25 / 8},
      {"root_at_t1", "(x - 2) * (x + 1) / 8", 0, 2, 2.0, 3.0 / 8},
      // A near miss: min g = 1e-3, far above every default epsilon and tolerance.
      {"no_root", "((x - 1.1)^2 + 0.01) / 10", 0, 2, std::nullopt},
      {"tangent", "(x - 1.1)^2 / 10", 0, 2, 1.1, 0, 0.1},
      // 1e-4 past t1: |g(t1)| = 3.75e-5 is ten times sphere-trace's default epsilon (3.8e-6),
      // so not even an ε-fattened strategy may report it.
      {"root_past_t1", "(x - 2.0001) * (x + 1) / 8", 0, 2, std::nullopt},
  }};
  return all;
}

/// The box the strategies are told about (its diagonal scales their defaults; sphere-trace
/// estimates its Lipschitz bound over it). It contains every case's span.
constexpr glm::dvec3 box_lo{-0.25, -1, -1}, box_hi{2.25, 1, 1};

double box_diagonal() {
  const glm::dvec3 e = box_hi - box_lo;
  return std::sqrt(e.x * e.x + e.y * e.y + e.z * e.z);
}

// ---- the expectation table ----------------------------------------------------------------------

enum class Outcome {
  hit,          ///< must report the first root
  miss,         ///< must report nothing
  hit_or_miss,  ///< may miss by design; a reported root must still be the first one
};
/// What a counter (EvalStats::unresolved, ::budget_exhausted) must be after first_root.
enum class Count { zero, positive, any };

struct Expect {
  Outcome outcome = Outcome::hit;
  Count unresolved = Count::zero;
  Count budget_exhausted = Count::zero;
};

constexpr Expect hit{Outcome::hit};
constexpr Expect miss{Outcome::miss};
constexpr Expect may_miss{Outcome::hit_or_miss};
constexpr Expect unresolved_hit{Outcome::hit, Count::positive};    // reported, and counted
constexpr Expect unresolved_miss{Outcome::miss, Count::positive};  // not reported, but counted
constexpr Expect budget_miss{Outcome::miss, Count::zero, Count::positive};  // step budget used up

using Row = std::array<Expect, case_count>;

/// The documented behaviour of each strategy on each case, the same in both precisions.
/// Polynomial-only strategies refuse the non-polynomial cases (cannot_serve), which is checked.
const std::map<std::string, Row>& table() {
  // Columns, in CaseId order: simple, simple_nonpolynomial, close_pair, pair_below_step,
  // root_at_t0, root_at_t1, no_root, tangent, root_past_t1.
  // Marching (march.h): "misses roots closer together than a step, and double (tangent)
  // roots, by design"; adaptive-march (adaptive.h): "misses tangent roots … and features
  // thinner than the local step". Whether a sample falls between the pair 2e-4 apart is luck.
  const Row march = {hit, hit, hit, may_miss, hit, hit, miss, miss, miss};
  // lipschitz-bisect (adaptive.h): "a leaf without [a sign change] that could not be discarded
  // is a tangent contact or a near miss: no hit, and the ray counts once in `unresolved`".
  const Row lipschitz = {hit, hit, hit, hit, hit, hit, miss, unresolved_miss, miss};
  // sphere-trace (sphere_trace.h): "sees tangent roots as hits when they get within epsilon
  // … grazing rays can use up max_steps". Towards a double root, g = k·e² at distance e, each
  // step k·e²/L adds k/L to 1/e, and the hit band |g| < ε·min(1, L) needs e < √(ε·min(1, L)/k):
  // n ≈ L/√(k·ε·min(1, L)) steps, with L the estimate 1.5·max|g′| over the box. The tangent case
  // (k = 0.1, L ≈ 0.41) would take ≈ 1040 of the 1000 default steps (≈ 650 before the band was
  // tied to L < 1, which made every sample of a tiny scene a hit); the pair 2e-4 apart looks like
  // a double root with k = 1/3 (L ≈ 1.35) down to e ≈ 1e-3 and would take ≈ 1200: the budget
  // runs out first in both.
  const Row sphere = {hit, hit, hit, budget_miss, hit, hit, miss, budget_miss, miss};
  // interval (interval_solver.h): a tangent leaf "is reported as a hit and counted in
  // EvalStats::unresolved".
  const Row interval = {hit, hit, hit, hit, hit, hit, miss, unresolved_hit, miss};
  // sturm: "double (tangent) roots are counted and found by the count bisection"; descartes:
  // a span with one critical point is decided exactly (a tangent root at |P| ≤ error bound);
  // closed-form: "a tangent (double) root is returned rather than lost". None is unresolved.
  const Row polynomial = {hit, hit, hit, hit, hit, hit, miss, hit, miss};
  static const std::map<std::string, Row> rows = {
      {"march-bisect", march},  {"march-illinois", march},        {"march-toms748", march},
      {"march-newton", march},  {"adaptive-march", march},        {"lipschitz-bisect", lipschitz},
      {"sphere-trace", sphere}, {"relaxed-sphere-trace", sphere}, {"interval", interval},
      {"sturm", polynomial},    {"descartes", polynomial},        {"closed-form", polynomial},
  };
  return rows;
}

// ---- the suite ----------------------------------------------------------------------------------

struct Param {
  std::string strategy;
  Precision precision;
};

void PrintTo(const Param& p, std::ostream* out) {
  *out << p.strategy << " in " << to_string(p.precision);
}

std::vector<Param> every_strategy_and_precision() {
  std::vector<Param> out;
  for (const StrategyInfo& info : strategies())
    for (Precision p : {Precision::double_, Precision::single}) out.push_back({info.name, p});
  return out;
}

std::string param_name(const ::testing::TestParamInfo<Param>& info) {
  std::string name = info.param.strategy + "_" + to_string(info.param.precision);
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

/// g of a case in number type T.
template <class T>
T g_of(const expr::Tape& tape, double t) {
  return tape.eval<T>(static_cast<T>(t), T(0), T(0));
}

class StrategySuite : public ::testing::TestWithParam<Param> {
 protected:
  const StrategyInfo& info() const { return *find_strategy(GetParam().strategy); }
  bool single() const { return GetParam().precision == Precision::single; }

  /// The slack for rounding on top of the stated tolerance. Double: a few ulps of g over
  /// |g′| ≥ 6e-5 is below 1e-11; at the double root, noise η in the jet coefficients moves the
  /// apparent root by √(η/k) ≈ √(1e-17/0.1) ≈ 1e-8. Float: x = t·d rounds by 6e-8 near 1 and
  /// the factored fields add a few ulps, and t itself resolves to 1.2e-7 — 4e-6 leaves 30 ulps.
  double rounding_slack(const Case& c) const {
    if (single()) return c.slope > 0 ? 4e-6 : 1e-5;
    return c.slope > 0 ? 1e-11 : 1e-7;
  }

  /// How far the root may lie outside [t, t + t_err] by the strategy's own contract: an
  /// epsilon on |g| (sphere tracing: the hit is within ε/|g′| of a simple root, √(ε/k) of a
  /// double one), else its bracket width (tolerance, or lipschitz-bisect's accuracy).
  static double stated_tolerance(const StrategyOptions& o, const Case& c) {
    if (auto it = o.find("epsilon"); it != o.end())
      return c.slope > 0 ? it->second / c.slope : std::sqrt(it->second / c.curvature);
    return stated_width(o).value_or(0);
  }
  /// The bracket width a strategy promises, if it states one.
  static std::optional<double> stated_width(const StrategyOptions& o) {
    if (o.count("epsilon")) return std::nullopt;  // t_err is a distance estimate, not a width
    if (auto it = o.find("tolerance"); it != o.end()) return it->second;
    if (auto it = o.find("accuracy"); it != o.end()) return it->second;
    return std::nullopt;
  }

  void check(CaseId id) const {
    const Case& c = cases()[id];
    const expr::Tape tape = expr::compile(c.equation, SourceLoc{"strategy_suite", 1, 1});
    if (const std::string why = info().cannot_serve(tape); !why.empty()) {
      // A polynomial-only strategy refuses a field that is no polynomial: that refusal is its
      // documented outcome (not a skip, so `scripts/test --no-skips` holds it to it).
      EXPECT_TRUE(info().polynomial_only) << why;
      EXPECT_FALSE(tape.is_polynomial()) << why;
      return;
    }
    const auto row = table().find(GetParam().strategy);
    ASSERT_NE(row, table().end()) << "strategy '" << GetParam().strategy
                                  << "' has no row in the expectation table: add one";
    const Expect expect = row->second[id];

    std::vector<std::string> warnings;
    StrategyContext context;
    context.bounds_diagonal = box_diagonal();
    context.box_lo = box_lo;
    context.box_hi = box_hi;
    context.field = &tape;
    context.precision = GetParam().precision;
    context.warnings = &warnings;
    const StrategyOptions options = info().resolve({}, context);
    const std::unique_ptr<RootFinder> finder = info().create(options, context);
    ASSERT_NE(finder, nullptr);

    RayQuery q;
    q.field = &tape;
    q.origin = {0, 0, 0};
    q.direction = {1, 0, 0};
    q.t0 = c.t0;
    q.t1 = c.t1;
    EvalStats first_stats, any_stats;
    const std::optional<Root> root = finder->first_root(q, first_stats);
    const bool any = finder->any_root(q, any_stats);

    std::ostringstream described;
    described.precision(10);
    described << c.name << ": g(t) = " << c.equation << " on [" << c.t0 << ", " << c.t1
              << "]\noptions:";
    for (const auto& [name, value] : options) described << " " << name << "=" << value;
    described << "\nfirst_root stats: " << to_string(first_stats)
              << "\nany_root stats: " << to_string(any_stats) << "\nroot: ";
    if (root) {
      described << "t = " << root->t << ", t_err = " << root->t_err;
    } else {
      described << "none";
    }
    SCOPED_TRACE(described.str());

    EXPECT_GT(first_stats.evals, 0u) << "first_root examined the span without counting";
    EXPECT_GT(any_stats.evals, 0u) << "any_root examined the span without counting";
    EXPECT_EQ(root.has_value(), any) << "any_root disagrees with first_root";

    switch (expect.outcome) {
      case Outcome::hit:
        ASSERT_TRUE(root) << "documented to find the first root";
        break;
      case Outcome::miss:
        EXPECT_FALSE(root) << "documented to report no root";
        break;
      case Outcome::hit_or_miss:
        break;
    }
    auto check_count = [](Count expected, uint64_t value, const char* what) {
      if (expected == Count::zero) {
        EXPECT_EQ(value, 0u) << what;
      } else if (expected == Count::positive) {
        EXPECT_GT(value, 0u) << what;
      }
    };
    check_count(expect.unresolved, first_stats.unresolved, "EvalStats::unresolved");
    check_count(expect.budget_exhausted, first_stats.budget_exhausted,
                "EvalStats::budget_exhausted");
    if (!root) return;

    ASSERT_TRUE(c.root) << "reported a root where there is none";
    EXPECT_GE(root->t, c.t0);
    EXPECT_LE(root->t, c.t1);
    EXPECT_GE(root->t_err, 0);
    const double slack = stated_tolerance(options, c) + rounding_slack(c);
    EXPECT_LE(root->t - slack, *c.root) << "the root lies before t";
    EXPECT_GE(root->t + root->t_err + slack, *c.root) << "the root lies past t + t_err";
    if (auto width = stated_width(options)) {
      // A bracket cannot shrink below two ulps of its ends in the number type g is computed in.
      const double resolution = (single() ? 4 * std::numeric_limits<float>::epsilon()
                                          : 4 * std::numeric_limits<double>::epsilon()) *
                                std::max(1.0, std::abs(root->t));
      EXPECT_LE(root->t_err, std::max(*width, resolution)) << "bracket wider than stated";
    }
    // t is on the side the ray came from: g(t) has the sign of g(t0), or is 0 — in the number
    // type the strategy computes in (the polynomial family computes in double, polynomial.h).
    const bool in_double = !single() || info().polynomial_only;
    const double g0 = in_double ? g_of<double>(tape, c.t0) : g_of<float>(tape, c.t0);
    const double gt = in_double ? g_of<double>(tape, root->t) : g_of<float>(tape, root->t);
    if (g0 != 0 && gt != 0) {
      EXPECT_EQ(gt < 0, g0 < 0) << "t is on the far side: g(t) = " << gt;
    }
    if (auto it = options.find("epsilon"); it != options.end()) {
      EXPECT_LT(std::abs(gt), it->second) << "an epsilon hit must have |g| < epsilon";
    }
  }
};

INSTANTIATE_TEST_SUITE_P(Registry, StrategySuite,
                         ::testing::ValuesIn(every_strategy_and_precision()), param_name);

TEST_P(StrategySuite, HasARowInTheExpectationTable) {
  EXPECT_TRUE(table().count(GetParam().strategy))
      << "strategy '" << GetParam().strategy << "' has no row in the expectation table: add one";
}
TEST_P(StrategySuite, SimpleRoot) { check(simple); }
TEST_P(StrategySuite, SimpleRootOfANonPolynomial) { check(simple_nonpolynomial); }
TEST_P(StrategySuite, FirstOfTwoCloseRoots) { check(close_pair); }
TEST_P(StrategySuite, FirstOfTwoRootsCloserThanAStep) { check(pair_below_step); }
TEST_P(StrategySuite, RootAtT0) { check(root_at_t0); }
TEST_P(StrategySuite, RootAtT1) { check(root_at_t1); }
TEST_P(StrategySuite, NoRoot) { check(no_root); }
TEST_P(StrategySuite, TangentRoot) { check(tangent); }
TEST_P(StrategySuite, RootJustPastT1) { check(root_past_t1); }

TEST(StrategySuiteTable, NamesOnlyRegisteredStrategies) {
  for (const auto& [name, row] : table()) EXPECT_NE(find_strategy(name), nullptr) << name;
}

TEST(StrategySuiteCases, CasesAreWhatTheySay) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const expr::Tape tape = expr::compile(c.equation, SourceLoc{"strategy_suite", 1, 1});
    // |g′| ≤ 1 on the box (so L = 1.1 would be a true bound), and the root
    // is a root of the slope and curvature stated.
    double max_slope = 0;
    for (int i = 0; i <= 2000; ++i) {
      const double t = box_lo.x + (box_hi.x - box_lo.x) * i / 2000;
      using D = Dual<double, 1>;
      const D g = tape.eval<D>(D(t, {1.0}), D(0.0), D(0.0));
      max_slope = std::max(max_slope, std::abs(g.d[0]));
    }
    EXPECT_LE(max_slope, 1.0);
    EXPECT_TRUE(c.t0 >= box_lo.x && c.t1 <= box_hi.x);
    if (c.root) {
      using D = Dual<double, 1>;
      const D g = tape.eval<D>(D(*c.root, {1.0}), D(0.0), D(0.0));
      EXPECT_NEAR(g.v, 0, 1e-15);
      EXPECT_NEAR(std::abs(g.d[0]), c.slope, 1e-12);
      if (c.slope == 0) {
        const double h = 1e-3;
        EXPECT_NEAR(g_of<double>(tape, *c.root + h) / (h * h), c.curvature, 1e-9);
      }
    }
  }
  // The end roots are exact zeros in both precisions; the one past t1 is not within any default
  // epsilon (sphere-trace: diagonal × 1e-6).
  for (CaseId id : {root_at_t0, root_at_t1}) {
    const Case& c = cases()[id];
    const expr::Tape tape = expr::compile(c.equation, SourceLoc{});
    EXPECT_EQ(g_of<double>(tape, *c.root), 0.0) << c.name;
    EXPECT_EQ(g_of<float>(tape, *c.root), 0.0f) << c.name;
  }
  const expr::Tape past = expr::compile(cases()[root_past_t1].equation, SourceLoc{});
  EXPECT_GT(std::abs(g_of<float>(past, 2.0)), 5 * 1e-6 * box_diagonal());
}

}  // namespace
}  // namespace zs
