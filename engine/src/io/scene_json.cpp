// Scene <-> JSON: reading, fidelity presets, validation and writing (docs/scene.md).
//
// Parsing runs in three passes so that every range check sees the effective value:
//   1. the fidelity preset overwrites the struct defaults,
//   2. explicit JSON values overwrite those (unknown keys and wrong types fail here),
//   3. ranges and cross-field rules are checked on the finished Scene.
// Numeric fields are described once, in tables (key, member, allowed range), which
// the reader, the checker and the writer all walk, so the three cannot drift apart.
#include "scene_json.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <map>
#include <memory>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "contact_numbers.h"
#include "overlap_check.h"

namespace jammap {
namespace {

using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Message text -------------------------------------------------------------

// Shortest text that reads back as the same double: "-1", "0.001", "200000".
std::string format_number(double x) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, result.ptr);
}

// Computed bounds with four significant digits: "9.129e-04".
std::string format_bound(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

// A parameter exactly, in the form people write stiffnesses: "2e+05".
std::string format_parameter(double x) {
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific);
  return std::string(buf, result.ptr);
}

// Appends v's compact text to out, stopping once out holds more than `limit` characters.
// Each level of nesting writes at least one character, so the recursion is at most
// `limit` deep however deeply the value nests (json::dump recurses to the full depth: an
// array nested 70 000 deep overflowed the stack while formatting its error message).
void append_json_text(std::string& out, const json& v, std::size_t limit) {
  if (out.size() > limit) return;
  if (v.is_array() || v.is_object()) {
    const bool array = v.is_array();
    out += array ? '[' : '{';
    bool first = true;
    for (auto it = v.begin(); it != v.end() && out.size() <= limit; ++it) {
      if (!first) out += ',';
      first = false;
      if (!array) out += json(it.key()).dump(-1, ' ', false, json::error_handler_t::replace) + ':';
      append_json_text(out, *it, limit);
    }
    out += array ? ']' : '}';
    return;
  }
  out += v.dump(-1, ' ', false, json::error_handler_t::replace);
}

// The offending JSON value as one short line (dump() escapes newlines in strings).
std::string format_json(const json& v) {
  constexpr std::size_t kMaxChars = 60;
  std::string text;
  append_json_text(text, v, kMaxChars);
  if (text.size() > kMaxChars) text = text.substr(0, kMaxChars) + "...";
  return text;
}

std::string index_path(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

[[noreturn]] void fail(const std::string& path, const std::string& expected, const std::string& got) {
  throw SceneError(path + ": expected " + expected + ", got " + got);
}

// ---- Allowed ranges -------------------------------------------------------------

// An interval of the real line; open or closed at each end, possibly unbounded.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double x) const {  // false for NaN
    const bool above_lo = lo_open ? x > lo : x >= lo;
    const bool below_hi = hi_open ? x < hi : x <= hi;
    return above_lo && below_hi;
  }

  // "a number > 0", "a number in (0, 2]", ...: the <what> of an error message.
  std::string describe() const {
    const bool has_lo = lo > -kInf;
    const bool has_hi = hi < kInf;
    if (has_lo && has_hi) {
      return std::string("a number in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
             (hi_open ? ")" : "]");
    }
    if (has_lo) return std::string("a number ") + (lo_open ? "> " : ">= ") + format_number(lo);
    if (has_hi) return std::string("a number ") + (hi_open ? "< " : "<= ") + format_number(hi);
    return "a number";
  }
};

constexpr Range kAnyNumber{};
constexpr Range kPositive{.lo = 0, .lo_open = true};
constexpr Range kNonNegative{.lo = 0};
// Random close packing of monodisperse spheres is ~0.64 and no packing exceeds
// pi/sqrt(18) = 0.7405; 0.74 is the hard ceiling.
// More grains than this (~100 GB of state and neighbour lists) is refused by check.
constexpr double kMaxGrains = 1e8;
constexpr Range kPhi{.lo = 0, .hi = 0.74, .lo_open = true, .hi_open = true};
// Small grains must be placeable by random insertion before they are inflated.
constexpr Range kPhiInitial{.lo = 0, .hi = 0.3, .lo_open = true};
constexpr Range kPlateSpacing{.lo = 0, .hi = 2, .lo_open = true};
constexpr Range kUnitInterval{.lo = 0, .hi = 1};
// A plate slab cut from a packing: only its spheres within about D + skin of the surface
// ever meet a grain, so beyond 3 D a slab only adds mass and unused spheres (and the
// packing it is cut from grows with it). Too thin a slab is refused when it is cut,
// where its holes are known (packing_plates.h).
constexpr Range kPlateThickness{.lo = 0, .hi = 3, .lo_open = true};
// Large over small diameter of a bidisperse packing; above 10 the cell list is mostly
// empty space for the small grains (and the grain count per box tiny).
constexpr Range kSizeRatio{.lo = 1, .hi = 10};
// A skin above one diameter only makes neighbour lists longer.
constexpr Range kSkin{.lo = 0, .hi = 1, .lo_open = true};
// Rough plates need at least two diameters along every edge of the box.
constexpr Range kPlateBoxEdge{.lo = 2};

// ---- Where each value came from -------------------------------------------------

// Lets a failed check say "(default)" or "(from fidelity ...)" when the user never
// wrote the offending field, which otherwise reads as a mystery value.
class Provenance {
 public:
  void set_explicit(const std::string& path) { explicit_.insert(path); }
  bool is_explicit(const std::string& path) const { return explicit_.contains(path); }

  void set_preset(std::string_view name, std::initializer_list<std::string_view> paths) {
    preset_ = name;
    for (std::string_view path : paths) preset_paths_.emplace(path);
  }

  // Suffix for the "got <value>" part of a message about `path`.
  std::string note(const std::string& path) const {
    if (is_explicit(path)) return "";
    if (preset_paths_.contains(path)) return " (from fidelity \"" + preset_ + "\")";
    return " (default)";
  }

 private:
  std::set<std::string> explicit_;
  std::set<std::string> preset_paths_;
  std::string preset_;
};

// ---- Reading JSON values ----------------------------------------------------------

// One JSON object read into a struct. It records every key the code asks for, so
// finish() can reject the keys nobody asked for and list the ones that exist.
class ObjectReader {
 public:
  // `provenance` may be null where nothing needs to know (particles).
  ObjectReader(const json& object, std::string path, Provenance* provenance)
      : object_(object), path_(std::move(path)), provenance_(provenance) {
    if (!object_.is_object()) fail(path_, "an object", format_json(object_));
  }

  // The value under `key`, or nullptr when it is absent.
  const json* find(std::string_view key) {
    known_.push_back(key);
    const auto it = object_.find(key);
    if (it == object_.end()) return nullptr;
    if (provenance_) provenance_->set_explicit(path_of(key));
    return &*it;
  }

  std::string path_of(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  void finish() const {
    for (const auto& item : object_.items()) {
      if (!is_known(item.key())) {
        throw SceneError(path_of(item.key()) + ": unknown key (expected one of " + known_list() + ")");
      }
    }
  }

 private:
  bool is_known(const std::string& key) const {
    for (std::string_view k : known_) {
      if (k == key) return true;
    }
    return false;
  }

  std::string known_list() const {
    std::string list;
    for (std::string_view k : known_) list += (list.empty() ? "" : ", ") + std::string(k);
    return list;
  }

  const json& object_;
  std::string path_;
  Provenance* provenance_;
  std::vector<std::string_view> known_;
};

// `range` only names the expectation here; it is checked later, on the effective value.
double read_number(const json& v, const std::string& path, const Range& range) {
  if (!v.is_number()) fail(path, range.describe(), format_json(v));
  const double x = v.get<double>();
  // Only a json built in code can hold inf or NaN (the parser rejects 1e999).
  if (!std::isfinite(x)) fail(path, "a finite number", format_json(v));
  return x;
}

bool read_bool(const json& v, const std::string& path) {
  if (!v.is_boolean()) fail(path, "true or false", format_json(v));
  return v.get<bool>();
}

std::array<double, 3> read_vec3(const json& v, const std::string& path, const Range& element) {
  if (!v.is_array() || v.size() != 3) fail(path, "an array of 3 numbers", format_json(v));
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) out[i] = read_number(v[i], index_path(path, i), element);
  return out;
}

std::uint64_t read_seed(const json& v, const std::string& path) {
  // JSON integers >= 0 parse as unsigned; a json built in code may hold a signed one.
  const bool ok = v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0);
  if (!ok) fail(path, "a non-negative integer", format_json(v));
  return v.get<std::uint64_t>();
}

// ---- Enumerations as strings ------------------------------------------------------

template <class E>
struct EnumName {
  std::string_view name;
  E value;
};

constexpr std::array<EnumName<CoulombCap>, 2> kCapNames{{
    {"total", CoulombCap::total},
    {"elastic", CoulombCap::elastic},
}};
constexpr std::array<EnumName<SpringRotation>, 2> kRotationNames{{
    {"project", SpringRotation::project},
    {"project_rescale", SpringRotation::project_rescale},
}};
// protocol.type: the JSON name of each alternative of ProtocolSpec, by its index.
constexpr std::array<EnumName<std::size_t>, std::variant_size_v<ProtocolSpec>> kProtocolNames{{
    {"none", ProtocolSpec(NoStress{}).index()},
    {"constant", ProtocolSpec(ConstantStress{}).index()},
    {"ramp", ProtocolSpec(StressRamp{}).index()},
    {"cycle", ProtocolSpec(StressCycle{}).index()},
    {"rotate", ProtocolSpec(RotatingStress{}).index()},
}};
// A protocol added to ProtocolSpec without a name here would read as "" of index 0.
constexpr bool names_every_protocol() {
  for (std::size_t i = 0; i < kProtocolNames.size(); ++i)
    if (kProtocolNames[i].value != i || kProtocolNames[i].name.empty()) return false;
  return true;
}
static_assert(names_every_protocol(), "kProtocolNames: one name per ProtocolSpec alternative, in its order");
constexpr std::array<EnumName<PlateConstruction>, 2> kPlateConstructionNames{{
    {"layer", PlateConstruction::layer},
    {"packing", PlateConstruction::packing},
}};
constexpr std::array<EnumName<FirstContact>, 2> kFirstContactNames{{
    {"cap", FirstContact::cap},
    {"zero", FirstContact::zero},
}};
constexpr std::array<EnumName<SizeDistribution>, 2> kSizeDistributionNames{{
    {"monodisperse", SizeDistribution::monodisperse},
    {"bidisperse", SizeDistribution::bidisperse},
}};
constexpr std::array<EnumName<GrainRotation>, 2> kGrainRotationNames{{
    {"free", GrainRotation::free},
    {"frozen", GrainRotation::frozen},
}};
constexpr std::array<EnumName<SettleUntil>, 2> kSettleUntilNames{{
    {"time", SettleUntil::time},
    {"arrested", SettleUntil::arrested},
}};
constexpr std::array<EnumName<StopRule>, 2> kStopRuleNames{{
    {"displacement", StopRule::displacement},
    {"velocity", StopRule::velocity},
}};

template <class E, std::size_t N>
std::string quoted_names(const std::array<EnumName<E>, N>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "\"" : ", \"") + std::string(n.name) + "\"";
  return list;
}

template <class E, std::size_t N>
E read_choice(const json& v, const std::string& path, const std::array<EnumName<E>, N>& names) {
  if (v.is_string()) {
    for (const auto& n : names) {
      if (n.name == v.get_ref<const std::string&>()) return n.value;
    }
  }
  fail(path, "one of " + quoted_names(names), format_json(v));
}

template <class E, std::size_t N>
std::string name_of(E value, const std::array<EnumName<E>, N>& names) {
  for (const auto& n : names) {
    if (n.value == value) return std::string(n.name);
  }
  throw SceneError("scene_to_json: enumeration value out of range");
}

// ---- Numeric field tables ---------------------------------------------------------

template <class Spec>
struct NumberField {
  std::string_view key;
  double Spec::*member;
  Range range;  // checked on the effective value; also names a type error's expectation
};

template <class Spec>
using NumberTable = std::span<const NumberField<Spec>>;

constexpr NumberField<ContactSpec> kContactNumbers[] = {
    {"k_n", &ContactSpec::k_n, kPositive},
    {"kt_over_kn", &ContactSpec::kt_over_kn, kNonNegative},
    {"gamma_n", &ContactSpec::gamma_n, kNonNegative},
    {"gamma_t", &ContactSpec::gamma_t, kNonNegative},
    {"mu", &ContactSpec::mu, kNonNegative},
};
constexpr NumberField<PlateSpec> kPlateNumbers[] = {
    {"spacing", &PlateSpec::spacing, kPlateSpacing},
    {"roughness", &PlateSpec::roughness, kUnitInterval},
    {"thickness", &PlateSpec::thickness, kPlateThickness},
    {"top_mass", &PlateSpec::top_mass, kNonNegative},
};
constexpr NumberField<PrepareSpec> kPrepareNumbers[] = {
    {"phi_initial", &PrepareSpec::phi_initial, kPhiInitial},
    {"t_grow", &PrepareSpec::t_grow, kPositive},
    {"drag", &PrepareSpec::drag, kNonNegative},
    {"ke_tol", &PrepareSpec::ke_tol, kPositive},
    {"t_relax_max", &PrepareSpec::t_relax_max, kNonNegative},
};
constexpr NumberField<IntegrationSpec> kIntegrationNumbers[] = {
    {"dt", &IntegrationSpec::dt, kPositive},
    {"dt_over_tc", &IntegrationSpec::dt_over_tc, kNonNegative},
    {"skin", &IntegrationSpec::skin, kSkin},
};
constexpr NumberField<StopSpec> kStopNumbers[] = {
    {"t_max", &StopSpec::t_max, kPositive},
    {"jam_displacement", &StopSpec::jam_displacement, kPositive},
    {"jam_velocity", &StopSpec::jam_velocity, kPositive},
    {"jam_duration", &StopSpec::jam_duration, kPositive},
};
constexpr NumberField<OutputSpec> kOutputNumbers[] = {
    {"series_interval", &OutputSpec::series_interval, kPositive},
    {"snapshot_interval", &OutputSpec::snapshot_interval, kNonNegative},
    {"checkpoint_interval", &OutputSpec::checkpoint_interval, kNonNegative},
};

// Each protocol's numbers, with the range its protocol needs (checked in this
// order). A protocol ignores the numbers it does not list.
constexpr NumberField<ConstantStress> kConstantNumbers[] = {
    {"sigma", &ConstantStress::sigma, kNonNegative},
};
constexpr NumberField<StressRamp> kRampNumbers[] = {
    {"sigma", &StressRamp::sigma, kPositive},
    {"rate", &StressRamp::rate, kPositive},
};
constexpr NumberField<StressCycle> kCycleNumbers[] = {
    {"sigma_max", &StressCycle::sigma_max, kPositive},
    {"rate", &StressCycle::rate, kPositive},
};
constexpr NumberField<RotatingStress> kRotateNumbers[] = {
    {"sigma", &RotatingStress::sigma, kNonNegative}, {"delta_sigma", &RotatingStress::delta_sigma, kPositive},
    {"period", &RotatingStress::period, kPositive},  {"t_hold", &RotatingStress::t_hold, kNonNegative},
    {"turns", &RotatingStress::turns, kPositive},    {"t_settle", &RotatingStress::t_settle, kNonNegative},
    {"t_ramp", &RotatingStress::t_ramp, kNonNegative},
};

// protocol.settle (rotate only): its numbers; `until` is read beside them.
constexpr NumberField<SettleSpec> kSettleNumbers[] = {
    {"max", &SettleSpec::max, kNonNegative},
    {"displacement", &SettleSpec::displacement, kPositive},
    {"duration", &SettleSpec::duration, kPositive},
};

NumberTable<NoStress> protocol_numbers(const NoStress&) { return {}; }
NumberTable<ConstantStress> protocol_numbers(const ConstantStress&) { return kConstantNumbers; }
NumberTable<StressRamp> protocol_numbers(const StressRamp&) { return kRampNumbers; }
NumberTable<StressCycle> protocol_numbers(const StressCycle&) { return kCycleNumbers; }
NumberTable<RotatingStress> protocol_numbers(const RotatingStress&) { return kRotateNumbers; }

// Every protocol number any protocol has, in the order the reader asks for them (and
// an unknown-key message lists them); the effective scene lists them all.
constexpr std::string_view kProtocolNumberKeys[] = {"sigma",    "sigma_max", "rate",   "delta_sigma", "t_settle",
                                                    "t_ramp",   "t_hold",    "period", "turns"};

template <class Spec>
const NumberField<Spec>* field_named(NumberTable<Spec> fields, std::string_view key) {
  for (const auto& f : fields)
    if (f.key == key) return &f;
  return nullptr;
}

// The default-constructed protocol of alternative `index`.
template <std::size_t... I>
ProtocolSpec protocol_with_index(std::size_t index, std::index_sequence<I...>) {
  ProtocolSpec p;
  ((index == I ? void(p = std::variant_alternative_t<I, ProtocolSpec>{}) : void()), ...);
  return p;
}

// A number the chosen protocol does not use: its default in the first protocol that
// has it (the effective scene lists it with this value unless the scene gave another).
template <std::size_t... I>
double default_protocol_number(std::string_view key, std::index_sequence<I...>) {
  std::optional<double> value;
  auto look_in = [&](const auto& protocol) {
    // A protocol without numbers has nothing to look in (and GCC's -Warray-bounds,
    // seeing a member access into an empty struct, would refuse the dead code).
    if constexpr (!std::is_empty_v<std::decay_t<decltype(protocol)>>) {
      if (const auto* f = field_named(protocol_numbers(protocol), key); f && !value) value = protocol.*(f->member);
    }
  };
  (look_in(std::variant_alternative_t<I, ProtocolSpec>{}), ...);
  return value.value_or(0);
}

constexpr auto kProtocolIndices = std::make_index_sequence<std::variant_size_v<ProtocolSpec>>{};

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

template <class Spec>
void read_numbers(ObjectReader& reader, Spec& spec, NumberTable<Spec> fields) {
  for (const auto& f : fields) {
    if (const json* v = reader.find(f.key)) {
      spec.*f.member = read_number(*v, reader.path_of(f.key), f.range);
    }
  }
}

template <class Spec>
void write_numbers(json& out, const Spec& spec, NumberTable<Spec> fields) {
  for (const auto& f : fields) out[std::string(f.key)] = spec.*f.member;
}

// `why` qualifies the expectation when the rule depends on another field.
void check_range(double x, const std::string& path, const Range& range, const std::string& note,
                 const std::string& why = "") {
  if (!range.contains(x)) fail(path, range.describe() + why, format_number(x) + note);
}

template <class Spec>
void check_numbers(const Spec& spec, const std::string& section, NumberTable<Spec> fields, const Provenance& provenance,
                   const std::string& why = "") {
  for (const auto& f : fields) {
    const std::string path = section + "." + std::string(f.key);
    check_range(spec.*f.member, path, f.range, provenance.note(path), why);
  }
}

// ---- Fidelity presets -------------------------------------------------------------

// Each departure from `paper` measured alone by the accuracy study (docs/accuracy.md). The softer presets
// scale gamma_n by sqrt(k_n / 2e5), which keeps the restitution coefficient exactly:
// omega_d^2 = 2 k_n - gamma_n^2 / 4 then scales with k_n, so gamma_n t_c is unchanged.
struct FidelityPreset {
  std::string_view name;
  std::array<double, 3> box;
  double k_n;
  double gamma_n;
  double dt_over_tc;
};

const FidelityPreset kFidelityPresets[] = {
    {"draft", {8, 8, 8}, 2e4, 50 * std::sqrt(0.1), 1.0 / 25},
    {"standard", {16, 16, 8}, 2e4, 50 * std::sqrt(0.1), 1.0 / 50},
    {"paper", {16, 16, 8}, 2e5, 50, 1.0 / 50},
};

const FidelityPreset& read_fidelity(const json& v) {
  if (v.is_string()) {
    for (const auto& preset : kFidelityPresets) {
      if (preset.name == v.get_ref<const std::string&>()) return preset;
    }
  }
  fail("fidelity", "one of \"draft\", \"standard\", \"paper\"", format_json(v));
}

void apply_preset(const FidelityPreset& preset, Scene& s, Provenance& provenance) {
  s.fidelity = std::string(preset.name);
  s.system.box = preset.box;
  s.contact.k_n = preset.k_n;
  s.contact.gamma_n = preset.gamma_n;
  s.integration.dt_over_tc = preset.dt_over_tc;
  provenance.set_preset(preset.name, {"system.box", "contact.k_n", "contact.gamma_n", "integration.dt_over_tc"});
}

// A preset's dt_over_tc would silently override an explicit dt (dt_over_tc > 0 wins),
// so an explicit dt switches it off unless dt_over_tc was also written explicitly.
void let_explicit_dt_win(Scene& s, const Provenance& provenance) {
  if (!s.fidelity.empty() && provenance.is_explicit("integration.dt") &&
      !provenance.is_explicit("integration.dt_over_tc")) {
    s.integration.dt_over_tc = 0;
  }
}

// ---- Section readers --------------------------------------------------------------

ParticleSpec read_particle(const json& v, const std::string& path) {
  ObjectReader reader(v, path, nullptr);
  ParticleSpec particle;
  const json* position = reader.find("position");
  if (!position) fail(reader.path_of("position"), "an array of 3 numbers", "nothing");
  particle.position = read_vec3(*position, reader.path_of("position"), kAnyNumber);
  if (const json* w = reader.find("velocity")) {
    particle.velocity = read_vec3(*w, reader.path_of("velocity"), kAnyNumber);
  }
  if (const json* w = reader.find("angular_velocity")) {
    particle.angular_velocity = read_vec3(*w, reader.path_of("angular_velocity"), kAnyNumber);
  }
  if (const json* w = reader.find("fixed")) particle.fixed = read_bool(*w, reader.path_of("fixed"));
  if (const json* w = reader.find("diameter")) {
    particle.diameter = read_number(*w, reader.path_of("diameter"), kPositive);
    check_range(particle.diameter, reader.path_of("diameter"), kPositive, "");
  }
  reader.finish();
  return particle;
}

std::vector<ParticleSpec> read_particles(const json& v, const std::string& path) {
  if (!v.is_array()) fail(path, "an array of particle objects", format_json(v));
  std::vector<ParticleSpec> particles;
  particles.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    particles.push_back(read_particle(v[i], index_path(path, i)));
  }
  return particles;
}

void read_system(const json& j, Scene& s, Provenance& provenance) {
  ObjectReader reader(j, "system", &provenance);
  SystemSpec& sys = s.system;
  if (const json* v = reader.find("box")) sys.box = read_vec3(*v, reader.path_of("box"), kPositive);
  if (const json* v = reader.find("phi")) sys.phi = read_number(*v, reader.path_of("phi"), kPhi);
  if (const json* v = reader.find("seed")) sys.seed = read_seed(*v, reader.path_of("seed"));
  if (const json* v = reader.find("periodic_z")) sys.periodic_z = read_bool(*v, reader.path_of("periodic_z"));
  if (const json* v = reader.find("size_distribution")) {
    sys.size_distribution = read_choice(*v, reader.path_of("size_distribution"), kSizeDistributionNames);
  }
  if (const json* v = reader.find("small_fraction")) {
    sys.small_fraction = read_number(*v, reader.path_of("small_fraction"), kUnitInterval);
  }
  if (const json* v = reader.find("size_ratio")) sys.size_ratio = read_number(*v, reader.path_of("size_ratio"), kSizeRatio);
  if (const json* v = reader.find("particles")) {
    sys.particles = read_particles(*v, reader.path_of("particles"));
  }
  reader.finish();
}

void read_contact(const json& j, Scene& s, Provenance& provenance) {
  ObjectReader reader(j, "contact", &provenance);
  read_numbers<ContactSpec>(reader, s.contact, kContactNumbers);
  if (const json* v = reader.find("cap")) {
    s.contact.cap = read_choice(*v, reader.path_of("cap"), kCapNames);
  }
  if (const json* v = reader.find("rotation")) {
    s.contact.rotation = read_choice(*v, reader.path_of("rotation"), kRotationNames);
  }
  if (const json* v = reader.find("limit_damping")) {
    s.contact.limit_damping = read_bool(*v, reader.path_of("limit_damping"));
  }
  if (const json* v = reader.find("first_contact")) {
    s.contact.first_contact = read_choice(*v, reader.path_of("first_contact"), kFirstContactNames);
  }
  reader.finish();
}

void read_plates(const json& j, Scene& s, Provenance& provenance) {
  // `"plates": null` and `"plates": false` are short for a box without plates.
  if (j.is_null() || (j.is_boolean() && !j.get<bool>())) {
    s.plates.enabled = false;
    provenance.set_explicit("plates.enabled");
    return;
  }
  if (!j.is_object()) fail("plates", "an object, null or false", format_json(j));
  ObjectReader reader(j, "plates", &provenance);
  if (const json* v = reader.find("enabled")) {
    s.plates.enabled = read_bool(*v, reader.path_of("enabled"));
  }
  if (const json* v = reader.find("construction")) {
    s.plates.construction = read_choice(*v, reader.path_of("construction"), kPlateConstructionNames);
  }
  read_numbers<PlateSpec>(reader, s.plates, kPlateNumbers);
  reader.finish();
}

void read_prepare(const json& j, Scene& s, Provenance& provenance) {
  ObjectReader reader(j, "prepare", &provenance);
  read_numbers<PrepareSpec>(reader, s.prepare, kPrepareNumbers);
  reader.finish();
}

// The type first, then every protocol number: the chosen protocol's go into its
// struct; the others are only type-checked, and kept for the effective scene when
// they differ from their defaults.
void read_protocol(const json& j, Scene& s, Provenance& provenance) {
  ObjectReader reader(j, "protocol", &provenance);
  if (const json* v = reader.find("type")) {
    s.protocol = protocol_with_index(read_choice(*v, reader.path_of("type"), kProtocolNames), kProtocolIndices);
  }
  std::visit(
      [&](auto& protocol) {
        for (std::string_view key : kProtocolNumberKeys) {
          const json* v = reader.find(key);
          if (!v) continue;
          const double x = read_number(*v, reader.path_of(key), kAnyNumber);
          if (const auto* f = field_named(protocol_numbers(protocol), key)) {
            protocol.*(f->member) = x;
          } else if (!same_bits(x, default_protocol_number(key, kProtocolIndices))) {
            s.unused_protocol_numbers[std::string(key)] = x;
          }
        }
      },
      s.protocol);
  if (const json* v = reader.find("settle")) {
    const std::string path = reader.path_of("settle");
    auto* rotate = std::get_if<RotatingStress>(&s.protocol);
    if (!rotate) fail(path, "no settle for protocol.type \"" + name_of(s.protocol.index(), kProtocolNames) + "\" (only \"rotate\" settles)", format_json(*v));
    ObjectReader settle(*v, path, &provenance);
    if (const json* u = settle.find("until")) rotate->settle.until = read_choice(*u, settle.path_of("until"), kSettleUntilNames);
    read_numbers<SettleSpec>(settle, rotate->settle, kSettleNumbers);
    settle.finish();
  }
  reader.finish();
}

void read_integration(const json& j, Scene& s, Provenance& provenance) {
  ObjectReader reader(j, "integration", &provenance);
  read_numbers<IntegrationSpec>(reader, s.integration, kIntegrationNumbers);
  if (const json* v = reader.find("grain_rotation")) {
    s.integration.grain_rotation = read_choice(*v, reader.path_of("grain_rotation"), kGrainRotationNames);
  }
  reader.finish();
}

void read_stop(const json& j, Scene& s, Provenance& provenance) {
  ObjectReader reader(j, "stop", &provenance);
  read_numbers<StopSpec>(reader, s.stop, kStopNumbers);
  if (const json* v = reader.find("early")) s.stop.early = read_bool(*v, reader.path_of("early"));
  if (const json* v = reader.find("rule")) s.stop.rule = read_choice(*v, reader.path_of("rule"), kStopRuleNames);
  reader.finish();
}

void read_output(const json& j, Scene& s, Provenance& provenance) {
  ObjectReader reader(j, "output", &provenance);
  read_numbers<OutputSpec>(reader, s.output, kOutputNumbers);
  reader.finish();
}

struct SectionReader {
  std::string_view key;
  void (*read)(const json&, Scene&, Provenance&);
};

constexpr SectionReader kSections[] = {
    {"system", read_system},     {"contact", read_contact},         {"plates", read_plates}, {"prepare", read_prepare},
    {"protocol", read_protocol}, {"integration", read_integration}, {"stop", read_stop},     {"output", read_output},
};

// ---- Checks on the effective scene ----------------------------------------------

json vec3_json(const std::array<double, 3>& v);

// LAMMPS' options exist on LAMMPS' law (and the frictionless one) only.
void check_contact_options(const Scene& s, const Provenance& provenance) {
  const ContactSpec& c = s.contact;
  if (c.mu == 0) return;
  const char* other = c.cap != CoulombCap::total ? "contact.cap \"elastic\""
                      : c.rotation != SpringRotation::project ? "contact.rotation \"project_rescale\""
                                                              : nullptr;
  if (!other) return;
  const std::string why = " with " + std::string(other) + " (LAMMPS' options come with LAMMPS' law: cap \"total\", rotation \"project\")";
  if (c.limit_damping) fail("contact.limit_damping", "false" + why, "true" + provenance.note("contact.limit_damping"));
  if (c.first_contact != FirstContact::cap)
    fail("contact.first_contact", "\"cap\"" + why, "\"zero\"" + provenance.note("contact.first_contact"));
}

void check_box(const Scene& s, const Provenance& provenance) {
  const std::string note = provenance.note("system.box");
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string path = index_path("system.box", i);
    check_range(s.system.box[i], path, kPositive, note);
    if (s.plates.enabled) {
      check_range(s.system.box[i], path, kPlateBoxEdge, note, " with plates enabled");
    }
  }
}

// Explicit grains deep inside each other, or coincident (overlap_check.h).
void check_overlaps(const SystemSpec& sys) {
  std::vector<std::array<double, 3>> positions;
  positions.reserve(sys.particles.size());
  std::vector<double> diameters;
  bool sized = false;
  for (const ParticleSpec& p : sys.particles) {
    positions.push_back(p.position);
    diameters.push_back(p.diameter);
    sized |= p.diameter != 1;
  }
  const auto pair = find_close_pair(positions, sys.box, kMinCentreDistance, sized ? &diameters : nullptr);
  if (!pair) return;
  const std::string path = index_path("system.particles", pair->second) + ".position";
  const std::string other = "system.particles[" + std::to_string(pair->first) + "]";
  if (pair->distance == 0) fail(path, "a grain apart from " + other, "the same centre (coincident grains)");
  auto three_digits = [](double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", x);
    return std::string(text);
  };
  fail(path,
       "a centre at least " + format_number(kMinCentreDistance) + " D from " + other +
           " (an overlap of at most half a diameter)",
       three_digits(pair->distance) + " D apart (an overlap of " + three_digits(1 - pair->distance) + " D)");
}

// Periodic in x and y, so the upper face belongs to the next image; z is bounded by
// the plate surfaces (or the box) at 0 and l_z.
void check_particles(const Scene& s) {
  const SystemSpec& sys = s.system;
  const Range axes[3] = {
      {.lo = 0, .hi = sys.box[0], .hi_open = true},
      {.lo = 0, .hi = sys.box[1], .hi_open = true},
      {.lo = 0, .hi = sys.box[2], .hi_open = sys.periodic_z},
  };
  const bool frozen = s.integration.grain_rotation == GrainRotation::frozen;
  for (std::size_t i = 0; i < sys.particles.size(); ++i) {
    const ParticleSpec& p = sys.particles[i];
    const std::string path = index_path("system.particles", i) + ".position";
    for (std::size_t a = 0; a < 3; ++a) {
      check_range(p.position[a], index_path(path, a), axes[a], "", " (inside system.box)");
    }
    const auto nonzero = [](const std::array<double, 3>& v) { return v[0] != 0 || v[1] != 0 || v[2] != 0; };
    const std::string particle = index_path("system.particles", i);
    if (frozen && nonzero(p.angular_velocity)) {
      fail(particle + ".angular_velocity", "[0, 0, 0] with integration.grain_rotation \"frozen\"",
           format_json(vec3_json(p.angular_velocity)));
    }
    if (!p.fixed) continue;
    if (nonzero(p.velocity)) fail(particle + ".velocity", "[0, 0, 0] for a fixed grain", format_json(vec3_json(p.velocity)));
    if (nonzero(p.angular_velocity)) {
      fail(particle + ".angular_velocity", "[0, 0, 0] for a fixed grain", format_json(vec3_json(p.angular_velocity)));
    }
    // A fixed grain inside a plate would press on a fixed plate forever: it must clear
    // both plate surfaces by its radius.
    const double radius = 0.5 * p.diameter;
    const Range clear{.lo = radius, .hi = sys.box[2] - radius};
    if (s.plates.enabled) check_range(p.position[2], index_path(path, 2), clear, "", " (a fixed grain clear of the plates)");
  }
  check_overlaps(sys);
}

// The size distribution: its numbers always checked (a typo should not wait for the day
// the distribution is switched on), the distribution only with a prepared packing.
void check_sizes(const Scene& s, const Provenance& provenance) {
  const SystemSpec& sys = s.system;
  check_range(sys.small_fraction, "system.small_fraction", kUnitInterval, provenance.note("system.small_fraction"));
  check_range(sys.size_ratio, "system.size_ratio", kSizeRatio, provenance.note("system.size_ratio"));
  if (sys.size_distribution != SizeDistribution::monodisperse && !sys.particles.empty())
    fail("system.size_distribution",
         "\"monodisperse\" with system.particles (explicit grains give their own diameter)",
         "\"" + name_of(sys.size_distribution, kSizeDistributionNames) + "\"");
}

void check_system(const Scene& s, const Provenance& provenance) {
  check_box(s, provenance);
  // Explicit grains fix N, so phi is not used and not checked.
  if (s.system.particles.empty()) {
    check_range(s.system.phi, "system.phi", kPhi, provenance.note("system.phi"));
    // Before anything allocates them: a box that needs more grains than any machine
    // holds would otherwise end in std::bad_alloc.
    const double grains = s.system.phi * s.system.box[0] * s.system.box[1] * s.system.box[2] / (M_PI / 6);
    if (!(grains <= kMaxGrains))
      fail("system.box", "a box of at most " + format_number(kMaxGrains) + " grains at system.phi = " +
                             format_number(s.system.phi),
           "one of " + format_bound(grains) + " grains" + provenance.note("system.box"));
  }
  // The plates are a layer of spheres each: their area is bounded the same way.
  if (s.plates.enabled && !(s.system.box[0] * s.system.box[1] <= kMaxGrains))
    fail("system.box", "l_x l_y of at most " + format_number(kMaxGrains) + " D^2 with plates enabled",
         format_number(s.system.box[0] * s.system.box[1]) + " D^2" + provenance.note("system.box"));
  check_particles(s);
  check_sizes(s, provenance);
  // A box periodic in z has no plates, and only explicit grains (the preparation fills
  // a slab between plates or open space).
  if (s.system.periodic_z && s.plates.enabled) {
    fail("system.periodic_z", "false with plates enabled (a box periodic in z has no plates: set plates.enabled false)",
         "true");
  }
  if (s.system.periodic_z && s.system.particles.empty()) {
    fail("system.periodic_z", "false without system.particles (only explicit grains fill a box periodic in z)", "true");
  }
}

// Neighbour search uses the minimum-image convention in the periodic plane, so an edge
// must span two interaction ranges (contact distance D plus the Verlet skin).
void check_minimum_image(const Scene& s, const Provenance& provenance) {
  const Range wide_enough{.lo = 2 * (largest_diameter(s.system) + s.integration.skin)};
  for (std::size_t i = 0; i < (s.system.periodic_z ? 3u : 2u); ++i) {
    check_range(s.system.box[i], index_path("system.box", i), wide_enough, provenance.note("system.box"),
                " (2 (D + integration.skin), minimum image; D the largest diameter)");
  }
}

void check_prepare(const Scene& s, const Provenance& provenance) {
  check_numbers<PrepareSpec>(s.prepare, "prepare", kPrepareNumbers, provenance);
  if (!s.system.particles.empty()) return;  // no preparation with explicit grains
  // Inflation only grows the grains, so it must start below the target.
  const std::string path = "prepare.phi_initial";
  if (!(s.prepare.phi_initial < s.system.phi)) {
    fail(path, "a number < system.phi = " + format_number(s.system.phi),
         format_number(s.prepare.phi_initial) + provenance.note(path));
  }
}

void check_protocol(const Scene& s, const Provenance& provenance) {
  const std::string why = " for protocol.type \"" + name_of(s.protocol.index(), kProtocolNames) + "\"";
  std::visit([&](const auto& protocol) { check_numbers(protocol, "protocol", protocol_numbers(protocol), provenance, why); },
             s.protocol);
  const auto* rotate = std::get_if<RotatingStress>(&s.protocol);
  if (rotate && !(rotate->t_hold >= rotate->t_settle + rotate->t_ramp)) {
    const std::string path = "protocol.t_hold";
    fail(path, "a number >= protocol.t_settle + protocol.t_ramp = " +
                   format_number(rotate->t_settle + rotate->t_ramp) + " (theta turns once delta_sigma is on)",
         format_number(rotate->t_hold) + provenance.note(path));
  }
  if (rotate) check_numbers<SettleSpec>(rotate->settle, "protocol.settle", kSettleNumbers, provenance);
  if (rotate && rotate->settle.until == SettleUntil::arrested) {
    // The settle ends at settle.max at the latest; before t_settle it never ends.
    if (!(rotate->settle.max >= rotate->t_settle)) {
      const std::string path = "protocol.settle.max";
      fail(path, "a number >= protocol.t_settle = " + format_number(rotate->t_settle) + " (the latest end of the settle)",
           format_number(rotate->settle.max) + provenance.note(path));
    }
    if (!(s.stop.t_max >= rotate->t_settle)) {
      const std::string path = "stop.t_max";
      fail(path, "a number >= protocol.t_settle = " + format_number(rotate->t_settle) +
                     " (with protocol.settle.until \"arrested\" the run's end moves with the settle's)",
           format_number(s.stop.t_max) + provenance.note(path));
    }
  }
}

// The effective step must respect the velocity-Verlet stability bound of the stiffest
// plausible grain (12 contacts); above it the integration blows up.
void check_time_step(const Scene& s, const Provenance& provenance) {
  const double k_n = s.contact.k_n;
  // The lightest grain sets the bound (m = d^3; grains of D >= 1 leave it as it was).
  const double d_min = std::min(1.0, smallest_diameter(s.system));
  const double bound = stable_time_step(k_n, d_min * d_min * d_min);
  const std::string stability =
      "velocity-Verlet stability bound 2/(sqrt(12) omega_0) for contact.k_n = " + format_parameter(k_n);
  const double ratio = s.integration.dt_over_tc;
  if (ratio <= 0) {
    const std::string path = "integration.dt";
    if (!(s.integration.dt <= bound)) {
      fail(path, "<= " + format_bound(bound) + " (" + stability + ")",
           format_number(s.integration.dt) + provenance.note(path));
    }
    return;
  }
  const std::string path = "integration.dt_over_tc";
  const double t_c = collision_time(k_n, s.contact.gamma_n);
  if (!std::isfinite(t_c)) {
    fail(path,
         "0 (no collision time: contact.gamma_n = " + format_parameter(s.contact.gamma_n) +
             " overdamps contact.k_n = " + format_parameter(k_n) + "; give integration.dt instead)",
         format_number(ratio) + provenance.note(path));
  }
  if (!(ratio * t_c <= bound)) {
    fail(path,
         "<= " + format_bound(bound / t_c) + " (t_c = " + format_bound(t_c) +
             ", so that dt = dt_over_tc t_c stays <= " + format_bound(bound) + ", the " + stability + ")",
         format_number(ratio) + provenance.note(path));
  }
}

// Every duration becomes a whole number of steps (llround of duration/dt). A count beyond
// 2^53 is no longer exact in a double and beyond ~9.2e18 overflows the step counter (the
// run would record 0 steps and "stop" at once); a duration under half a step rounds to no
// step at all. Both are refused here, naming the field, rather than run silently empty.
constexpr double kMaxSteps = 9007199254740992.0;  // 2^53

// `needs_a_step`: a duration that must be at least one step (t_max); an interval shorter
// than a step already means "every step" (steps_for rounds it up to 1).
void check_step_count(double duration, const std::string& path, double dt, const Provenance& provenance,
                      bool needs_a_step) {
  const double steps = duration / dt;
  if (!(steps <= kMaxSteps)) {
    fail(path,
         "at most 2^53 = 9.007e15 steps of dt = " + format_bound(dt) + " (<= " + format_bound(kMaxSteps * dt) +
             " τ" + (needs_a_step ? "; for \"until it jams\" give a finite t_max with stop.early)" : ")"),
         format_number(duration) + " (" + format_bound(steps) + " steps)" + provenance.note(path));
  }
  if (needs_a_step && !(steps >= 0.5)) {
    fail(path, ">= half a step, dt/2 = " + format_bound(dt / 2) + " (it would round to no step)",
         format_number(duration) + provenance.note(path));
  }
}

void check_step_counts(const Scene& s, const Provenance& provenance) {
  const double dt =
      effective_time_step(s.integration.dt, s.integration.dt_over_tc, s.contact.k_n, s.contact.gamma_n);
  check_step_count(s.stop.t_max, "stop.t_max", dt, provenance, true);
  check_step_count(s.stop.jam_duration, "stop.jam_duration", dt, provenance, false);
  check_step_count(s.output.series_interval, "output.series_interval", dt, provenance, false);
  check_step_count(s.output.snapshot_interval, "output.snapshot_interval", dt, provenance, false);
  check_step_count(s.output.checkpoint_interval, "output.checkpoint_interval", dt, provenance, false);
  if (s.system.particles.empty()) {
    check_step_count(s.prepare.t_grow, "prepare.t_grow", dt, provenance, false);
    check_step_count(s.prepare.t_relax_max, "prepare.t_relax_max", dt, provenance, false);
  }
}

void check_scene(const Scene& s, const Provenance& provenance) {
  check_system(s, provenance);
  check_numbers<ContactSpec>(s.contact, "contact", kContactNumbers, provenance);
  check_contact_options(s, provenance);
  check_numbers<PlateSpec>(s.plates, "plates", kPlateNumbers, provenance);
  check_prepare(s, provenance);
  check_protocol(s, provenance);
  check_numbers<IntegrationSpec>(s.integration, "integration", kIntegrationNumbers, provenance);
  check_time_step(s, provenance);
  check_minimum_image(s, provenance);
  check_numbers<StopSpec>(s.stop, "stop", kStopNumbers, provenance);
  check_numbers<OutputSpec>(s.output, "output", kOutputNumbers, provenance);
  check_step_counts(s, provenance);
}

// ---- Writers ----------------------------------------------------------------------

json vec3_json(const std::array<double, 3>& v) { return json::array({v[0], v[1], v[2]}); }

json system_json(const SystemSpec& sys) {
  json particles = json::array();
  for (const auto& p : sys.particles) {
    json particle = {{"position", vec3_json(p.position)},
                     {"velocity", vec3_json(p.velocity)},
                     {"angular_velocity", vec3_json(p.angular_velocity)}};
    if (p.fixed) particle["fixed"] = true;  // written only when set: mobile grains' entries are as before
    if (p.diameter != 1) particle["diameter"] = p.diameter;  // likewise
    particles.push_back(particle);
  }
  json out = {{"box", vec3_json(sys.box)}, {"phi", sys.phi}, {"seed", sys.seed}, {"particles", particles}};
  // The size distribution is written only when it is not the default, so that a
  // monodisperse scene stores the bytes it did before sizes existed.
  const SystemSpec defaults;
  const bool sized = sys.size_distribution != SizeDistribution::monodisperse;
  if (sized) out["size_distribution"] = name_of(sys.size_distribution, kSizeDistributionNames);
  if (sized || !same_bits(sys.small_fraction, defaults.small_fraction)) out["small_fraction"] = sys.small_fraction;
  if (sized || !same_bits(sys.size_ratio, defaults.size_ratio)) out["size_ratio"] = sys.size_ratio;
  if (sys.periodic_z) out["periodic_z"] = true;  // LAMMPS' options are written only when used (below)
  return out;
}

json contact_json(const ContactSpec& c) {
  json out = json::object();
  write_numbers<ContactSpec>(out, c, kContactNumbers);
  out["cap"] = name_of(c.cap, kCapNames);
  out["rotation"] = name_of(c.rotation, kRotationNames);
  // The options a LAMMPS input carries over appear only when they differ from their
  // defaults, so that a scene without them stores the very bytes it did before they
  // existed (and older readers still read it).
  if (c.limit_damping) out["limit_damping"] = true;
  if (c.first_contact != FirstContact::cap) out["first_contact"] = name_of(c.first_contact, kFirstContactNames);
  return out;
}

json plates_json(const PlateSpec& p) {
  json out = {{"enabled", p.enabled}, {"construction", name_of(p.construction, kPlateConstructionNames)}};
  write_numbers<PlateSpec>(out, p, kPlateNumbers);
  return out;
}

// The type and every protocol number: the chosen protocol's, then those the scene
// gave for others, then defaults.
json protocol_json(const Scene& s) {
  json out = {{"type", name_of(s.protocol.index(), kProtocolNames)}};
  for (std::string_view key : kProtocolNumberKeys) {
    std::visit(
        [&](const auto& protocol) {
          const std::string name(key);
          if (const auto* f = field_named(protocol_numbers(protocol), key)) {
            out[name] = protocol.*(f->member);
          } else if (const auto given = s.unused_protocol_numbers.find(name); given != s.unused_protocol_numbers.end()) {
            out[name] = given->second;
          } else {
            out[name] = default_protocol_number(key, kProtocolIndices);
          }
        },
        s.protocol);
  }
  if (const auto* rotate = std::get_if<RotatingStress>(&s.protocol)) {
    json settle = {{"until", name_of(rotate->settle.until, kSettleUntilNames)}};
    write_numbers<SettleSpec>(settle, rotate->settle, kSettleNumbers);
    out["settle"] = settle;
  }
  return out;
}

json stop_json(const StopSpec& st) {
  json out = {{"early", st.early}, {"rule", name_of(st.rule, kStopRuleNames)}};
  write_numbers<StopSpec>(out, st, kStopNumbers);
  return out;
}

template <class Spec>
json numbers_json(const Spec& spec, NumberTable<Spec> fields) {
  json out = json::object();
  write_numbers<Spec>(out, spec, fields);
  return out;
}

}  // namespace

Scene scene_from_json(const json& j) {
  if (!j.is_object()) fail("scene", "a JSON object", format_json(j));
  Scene s;
  Provenance provenance;
  ObjectReader root(j, "", &provenance);
  if (const json* v = root.find("fidelity")) apply_preset(read_fidelity(*v), s, provenance);
  for (const auto& section : kSections) {
    if (const json* v = root.find(section.key)) section.read(*v, s, provenance);
  }
  root.finish();
  let_explicit_dt_win(s, provenance);
  check_scene(s, provenance);
  return s;
}

namespace {

// JSON allows a key twice in an object and nlohmann keeps the last; in a scene that is
// almost always a mistake (an edit that meant to replace a value), so it is refused.
// The parser's callback sees every key as it is read; one set of keys per open object.
class DuplicateKeyCheck {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        keys_.emplace_back();
        break;
      case json::parse_event_t::object_end:
        if (!keys_.empty()) keys_.pop_back();
        break;
      case json::parse_event_t::key:
        if (!keys_.empty() && !keys_.back().insert(parsed.get<std::string>()).second && duplicate_.empty())
          duplicate_ = parsed.get<std::string>();
        break;
      default:
        break;
    }
    return true;
  }
  const std::string& duplicate() const { return duplicate_; }

 private:
  std::vector<std::set<std::string>> keys_;
  std::string duplicate_;
};

}  // namespace

Scene load_scene(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw SceneError(path + ": is a directory (expected a scene file, JSON)");
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open");
  std::string text;
  try {
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::exception&) {
    in.setstate(std::ios::badbit);
  }
  if (in.bad()) throw SceneError(path + ": cannot read");
  json j;
  auto check = std::make_shared<DuplicateKeyCheck>();
  try {
    j = json::parse(text, [check](int depth, json::parse_event_t event, json& parsed) {
      return (*check)(depth, event, parsed);
    });
  } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999
    // Keep the parser's own words but drop its "[json.exception.parse_error.101] " tag.
    std::string message = e.what();
    message = message.substr(0, message.find('\n'));
    if (const auto tag_end = message.find("] "); message.starts_with("[") && tag_end != std::string::npos) {
      message = message.substr(tag_end + 2);
    }
    throw SceneError(path + ": invalid JSON: " + message);
  }
  if (!check->duplicate().empty())
    throw SceneError(path + ": key \"" + check->duplicate() +
                     "\" appears twice in one object (JSON would keep only the last; give it once)");
  return scene_from_json(j);
}

json scene_to_json(const Scene& s) {
  json out = json::object();
  if (!s.fidelity.empty()) out["fidelity"] = s.fidelity;
  out["system"] = system_json(s.system);
  out["contact"] = contact_json(s.contact);
  out["plates"] = plates_json(s.plates);
  out["prepare"] = numbers_json<PrepareSpec>(s.prepare, kPrepareNumbers);
  out["protocol"] = protocol_json(s);
  out["integration"] = numbers_json<IntegrationSpec>(s.integration, kIntegrationNumbers);
  if (s.integration.grain_rotation != GrainRotation::free)
    out["integration"]["grain_rotation"] = name_of(s.integration.grain_rotation, kGrainRotationNames);
  out["stop"] = stop_json(s.stop);
  out["output"] = numbers_json<OutputSpec>(s.output, kOutputNumbers);
  return out;
}

}  // namespace jammap
