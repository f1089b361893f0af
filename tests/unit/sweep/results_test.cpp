// Aggregation into results.csv: one row per run in expansion order, energy gap against the
// reference run of the same seed, missing values empty, deterministic formatting.
#include "swarm/sweep/results.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace swarm::sweep {
namespace {

using nlohmann::json;

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream ls(line);
        while (std::getline(ls, cell, ',')) cells.push_back(cell);
        if (!line.empty() && line.back() == ',') cells.emplace_back();
        rows.push_back(cells);
    }
    return rows;
}

std::string column(const std::vector<std::vector<std::string>>& rows, std::size_t row,
                   const std::string& name) {
    for (std::size_t c = 0; c < rows[0].size(); ++c) {
        if (rows[0][c] == name) return c < rows[row].size() ? rows[row][c] : "<missing>";
    }
    return "<no column " + name + ">";
}

json summary(double energy_a, double energy_b, bool converged) {
    json s;
    s["t_end"] = 20.0;
    s["global"] = {{"min_separation", 2.5}};
    s["phases"] = json::array();
    s["phases"].push_back({{"name", "A"},
                           {"t_start", 2.0},
                           {"converged", converged},
                           {"t_converge", converged ? json(7.25) : json()},
                           {"energy_end", energy_a},
                           {"max_radius_error", 0.125},
                           {"min_separation", 3.0},
                           {"separation_violations", 0},
                           {"max_speed_dev", 1.5},
                           {"mean_neighbours", 8.0},
                           {"connectivity", 9.0}});
    s["phases"].push_back({{"name", "B"}, {"energy_end", energy_b}, {"converged", true}});
    s["links"] = {{"offered", 100}, {"dropped", 30}, {"delayed", 0}, {"used", 70}, {"rejected", 0}};
    return s;
}

SweepSpec two_by_two() {
    auto spec = parse_sweep(R"(scenario: base.yaml
seeds: [1, 2]
axes:
  - {name: loss, field: network.links.loss, values: [0, 0.3]}
)",
                            "t.yaml");
    resolve_base_values(spec, "", {{"network.links.loss", "0"}});
    return spec;
}

TEST(SweepResults, EnergyGapIsAgainstTheReferenceOfTheSameSeed) {
    const auto spec = two_by_two();
    const auto runs = expand(spec);  // seed=1, seed=2, loss=0.3+seed=1, loss=0.3+seed=2
    ASSERT_EQ(runs.size(), 4u);
    std::vector<RunResult> results{{"ok", summary(10.0, 20.0, true), std::nullopt},
                                   {"ok", summary(11.0, 21.0, true), std::nullopt},
                                   {"ok", summary(12.5, 20.25, false), std::nullopt},
                                   {"failed", std::nullopt, std::nullopt}};
    const auto rows = parse_csv(results_csv(spec, runs, results, "sim"));
    ASSERT_EQ(rows.size(), 5u);
    EXPECT_EQ(rows[0][0], "run_id");
    EXPECT_EQ(column(rows, 1, "run_id"), "seed=1");
    EXPECT_EQ(column(rows, 1, "loss"), "0");
    EXPECT_EQ(column(rows, 3, "loss"), "0.3");
    EXPECT_EQ(column(rows, 1, "A_energy_gap"), "0");
    EXPECT_EQ(column(rows, 3, "A_energy_gap"), "2.5");   // 12.5 - 10 (seed 1)
    EXPECT_EQ(column(rows, 3, "B_energy_gap"), "0.25");  // 20.25 - 20
    EXPECT_EQ(column(rows, 3, "A_converged"), "0");
    EXPECT_EQ(column(rows, 3, "A_t_converge"), "");
    EXPECT_EQ(column(rows, 1, "A_t_converge"), "7.25");
    EXPECT_EQ(column(rows, 1, "A_convergence_time"), "5.25");  // after t_start = 2
    EXPECT_EQ(column(rows, 3, "A_convergence_time"), "");
    EXPECT_EQ(column(rows, 1, "A_lambda2"), "9");
    EXPECT_EQ(column(rows, 1, "A_pattern_error"), "0.125");
    EXPECT_EQ(column(rows, 1, "links_dropped"), "30");
    EXPECT_EQ(column(rows, 1, "states_hash"), "");
    EXPECT_EQ(column(rows, 4, "status"), "failed");
    EXPECT_EQ(column(rows, 4, "A_energy_end"), "");
    EXPECT_EQ(column(rows, 4, "seed"), "2");
    EXPECT_EQ(column(rows, 2, "reference_id"), "seed=2");
    // Every row has the header's number of cells.
    for (const auto& r : rows) EXPECT_EQ(r.size(), rows[0].size());
}

TEST(SweepResults, SameInputsGiveTheSameText) {
    const auto spec = two_by_two();
    const auto runs = expand(spec);
    std::vector<RunResult> results(runs.size(),
                                   RunResult{"ok", summary(1.0 / 3.0, 2.0, true), std::nullopt});
    const auto a = results_csv(spec, runs, results, "sim");
    const auto b = results_csv(spec, runs, results, "sim");
    EXPECT_EQ(a, b);
    EXPECT_NE(a.find("0.3333333333333333"), std::string::npos);  // round-trip precision
}

TEST(SweepResults, CsvCells) {
    EXPECT_EQ(csv_cell(json()), "");
    EXPECT_EQ(csv_cell(json(true)), "1");
    EXPECT_EQ(csv_cell(json(42)), "42");
    EXPECT_EQ(csv_cell(json(0.1)), "0.1");
    EXPECT_EQ(csv_cell(json("a,b")), "\"a,b\"");
    EXPECT_EQ(csv_cell(json("abc")), "abc");
}

TEST(SweepResults, TransportColumnsAndReproducibility) {
    const auto spec = two_by_two();
    const auto runs = expand(spec);
    std::vector<RunResult> results(runs.size(), RunResult{"ok", summary(1.0, 2.0, true), {}});
    results[2].transport =
        json{{"udp_received", 4000}, {"udp_dropped", 1200}, {"delivered_fraction", 0.6875}};
    const auto rt = parse_csv(results_csv(spec, runs, results, "realtime"));
    EXPECT_EQ(column(rt, 1, "reproducible"), "0");
    EXPECT_EQ(column(rt, 3, "udp_received"), "4000");
    EXPECT_EQ(column(rt, 3, "udp_dropped"), "1200");
    EXPECT_EQ(column(rt, 3, "udp_drop_fraction"), "0.3");
    EXPECT_EQ(column(rt, 3, "delivered_fraction"), "0.6875");
    EXPECT_EQ(column(rt, 1, "udp_drop_fraction"), "");  // not wrapped: empty
    for (const auto& r : rt) EXPECT_EQ(r.size(), rt[0].size());
    const auto sim = parse_csv(results_csv(spec, runs, results, "sim"));
    EXPECT_EQ(column(sim, 1, "reproducible"), "1");
}

TEST(SweepResults, DeliveredFractionCountsPeersOnly) {
    // 3 agents, 100 steps each: 2 x 300 = 600 states could be received; own (sender == id)
    // entries do not count.
    auto agent = [](int id, std::vector<int> offered) {
        json links = json::array();
        for (int j = 0; j < 3; ++j) links.push_back({{"sender", j}, {"offered", offered[j]}});
        return json{{"id", id}, {"steps", 100}, {"links", links}};
    };
    const std::vector<json> c{agent(0, {100, 90, 80}), agent(1, {70, 100, 60}),
                              agent(2, {50, 40, 100})};
    const auto f = delivered_fraction(c);
    ASSERT_TRUE(f.has_value());
    EXPECT_DOUBLE_EQ(*f, (90.0 + 80 + 70 + 60 + 50 + 40) / 600.0);
    EXPECT_FALSE(delivered_fraction({agent(0, {1, 2, 3})}).has_value());
    const std::vector<json> aged{{{"timing", {{"state_age_s", {{"p50", 0.01}, {"p99", 0.04}}}}}},
                                 {{"timing", {{"state_age_s", {{"p50", 0.03}, {"p99", 0.08}}}}}}};
    EXPECT_DOUBLE_EQ(*mean_state_age(aged, "p50"), 0.02);
    EXPECT_DOUBLE_EQ(*mean_state_age(aged, "p99"), 0.06);
    EXPECT_FALSE(mean_state_age(c, "p50").has_value());
}

}  // namespace
}  // namespace swarm::sweep
