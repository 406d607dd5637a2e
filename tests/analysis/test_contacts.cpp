// analyse_contacts on a hand-built network whose Z, rattlers and fabric are
// counted by hand in the comments; read back through a run file.
#include <gtest/gtest.h>

#include <filesystem>

#include "contacts.h"
#include "input_error.h"
#include "run_file_reader.h"
#include "run_file.h"
#include "synthetic_run.h"

using namespace jammap;
using namespace jammap::analysis;

namespace {

// 15 grains in a 10 x 10 x 8 box:
//  g0..g7   a column at (2, 2), z = 0.5 .. 7.5, from the bottom plate sphere b0
//           (z = -0.5) to the top plate sphere t0 (z = 8.5): 9 z-contacts, |F_n| = 10
//  g8..g11  a square at z = 4 straddling the periodic x boundary (x = 9.5 and 0.5):
//           2 x-contacts and 2 y-contacts, |F_n| = 1
//  g12      touches g3 along x and g13 along x, |F_n| = 0.5: after g13 goes, it
//           has one contact left and goes in the second round
//  g13      one contact: a rattler in the first round
//  g14      no contact: a rattler in the first round
struct Network {
  StateRecord state;
  std::vector<ContactRecord> contacts;
};

Network hand_built() {
  Network net;
  StateRecord& s = net.state;
  s.box = {10, 10, 8};
  for (int i = 0; i < 8; ++i) s.position.push_back({2, 2, 0.5 + i});
  s.position.push_back({9.5, 6, 4});
  s.position.push_back({0.5, 6, 4});
  s.position.push_back({9.5, 7, 4});
  s.position.push_back({0.5, 7, 4});
  s.position.push_back({3, 2, 3.5});
  s.position.push_back({4, 2, 3.5});
  s.position.push_back({8, 2, 2});
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    s.image.push_back({0, 0, 0});
    s.velocity.push_back({0, 0, 0});
    s.angular_velocity.push_back({0, 0, 0});
  }
  s.bottom_plate = {{2, 2, -0.5}};
  s.top_plate_reference = {{2, 2, 8.5}};
  s.top_mass = 100;
  const std::int64_t bottom = 15, top = 16;
  auto add = [&](std::int64_t i, std::int64_t j, Triple direction, double force) {
    net.contacts.push_back({{i, j}, {force * direction[0], force * direction[1], force * direction[2]}, {0, 0, 0}});
  };
  add(0, bottom, {0, 0, 1}, 10);
  for (int i = 0; i < 7; ++i) add(i + 1, i, {0, 0, 1}, 10);
  add(7, top, {0, 0, -1}, 10);
  add(9, 8, {1, 0, 0}, 1);
  add(11, 10, {1, 0, 0}, 1);
  add(10, 8, {0, 1, 0}, 1);
  add(11, 9, {0, 1, 0}, 1);
  add(12, 3, {1, 0, 0}, 0.5);
  add(13, 12, {1, 0, 0}, 0.5);
  return net;
}

void check_network(const ContactAnalysis& a) {
  EXPECT_EQ(a.grains, 15u);
  EXPECT_EQ(a.contacts, 15u);
  // 13 grain-grain contacts count twice, 2 plate contacts once: 28 / 15.
  EXPECT_NEAR(a.z_all, 28.0 / 15.0, 1e-12);
  EXPECT_EQ(a.rattlers, 3u);  // g13, g14, then g12
  EXPECT_EQ(a.removal_rounds, 2u);
  // 12 grains keep 7 + 4 grain-grain and 2 plate contacts: (22 + 2) / 12.
  EXPECT_NEAR(a.z_without_rattlers, 2.0, 1e-12);
  EXPECT_NEAR(a.mean_force, 95.0 / 15.0, 1e-12);
  // Fabric: 9 of 15 along z, 4 along x (2 across the periodic boundary), 2 along y.
  const auto& r = a.fabric_all.tensor;
  EXPECT_NEAR(r[0], 4.0 / 15.0, 1e-12);
  EXPECT_NEAR(r[4], 2.0 / 15.0, 1e-12);
  EXPECT_NEAR(r[8], 9.0 / 15.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(a.fabric_all.anisotropy, 7.0 / 15.0, 1e-12);
  EXPECT_NEAR(a.fabric_all.principal[2], 1.0, 1e-12);
  // Strongest 10 %: ceil(1.5) = 2 column contacts, all along z.
  EXPECT_EQ(a.fabric_strong.contacts, 2u);
  EXPECT_NEAR(a.fabric_strong.anisotropy, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.strong_threshold, 10.0);
  EXPECT_FALSE(a.strong_percolates);
}

TEST(Contacts, HandBuiltNetworkHasKnownZRattlersAndFabric) {
  const Network net = hand_built();
  check_network(analyse_contacts(net.state, net.contacts, 0.8, {}));
}

TEST(Contacts, StrongColumnPercolatesWhenItIsAllStrong) {
  const Network net = hand_built();
  ContactSettings settings;
  settings.strong_fraction = 0.6;  // ceil(9) = the 9 column contacts
  const ContactAnalysis a = analyse_contacts(net.state, net.contacts, 0.8, settings);
  EXPECT_TRUE(a.strong_percolates);
  EXPECT_NEAR(a.largest_strong_cluster, 8.0 / 15.0, 1e-12);
}

TEST(Contacts, FrictionlessCriterionNeedsFourContacts) {
  const Network net = hand_built();
  const ContactAnalysis a = analyse_contacts(net.state, net.contacts, 0.0, {});
  EXPECT_EQ(a.rattler_min_contacts, 4);
  EXPECT_EQ(a.rattlers, 15u);  // nothing here has four contacts
}

TEST(Contacts, NetworkSurvivesTheRunFileRoundTrip) {
  const Network net = hand_built();
  const std::string path = (std::filesystem::temp_directory_path() / "jamana_contacts.h5").string();
  {
    RunFileWriter writer(path, "run");
    writer.write_parameters(jammap::testing::synthetic_scene({}), 1);
    writer.append_snapshot(net.state, {});  // an earlier snapshot without contacts
    writer.append_snapshot(net.state, net.contacts);
    writer.commit();
  }
  const ContactNetwork last = RunFileReader(path).contact_network(-1);
  EXPECT_EQ(last.snapshot, 1u);
  ASSERT_EQ(last.contacts.size(), 15u);
  check_network(analyse_contacts(last.state, last.contacts, 0.8, {}));
  EXPECT_TRUE(RunFileReader(path).contact_network(0).contacts.empty());
  EXPECT_THROW(RunFileReader(path).contact_network(2), InputError);
  std::filesystem::remove(path);
}

}  // namespace
