#include "simulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "numerical_error.h"

namespace jammap {

namespace {

// Calls f(std::true_type) for a sized system, f(std::false_type) for a monodisperse one.
template <class F>
void with_size_handling(const System& s, F&& f) {
  if (s.sized())
    f(std::true_type{});
  else
    f(std::false_type{});
}

bool law_is_frictional(const AnyContactLaw& law) {
  return std::visit([](const auto& l) { return std::decay_t<decltype(l)>::frictional; }, law);
}

void ensure_grain_ids(System& s) {
  if (s.grain_id.size() == s.n_grains) return;
  s.grain_id.resize(s.n_grains);
  for (std::size_t k = 0; k < s.n_grains; ++k) s.grain_id[k] = static_cast<std::uint32_t>(k);
}

// Contact records of one list [begin, end) in original ids, i < j, sorted by pair: the
// order an unreordered run lists them in. Forces act on i, so a swap negates them.
void records_in_original_ids(std::vector<ContactRecord>& records, std::size_t begin, std::size_t end,
                             const System& s) {
  for (std::size_t c = begin; c < end; ++c) {
    ContactRecord& r = records[c];
    r.pair[0] = s.grain_id[static_cast<std::size_t>(r.pair[0])];
    if (static_cast<std::size_t>(r.pair[1]) < s.n_grains) r.pair[1] = s.grain_id[static_cast<std::size_t>(r.pair[1])];
    if (r.pair[0] > r.pair[1]) {
      std::swap(r.pair[0], r.pair[1]);
      for (int a = 0; a < 3; ++a) {
        r.normal_force[a] = -r.normal_force[a];
        r.tangential_force[a] = -r.tangential_force[a];
      }
    }
  }
  std::sort(records.begin() + static_cast<std::ptrdiff_t>(begin), records.begin() + static_cast<std::ptrdiff_t>(end),
            [](const ContactRecord& a, const ContactRecord& b) { return a.pair < b.pair; });
}

}  // namespace

Simulation::Simulation(System system, SimulationSettings settings)
    : system_(std::move(system)),
      settings_(std::move(settings)),
      builder_(settings_.skin, law_is_frictional(settings_.law), settings_.reorder_every) {
  ensure_grain_ids(system_);
  if (settings_.top_plate_free && system_.n_top > 0 && !(system_.top.mass > 0))
    throw std::invalid_argument("plates.top_mass: expected a top plate of positive mass");
  system_.force.assign(system_.n_grains, Vec3{});
  system_.torque.assign(system_.n_grains, Vec3{});
  // Frozen rotation holds every angular velocity at zero (LAMMPS: fix nve, not nve/sphere).
  if (settings_.rotation_frozen) system_.angular_velocity.assign(system_.n_grains, Vec3{});
  builder_.build(system_, lists_);
  split_among_threads();
  start_threads();
  // Forces of the initial state, with no slip: springs advance only during steps.
  measure_initial_forces();
}

void Simulation::measure_initial_forces() {
  with_size_handling(system_, [&](auto sized) {
    std::visit([&](const auto& law) { compute_forces<std::decay_t<decltype(law)>, decltype(sized)::value>(law, true, nullptr); },
               settings_.law);
  });
}

Simulation::Simulation(SimulationState state, SimulationSettings settings)
    : system_(std::move(state.system)),
      settings_(std::move(settings)),
      builder_(settings_.skin, law_is_frictional(settings_.law), settings_.reorder_every),
      lists_(std::move(state.lists)),
      step_(state.step),
      time_(static_cast<double>(state.step) * settings_.dt) {
  ensure_grain_ids(system_);
  builder_.restore(state.builder);
  split_among_threads();
  start_threads();
}

void Simulation::start_threads() {
  if (settings_.threads > 1) team_ = std::make_unique<ThreadTeam>(settings_.threads);
}

const System& Simulation::system() const {
  if (!original_system_) original_system_ = system_.in_original_order();
  return *original_system_;
}

std::size_t Simulation::memory_index(std::size_t id) const {
  for (std::size_t k = 0; k < system_.n_grains; ++k)
    if (system_.grain_id[k] == id) return k;
  return id;
}

const NeighbourLists& Simulation::neighbour_lists() const {
  if (!original_lists_) {
    NeighbourLists l = lists_;
    const std::vector<std::uint32_t>& id = system_.grain_id;
    rename_grains(l.grain_grain, id, system_.n_grains);
    rename_grains(l.grain_bottom, id, system_.n_grains);
    rename_grains(l.grain_top, id, system_.n_grains);
    original_lists_ = std::move(l);
  }
  return *original_lists_;
}

void Simulation::measure(std::vector<ContactRecord>* records) {
  if (ended_) throw std::logic_error("simulation: measured after its last steps (end_with_next_steps)");
  invalidate_views();
  with_size_handling(system_, [&](auto sized) {
    std::visit([&](const auto& law) { compute_forces<std::decay_t<decltype(law)>, decltype(sized)::value>(law, true, records); },
               settings_.law);
  });
}

void Simulation::step(bool observe, std::vector<ContactRecord>* records) { steps(1, observe, records); }

void Simulation::split_among_threads() {
  // Threads own contiguous ranges of grains (in memory order: slabs of x-y columns),
  // balanced by their grain-grain pairs; each thread takes the pairs of every list
  // whose i it owns, and integrates its own grains.
  const std::size_t threads = static_cast<std::size_t>(std::max(1, settings_.threads));
  const std::size_t n = system_.n_grains;
  const auto& gg = lists_.grain_grain.pairs;
  grain_bound_.assign(threads + 1, n);
  grain_bound_[0] = 0;
  for (std::size_t t = 1; t < threads; ++t)
    grain_bound_[t] = gg.empty() ? n * t / threads : std::max<std::size_t>(grain_bound_[t - 1], gg[gg.size() * t / threads].i);
  const PairList* lists[3] = {&lists_.grain_grain, &lists_.grain_bottom, &lists_.grain_top};
  for (int l = 0; l < 3; ++l) {
    const auto& pairs = lists[l]->pairs;
    pair_bound_[l].assign(threads + 1, pairs.size());
    for (std::size_t t = 0; t < threads; ++t)
      pair_bound_[l][t] = static_cast<std::size_t>(
          std::lower_bound(pairs.begin(), pairs.end(), grain_bound_[t],
                           [](const Pair& p, std::size_t i) { return p.i < i; }) -
          pairs.begin());
  }
  // Each thread updates the springs of its own pairs: one store per thread's range.
  PairList* mutable_lists[3] = {&lists_.grain_grain, &lists_.grain_bottom, &lists_.grain_top};
  for (int l = 0; l < 3; ++l) {
    PairList& list = *mutable_lists[l];
    if (law_is_frictional(settings_.law) && !has_springs(list)) set_springs_per_pair(list, std::vector<Vec3>(list.pairs.size()));
    split_springs(list, pair_bound_[l]);
  }
}

template <class Law, bool Sized>
void Simulation::compute_forces(const Law& law, bool observe, std::vector<ContactRecord>* records) {
  // No slip: springs advance only during steps.
  StageProfile::Laps laps(profile_);
  prepare_pair_passes<Law>();
  commit_near_pass({true, 0.0});  // a full pass, which refills the near lists
  const PairSetup g = pair_setup<Sized>();
  const int threads = settings_.threads;
  if (threads == 1) {
    pair_forces_on_thread<Law, Sized>(law, 0, 0, system_.n_grains, g, 0.0, observe, records, true);
    add_drag<Sized>(0, system_.n_grains);
  } else {
    auto job = [&](int t) {
      const std::size_t lo = grain_bound_[static_cast<std::size_t>(t)], hi = grain_bound_[static_cast<std::size_t>(t) + 1];
      pair_forces_on_thread<Law, Sized>(law, t, lo, hi, g, 0.0, observe, records, true);
      team_->barrier().wait();
      collect_halo<Law>(lo, hi);
      add_drag<Sized>(lo, hi);
    };
    team_->run(job);
  }
  combine_thread_results(observe, records);
  laps.lap(Stage::pair_forces);
  add_plate_forces(observe);
  laps.lap(Stage::plate);
}

template <bool Sized>
Simulation::PairSetup Simulation::pair_setup() const {
  const System& s = system_;
  const double rg = 0.5 * s.grain_diameter, rp = 0.5 * s.plate_diameter;
  const double m = s.grain_mass;
  const double m_top = settings_.top_plate_free ? m * s.top.mass / (m + s.top.mass) : m;
  PairSetup g{{s.grain_diameter, 0.5 * m, rg, rg}, {rg + rp, m, rg, rp}, {rg + rp, m_top, rg, rp}};
  if constexpr (Sized) {
    // Radii R = scale * size: grains at the current inflation, the others at full size.
    for (PairGeometry* p : {&g.grain, &g.bottom, &g.top}) {
      p->size = s.size.data();
      p->mass = s.mass.data();
      p->scale_i = 0.5 * s.grain_diameter;
      p->scale_j = 0.5;
    }
    g.grain.scale_j = 0.5 * s.grain_diameter;
    g.top.partner_mass = settings_.top_plate_free ? s.top.mass : 0.0;
  }
  return g;
}

template <class Law>
void Simulation::prepare_pair_passes() {
  const auto threads = static_cast<std::size_t>(settings_.threads);
  if (scratch_.size() != threads) {
    scratch_.resize(threads);
    near_valid_ = false;  // new scratch has no near lists
  }
  if (displacement_.size() != threads) {
    displacement_.assign(threads, 0.0);
    speed2_.assign(threads, 0.0);
  }
}

// Each thread zeroes and sums the forces of its own grains; a reaction on a grain
// of a later thread goes to the thread's halo list and is added by the owner after
// the loop (collect_halo), in thread order. For one thread this is exactly the serial
// loop; for several the summation order, and so the round-off, depends on the thread
// count (only).
template <class Law, bool Sized>
void Simulation::pair_forces_on_thread(const Law& law, int t, std::size_t lo, std::size_t hi, const PairSetup& g,
                                       double slip_dt, bool observe, std::vector<ContactRecord>* records,
                                       bool full_pass, const Vec3* top_position) {
  if (observe)
    pair_forces_on_thread<Law, Sized, true>(law, t, lo, hi, g, slip_dt, records, full_pass, top_position);
  else
    pair_forces_on_thread<Law, Sized, false>(law, t, lo, hi, g, slip_dt, records, full_pass, top_position);
}

template <class Law, bool Sized, bool Observe>
void Simulation::pair_forces_on_thread(const Law& law, int t, std::size_t lo, std::size_t hi, const PairSetup& g,
                                       double slip_dt, std::vector<ContactRecord>* records, bool full_pass,
                                       const Vec3* top_position) {
  System& s = system_;
  ThreadScratch& w = scratch_[static_cast<std::size_t>(t)];
  const double margin = near_margin_per_skin * settings_.skin;
  for (NearPairs& near : w.near) {
    near.margin = w.final_pass ? 0.0 : margin;
    near.full = full_pass;
  }
  Kinematics k;
  k.velocity = s.velocity.data();
  k.angular_velocity = s.angular_velocity.data();
  k.plate_velocity = {s.top.motion.velocity[0], s.top.motion.velocity[1], 0};
  k.top_position = top_position;
  k.top_begin = static_cast<std::uint32_t>(s.top_begin());
  const Vec3* pos = s.position.data();
  PairList* lists[3] = {&lists_.grain_grain, &lists_.grain_bottom, &lists_.grain_top};
  Vec3* force = s.force.data();
  Vec3* torque = s.torque.data();
  std::fill(force + lo, force + hi, Vec3{});
  if constexpr (Law::frictional) std::fill(torque + lo, torque + hi, Vec3{});
  w.halo.clear();
  // One thread lists its contacts straight into `records` (no second copy at the
  // peak of a snapshot); several each into their own, combined in thread order.
  const bool direct = records && settings_.threads == 1;
  // Room for one record per listed pair first, so that the vector never grows during
  // the loop (a reallocation holds the old records and their copy at once, beside the
  // whole simulation: the run's peak memory). Only the pages written become resident.
  if (direct)
    records->reserve(records->size() + lists_.grain_grain.pairs.size() + lists_.grain_bottom.pairs.size() +
                     lists_.grain_top.pairs.size());
  if (direct) w.record_begin = records->size();
  for (int l = 0; l < 3; ++l) {
    w.observation[l] = Observation{};
    w.records[l].clear();
    w.observation[l].records = records ? (direct ? records : &w.records[l]) : nullptr;
    w.partner_force[l] = Vec3{};
  }
  const auto ut = static_cast<std::size_t>(t);
  const auto halo_begin = static_cast<std::uint32_t>(hi);
  // A box periodic in z (no plates) is chosen once per call, not per pair.
  auto grains_and_fixed = [&](auto periodic_tag) {
    constexpr bool pz = decltype(periodic_tag)::value;
    add_pair_forces<Partner::grain, Observe, Law, pz, Sized>(law, *lists[0], pair_bound_[0][ut], pair_bound_[0][ut + 1],
                                                             pos, k, g.grain, slip_dt, force, torque,
                                                             w.partner_force[0], &w.observation[0], halo_begin,
                                                             &w.halo, w.touching, &w.near[0]);
    if (direct) w.record_end[0] = records->size();
    add_pair_forces<Partner::fixed_plate, Observe, Law, pz, Sized>(
        law, *lists[1], pair_bound_[1][ut], pair_bound_[1][ut + 1], pos, k, g.bottom, slip_dt, force, torque,
        w.partner_force[1], &w.observation[1], halo_begin, nullptr, w.touching, &w.near[1]);
    if (direct) w.record_end[1] = records->size();
  };
  if (s.periodic_z)
    grains_and_fixed(std::true_type{});
  else
    grains_and_fixed(std::false_type{});
  add_pair_forces<Partner::moving_plate, Observe, Law, false, Sized>(
      law, *lists[2], pair_bound_[2][ut], pair_bound_[2][ut + 1], pos, k, g.top, slip_dt, force, torque,
      w.partner_force[2], &w.observation[2], halo_begin, nullptr, w.touching, &w.near[2]);
  if (direct) w.record_end[2] = records->size();
}

template <class Law>
void Simulation::collect_halo(std::size_t lo, std::size_t hi) {
  System& s = system_;
  for (const ThreadScratch& w : scratch_)
    for (const HaloForce& h : w.halo)
      if (h.j >= lo && h.j < hi) {
        s.force[h.j] += h.force;
        if constexpr (Law::frictional) s.torque[h.j] += h.torque;
      }
}

template <bool Sized>
void Simulation::add_drag(std::size_t lo, std::size_t hi) {
  System& s = system_;
  if (!(settings_.drag > 0)) return;
  if constexpr (Sized) {
    for (std::size_t i = lo; i < hi; ++i) s.force[i] -= (settings_.drag * s.mass[i]) * s.velocity[i];
  } else {
    const double c = settings_.drag * s.grain_mass;
    for (std::size_t i = lo; i < hi; ++i) s.force[i] -= c * s.velocity[i];
  }
}

void Simulation::combine_thread_results(bool observe, std::vector<ContactRecord>* records) {
  System& s = system_;
  const int threads = settings_.threads;
  Observation obs_gg, obs_gb, obs_gt;
  Observation* combined[3] = {&obs_gg, &obs_gb, &obs_gt};
  Vec3 bottom_force, top_force;
  for (int t = 0; t < threads; ++t) {
    const ThreadScratch& w = scratch_[static_cast<std::size_t>(t)];
    bottom_force += w.partner_force[1];
    top_force += w.partner_force[2];
    for (int l = 0; l < 3; ++l) {
      combined[l]->contacts += w.observation[l].contacts;
      combined[l]->elastic_energy += w.observation[l].elastic_energy;
      for (int a = 0; a < 9; ++a) combined[l]->virial[a] += w.observation[l].virial[a];
    }
  }
  if (records && threads == 1) {
    std::size_t first = scratch_[0].record_begin;
    for (int l = 0; l < 3; ++l) {
      records_in_original_ids(*records, first, scratch_[0].record_end[l], s);
      first = scratch_[0].record_end[l];
    }
  } else if (records) {
    std::size_t total = records->size();
    for (const ThreadScratch& w : scratch_)
      for (const auto& r : w.records) total += r.size();
    records->reserve(total);
    for (int l = 0; l < 3; ++l) {
      const std::size_t first = records->size();
      for (int t = 0; t < threads; ++t) {
        auto& r = scratch_[static_cast<std::size_t>(t)].records[l];
        records->insert(records->end(), r.begin(), r.end());
        std::vector<ContactRecord>().swap(r);  // no second copy of the records kept between snapshots
      }
      records_in_original_ids(*records, first, records->size(), s);
    }
  }

  if (observe) {
    observation_.contacts_grain_grain = obs_gg.contacts;
    observation_.contacts_bottom = obs_gb.contacts;
    observation_.contacts_top = obs_gt.contacts;
    observation_.elastic_energy = obs_gg.elastic_energy + obs_gb.elastic_energy + obs_gt.elastic_energy;
    for (int a = 0; a < 9; ++a) observation_.virial[a] = obs_gg.virial[a] + obs_gb.virial[a] + obs_gt.virial[a];
    observation_.bottom_force = bottom_force;
    observation_.top_force = top_force;
  }
  s.top.force = {top_force.x, top_force.y};
}

void Simulation::add_plate_forces(bool observe) {
  System& s = system_;
  // A free plate is dragged too during preparation, or it would ring (damped only
  // through the grains' contacts) long after the grains have come to rest.
  if (settings_.drag > 0 && settings_.top_plate_free && s.n_top > 0)
    for (int a = 0; a < 2; ++a) s.top.force[a] -= settings_.drag * s.top.mass * s.top.motion.velocity[a];
  std::array<double, 2> applied{0, 0};
  if (settings_.applied_stress) applied = settings_.applied_stress(time_);
  const double area = s.box[0] * s.box[1];
  s.top.force[0] += applied[0] * area;
  s.top.force[1] += applied[1] * area;
  if (observe) observation_.applied_stress = applied;
}

namespace {

// v += dt/2 F/m and, for frictional laws, w += dt/2 tau/I on grains [lo, hi).
template <class Law, bool Sized>
void kick_grains(System& s, double h, std::size_t lo, std::size_t hi, bool rotate) {
  if constexpr (Sized) {  // each grain's mass and moment of inertia (at its current diameter)
    for (std::size_t i = lo; i < hi; ++i) s.velocity[i] += (h / s.mass[i]) * s.force[i];
    if constexpr (Law::frictional)
      if (rotate)
        for (std::size_t i = lo; i < hi; ++i) s.angular_velocity[i] += (h / s.inertia_of(i)) * s.torque[i];
    return;
  }
  const double inv_m = 1.0 / s.grain_mass, inv_i = 1.0 / s.grain_inertia();
  for (std::size_t i = lo; i < hi; ++i) s.velocity[i] += (h * inv_m) * s.force[i];
  if constexpr (Law::frictional)
    if (rotate)  // frozen rotation: decided once per kick, not per grain
      for (std::size_t i = lo; i < hi; ++i) s.angular_velocity[i] += (h * inv_i) * s.torque[i];
}

// The start of a step on grains [lo, hi), in one pass over their arrays: the first
// half-kick (preceded, with `deferred`, by the previous step's second, which used the
// same forces: v + a F + a F in that order, bitwise the two kicks apart), then the drift,
// which also measures the largest squared displacement since the build and the largest
// squared speed (returned in max2, v2).
template <class Law, bool Sized>
__attribute__((target_clones("avx512f", "avx2", "default"))) void kick_and_drift(System& s, double h, double dt, std::size_t lo, std::size_t hi, bool rotate, bool deferred,
                    const Vec3* __restrict at_build, double& max2_out, double& v2_out) {
  Vec3* __restrict x = s.position.data();
  Vec3* __restrict v = s.velocity.data();
  const Vec3* __restrict f = s.force.data();
  double max2 = 0, v2 = 0;
  auto drift = [&](std::size_t i) {
    x[i] += dt * v[i];
    max2 = std::max(max2, norm2(x[i] - at_build[i]));
    v2 = std::max(v2, norm2(v[i]));
  };
  if constexpr (Sized) {
    for (std::size_t i = lo; i < hi; ++i) {
      const double a = h / s.mass[i];
      if (deferred) v[i] += a * f[i];
      v[i] += a * f[i];
      drift(i);
    }
  } else {
    const double a = h * (1.0 / s.grain_mass);
    if (deferred)
      for (std::size_t i = lo; i < hi; ++i) {
        v[i] += a * f[i];
        v[i] += a * f[i];
        drift(i);
      }
    else
      for (std::size_t i = lo; i < hi; ++i) {
        v[i] += a * f[i];
        drift(i);
      }
  }
  max2_out = max2, v2_out = v2;
  if constexpr (Law::frictional)
    if (rotate) {
      Vec3* __restrict w = s.angular_velocity.data();
      const Vec3* __restrict tq = s.torque.data();
      if constexpr (Sized) {
        for (std::size_t i = lo; i < hi; ++i) {
          const double b = h / s.inertia_of(i);
          if (deferred) w[i] += b * tq[i];
          w[i] += b * tq[i];
        }
      } else {
        const double b = h * (1.0 / s.grain_inertia());
        if (deferred)
          for (std::size_t i = lo; i < hi; ++i) {
            w[i] += b * tq[i];
            w[i] += b * tq[i];
          }
        else
          for (std::size_t i = lo; i < hi; ++i) w[i] += b * tq[i];
      }
    }
}

}  // namespace

void Simulation::kick_plate() {
  System& s = system_;
  const double h = 0.5 * settings_.dt;
  if (settings_.top_plate_free && s.n_top > 0)
    for (int a = 0; a < 2; ++a) s.top.motion.velocity[a] += h * s.top.force[a] / s.top.mass;
}

void Simulation::drift_plate() {
  if (settings_.top_plate_free && system_.n_top > 0) system_.move_top_plate(settings_.dt);
}

Simulation::NearPass Simulation::next_near_pass(double max_speed2) const {
  // Each particle moved at most dt |v| this step (the top plate's spheres V dt), so
  // near_travel_ bounds every displacement since the full pass; a pair closes by at
  // most twice that. 10 % of the margin is kept against round-off in the bound.
  const System& s = system_;
  const double dt = settings_.dt;
  const double plate_step = dt * std::hypot(s.top.motion.velocity[0], s.top.motion.velocity[1]);
  const double travel = near_travel_ + std::max(dt * std::sqrt(max_speed2), plate_step);
  const double margin = near_margin_per_skin * settings_.skin;
  const double growth = std::abs(s.largest_grain_diameter() - near_diameter_);
  return {!near_valid_ || !(2 * travel + growth <= 0.9 * margin), travel};
}

void Simulation::release_for_final_pass(std::size_t t) {
  ThreadScratch& w = scratch_[t];
  for (NearPairs& near : w.near) {
    IndexScratch().swap(near.index);
    near.count = 0;
  }
  w.final_pass = true;
  if (t == 0) builder_.release_reference_positions();
}

void Simulation::commit_near_pass(NearPass pass) {
  if (pass.full) {
    near_valid_ = true;
    near_travel_ = 0;
    near_diameter_ = system_.largest_grain_diameter();
  } else {
    near_travel_ = pass.travel;
  }
}

void Simulation::steps(std::int64_t count, bool observe, std::vector<ContactRecord>* records) {
  if (ended_) throw std::logic_error("simulation: stepped after its last steps (end_with_next_steps)");
  if (count <= 0) return;
  ended_ = ending_;
  invalidate_views();
  try {
    with_size_handling(system_, [&](auto sized) {
      std::visit(
          [&](const auto& law) {
            steps_with<std::decay_t<decltype(law)>, decltype(sized)::value>(law, count, observe || records, records);
          },
          settings_.law);
    });
  } catch (const NumericalError& e) {
    throw NumericalError("step " + std::to_string(step_ + 1) + ": " + e.what());
  }
}

// `count` steps in one call of the thread team (threads > 1), the last one observed if
// asked: the threads meet at two barriers per step, where they met at two OpenMP
// fork/joins and a barrier (docs/architecture.md, "Threads, fourth round").
template <class Law, bool Sized>
void Simulation::steps_with(const Law& law, std::int64_t count, bool observe, std::vector<ContactRecord>* records) {
  StageProfile::Laps laps(profile_);
  prepare_pair_passes<Law>();
  failure_ = nullptr;
  const int threads = settings_.threads;
  auto job = [&](int t) {
    const ThreadRole role{t, threads == 1 ? nullptr : &team_->barrier()};
    for (std::int64_t k = 0; k < count; ++k) {
      const bool last = k + 1 == count;
      if (!step_on_thread<Law, Sized>(law, role, k == 0, last, observe && last, last ? records : nullptr, laps)) break;
    }
  };
  if (threads == 1)
    job(0);
  else
    team_->run(job);
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

// One velocity-Verlet step on thread team.t (docs/architecture.md, "The step"). Each
// thread kicks, drifts and sums the forces of the grains it owns, so that they stay in
// its cache; thread 0 also moves the plate, decides nothing the others do not decide
// identically, and does the serial sums. Two barriers a step (two more when the lists
// are rebuilt):
//   A  after the drift: every position is final, and every thread's largest
//      displacement and speed is there to be read;
//   C  after the pair loop: every force (and halo reaction) is complete.
// Nothing is written between two barriers that another thread reads between the same
// two. Stage times are thread 0's, so they include its waits. Returns false if the
// build failed (failure_ holds why), on every thread.
template <class Law, bool Sized>
bool Simulation::step_on_thread(const Law& law, const ThreadRole& team, bool first, bool last, bool observe,
                                std::vector<ContactRecord>* records, StageProfile::Laps& laps) {
  System& s = system_;
  const auto t = static_cast<std::size_t>(team.t);
  const bool lead = t == 0;
  const double dt = settings_.dt, h = 0.5 * dt;
  const bool rotate = !settings_.rotation_frozen;
  std::size_t lo = grain_bound_[t], hi = grain_bound_[t + 1];

  // First half-kick and drift (and, after the first step of this call, the previous
  // step's second half-kick of the grains, deferred to here: one pass over their arrays
  // instead of three). The drift also measures how far the grains moved since the last
  // build: the largest of exact per-thread maxima, independent of the count.
  if (lead) kick_plate();
  kick_and_drift<Law, Sized>(s, h, dt, lo, hi, rotate, !first, builder_.position_at_build().data(), displacement_[t],
                             speed2_[t]);
  if (lead) drift_plate();
  team.sync();  // A
  if (lead) laps.lap(Stage::drift);

  // Every thread reads the same maxima, so all take the same decisions.
  double max_displacement2 = 0, max_speed2 = 0;
  for (double d : displacement_) max_displacement2 = std::max(max_displacement2, d);
  for (double v2 : speed2_) max_speed2 = std::max(max_speed2, v2);
  max_displacement2 = std::max(max_displacement2, norm2(s.top.drift_since_build));
  bool rebuilt = false;
  if (builder_.needs_rebuild_for(s, max_displacement2)) {
    rebuilt = true;
    team.sync();  // everyone has read what the build changes
    if (lead) {
      try {
        builder_.build(s, lists_);
        split_among_threads();
        near_valid_ = false;  // new pair indices and thread ranges
      } catch (...) {
        failure_ = std::current_exception();
      }
    }
    team.sync();
    if (failure_) return false;
    lo = grain_bound_[t], hi = grain_bound_[t + 1];
  }
  const NearPass near = next_near_pass(max_speed2);
  const PairSetup g = pair_setup<Sized>();  // after a build: it points into the grain arrays
  if (ending_ && observe) release_for_final_pass(t);  // nothing reads them after barrier A
  if (lead) laps.lap(Stage::neighbours);

  const Vec3* top_position = own_top_positions(t, first || rebuilt);
  pair_forces_on_thread<Law, Sized>(law, team.t, lo, hi, g, dt, observe, records, near.full, top_position);
  team.sync();  // C
  collect_halo<Law>(lo, hi);
  add_drag<Sized>(lo, hi);
  if (lead) laps.lap(Stage::pair_forces);
  // The second half-kick, forces complete: on the last step of this call only; the
  // others' is done by the next step's first pass (kick_and_drift), with these forces.
  if (last) kick_grains<Law, Sized>(s, h, lo, hi, rotate);
  if (lead) {
    laps.lap(Stage::kick);
    commit_near_pass(near);
    combine_thread_results(observe, records);
    laps.lap(Stage::pair_forces);
    add_plate_forces(observe);
    laps.lap(Stage::plate);
    kick_plate();
    laps.lap(Stage::kick);
    ++step_;
    time_ = static_cast<double>(step_) * dt;
  }
  return true;
}

const Vec3* Simulation::own_top_positions(std::size_t t, bool copy) {
  const System& s = system_;
  if (settings_.threads == 1 || s.n_top == 0) return nullptr;
  std::vector<Vec3>& own = scratch_[t].top_position;
  const Vec3* shared = s.position.data() + s.top_begin();
  if (copy || own.size() != s.n_top) {
    own.assign(shared, shared + s.n_top);
  } else if (settings_.top_plate_free) {
    // System::move_top_plate's additions, on this thread's copy (the plate's velocity
    // is final from thread 0's kick until barrier C).
    const Vec3 step{s.top.motion.velocity[0] * settings_.dt, s.top.motion.velocity[1] * settings_.dt, 0};
    for (Vec3& p : own) p += step;
  }
  return own.data();
}

double Simulation::kinetic_energy() const {
  double ke = 0;
  if (system_.sized()) {
    for (std::size_t i = 0; i < system_.n_grains; ++i)
      ke += 0.5 * system_.mass[i] * norm2(system_.velocity[i]) +
            0.5 * system_.inertia_of(i) * norm2(system_.angular_velocity[i]);
    return ke;
  }
  const double inertia = system_.grain_inertia();
  for (std::size_t i = 0; i < system_.n_grains; ++i)
    ke += 0.5 * system_.grain_mass * norm2(system_.velocity[i]) + 0.5 * inertia * norm2(system_.angular_velocity[i]);
  return ke;
}

}  // namespace jammap
