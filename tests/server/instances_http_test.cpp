// Every forest of bench/instances through the REST API with every algorithm that takes
// it, each plan checked by the independent validator.

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/temp_dir.h"
#include "tests/support/test_server.h"

namespace lookout::testing {
namespace {

struct PlanRun {
    std::string instance;
    std::string forest_text;
    json request;
    std::int64_t plan = -1;
};

// Small budgets keep the suite fast; quality is bench/'s business.
json request_for(const std::string& algorithm, const std::string& instance) {
    const bool large = instance.rfind("scale", 0) == 0;
    // The memetic search's local search is slow under a sortie limit (wgs84-blackforest):
    // the time limit caps it.
    if (algorithm == "memetic")
        return {{"algorithm", algorithm}, {"generations", large ? 2 : 10}, {"seed", 2}, {"time_limit_s", 1}};
    if (algorithm == "exact") return {{"algorithm", algorithm}};
    return {{"algorithm", algorithm}, {"generations", large ? 10 : 30}, {"seed", 2}};
}

TEST(InstancesHttp, EveryInstanceWithEveryAlgorithmValidates) {
    TempDir dir;
    TestServer server(dir.file("lookout.db"));
    auto client = server.client();

    std::vector<PlanRun> runs;
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(source_dir() / "bench" / "instances"))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    ASSERT_FALSE(files.empty());
    for (const auto& file : files) {
        const std::string name = file.stem().string();
        const std::string text = read_text(file);
        const auto forest = create_forest(*client, text);
        ASSERT_GT(forest, 0) << name;
        // scale1000: one quick GA run shows the large path works; the rest would only
        // slow the suite down.
        std::vector<std::string> algorithms = {"ga", "msga", "msga-mutation", "msga-crossover", "memetic"};
        if (name.rfind("scale1000", 0) == 0) algorithms = {"ga"};
        if (name.rfind("case1", 0) == 0) algorithms.push_back("exact");
        for (const auto& algorithm : algorithms) {
            PlanRun run{name, text, request_for(algorithm, name)};
            run.plan = submit_plan(*client, forest, run.request);
            runs.push_back(std::move(run));
        }
    }
    // Exact (the branch-and-cut above the dynamic program's size) is refused for forests
    // above its size limit, at submission.
    const auto large = create_forest(*client, read_text(source_dir() / "bench" / "instances" / "scale1000-s01.json"));
    auto refused = client->Post("/v1/forests/" + std::to_string(large) + "/plans", R"({"algorithm": "exact"})",
                                "application/json");
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->status, 422);

    std::vector<std::pair<std::string, json>> pairs;
    for (const auto& run : runs) {
        const auto plan = wait_for_plan(*client, run.plan, std::chrono::seconds(90));
        ASSERT_EQ(plan["status"], "succeeded") << run.instance << " " << run.request.dump() << ": " << plan.dump();
        pairs.emplace_back(run.forest_text, plan);
    }
    std::string output;
    const auto codes = validate_plans(dir.path(), pairs, &output);
    for (std::size_t i = 0; i < runs.size(); ++i)
        EXPECT_EQ(codes[i], 0) << runs[i].instance << " " << runs[i].request.dump() << "\n" << output;
}

}  // namespace
}  // namespace lookout::testing
