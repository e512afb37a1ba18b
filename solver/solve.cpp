#include "solver/solve.h"

#include <array>
#include <stdexcept>
#include <string>

#include "solver/exact.h"
#include "solver/fleet.h"
#include "solver/genetic.h"
#include "solver/hgwode.h"
#include "solver/iga.h"
#include "solver/imo_ga.h"
#include "solver/memetic.h"
#include "solver/p_alns.h"

namespace lookout::solver {
namespace {

struct AlgorithmName {
    Algorithm algorithm;
    std::string_view name;
};

constexpr std::array<AlgorithmName, 10> kAlgorithmNames{{
    {Algorithm::ga, "ga"},
    {Algorithm::msga_mutation, "msga-mutation"},
    {Algorithm::msga_crossover, "msga-crossover"},
    {Algorithm::msga, "msga"},
    {Algorithm::memetic, "memetic"},
    {Algorithm::exact, "exact"},
    {Algorithm::p_alns, "p-alns"},
    {Algorithm::iga, "iga"},
    {Algorithm::hgwode, "hgwode"},
    {Algorithm::imo_ga, "imo-ga"},
}};

SolveResult run_algorithm(const Instance& instance, const SolveOptions& options) {
    // Several UAVs or a round window: only the fleet planner (behind memetic) honours them.
    require_single_uav_algorithm(instance, options.algorithm);
    if (instance.needs_fleet_planner()) return run_fleet(instance, options);
    switch (options.algorithm) {
    case Algorithm::ga: return run_genetic(instance, options, {false, false});
    case Algorithm::msga_mutation: return run_genetic(instance, options, {true, false});
    case Algorithm::msga_crossover: return run_genetic(instance, options, {false, true});
    case Algorithm::msga: return run_genetic(instance, options, {true, true});
    case Algorithm::memetic: return run_memetic(instance, options);
    case Algorithm::exact: return run_exact(instance, options);
    case Algorithm::p_alns: return run_p_alns(instance, options);
    case Algorithm::iga: return run_iga(instance, options);
    case Algorithm::hgwode: return run_hgwode(instance, options);
    case Algorithm::imo_ga: return run_imo_ga(instance, options);
    }
    throw std::invalid_argument("unknown algorithm");
}

}  // namespace

std::string_view to_string(Algorithm algorithm) {
    for (const auto& entry : kAlgorithmNames)
        if (entry.algorithm == algorithm) return entry.name;
    return "unknown";
}

std::optional<Algorithm> parse_algorithm(std::string_view text) {
    for (const auto& entry : kAlgorithmNames)
        if (entry.name == text) return entry.algorithm;
    return std::nullopt;
}

int default_population(Algorithm algorithm) {
    // The paper's protocol (Sec. 4) for its own algorithms; the memetic search keeps a
    // small population because local search does most of the work.
    switch (algorithm) {
    case Algorithm::memetic: return 25;
    case Algorithm::exact: return 1;
    default: return 20;
    }
}

int default_generations(Algorithm algorithm) {
    switch (algorithm) {
    case Algorithm::memetic: return 5000;  // a cap: the search stops earlier when it stalls
    case Algorithm::exact: return 1;
    default: return 1000;
    }
}

SolveResult solve(const Instance& instance, const SolveOptions& options) {
    if (options.population && (*options.population < 2 || *options.population > 100000))
        throw std::invalid_argument("population must be between 2 and 100000");
    if (options.generations && (*options.generations < 1 || *options.generations > 10000000))
        throw std::invalid_argument("generations must be between 1 and 10000000");
    if (options.time_limit && options.time_limit->count() < 0)
        throw std::invalid_argument("time limit must not be negative");
    if (options.certify_time_limit && options.certify_time_limit->count() < 0)
        throw std::invalid_argument("certify time limit must not be negative");
    SolveResult result = run_algorithm(instance, options);
    // exact certifies its own plan; a stopped run is not worth a proof.
    if (instance.needs_fleet_planner()) {
        // The branch-and-cut bounds one UAV from one base without a clock, not a fleet.
        if (options.certify && !result.stopped)
            result.plan.certificate = Certificate{std::nullopt, std::nullopt, false, "certificates cover one UAV from one base; a fleet plan has none"};
    } else if (options.certify && options.algorithm != Algorithm::exact && !result.stopped) {
        certify(instance, options, result);
    }
    with_paths(instance, result.plan);
    return result;
}

}  // namespace lookout::solver
