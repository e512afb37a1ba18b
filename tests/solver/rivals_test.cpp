// The rivals of the paper's comparison (Sec. 4.3): P-ALNS, IGA, HGWODE, IMO-GA through
// the solver's one entry point, as the CLI and the plan requests run them.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <stop_token>
#include <string>
#include <vector>

#include "solver/solve.h"
#include "tests/support/random_forest.h"

namespace lookout::solver {
namespace {

using testing::random_forest;
using testing::RandomForestSpec;

const std::vector<Algorithm> kRivals{Algorithm::p_alns, Algorithm::iga, Algorithm::hgwode, Algorithm::imo_ga};

SolveOptions small_run(Algorithm algorithm, std::uint64_t seed) {
    SolveOptions options;
    options.algorithm = algorithm;
    options.seed = seed;
    options.population = 8;
    options.generations = 40;
    return options;
}

std::string rival_problems(const std::vector<std::string>& problems) {
    std::string text;
    for (const auto& problem : problems) text += problem + "\n";
    return text;
}

std::string name_of(Algorithm algorithm) { return std::string(to_string(algorithm)); }

TEST(Rivals, NamesRoundTrip) {
    for (const char* name : {"p-alns", "iga", "hgwode", "imo-ga"}) {
        const auto algorithm = parse_algorithm(name);
        ASSERT_TRUE(algorithm) << name;
        EXPECT_EQ(to_string(*algorithm), name);
        EXPECT_EQ(default_population(*algorithm), 20);
        EXPECT_EQ(default_generations(*algorithm), 1000);
    }
    for (Algorithm rival : kRivals) EXPECT_EQ(parse_algorithm(to_string(rival)), rival);
}

TEST(Rivals, FeasiblePlansOnRandomForests) {
    for (int rounds = 1; rounds <= 3; ++rounds) {
        for (bool limited : {false, true}) {
            for (std::uint64_t seed = 1; seed <= 2; ++seed) {
                RandomForestSpec spec;
                spec.high = 3;
                spec.low = 9;
                spec.rounds = rounds;
                spec.crs = seed == 2 ? Crs::wgs84 : Crs::planar;
                // About three times the longest out-and-back: several sorties a round.
                if (limited) spec.max_sortie_km = 3 * spec.side_km;
                const Instance instance(random_forest(spec, seed));
                for (Algorithm rival : kRivals) {
                    SCOPED_TRACE(name_of(rival) + " rounds " + std::to_string(rounds) + (limited ? " limited" : "") +
                                 " seed " + std::to_string(seed));
                    const SolveResult result = solve(instance, small_run(rival, seed));
                    EXPECT_EQ(rival_problems(check_feasible(instance, result.plan)), "");
                    EXPECT_EQ(result.population, 8);
                    EXPECT_EQ(result.generations, 40);
                    EXPECT_EQ(result.generations_run, 40);
                    ASSERT_EQ(result.best_km_per_generation.size(), 40u);
                    EXPECT_FALSE(result.stopped);
                    EXPECT_NEAR(result.plan.total_km, result.best_km_per_generation.back(), 1e-9);
                }
            }
        }
    }
}

TEST(Rivals, EdgeForests) {
    // No point at all, only high points, only low points, a single point.
    for (auto [high, low] : std::vector<std::pair<int, int>>{{0, 0}, {3, 0}, {0, 4}, {1, 0}, {0, 1}}) {
        for (int rounds = 1; rounds <= 3; ++rounds) {
            RandomForestSpec spec;
            spec.high = high;
            spec.low = low;
            spec.rounds = rounds;
            const Instance instance(random_forest(spec, 8));
            for (Algorithm rival : kRivals) {
                SCOPED_TRACE(name_of(rival) + " " + std::to_string(high) + "+" + std::to_string(low) + " rounds " +
                             std::to_string(rounds));
                const SolveResult result = solve(instance, small_run(rival, 8));
                EXPECT_EQ(rival_problems(check_feasible(instance, result.plan)), "");
                EXPECT_EQ(result.plan.rounds.size(), static_cast<std::size_t>(rounds));
            }
        }
    }
}

TEST(Rivals, SameSeedSamePlan) {
    RandomForestSpec spec;
    spec.high = 5;
    spec.low = 20;
    const Instance instance(random_forest(spec, 12));
    for (Algorithm rival : kRivals) {
        SCOPED_TRACE(name_of(rival));
        const SolveResult first = solve(instance, small_run(rival, 12));
        const SolveResult second = solve(instance, small_run(rival, 12));
        ASSERT_EQ(first.plan.rounds.size(), second.plan.rounds.size());
        EXPECT_EQ(first.plan.total_km, second.plan.total_km);
        for (std::size_t r = 0; r < first.plan.rounds.size(); ++r) {
            ASSERT_EQ(first.plan.rounds[r].sorties.size(), second.plan.rounds[r].sorties.size());
            for (std::size_t s = 0; s < first.plan.rounds[r].sorties.size(); ++s)
                EXPECT_EQ(first.plan.rounds[r].sorties[s].stops, second.plan.rounds[r].sorties[s].stops);
        }
        EXPECT_EQ(first.best_km_per_generation, second.best_km_per_generation);
        const SolveResult other = solve(instance, small_run(rival, 13));
        EXPECT_NE(first.best_km_per_generation, other.best_km_per_generation);
    }
}

TEST(Rivals, StopTokenEndsTheRunWithTheBestSoFar) {
    RandomForestSpec spec;
    spec.high = 4;
    spec.low = 12;
    const Instance instance(random_forest(spec, 5));
    for (Algorithm rival : kRivals) {
        SCOPED_TRACE(name_of(rival));
        std::stop_source source;
        SolveOptions options = small_run(rival, 5);
        options.generations = 100000;
        options.stop = source.get_token();
        options.on_progress = [&](const Progress& progress) {
            if (progress.generation == 7) source.request_stop();
        };
        const SolveResult result = solve(instance, options);
        EXPECT_TRUE(result.stopped);
        EXPECT_EQ(result.generations_run, 7);
        EXPECT_EQ(result.best_km_per_generation.size(), 7u);
        EXPECT_EQ(rival_problems(check_feasible(instance, result.plan)), "");
        EXPECT_NEAR(result.plan.total_km, result.best_km_per_generation.back(), 1e-9);
    }
}

TEST(Rivals, StopBeforeStartStillGivesAPlan) {
    RandomForestSpec spec;
    const Instance instance(random_forest(spec, 6));
    for (Algorithm rival : kRivals) {
        SCOPED_TRACE(name_of(rival));
        std::stop_source source;
        source.request_stop();
        SolveOptions options = small_run(rival, 6);
        options.stop = source.get_token();
        const SolveResult result = solve(instance, options);
        EXPECT_TRUE(result.stopped);
        EXPECT_EQ(result.generations_run, 0);
        EXPECT_EQ(rival_problems(check_feasible(instance, result.plan)), "");
    }
}

TEST(Rivals, TimeLimitEndsALongRun) {
    RandomForestSpec spec;
    spec.high = 6;
    spec.low = 30;
    const Instance instance(random_forest(spec, 7));
    for (Algorithm rival : kRivals) {
        SCOPED_TRACE(name_of(rival));
        SolveOptions options = small_run(rival, 7);
        options.generations = 10000000;
        options.time_limit = std::chrono::milliseconds(100);
        double last_fraction = 0;
        options.on_progress = [&](const Progress& progress) { last_fraction = progress.fraction; };
        const auto started = std::chrono::steady_clock::now();
        const SolveResult result = solve(instance, options);
        const auto elapsed = std::chrono::steady_clock::now() - started;
        EXPECT_FALSE(result.stopped);
        EXPECT_GT(result.generations_run, 0);
        EXPECT_LT(result.generations_run, 10000000);
        // Generous: the machine may be busy, but a run that ignored the limit would take hours.
        EXPECT_LT(elapsed, std::chrono::seconds(5));
        EXPECT_GT(last_fraction, 0.5);
        EXPECT_EQ(rival_problems(check_feasible(instance, result.plan)), "");
    }
}

TEST(Rivals, ZeroTimeLimitRunsNoGeneration) {
    RandomForestSpec spec;
    const Instance instance(random_forest(spec, 6));
    for (Algorithm rival : kRivals) {
        SCOPED_TRACE(name_of(rival));
        SolveOptions options = small_run(rival, 6);
        options.time_limit = std::chrono::milliseconds(0);
        const SolveResult result = solve(instance, options);
        EXPECT_EQ(result.generations_run, 0);
        EXPECT_EQ(rival_problems(check_feasible(instance, result.plan)), "");
    }
}

TEST(Rivals, ProgressOncePerGenerationWithNonIncreasingBest) {
    RandomForestSpec spec;
    spec.high = 4;
    spec.low = 13;
    const Instance instance(random_forest(spec, 9));
    for (Algorithm rival : kRivals) {
        SCOPED_TRACE(name_of(rival));
        std::vector<Progress> reports;
        SolveOptions options = small_run(rival, 9);
        options.on_progress = [&](const Progress& progress) { reports.push_back(progress); };
        const SolveResult result = solve(instance, options);
        ASSERT_EQ(reports.size(), 40u);
        for (std::size_t i = 0; i < reports.size(); ++i) {
            EXPECT_EQ(reports[i].generation, static_cast<int>(i) + 1);
            EXPECT_EQ(reports[i].generations, 40);
            EXPECT_DOUBLE_EQ(reports[i].best_km, result.best_km_per_generation[i]);
            EXPECT_NEAR(reports[i].fraction, static_cast<double>(i + 1) / 40.0, 1e-12);
            if (i > 0) {
                EXPECT_LE(reports[i].best_km, reports[i - 1].best_km);
            }
        }
    }
}

TEST(Rivals, EachBeatsTheGaOnAPaperSizedForest) {
    // A loose check at a small budget (bench/README.md has the real figures): on a
    // case-3-sized forest each rival's mean over a few seeds is below the GA's.
    RandomForestSpec spec;
    spec.high = 10;
    spec.low = 50;
    spec.side_km = 50;
    const Instance instance(random_forest(spec, 3));
    auto mean_km = [&](Algorithm algorithm) {
        double km = 0;
        for (std::uint64_t seed = 1; seed <= 3; ++seed) {
            SolveOptions options;
            options.algorithm = algorithm;
            options.seed = seed;
            options.generations = 200;
            km += solve(instance, options).plan.total_km;
        }
        return km / 3;
    };
    const double ga = mean_km(Algorithm::ga);
    for (Algorithm rival : kRivals) EXPECT_LT(mean_km(rival), ga) << name_of(rival);
}

}  // namespace
}  // namespace lookout::solver
