#include "mpbench/frontend/ompl_geometric.hpp"

#include <charconv>
#include <cmath>
#include <exception>
#include <map>

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/core/stopwatch.hpp"
#include "ompl_geometric_kpiece.hpp"
#include "ompl_geometric_prm.hpp"
#include "ompl_geometric_space.hpp"
#include "ompl_support.hpp"

namespace mpb {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// A planner with its own RNG (if it has one) seeded per plan; `work` counts the plan's units.
using Allocator = ob::PlannerPtr (*)(const ob::SpaceInformationPtr&, std::uint_fast32_t seed,
                                     const std::atomic<int64_t>& work);
template <typename P>
ob::PlannerPtr allocate(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed,
                        const std::atomic<int64_t>&) {
  return std::make_shared<ompl_support::Seeded<P>>(si, seed);
}
template <typename P>
ob::PlannerPtr allocate_as(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed,
                           const std::atomic<int64_t>&) {
  return std::make_shared<P>(si, seed);
}
template <typename P>
ob::PlannerPtr allocate_prm(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed,
                            const std::atomic<int64_t>& work) {
  return std::make_shared<ompl_geometric::SingleThreadPrm<P>>(si, seed, work);
}

struct PlannerType {
  const char* name;  // OMPL's class name, as its benchmark tools name planners
  Allocator make;
  // Goal states it may draw from the goal ball through OMPL's PlannerInputStates (PRM's goal
  // milestones, BIT*'s and AIT*'s goal vertices, FMT's goal nodes). OMPL's planners keep every
  // goal state they are offered, and the ball has infinitely many, so the count must be finite
  // (GoalBall::set_max_sample_count); RRT-style goal bias draws from the ball directly and is not
  // limited by it. BIT* and ABIT* get one: OMPL 1.5's BIT* pruning, with several goals, can
  // prune the goal or start of the current solution and then dereferences it in
  // bestPathFromGoalToStart (SIGSEGV; ompl/ompl issue 949, fixed after 1.5 by pull request 1070).
  unsigned goal_states = 10;
};

// Every planner in ompl/geometric/planners of OMPL 1.5 that solves a plain single-query problem
// on one thread, bounded by the iteration budget and seeded per plan (docs/planners.md). Left
// out: pRRT, pSBL and CForest (several threads inside one trial, where every trial is
// single-threaded by design), TSRRT (needs a task-space projection), VFRRT (a vector field), XXL
// (a workspace decomposition), QRRT (a sequence of quotient spaces), the experience planners
// LightningRetrieveRepair/ThunderRetrieveRepair (an experience database), LazyLBTRRT, whose
// OMPL 1.5 solution on the default obstacle map (seed 9) crossed an obstacle, and SPARS,
// SPARStwo and STRIDE, which OMPL 1.5 does not let a plan reproduce: the SPARS planners look for
// a solution in a second thread on a wall-clock schedule, and STRIDE picks the motion to expand
// through its GNAT's pivots, drawn from an RNG that cannot be seeded.
const PlannerType kPlanners[] = {
    {"RRT", &allocate<og::RRT>},
    {"RRTConnect", &allocate<og::RRTConnect>},
    {"RRTstar", &allocate<og::RRTstar>},
    {"InformedRRTstar", &allocate<og::InformedRRTstar>},
    {"SORRTstar", &allocate<og::SORRTstar>},
    {"BITstar", &allocate<og::BITstar>, 1},
    {"ABITstar", &allocate<og::ABITstar>, 1},
    {"AITstar", &allocate<og::AITstar>},
    {"FMT", &allocate<og::FMT>},
    {"BFMT", &allocate<og::BFMT>},
    {"LazyPRM", &allocate<og::LazyPRM>},
    {"LazyPRMstar", &allocate<og::LazyPRMstar>},
    {"SST", &allocate<og::SST>},
    {"RRTsharp", &allocate<og::RRTsharp>},
    {"RRTXstatic", &allocate<og::RRTXstatic>},
    {"LazyRRT", &allocate<og::LazyRRT>},
    {"TRRT", &allocate<og::TRRT>},
    {"BiTRRT", &allocate<og::BiTRRT>},
    {"LBTRRT", &allocate<og::LBTRRT>},
    {"PRM", &allocate_prm<og::PRM>},
    {"PRMstar", &allocate_prm<og::PRMstar>},
    {"EST", &allocate<og::EST>},
    {"BiEST", &allocate<og::BiEST>},
    {"ProjEST", &allocate<og::ProjEST>},
    {"KPIECE1", &allocate_as<ompl_geometric::SeededKpiece1>},
    {"BKPIECE1",
     &allocate_as<
         ompl_geometric::SeededBidirectionalKpiece<og::BKPIECE1, ompl_geometric::Bkpiece1Rng>>},
    {"LBKPIECE1",
     &allocate_as<
         ompl_geometric::SeededBidirectionalKpiece<og::LBKPIECE1, ompl_geometric::Lbkpiece1Rng>>},
    {"SBL", &allocate<og::SBL>},
    {"PDST", &allocate<og::PDST>},
    {"RLRT", &allocate<og::RLRT>},
    {"BiRLRT", &allocate<og::BiRLRT>},
};

const PlannerType* find_type(std::string_view name) {
  if (name.substr(0, kOmplPrefix.size()) != kOmplPrefix) return nullptr;
  name.remove_prefix(kOmplPrefix.size());
  for (const auto& t : kPlanners)
    if (name == t.name) return &t;
  return nullptr;
}

// What the most common OMPL parameters mean here; the range is always OMPL's own.
std::string help_for(const std::string& name, const std::string& range) {
  static const std::map<std::string, std::string> kHelp = {
      {"range",
       "m; longest motion added in one step (0: OMPL's choice, a fifth of the map's "
       "diagonal)"},
      {"goal_bias", "share of samples drawn inside the goal ball"},
      {"rewire_factor", "scales the rewiring neighbourhood above the asymptotic-optimality bound"},
      {"use_k_nearest", "1: connect to the k nearest; 0: within a radius"},
      {"delay_collision_checking", "1: sort neighbours by cost before collision checks"},
      {"intermediate_states", "1: keep the intermediate states of each motion in the tree"},
      {"num_samples", "samples drawn before the search"},
      {"samples_per_batch", "samples added per batch"},
      {"max_nearest_neighbors", "neighbours tried per new milestone (0: OMPL's k-PRM default)"},
  };
  auto it = kHelp.find(name);
  const std::string what = it != kHelp.end() ? it->second + "; " : "";
  return what + "OMPL range suggestion '" + range + "'";
}

std::optional<double> number(const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// One OMPL parameter as a ParamSpec, from its value and range suggestion: "lo:hi" or
// "lo:step:hi" (an integer when no bound has a decimal point or exponent), "0,1" (a flag) or
// "a,b,c" (choices). Parameters OMPL declares without a range get none (nothing to tune or check
// against); a default outside OMPL's suggested range widens the range to include it.
std::optional<ParamSpec> spec_of(const std::string& name, const ob::GenericParam& param) {
  const std::string range = param.getRangeSuggestion();
  const std::string value = param.getValue();
  if (range.empty()) return std::nullopt;
  ParamSpec spec;
  spec.name = name;
  spec.help = help_for(name, range);
  if (range.find(',') != std::string::npos) {
    std::vector<std::string> items;
    for (size_t start = 0;;) {
      const size_t comma = range.find(',', start);
      items.push_back(range.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (items == std::vector<std::string>{"0", "1"}) {
      auto v = number(value);
      if (!v) return std::nullopt;
      spec.integer = true;
      spec.min = 0;
      spec.max = 1;
      spec.default_value = *v;
      return spec;
    }
    auto it = std::find(items.begin(), items.end(), value);
    if (it == items.end()) return std::nullopt;
    spec.choices = items;
    spec.default_value = static_cast<double>(it - items.begin());
    spec.max = static_cast<double>(items.size() - 1);
    spec.integer = true;
    return spec;
  }
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const size_t colon = range.find(':', start);
    parts.push_back(range.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() != 2 && parts.size() != 3) return std::nullopt;
  auto lo = number(parts.front()), hi = number(parts.back()), v = number(value);
  if (!lo || !hi || !v || *lo > *hi) return std::nullopt;
  spec.integer = std::none_of(parts.begin(), parts.end(), [](const std::string& p) {
    return p.find_first_of(".eE") != std::string::npos;
  });
  spec.min = std::min(*lo, *v);
  spec.max = std::max(*hi, *v);
  spec.default_value = *v;
  return spec;
}

// The declared parameters of every planner, read once from instances on a small free space.
const std::map<std::string, ParamSpecs>& declared_params() {
  static const std::map<std::string, ParamSpecs> table = [] {
    ompl_support::silence_ompl();  // reading some deprecated parameters logs a warning
    std::map<std::string, ParamSpecs> out;
    VoxelMap empty(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3i(4, 4, 4));
    auto si = ompl_support::geometric_space_information(
        ompl_support::position_space(empty, ompl_support::local_seed(1, 1)), empty);
    for (const auto& t : kPlanners) {
      const std::atomic<int64_t> no_work{0};
      ob::PlannerPtr planner = t.make(si, 1, no_work);
      ParamSpecs specs;
      for (const auto& [name, param] : planner->params().getParams())
        if (auto s = spec_of(name, *param)) specs.push_back(std::move(*s));
      out[std::string(kOmplPrefix) + t.name] = std::move(specs);
    }
    return out;
  }();
  return table;
}

std::string param_text(const ParamSpec& spec, double v) {
  if (!spec.choices.empty()) return spec.choices.at(static_cast<size_t>(v));
  if (spec.integer) return std::to_string(static_cast<long long>(v));
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

class OmplGeometricFrontEnd : public FrontEnd {
 public:
  OmplGeometricFrontEnd(const PlannerType& type, const ParamSpecs& specs, ParamValues values)
      : type_(type), specs_(specs), values_(std::move(values)) {
    ompl_support::silence_ompl();
  }

  FrontEndResult plan(const FrontEndRequest& request) override {
    if (auto failed = check_request(request)) return *failed;
    const Stopwatch clock;
    FrontEndResult result;
    std::atomic<int64_t> checks{0};
    try {
      auto si = ompl_support::geometric_space_information(
          ompl_support::position_space(*request.map, ompl_support::local_seed(request.seed, 1),
                                       nullptr, 0, &checks, /*stream_per_sampler=*/true),
          *request.map, &checks);
      auto pdef =
          ompl_support::make_problem(si, request, derive_seed(request.seed, 2),
                                     ompl_geometric::counting_path_length(
                                         si, checks, ompl_support::local_seed(request.seed, 4)));
      auto* goal = pdef->getGoal()->as<ompl_support::GoalBall>();
      goal->set_max_sample_count(type_.goal_states);
      goal->set_free_samples_only(true);
      si->getStateSpace()->registerDefaultProjection(ompl_geometric::seeded_default_projection(
          si->getStateSpace(), ompl_support::local_seed(request.seed, 5)));
      ob::PlannerPtr planner = type_.make(si, ompl_support::local_seed(request.seed, 3), checks);
      for (const auto& spec : specs_) {
        const double v = values_.get(spec.name);
        if (v == spec.default_value) continue;  // OMPL's own default stays untouched
        if (!planner->params().setParam(spec.name, param_text(spec, v))) {
          result.status = FrontEndStatus::invalid_input;
          result.reason = "OMPL refused " + spec.name + " = " + param_text(spec, v);
          return result;
        }
      }
      planner->setProblemDefinition(pdef);
      planner->setup();
      planner->solve(ompl_support::make_termination(
          request.budget, clock, [&checks] { return checks.load(std::memory_order_relaxed); }));
      result.expansions = checks.load();
      if (!pdef->hasExactSolution()) {
        result.status = FrontEndStatus::timeout;
        result.reason = "no path reached the goal region within the budget";
      } else {
        result.path = ompl_support::waypoints_to_goal(
            *pdef->getSolutionPath()->as<og::PathGeometric>(), request);
        // OMPL reports a path it holds exact; we check it as every answer is checked.
        if (auto why = invalid_path_reason(request, result.path)) {
          result.status = FrontEndStatus::invalid_path;
          result.reason = "OMPL's solution: " + *why;
        } else {
          result.status = FrontEndStatus::solved;
        }
        result.length_m = path_length(result.path);
      }
    } catch (const std::exception& e) {
      return ompl_support::crash_result(e, clock);
    }
    result.time_ms = clock.elapsed_ms();
    return result;
  }

 private:
  const PlannerType& type_;
  const ParamSpecs& specs_;
  ParamValues values_;
};

}  // namespace

const std::vector<std::string>& ompl_geometric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& t : kPlanners) out.push_back(std::string(kOmplPrefix) + t.name);
    return out;
  }();
  return names;
}

bool is_ompl_geometric_name(std::string_view name) {
  return find_type(name) != nullptr;
}

Result<ParamSpecs> ompl_geometric_params(const std::string& name) {
  if (!find_type(name)) return invalid_argument("unknown OMPL geometric planner '" + name + "'");
  return declared_params().at(name);
}

Result<std::unique_ptr<FrontEnd>> make_ompl_geometric(const std::string& name,
                                                      const nlohmann::json& params) {
  const PlannerType* type = find_type(name);
  if (!type) return invalid_argument("unknown OMPL geometric planner '" + name + "'");
  const ParamSpecs& specs = declared_params().at(name);
  auto values = resolve_params(specs, params, name);
  if (!values) return values.error();
  return std::unique_ptr<FrontEnd>(
      std::make_unique<OmplGeometricFrontEnd>(*type, specs, std::move(*values)));
}

}  // namespace mpb
