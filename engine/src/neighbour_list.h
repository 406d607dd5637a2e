// Verlet lists built from a cell list, with the tangential springs that live on them.
//
// Three lists, one per kind of partner, so each pair loop knows its partner's
// mass and motion at compile time: grain-grain, grain-bottom plate, grain-top plate.
// Pairs are kept sorted by their packed key (i << 32 | j, i < j). At a rebuild the
// springs of the old list are carried over to the new one by a linear merge of the
// two sorted key sequences: O(pairs), deterministic, no search, no allocation once
// the capacities have settled.
#pragma once

#include <cstdint>
#include <vector>

#include "system.h"
#include "vec3.h"

namespace jammap {

struct Pair {
  std::uint32_t i, j;
  double shift_x, shift_y;  // periodic image: r_ij = r_i - r_j + shift, fixed between builds
  std::uint64_t key() const { return (static_cast<std::uint64_t>(i) << 32) | j; }
};

struct PairList {
  std::vector<Pair> pairs;
  std::vector<Vec3> spring;  // tangential spring u_t per pair; empty for frictionless laws
};

struct NeighbourLists {
  PairList grain_grain, grain_bottom, grain_top;
};

// What a builder must remember between builds for the next rebuild decision to be
// the same after a checkpoint and resume.
struct BuilderState {
  std::vector<Vec3> position_at_build;
  double diameter_at_build = 0;
  std::uint64_t builds = 0;
};

class NeighbourBuilder {
 public:
  // `skin`: extra range beyond contact, D. `with_springs`: keep tangential history.
  NeighbourBuilder(double skin, bool with_springs) : skin_(skin), with_springs_(with_springs) {}

  // Wraps the system into the box and rebuilds all three lists, carrying springs over.
  void build(System& system, NeighbourLists& lists);
  // True once some pair might have come within contact range without being listed:
  // twice the largest displacement since the build, plus any growth of the grains,
  // exceeds the skin.
  bool needs_rebuild(const System& system) const;

  std::uint64_t builds() const { return builds_; }
  BuilderState state() const { return {position_at_build_, diameter_at_build_, builds_}; }
  void restore(const BuilderState& s) {
    position_at_build_ = s.position_at_build;
    diameter_at_build_ = s.diameter_at_build;
    builds_ = s.builds;
  }
  double skin() const { return skin_; }

 private:
  void bin_particles(const System& system, double cutoff);
  void build_list_for(const System& system, double cutoff, NeighbourLists& lists);

  double skin_;
  bool with_springs_;
  std::uint64_t builds_ = 0;
  std::vector<Vec3> position_at_build_;
  double diameter_at_build_ = 0;

  // Cell list scratch (kept to avoid reallocation).
  int nx_ = 1, ny_ = 1, nz_ = 1;
  double z_min_ = 0, cell_z_ = 1;
  std::vector<std::uint32_t> cell_start_, cell_members_;
  std::vector<std::uint32_t> particle_cell_;
  std::vector<Pair> candidates_;
  NeighbourLists previous_;
};

// Copy springs of pairs present in both lists (both sorted by key); others start at zero.
void carry_springs_over(const PairList& previous, PairList& next);

}  // namespace jammap
