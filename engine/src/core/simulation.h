// The time step: velocity Verlet as a short list of named, timed stages.
//
//   kick (v += dt/2 a, w += dt/2 alpha, plate V += dt/2 F/M)
//   drift (x += v dt; the top plate moves rigidly by V dt)
//   neighbours (rebuild the Verlet lists only when the skin may be exceeded)
//   pair_forces (grain-grain, grain-bottom, grain-top; drag during preparation)
//   plate (applied stress + grain forces on the top plate)
//   kick (second half)
// The plate therefore moves with the grains in the drift, before forces are
// evaluated, and is integrated by the same scheme (tested in test_plate).
#pragma once

#include <array>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "contact_law.h"
#include "neighbour_list.h"
#include "pair_forces.h"
#include "stage_profile.h"
#include "system.h"
#include "thread_team.h"

namespace jammap {

struct SimulationSettings {
  AnyContactLaw law = FrictionlessLaw{};
  double dt = 1e-4;
  double skin = 0.2;
  double drag = 0;             // viscous drag on the grains, 1/tau (preparation only)
  int threads = 1;             // threads of the step; results depend on it at round-off level
  // Neighbour builds between spatial reorderings of the grains (0: never). The
  // summation order, and so the round-off, depends on it (only).
  int reorder_every = 4;
  bool top_plate_free = true;  // integrate the top plate; false holds it fixed (infinite mass)
  // Grains do not turn: angular velocities stay zero, torques are not integrated
  // (scene integration.grain_rotation "frozen").
  bool rotation_frozen = false;
  // Applied shear stress (sigma_zx, sigma_zy) on the top plate at time t; empty = none.
  std::function<std::array<double, 2>(double)> applied_stress;
};

// What one observed step measured (forces at the end of the step).
struct StepObservation {
  std::size_t contacts_grain_grain = 0, contacts_bottom = 0, contacts_top = 0;
  double elastic_energy = 0;
  std::array<double, 9> virial{};
  Vec3 bottom_force, top_force;  // force of the grains on each plate
  std::array<double, 2> applied_stress{0, 0};
};

// Everything the next step depends on, bit for bit: what a checkpoint holds. In
// memory order: grains as stored, with their original ids (system.grain_id).
struct SimulationState {
  System system;         // including forces and torques of the last step
  NeighbourLists lists;  // pairs (memory indices) with their periodic shifts and springs
  BuilderState builder;
  std::int64_t step = 0;
};

class Simulation {
 public:
  // Starts from `system`: builds the lists and computes the initial forces.
  Simulation(System system, SimulationSettings settings);
  // Continues exactly where `state` was taken (no rebuild, no force evaluation).
  Simulation(SimulationState state, SimulationSettings settings);
  SimulationState state() const { return {system_, lists_, builder_.state(), step_}; }

  // One step. `observe`: measure contacts, energies and virial on this step.
  // `records`: also list every contact with its forces (implies observe).
  void step(bool observe = false, std::vector<ContactRecord>* records = nullptr);
  // `count` steps, the same bit for bit as `count` calls of step() with only the last
  // observing (and listing the contacts if asked); with several threads they share one
  // parallel region, so that the threads meet at barriers, not at fork/joins.
  void steps(std::int64_t count, bool observe_last = false, std::vector<ContactRecord>* records = nullptr);

  // Re-evaluates the forces of the current state without advancing anything (no
  // slip added to the springs), observing, and listing the contacts if asked.
  void measure(std::vector<ContactRecord>* records = nullptr);

  // The next call of steps() is the simulation's last (a run's end): its last step, if
  // observed, first releases what only later steps would read (each thread's near
  // lists, which that step's pass 1 does without: it scans every listed pair; the
  // builder's reference positions), so that less of the engine sits beside the contact
  // records at the run's peak memory (docs/architecture.md, "Speed, fourth round").
  // The results are the same; a later step or measurement throws std::logic_error.
  void end_with_next_steps() { ending_ = true; }

  // What the last observed step (or measure) measured; observables.h turns it into
  // the series row.
  const StepObservation& last_observation() const { return observation_; }

  // The system with grains in original-id order (a copy made when first asked for
  // after a change; do not hold the reference across steps).
  const System& system() const;
  // The system as stored: grains in memory order, system.grain_id their original ids.
  const System& stored_system() const { return system_; }
  // Moves the system out (the run's end): the simulation is then fit only to be
  // destroyed, which releases its lists, springs and scratch while the system lives on.
  System release_system() {
    invalidate_views();
    return std::move(system_);
  }
  // Direct access (memory order) for tests and the fault-injection hook of the run loop.
  System& mutable_system() {
    invalidate_views();
    near_valid_ = false;
    return system_;
  }
  // Memory index of the grain with original id `id`.
  std::size_t memory_index(std::size_t id) const;
  // For preparation: change the grain diameter between steps (inflation).
  void set_grain_diameter(double d) {
    invalidate_views();
    system_.grain_diameter = d;
  }
  // Near-list margin as a fraction of the skin (pair_forces.h NearPairs): pass 1 scans
  // only the pairs within contact + margin until the particles may have closed it.
  // Measured (callgrind, 100 steps, docs/architecture.md): 0.25, 0.1, 0.05 and 0.025
  // give 115, 108, 104, 101 M instructions jammed and 58, 52, 48, 45 M flowing.
  static constexpr double near_margin_per_skin = 0.025;
  // For preparation: release (or hold) the top plate between steps.
  void set_top_plate_free(bool free) { settings_.top_plate_free = free; }
  const SimulationSettings& settings() const { return settings_; }
  std::int64_t step_count() const { return step_; }
  double time() const { return time_; }
  double kinetic_energy() const;
  // The Verlet lists in original ids (a copy, like system()).
  const NeighbourLists& neighbour_lists() const;
  std::uint64_t neighbour_builds() const { return builder_.builds(); }
  StageProfile& profile() { return profile_; }

 private:
  void invalidate_views() {
    original_system_.reset();
    original_lists_.reset();
  }
  // `Sized`: per-grain radii and masses (System::size); chosen once per call from the
  // system, as the law is, so that a monodisperse system runs the code it ran before.
  void measure_initial_forces();
  template <class Law, bool Sized>
  void steps_with(const Law& law, std::int64_t count, bool observe, std::vector<ContactRecord>* records);

  // Thread t of the step's threads, meeting the others at `barrier` (none for one thread).
  struct ThreadRole {
    int t = 0;
    ThreadBarrier* barrier = nullptr;
    void sync() const {
      if (barrier) barrier->wait();
    }
  };
  // One step on thread team.t (the stages of docs/architecture.md, "The step"); false
  // if the neighbour build failed (failure_), on every thread.
  template <class Law, bool Sized>
  bool step_on_thread(const Law& law, const ThreadRole& team, bool first, bool last, bool observe,
                      std::vector<ContactRecord>* records, StageProfile::Laps& laps);
  // Several threads: thread t's copy of the top plate's sphere positions made equal to
  // those of the system after this step's drift, by the same additions (or copied, on
  // the first step of a call and after a build). Returns it (nullptr: one thread).
  const Vec3* own_top_positions(std::size_t t, bool copy);
  void kick_plate();  // half-kick of a free top plate
  void drift_plate();
  // Whether this step's pass 1 scans every listed pair (when the near lists are not
  // valid, or the particles may have moved half the margin since the last full pass,
  // from a bound on their speeds, or the grains grew), and the bound on their travel.
  // Computed alike by every thread; committed by thread 0 once the pass is done.
  struct NearPass {
    bool full = true;
    double travel = 0;
  };
  NearPass next_near_pass(double max_speed2) const;
  void commit_near_pass(NearPass pass);
  // end_with_next_steps: thread t's near lists (thread 0: the builder's reference
  // positions too), before the last step's pair pass.
  void release_for_final_pass(std::size_t t);
  // Forces on the top plate beyond the grains': drag (preparation) and the applied
  // stress sigma(t) l_x l_y.
  void add_plate_forces(bool observe);

  // Forces of the current state without a step (constructor, measure).
  template <class Law, bool Sized>
  void compute_forces(const Law& law, bool observe, std::vector<ContactRecord>* records);
  // The geometry of each list's pairs (for a sized system, pointers into the grain
  // arrays: made again after every build).
  struct PairSetup {
    PairGeometry grain, bottom, top;
  };
  template <bool Sized>
  PairSetup pair_setup() const;
  // Per-thread scratch, the per-thread maxima and the live marks, before the threads start.
  template <class Law>
  void prepare_pair_passes();
  // The pair loop on thread t's grains [lo, hi): their forces zeroed and summed, the
  // reactions on later threads' grains into its halo list.
  template <class Law, bool Sized>
  void pair_forces_on_thread(const Law& law, int t, std::size_t lo, std::size_t hi, const PairSetup& g, double slip_dt,
                             bool observe, std::vector<ContactRecord>* records, bool full_pass,
                             const Vec3* top_position = nullptr);
  template <class Law, bool Sized, bool Observe>
  void pair_forces_on_thread(const Law& law, int t, std::size_t lo, std::size_t hi, const PairSetup& g, double slip_dt,
                             std::vector<ContactRecord>* records, bool full_pass, const Vec3* top_position);
  // After every thread's pair loop: the halo reactions on grains [lo, hi), in thread order.
  template <class Law>
  void collect_halo(std::size_t lo, std::size_t hi);
  template <bool Sized>
  void add_drag(std::size_t lo, std::size_t hi);  // preparation only
  // The threads' observations, plate forces and contact records, combined in thread
  // order; sets the grains' force on the top plate.
  void combine_thread_results(bool observe, std::vector<ContactRecord>* records);

  // Grain ranges of the threads (and the pair ranges of each list) from the lists.
  void split_among_threads();
  void start_threads();  // the team's workers, for more than one thread

  // Per-thread results of the pair loop (forces go straight to the system's arrays).
  struct ThreadScratch {
    std::vector<HaloForce> halo;         // reactions on grains of later threads
    IndexScratch touching;                // pair loop scratch: overlapping pairs
    NearPairs near[3];                    // of the thread's range of each list
    Observation observation[3];
    std::vector<ContactRecord> records[3];  // several threads: each one's contact records
    std::size_t record_begin = 0, record_end[3] = {0, 0, 0};  // one thread: each list's in the output
    Vec3 partner_force[3];
    // Several threads: the top plate's sphere positions, this thread's copy (the plate
    // is moved by thread 0; reading its lines from every thread cost each step a miss
    // per line, docs/architecture.md "Threads, fifth round").
    std::vector<Vec3> top_position;
    bool final_pass = false;  // near lists released (end_with_next_steps): scan every pair
  };

  System system_;
  SimulationSettings settings_;
  std::vector<ThreadScratch> scratch_;
  std::vector<std::size_t> grain_bound_;    // thread t owns grains [bound[t], bound[t + 1])
  std::vector<std::size_t> pair_bound_[3];  // and pairs [bound[t], bound[t + 1]) of each list
  std::vector<double> displacement_;        // per-thread largest squared drift since the build
  std::vector<double> speed2_;              // per-thread largest |v|^2 of the drift
  // Near lists: valid from a full pass until a build, a change made from outside, or
  // the particles may have closed the margin (near_travel_ bounds their displacement
  // since the full pass, near_diameter_ is the grain diameter then).
  bool near_valid_ = false;
  bool ending_ = false, ended_ = false;  // end_with_next_steps: called; its steps done
  double near_travel_ = 0, near_diameter_ = 0;
  NeighbourBuilder builder_;
  NeighbourLists lists_;
  StepObservation observation_;
  StageProfile profile_;
  std::int64_t step_ = 0;
  double time_ = 0;
  std::unique_ptr<ThreadTeam> team_;  // several threads: the workers, for the simulation's lifetime
  std::exception_ptr failure_;        // a build that failed on thread 0 inside a step
  mutable std::optional<System> original_system_;
  mutable std::optional<NeighbourLists> original_lists_;
};

}  // namespace jammap
