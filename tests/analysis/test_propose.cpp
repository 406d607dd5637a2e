// The proposal rule: deterministic, a coarse start from nothing, seeds shared (the
// smallest unused at a φ), Undecided runs never counted and extended where they sit on
// the line, done when every line is at its target, and bad plans refused by key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "jamana_cli.h"
#include "proposal.h"

using namespace jammap::analysis;

namespace {

Plan plan_of(const std::string& text) { return parse_plan(nlohmann::json::parse(text), "plan.json"); }

const char* const kPlan =
    R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.56,0.64],"precision":0.002}],)"
    R"("batch":8,"phi_step":0.0005,"first_seed":1,"t_max":100})";

RunOutcome run(double phi, std::uint64_t seed, Regime r, double until = 100) {
  RunOutcome o;
  o.sigma = 0.5, o.mu = 0.8, o.phi = phi, o.seed = seed, o.regime = r, o.observed_until = until;
  o.source = "run_" + std::to_string(phi) + "_" + std::to_string(seed) + ".json";
  return o;
}

// A map with all three lines somewhere in 0.590–0.615, four seeds per φ.
std::vector<RunOutcome> coarse_map() {
  std::vector<RunOutcome> runs;
  for (double phi : {0.56, 0.57, 0.58, 0.59, 0.60, 0.61, 0.62, 0.63, 0.64})
    for (std::uint64_t s = 1; s <= 4; ++s)
      runs.push_back(run(phi, s,
                         phi < 0.595   ? Regime::Flow
                         : phi < 0.605 ? (s % 2 ? Regime::FlowAndJam : Regime::SlipAndJam)
                         : phi < 0.615 ? Regime::SlipAndJam
                                       : Regime::Jam));
  return runs;
}

TEST(Propose, CoarseStartFromNoRunsIsEvenOnTheLattice) {
  const ProposalResult r = propose({}, plan_of(kPlan));
  ASSERT_EQ(r.proposals.size(), 8u);
  EXPECT_FALSE(r.done);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(r.proposals[i].phi, 0.56 + 0.01 * (i + 0.5), 0.00026);
    const double k = (r.proposals[i].phi - 0.56) / 0.0005;
    EXPECT_NEAR(k, std::round(k), 1e-6);
    EXPECT_EQ(r.proposals[i].seed, 1u);
  }
  // The coarse start is its own size, not the batch's.
  EXPECT_EQ(propose({}, plan_of(R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.56,0.64],"precision":0.002}],)"
                                R"("batch":4,"coarse":12,"phi_step":0.0005,"first_seed":3,"t_max":100})"))
                .proposals.size(),
            12u);
  ASSERT_EQ(r.lines.size(), 3u);
  EXPECT_NEAR(r.lines[0].posterior.sd, 0.088 / std::sqrt(12.0), 1e-4);  // flat prior over 0.556–0.644
}

TEST(Propose, IsDeterministicAndGivesEachNewRunTheSmallestUnusedSeed) {
  const std::vector<RunOutcome> runs = coarse_map();
  const Plan plan = plan_of(kPlan);
  const ProposalResult a = propose(runs, plan), b = propose(runs, plan);
  EXPECT_EQ(a.to_json().dump(), b.to_json().dump());
  // At most a batch: the batch ends early once every line is expected at its target.
  ASSERT_GE(a.proposals.size(), 1u);
  ASSERT_LE(a.proposals.size(), 8u);
  for (std::size_t i = 0; i < a.proposals.size(); ++i) {
    const ProposedRun& p = a.proposals[i];
    EXPECT_GE(p.phi, 0.56);
    EXPECT_LE(p.phi, 0.64);
    std::vector<std::uint64_t> used;
    for (const RunOutcome& r : runs)
      if (std::abs(r.phi - p.phi) < 1e-9) used.push_back(r.seed);
    for (std::size_t j = 0; j < i; ++j)
      if (std::abs(a.proposals[j].phi - p.phi) < 1e-9) used.push_back(a.proposals[j].seed);
    std::uint64_t expected = 1;
    while (std::find(used.begin(), used.end(), expected) != used.end()) ++expected;
    EXPECT_EQ(p.seed, expected) << "proposal " << i << " at phi " << p.phi;
    // The lines lie in 0.59–0.615: nothing is proposed far from them.
    EXPECT_GT(p.phi, 0.585);
    EXPECT_LT(p.phi, 0.62);
  }
}

TEST(Propose, UndecidedRunsAreNotDataAndAreExtendedWhereTheLineIs) {
  // Flow at ≤ 0.600, Jam at ≥ 0.601 (20 seeds each): every line is in the gap, where the
  // only lattice point, 0.6005, holds two Undecided runs. They are extended first (to
  // twice their length), then new runs there take the next seeds.
  std::vector<RunOutcome> runs;
  for (double phi : {0.595, 0.600})
    for (std::uint64_t s = 1; s <= 20; ++s) runs.push_back(run(phi, s, Regime::Flow));
  for (double phi : {0.601, 0.606})
    for (std::uint64_t s = 1; s <= 20; ++s) runs.push_back(run(phi, s, Regime::Jam));
  const Plan plan = plan_of(
      R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.59,0.61],"precision":1e-5}],"batch":4,"phi_step":0.0005,)"
      R"("first_seed":1,"t_max":100})");
  const ProposalResult without = propose(runs, plan);
  runs.push_back(run(0.6005, 2, Regime::Undecided, 100));
  runs.push_back(run(0.6005, 1, Regime::Undecided, 300));
  const ProposalResult with = propose(runs, plan);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(with.lines[k].posterior.mean, without.lines[k].posterior.mean);
    EXPECT_EQ(with.lines[k].undecided, 2u);
  }
  ASSERT_EQ(with.extend.size(), 2u);
  EXPECT_EQ(with.extend[0].run->seed, 1u);  // the smaller seed first
  EXPECT_DOUBLE_EQ(with.extend[0].t_max, 600);
  EXPECT_DOUBLE_EQ(with.extend[1].t_max, 200);
  ASSERT_EQ(with.proposals.size(), 2u);
  EXPECT_NEAR(with.proposals[0].phi, 0.6005, 1e-12);
  EXPECT_EQ(with.proposals[0].seed, 3u);
  EXPECT_EQ(with.proposals[1].seed, 4u);
}

TEST(Propose, IsDoneWhenEveryLineIsAtItsTarget) {
  // Separated at a 0.001 gap: se ≈ 0.001/√12 < 0.002 for all three lines.
  std::vector<RunOutcome> runs;
  for (double phi : {0.59, 0.60})
    for (std::uint64_t s = 1; s <= 10; ++s) runs.push_back(run(phi, s, Regime::Flow));
  for (double phi : {0.601, 0.61})
    for (std::uint64_t s = 1; s <= 10; ++s) runs.push_back(run(phi, s, Regime::Jam));
  const ProposalResult r = propose(runs, plan_of(kPlan));
  EXPECT_TRUE(r.done) << r.reason;
  EXPECT_TRUE(r.proposals.empty());
  for (const LineStatus& l : r.lines) EXPECT_TRUE(l.at_target) << l.posterior.sd;
  // A budget already spent ends the mapping too, and says so.
  const ProposalResult spent = propose(coarse_map(), plan_of(R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.56,0.64],)"
                                                                R"("precision":0.0001,"budget":36}],"batch":8,)"
                                                                R"("phi_step":0.0005,"first_seed":1,"t_max":100})"));
  EXPECT_TRUE(spent.done);
  EXPECT_TRUE(spent.proposals.empty());
  EXPECT_NE(spent.reason.find("budget spent"), std::string::npos) << spent.reason;
}

TEST(Propose, BadPlansAreOneLineNamingTheKey) {
  using jammap::testing::expect_one_line;
  using jammap::testing::run_jamana;
  const auto dir = std::filesystem::temp_directory_path() / ("jamana_propose_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto check = [&](const std::string& text, const std::string& key, const std::string& what) {
    const std::string path = (dir / "plan.json").string();
    std::ofstream(path) << text;
    const auto r = run_jamana("propose --plan " + path);
    expect_one_line(r, key, what);
  };
  const std::string tail = R"(,"batch":8,"phi_step":0.0005,"first_seed":1,"t_max":100})";
  check(R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.56,0.64],"precision":0}])" + tail, "targets[0].precision",
        "expected a number > 0");
  check(R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.56,0.80],"precision":0.002}])" + tail, "targets[0].phi",
        "0 < lo < hi < 0.74");
  check(R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.60,0.60],"precision":0.002}])" + tail, "targets[0].phi",
        "0 < lo < hi < 0.74");
  check(R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.56,0.64],"precision":0.002}],"batch":0,"phi_step":0.0005,)"
        R"("first_seed":1,"t_max":100})",
        "batch", "expected an integer >= 1");
  check(R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.56,0.64],"precision":0.002}],"batch":8,"first_seed":1,)"
        R"("t_max":100})",
        "phi_step", "missing");
  check(R"({"targets":[{"mu":0.8,"phi":[0.56,0.64],"precision":0.002}])" + tail, "targets[0].sigma", "missing");
  check(R"({"targets":[{"sigma":0.5,"mu":0.8,"phi":[0.56,0.64],"precision":{"phi_j1":0.002}}])" + tail,
        "targets[0].precision.phi_j2", "missing");
  std::filesystem::remove_all(dir);
}

TEST(Propose, CommandReadsOutcomesAndWritesTheContract) {
  using jammap::testing::run_jamana;
  const auto dir = std::filesystem::temp_directory_path() / ("jamana_propose_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "plan.json") << kPlan;
  {
    std::ofstream csv(dir / "runs.csv");
    csv << "sigma,mu,phi,seed,regime,t_jam,observed_until\n";
    for (const RunOutcome& r : coarse_map())
      csv << "0.5,0.8," << r.phi << ',' << r.seed << ',' << regime_name(r.regime) << ','
          << (r.regime == Regime::Flow ? "" : "12.5") << ",100\n";
  }
  const std::string args = "propose --plan " + (dir / "plan.json").string() + " --outcomes " + (dir / "runs.csv").string();
  const auto a = run_jamana(args), b = run_jamana(args);
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);  // byte for byte
  const auto j = nlohmann::json::parse(a.out);
  ASSERT_EQ(j.at("lines").size(), 3u);
  for (const char* key : {"sigma", "mu", "line", "phi", "se", "lo68", "hi68", "lo95", "hi95", "at_target"})
    EXPECT_TRUE(j.at("lines")[0].contains(key)) << key;
  EXPECT_GE(j.at("proposals").size(), 1u);
  for (const char* key : {"sigma", "mu", "phi", "seed"}) EXPECT_TRUE(j.at("proposals")[0].contains(key)) << key;
  EXPECT_TRUE(j.at("extend").is_array());
  EXPECT_FALSE(j.at("done").get<bool>());
  EXPECT_FALSE(j.at("reason").get<std::string>().empty());
  std::filesystem::remove_all(dir);
}

TEST(Propose, BadOutcomesCsvIsOneLineNamingTheColumn) {
  using jammap::testing::expect_one_line;
  using jammap::testing::run_jamana;
  const auto dir = std::filesystem::temp_directory_path() / ("jamana_outcomes_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "runs.csv").string();
  std::ofstream(csv) << "sigma,mu,phi,seed,regime,t_jam,observed_until\n0.5,0.8,0.6,1,Stuck,,100\n";
  expect_one_line(run_jamana("phase --outcomes " + csv), "runs.csv: line 2", "regime: expected Flow");
  std::ofstream(csv) << "sigma,mu,phi,seed,regime,observed_until\n";
  expect_one_line(run_jamana("phase --outcomes " + csv), "runs.csv", "no column t_jam");
  std::filesystem::remove_all(dir);
}

}  // namespace
