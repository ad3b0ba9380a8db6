// The LIGGGHTS impact deck and its dump parser, without LIGGGHTS: the deck text for a wall
// and a two-sphere case, and the contact measurement on a hand-written dump.
#include <gtest/gtest.h>

#include <string>

#include <fmt/format.h>

#include "liggghts/impact_deck.hpp"

using namespace graincal;

namespace {

ImpactCase wall_case() {
  ImpactCase c;
  c.sphere = {0.01, {"a", 20e9, 0.25, 2000}, {0, 0, -1}, {}};
  c.wall = {"w", 20e9, 0.25, 2000};
  c.pair = {0.9, 0.0, 0.0};
  return c;
}

}  // namespace

TEST(LiggghtsImpactDeck, WallCaseUsesAPrimitivePlaneOfType2) {
  const auto deck = liggghts::write_impact_deck(wall_case());
  const std::string& d = deck.files.at(liggghts::kDeckName);
  EXPECT_NE(d.find("primitive type 2 zplane 0.0"), std::string::npos);
  EXPECT_NE(d.find("pair_style gran model hertz tangential history rolling_friction cdt"), std::string::npos);
  EXPECT_EQ(d.find("create_atoms 2"), std::string::npos);
  EXPECT_EQ(deck.steps, 3 * 2000);  // three Hertz contact times at 2000 steps each
  EXPECT_EQ(deck.dump_every, 1);
}

TEST(LiggghtsImpactDeck, ParserCountsContactStepsAndMaxOverlap) {
  const auto c = wall_case();
  liggghts::ImpactDeck deck;
  deck.timestep_s = 1e-6;
  deck.dump_every = 1;
  // z: touching, then overlaps of 1, 3, 2 um, then free again; the sphere comes back up.
  const double z[] = {0.01, 0.009999, 0.009997, 0.009998, 0.0100005, 0.010001};
  const double vz[] = {-1, -0.5, 0, 0.5, 0.9, 0.9};
  std::string text;
  for (int k = 0; k < 6; ++k)
    text += fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
                        "ITEM: ATOMS id x y z vx vy vz omegax omegay omegaz\n1 0 0 {:.17g} 0 0 {} 0 0 0\n",
                        k, z[k], vz[k]);
  const auto r = liggghts::parse_impact_dump(text, c, deck, "test");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ(r->contact_duration_s, 3e-6);
  EXPECT_NEAR(r->max_overlap_m, 3e-6, 1e-15);
  EXPECT_TRUE(r->separated);
  EXPECT_DOUBLE_EQ(r->velocity_m_s.z, 0.9);
  EXPECT_GT(r->normal_impulse_n_s, 0);
}

TEST(LiggghtsImpactDeck, ParserRejectsOtherColumns) {
  const auto c = wall_case();
  const liggghts::ImpactDeck deck;
  const std::string text = "ITEM: TIMESTEP\n0\nITEM: ATOMS id x y z\n1 0 0 0.01\n";
  EXPECT_FALSE(liggghts::parse_impact_dump(text, c, deck, "test"));
}
