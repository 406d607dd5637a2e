// Springs are stored for the pairs that may have one only (SpringStore,
// neighbour_list.h): the store must hold every contact's spring and no ended contact's,
// and converting to one spring per pair (checkpoints) and splitting among threads must
// keep every bit, -0 included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "neighbour_list.h"
#include "simulation.h"
#include "test_support.h"

namespace jammap {
namespace {

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }

TEST(SpringStore, PerPairRoundTripAndSplitKeepEveryBit) {
  PairList list;
  for (std::uint32_t j = 1; j <= 6; ++j) list.pairs.push_back({0, j, 0, 0});
  const std::vector<Vec3> per_pair = {{1, 2, 3}, {}, {-0.0, 0, 0}, {0, 0, 4}, {}, {5, -6, 7}};
  set_springs_per_pair(list, per_pair);
  ASSERT_EQ(list.springs.size(), 1u);
  EXPECT_EQ(list.springs[0].pair, (std::vector<std::uint32_t>{0, 2, 3, 5}));  // +0 springs are not stored
  split_springs(list, {0, 1, 4, 6});
  ASSERT_EQ(list.springs.size(), 3u);
  EXPECT_EQ(list.springs[0].pair, (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(list.springs[1].pair, (std::vector<std::uint32_t>{2, 3}));
  EXPECT_EQ(list.springs[2].pair, (std::vector<std::uint32_t>{5}));
  const std::vector<Vec3> back = springs_per_pair(list);
  ASSERT_EQ(back.size(), per_pair.size());
  for (std::size_t p = 0; p < back.size(); ++p) EXPECT_TRUE(same_bits(back[p], per_pair[p])) << p;
}

// A sheared frictional packing: after each observed step every stored spring with a
// non-zero value belongs to a contact, and every contact has an entry.
TEST(SpringStore, HoldsTheContactsAndNoEndedOne) {
  const StateRecord start = testing::quick_packing({8, 8, 5}, 0.64);
  Simulation sim(System::from_record(start), testing::shear_settings(testing::paper_contact(0.8), 0.5));
  std::size_t checked = 0;
  for (int k = 0; k < 300; ++k) {
    sim.step(k % 10 == 0);
    if (k % 10 != 0) continue;
    const NeighbourLists lists = sim.state().lists;  // the stores as the pair loop left them
    const StepObservation& seen = sim.last_observation();
    const std::size_t contacts[3] = {seen.contacts_grain_grain, seen.contacts_bottom, seen.contacts_top};
    const PairList* each[3] = {&lists.grain_grain, &lists.grain_bottom, &lists.grain_top};
    for (int l = 0; l < 3; ++l) {
      std::size_t entries = 0, non_zero = 0;
      for (const SpringStore& store : each[l]->springs) {
        entries += store.pair.size();
        for (std::size_t e = 0; e < store.u.size(); ++e) {
          const Vec3 u = store.u[e];
          non_zero += (u.x != 0 || u.y != 0 || u.z != 0);
        }
      }
      EXPECT_LE(non_zero, contacts[l]) << "step " << k << " list " << l;
      EXPECT_GE(entries, contacts[l]) << "step " << k << " list " << l;
    }
    checked += seen.contacts_grain_grain + seen.contacts_bottom + seen.contacts_top;
  }
  EXPECT_GT(checked, 100u);  // the packing does touch
}

}  // namespace
}  // namespace jammap
