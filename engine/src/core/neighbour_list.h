// Verlet lists built from a cell list, with the tangential springs that live on them.
//
// Three lists, one per kind of partner, so each pair loop knows its partner's
// mass and motion at compile time: grain-grain, grain-bottom plate, grain-top plate.
// Pairs are kept sorted by their packed key (i << 32 | j, i < j). At a rebuild the
// springs of the old list are carried over to the new one by a linear merge of the
// two sorted key sequences: O(pairs), deterministic, no search, no allocation once
// the capacities have settled.
//
// Spatial reordering: every `reorder_every` builds (counting from the first) the
// builder moves the grains into cell order before listing them, so that the partners
// of a grain sit near it in memory. The pairs of the previous lists are renamed to the
// new indices (a pair whose ends swap order has its shift and spring negated, which is
// exact) and re-sorted by key, so springs carry over as without reordering. Springs are
// kept only for the pairs that may have one (SpringStore). Whether a
// build reorders depends only on the build count, which checkpoints keep.
//
// A pair is 8 bytes (the pass over all listed pairs each step streams them): its
// periodic image is two 2-bit codes, not two doubles of shift. Positions are wrapped
// into the box at every build and the box is at least two cutoffs wide, so the image
// of a pair along an axis is k = round((x_i - x_j) / l) in {-1, 0, 1}, and its shift
// -k l is one of three exact doubles, looked up in the list's `ImageShifts`.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "system.h"
#include "vec3.h"

namespace jammap {

// Image codes: 0 no shift, 1 shift -l (k = +1), 2 shift +l (k = -1).
inline constexpr std::uint32_t image_code(double k) { return k > 0 ? 1u : (k < 0 ? 2u : 0u); }
// The code of the pair seen from the other end (r_ji = -r_ij).
inline constexpr std::uint32_t opposite_image(std::uint32_t code) { return code == 0 ? 0u : 3u - code; }

struct Pair {
  static constexpr std::uint32_t max_particles = 1u << 28;
  std::uint32_t i;
  std::uint32_t j : 28;
  std::uint32_t image_x : 2, image_y : 2;  // periodic image: r_ij = r_i - r_j + shift(image), fixed between builds
  std::uint64_t key() const { return (static_cast<std::uint64_t>(i) << 32) | j; }
};
static_assert(sizeof(Pair) == 8);

// The shift of each image code along x and y: exactly -k l (and +0 for k = 0, which
// gives r_ij bitwise what adding -0 did: x - y is never -0).
struct ImageShifts {
  double x[4] = {0, 0, 0, 0}, y[4] = {0, 0, 0, 0};
  double z[4] = {0, 0, 0, 0};  // used only in a box periodic in z (PairList::image_z)
  ImageShifts() = default;
  ImageShifts(double lx, double ly, double lz = 0) : x{0.0, -lx, lx, 0.0}, y{0.0, -ly, ly, 0.0}, z{0.0, -lz, lz, 0.0} {}
};

// Springs as structure of arrays (one array per component): the pair loop's contact
// law reads and advances a block of consecutive entries in place, with no copy into its
// own block and back (docs/architecture.md, "Speed, sixth round").
struct SpringColumns {
  std::vector<double> x, y, z;
  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) { x.resize(n), y.resize(n), z.resize(n); }
  void push_back(const Vec3& u) { x.push_back(u.x), y.push_back(u.y), z.push_back(u.z); }
  Vec3 operator[](std::size_t e) const { return {x[e], y[e], z[e]}; }
  void set(std::size_t e, const Vec3& u) { x[e] = u.x, y[e] = u.y, z[e] = u.z; }
  // Entries [from, from + n) moved to [to, to + n) (the ranges may overlap).
  void move(std::size_t to, std::size_t from, std::size_t n) {
    for (std::vector<double>* a : {&x, &y, &z}) std::memmove(a->data() + to, a->data() + from, n * sizeof(double));
  }
};

// The tangential springs of one range of a list's pairs (a thread's: pairs [first,
// end)), for the pairs whose spring may be non-zero only: their pair indices in
// increasing order, and their springs beside them (structure of arrays). Every pair of
// the range whose spring has any bit set is in `pair` or `kept`, so the others'
// springs are +0. Between two builds `pair` is the list of the pairs that touched at
// the last force evaluation, in the order pass 2 visits them (a contact that ends
// drops out: its spring dies with the overlap); `kept` holds, rarely, a pair whose
// zeroed spring kept a -0 (left as it is, bit for bit). About one entry per grain
// where a spring per listed pair took 4-5 (docs/architecture.md, "Speed, fourth round").
struct SpringStore {
  std::size_t first = 0, end = 0;   // the range of pairs it covers
  std::vector<std::uint32_t> pair;  // indices into PairList::pairs
  SpringColumns u;                  // the spring u_t of each
  std::vector<std::uint32_t> kept_pair;  // not touching, spring zero but for a -0
  std::vector<Vec3> kept_u;
  // align_springs scratch: entries read ahead of the slot being rewritten.
  std::vector<std::uint32_t> ahead_pair;
  std::vector<Vec3> ahead_u;
};

// Rewrites `store` in place so that entry c is the spring of touch[c] (the pairs
// touching now, increasing): the old value of a pair that touched before (or was
// kept), +0 for a contact that begins. A pair that no longer touches leaves with its
// spring, zeroed; a spring already zero is left as it is (kept if a -0 makes it non-+0).
void align_springs(SpringStore& store, const std::uint32_t* touch, std::size_t n_touch);

struct PairList {
  std::vector<Pair> pairs;
  // Frictional laws: the springs, in stores over consecutive ranges that together
  // cover every pair (one per thread, so that each updates its own); empty for
  // frictionless laws.
  std::vector<SpringStore> springs;
  ImageShifts shifts;        // of the box the list was built in
  // Image code in z per pair, only in a box periodic in z (the pair record has no bits
  // left); empty otherwise, so that the usual slab neither stores nor loads it.
  std::vector<std::uint8_t> image_z;
};

inline bool has_springs(const PairList& list) { return !list.springs.empty(); }
// One spring per pair, in pair order (+0 for a pair without one); empty for a list
// without springs. For checkpoints, views in original ids and tests.
std::vector<Vec3> springs_per_pair(const PairList& list);
// The inverse: one store over all pairs, of the springs with any bit set; an empty
// `per_pair` leaves the list without springs.
void set_springs_per_pair(PairList& list, const std::vector<Vec3>& per_pair);
// Splits the springs into stores over the ranges [bound[r], bound[r + 1]) (bound from
// 0 to the pair count), whatever their current ranges; does nothing without springs.
void split_springs(PairList& list, const std::vector<std::size_t>& bound);

// A spring carried from one build to the next: only those with any bit set are
// carried (the others are zero in the new list anyway), so the previous lists need
// not be kept whole across a build.
struct CarriedSpring {
  std::uint64_t key;
  Vec3 spring;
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
  // `reorder_every`: builds between spatial reorderings of the grains (0: never).
  NeighbourBuilder(double skin, bool with_springs, int reorder_every = 0)
      : skin_(skin), with_springs_(with_springs), reorder_every_(reorder_every) {}

  // Wraps the system into the box, reorders the grains if this build is due to, and
  // rebuilds all three lists, carrying springs over.
  void build(System& system, NeighbourLists& lists);
  // Largest squared displacement since the build of the grains [begin, end), with
  // the top plate's drift (for threads that check their own grains).
  double max_displacement2(const System& system, std::size_t begin, std::size_t end) const;
  bool needs_rebuild_for(const System& system, double max_displacement2) const {
    return 2.0 * std::sqrt(max_displacement2) + (system.largest_grain_diameter() - diameter_at_build_) > skin_;
  }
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
  // The positions at the last build, released when no step is to follow (a run's
  // last, Simulation::end_with_next_steps): after that, no rebuild decision can be made.
  void release_reference_positions() { std::vector<Vec3>().swap(position_at_build_); }
  double skin() const { return skin_; }
  const std::vector<Vec3>& position_at_build() const { return position_at_build_; }

 private:
  void bin_particles(const System& system, double cutoff);
  // Moves the grains into cell order (columns in x-y, z fastest) and renames the
  // previous lists' pairs to match.
  void reorder(System& system);
  // The springs of `lists` worth carrying over, into carried_.
  void keep_springs(const NeighbourLists& lists);
  void build_list_for(const System& system, double cutoff, NeighbourLists& lists);

  double skin_;
  bool with_springs_;
  int reorder_every_;
  std::uint64_t builds_ = 0;
  std::vector<Vec3> position_at_build_;
  double diameter_at_build_ = 0;

  // Cell list scratch of one build: released at its end (~10 B per particle that
  // would otherwise sit beside the lists through every step and snapshot; builds are
  // rare in a jammed state). Blocks freed inside the heap stay resident until the heap
  // is trimmed, which the run does before its peaks (docs/architecture.md "Speed,
  // fourth round").
  int nx_ = 1, ny_ = 1, nz_ = 1;
  double z_min_ = 0, cell_z_ = 1;
  std::vector<std::uint32_t> cell_start_, cell_members_;
  std::vector<std::uint32_t> particle_cell_;
  struct Candidate {
    Pair pair;
    std::uint8_t image_z;
  };
  std::vector<Candidate> candidates_;
  std::vector<CarriedSpring> carried_[3];  // grain-grain, grain-bottom, grain-top

 public:
  // Bytes the builder holds as cell-list scratch between builds (none once a build
  // has returned), for tests.
  std::size_t scratch_capacity_bytes() const {
    return (cell_start_.capacity() + cell_members_.capacity() + particle_cell_.capacity()) * sizeof(std::uint32_t) +
           candidates_.capacity() * sizeof(Candidate);
  }
};

// Copy springs of pairs present in both (both sorted by key) into one store over all
// of `next`'s pairs; others start at zero.
void carry_springs_over(const std::vector<CarriedSpring>& previous, PairList& next);
// The springs of `list` with any bit set, in key order.
void springs_to_carry(const PairList& list, std::vector<CarriedSpring>& out);
// Renames carried springs as rename_grains does pairs (a swap negates the spring) and
// re-sorts them by key.
void rename_grains(std::vector<CarriedSpring>& carried, const std::vector<std::uint32_t>& new_index,
                   std::size_t n_grains);

// Renames the grains of `list` (grain k becomes new_index[k]; plate spheres, ids >=
// n_grains, keep theirs), keeps i < j by swapping ends (negating shift and spring),
// and re-sorts by key.
// (A swapped pair's image code becomes the opposite one.)
void rename_grains(PairList& list, const std::vector<std::uint32_t>& new_index, std::size_t n_grains);

}  // namespace jammap
