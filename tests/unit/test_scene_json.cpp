// Scene JSON: round trips, fidelity presets and one test per class of input error.
// Error tests assert the message's leading "<json.path>: expected ..." text, because
// that prefix is what a user reads to find the bad field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

#include "scene_json.h"

namespace jammap {
namespace {

using nlohmann::json;

// ---- Exact comparison of scenes (scene.h defines no operator==) ---------------------

auto fields(const ParticleSpec& p) { return std::tie(p.position, p.velocity, p.angular_velocity, p.diameter); }
auto fields(const SystemSpec& s) {
  return std::tie(s.box, s.phi, s.seed, s.size_distribution, s.small_fraction, s.size_ratio);
}
auto fields(const ContactSpec& c) {
  return std::tie(c.k_n, c.kt_over_kn, c.gamma_n, c.gamma_t, c.mu, c.cap, c.rotation);
}
auto fields(const PlateSpec& p) {
  return std::tie(p.enabled, p.construction, p.spacing, p.roughness, p.thickness, p.top_mass);
}
auto fields(const PrepareSpec& p) { return std::tie(p.phi_initial, p.t_grow, p.drag, p.ke_tol, p.t_relax_max); }
// Protocol structs are plain aggregates of doubles: equal bytes are a bitwise round
// trip, whatever the protocol (no per-protocol list to keep in step here).
void expect_same_protocol(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.protocol.index(), b.protocol.index());
  std::visit(
      [&](const auto& pa) {
        using P = std::decay_t<decltype(pa)>;
        if constexpr (!std::is_empty_v<P>) {  // NoStress: nothing to compare
          static_assert(std::is_trivially_copyable_v<P> && sizeof(P) % sizeof(double) == 0, "doubles only");
          EXPECT_EQ(std::memcmp(&pa, &std::get<P>(b.protocol), sizeof(P)), 0) << "protocol " << a.protocol.index();
        }
      },
      a.protocol);
  EXPECT_EQ(a.unused_protocol_numbers, b.unused_protocol_numbers);
}
auto fields(const IntegrationSpec& i) { return std::tie(i.dt, i.dt_over_tc, i.skin); }
auto fields(const StopSpec& s) { return std::tie(s.t_max, s.early, s.rule, s.jam_displacement, s.jam_velocity, s.jam_duration); }
auto fields(const OutputSpec& o) { return std::tie(o.series_interval, o.snapshot_interval, o.checkpoint_interval); }

// Bitwise-equal doubles: a round trip must not lose a single ulp.
void expect_same(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.fidelity, b.fidelity);
  EXPECT_EQ(fields(a.system), fields(b.system));
  ASSERT_EQ(a.system.particles.size(), b.system.particles.size());
  for (std::size_t i = 0; i < a.system.particles.size(); ++i) {
    EXPECT_EQ(fields(a.system.particles[i]), fields(b.system.particles[i])) << "particle " << i;
  }
  EXPECT_EQ(fields(a.contact), fields(b.contact));
  EXPECT_EQ(fields(a.plates), fields(b.plates));
  EXPECT_EQ(fields(a.prepare), fields(b.prepare));
  expect_same_protocol(a, b);
  EXPECT_EQ(fields(a.integration), fields(b.integration));
  EXPECT_EQ(fields(a.stop), fields(b.stop));
  EXPECT_EQ(fields(a.output), fields(b.output));
}

// Through text, as a run file stores it.
Scene round_trip(const Scene& s) { return scene_from_json(json::parse(scene_to_json(s).dump())); }

// ---- Error helpers ----------------------------------------------------------------

std::string error_of(const json& scene) {
  try {
    scene_from_json(scene);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string load_error_of(const std::string& path) {
  try {
    load_scene(path);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

// Every message is one line that starts with the expected path and expectation.
testing::AssertionResult message_starts_with(const std::string& message, std::string_view prefix) {
  if (!message.starts_with(prefix)) {
    return testing::AssertionFailure() << "message \"" << message << "\" does not start with \"" << prefix << "\"";
  }
  if (message.find('\n') != std::string::npos) {
    return testing::AssertionFailure() << "message \"" << message << "\" spans several lines";
  }
  return testing::AssertionSuccess();
}

testing::AssertionResult fails_with(const json& scene, std::string_view prefix) {
  return message_starts_with(error_of(scene), prefix);
}

bool contains(const std::string& text, std::string_view part) { return text.find(part) != std::string::npos; }

std::string write_temp_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// A scene in which every field differs from its default, grains included.
Scene unusual_scene() {
  Scene s;
  s.fidelity = "draft";
  s.system.box = {10.5, 11.25, 7.125};
  s.system.phi = 0.55;
  s.system.seed = 18446744073709551615ull;  // largest seed: must survive as an integer
  s.system.particles = {
      {{0.1, 0.2, 0.3}, {1.0 / 3, -2.5, 0}, {0, 0, 7.75}},
      {{10.4, 11.2, 7.125}, {0, 0, 0}, {-0.1, 1e-17, 3}},
  };
  s.contact = {1.5e5, 0.3, 12.5, 3.25, 0.45, CoulombCap::elastic, SpringRotation::project_rescale};
  s.plates = {false, PlateConstruction::packing, 0.95, 0.35, 2.25, 200};
  s.prepare = {0.15, 12, 2.5, 1e-10, 75};
  s.protocol = RotatingStress{0.01, 1e-4, 0.5, 1.25, 2.5, 100, 1.5, {SettleUntil::arrested, 60, 2e-3, 4}};
  s.unused_protocol_numbers = {{"sigma_max", 0.02}, {"rate", 0.03}};  // echoed, not used
  s.integration = {5e-5, 0.015, 0.3};
  s.stop = {40, true, StopRule::velocity, 0.02, 2e-5, 7};
  s.output = {0.05, 1.5, 20};
  return s;
}

// ---- Round trips ------------------------------------------------------------------

TEST(SceneJson, EmptyObjectGivesStructDefaults) { expect_same(scene_from_json(json::object()), Scene{}); }

TEST(SceneJson, DefaultsRoundTrip) { expect_same(round_trip(Scene{}), Scene{}); }

TEST(SceneJson, FullSceneRoundTrip) {
  const Scene s = unusual_scene();
  expect_same(round_trip(s), s);
}

TEST(SceneJson, WrittenSceneHasEverySectionAndEnumsAsStrings) {
  const json j = scene_to_json(unusual_scene());
  for (const char* key :
       {"fidelity", "system", "contact", "plates", "prepare", "protocol", "integration", "stop", "output"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["contact"]["cap"], "elastic");
  EXPECT_EQ(j["contact"]["rotation"], "project_rescale");
  EXPECT_EQ(j["protocol"]["type"], "rotate");
  EXPECT_FALSE(j["protocol"].contains("kind"));
  EXPECT_TRUE(j["system"]["seed"].is_number_unsigned());
}

TEST(SceneJson, NoFidelityKeyWhenNoPresetWasUsed) { EXPECT_FALSE(scene_to_json(Scene{}).contains("fidelity")); }

// ---- Fidelity presets -------------------------------------------------------------

TEST(SceneJson, DraftPresetFillsItsFields) {
  const Scene s = scene_from_json({{"fidelity", "draft"}});
  EXPECT_EQ(s.fidelity, "draft");
  EXPECT_EQ(s.system.box, (std::array<double, 3>{8, 8, 8}));
  EXPECT_EQ(s.contact.k_n, 2e4);
  EXPECT_DOUBLE_EQ(s.contact.gamma_n, 50 * std::sqrt(0.1));
  EXPECT_DOUBLE_EQ(s.integration.dt_over_tc, 1.0 / 25);
  EXPECT_EQ(s.contact.mu, ContactSpec{}.mu);  // untouched by the preset
}

TEST(SceneJson, PaperPresetFillsItsFields) {
  const Scene s = scene_from_json({{"fidelity", "paper"}});
  EXPECT_EQ(s.system.box, (std::array<double, 3>{16, 16, 8}));
  EXPECT_EQ(s.contact.k_n, 2e5);
  EXPECT_EQ(s.contact.gamma_n, 50);
  EXPECT_DOUBLE_EQ(s.integration.dt_over_tc, 1.0 / 50);
}

TEST(SceneJson, ExplicitValuesBeatThePreset) {
  const Scene s =
      scene_from_json({{"fidelity", "standard"}, {"system", {{"box", {12, 12, 6}}}}, {"contact", {{"k_n", 1e5}}}});
  EXPECT_EQ(s.system.box, (std::array<double, 3>{12, 12, 6}));
  EXPECT_EQ(s.contact.k_n, 1e5);
  EXPECT_DOUBLE_EQ(s.contact.gamma_n, 50 * std::sqrt(0.1));  // still the preset's
}

TEST(SceneJson, ExplicitDtSwitchesOffThePresetDtOverTc) {
  const Scene s = scene_from_json({{"fidelity", "paper"}, {"integration", {{"dt", 5e-5}}}});
  EXPECT_EQ(s.integration.dt, 5e-5);
  EXPECT_EQ(s.integration.dt_over_tc, 0);
}

TEST(SceneJson, ExplicitDtOverTcBeatsExplicitDt) {
  const Scene s = scene_from_json({{"fidelity", "paper"}, {"integration", {{"dt", 5e-5}, {"dt_over_tc", 0.01}}}});
  EXPECT_EQ(s.integration.dt, 5e-5);
  EXPECT_EQ(s.integration.dt_over_tc, 0.01);
}

TEST(SceneJson, PresetScenesRoundTrip) {
  for (const char* name : {"draft", "standard", "paper"}) {
    const Scene plain = scene_from_json({{"fidelity", name}});
    expect_same(round_trip(plain), plain);
    const Scene with_dt = scene_from_json({{"fidelity", name}, {"integration", {{"dt", 2e-5}}}});
    expect_same(round_trip(with_dt), with_dt);
  }
}

TEST(SceneJson, BadFidelityName) {
  EXPECT_TRUE(
      fails_with({{"fidelity", "fast"}}, "fidelity: expected one of \"draft\", \"standard\", \"paper\", got \"fast\""));
}

// ---- Unknown keys -----------------------------------------------------------------

TEST(SceneJsonErrors, UnknownTopLevelKey) {
  EXPECT_TRUE(fails_with({{"sytem", json::object()}},
                         "sytem: unknown key (expected one of fidelity, system, contact, plates, "
                         "prepare, protocol, integration, stop, output)"));
}

TEST(SceneJsonErrors, UnknownNestedKey) {
  EXPECT_TRUE(fails_with({{"contact", {{"k_nn", 1}}}},
                         "contact.k_nn: unknown key (expected one of k_n, kt_over_kn, gamma_n, "
                         "gamma_t, mu, cap, rotation, limit_damping, first_contact)"));
  EXPECT_TRUE(
      fails_with({{"protocol", {{"kind", "cycle"}}}}, "protocol.kind: unknown key (expected one of type, sigma,"));
}

TEST(SceneJsonErrors, UnknownParticleKey) {
  const json particle = {{"position", {1, 1, 1}}, {"mass", 2}};
  EXPECT_TRUE(fails_with({{"system", {{"particles", {particle}}}}},
                         "system.particles[0].mass: unknown key (expected one of position, "
                         "velocity, angular_velocity, fixed, diameter)"));
}

// ---- Wrong JSON types -------------------------------------------------------------

TEST(SceneJsonErrors, StringWhereANumberIsExpected) {
  EXPECT_TRUE(fails_with({{"system", {{"box", {16, 16, "a"}}}}}, "system.box[2]: expected a number > 0, got \"a\""));
}

TEST(SceneJsonErrors, BoolIsNotANumber) {
  EXPECT_TRUE(fails_with({{"contact", {{"mu", true}}}}, "contact.mu: expected a number >= 0, got true"));
}

TEST(SceneJsonErrors, IntegersAreNumbers) { EXPECT_EQ(scene_from_json({{"stop", {{"t_max", 3}}}}).stop.t_max, 3.0); }

TEST(SceneJsonErrors, SectionMustBeAnObject) {
  EXPECT_TRUE(fails_with({{"contact", 3}}, "contact: expected an object, got 3"));
  EXPECT_TRUE(fails_with(json::array(), "scene: expected a JSON object, got []"));
}

TEST(SceneJsonErrors, BoxMustHaveThreeEntries) {
  EXPECT_TRUE(fails_with({{"system", {{"box", {16, 16}}}}}, "system.box: expected an array of 3 numbers, got [16,16]"));
}

TEST(SceneJsonErrors, SeedMustBeANonNegativeInteger) {
  EXPECT_TRUE(fails_with({{"system", {{"seed", -1}}}}, "system.seed: expected a non-negative integer, got -1"));
  EXPECT_TRUE(fails_with({{"system", {{"seed", 1.5}}}}, "system.seed: expected a non-negative integer, got 1.5"));
}

TEST(SceneJsonErrors, FlagMustBeABool) {
  EXPECT_TRUE(fails_with({{"stop", {{"early", "yes"}}}}, "stop.early: expected true or false, got \"yes\""));
  EXPECT_TRUE(fails_with({{"stop", {{"rule", "speed"}}}}, "stop.rule: expected one of \"displacement\", \"velocity\", got \"speed\""));
}

TEST(SceneJsonErrors, NonFiniteNumber) {
  // Only a json built in code can hold infinity; the parser rejects 1e999 (SceneFile tests).
  const json j = {{"stop", {{"t_max", std::numeric_limits<double>::infinity()}}}};
  EXPECT_TRUE(fails_with(j, "stop.t_max: expected a finite number"));
}

// ---- Enumerations -----------------------------------------------------------------

TEST(SceneJson, EnumsFromStrings) {
  const Scene s = scene_from_json(
      {{"contact", {{"cap", "elastic"}, {"rotation", "project_rescale"}}}, {"protocol", {{"type", "none"}}}});
  EXPECT_EQ(s.contact.cap, CoulombCap::elastic);
  EXPECT_EQ(s.contact.rotation, SpringRotation::project_rescale);
  EXPECT_TRUE(std::holds_alternative<NoStress>(s.protocol));
}

TEST(SceneJsonErrors, BadEnumString) {
  EXPECT_TRUE(fails_with({{"contact", {{"cap", "plastic"}}}},
                         "contact.cap: expected one of \"total\", \"elastic\", got \"plastic\""));
  EXPECT_TRUE(fails_with({{"protocol", {{"type", "shear"}}}},
                         "protocol.type: expected one of \"none\", \"constant\", \"ramp\", "
                         "\"cycle\", \"rotate\", got \"shear\""));
  EXPECT_TRUE(fails_with({{"contact", {{"rotation", 1}}}}, "contact.rotation: expected one of"));
  EXPECT_TRUE(fails_with({{"plates", {{"construction", "lattice"}}}},
                         "plates.construction: expected one of \"layer\", \"packing\", got \"lattice\""));
}

TEST(SceneJsonErrors, PlateThickness) {
  EXPECT_TRUE(fails_with({{"plates", {{"construction", "packing"}, {"thickness", 0}}}},
                         "plates.thickness: expected a number in (0, 3], got 0"));
  EXPECT_TRUE(fails_with({{"plates", {{"construction", "packing"}, {"thickness", -1}}}},
                         "plates.thickness: expected a number in (0, 3], got -1"));
  EXPECT_TRUE(fails_with({{"plates", {{"construction", "packing"}, {"thickness", 3.5}}}},
                         "plates.thickness: expected a number in (0, 3], got 3.5"));
  EXPECT_TRUE(fails_with({{"plates", {{"thickness", "thick"}}}},
                         "plates.thickness: expected a number in (0, 3], got \"thick\""));
  const Scene s = scene_from_json({{"plates", {{"construction", "packing"}, {"thickness", 1.5}}}});
  EXPECT_EQ(s.plates.construction, PlateConstruction::packing);
  EXPECT_EQ(s.plates.thickness, 1.5);
  EXPECT_EQ(scene_from_json(json::object()).plates.construction, PlateConstruction::layer);  // today's plate stays the default
}

// ---- Ranges -----------------------------------------------------------------------

TEST(SceneJsonErrors, PhiOutOfRange) {
  EXPECT_TRUE(fails_with({{"system", {{"phi", 0.74}}}}, "system.phi: expected a number in (0, 0.74), got 0.74"));
  EXPECT_TRUE(fails_with({{"system", {{"phi", 0}}}}, "system.phi: expected a number in (0, 0.74), got 0"));
}

TEST(SceneJsonErrors, NegativeStiffness) {
  EXPECT_TRUE(fails_with({{"contact", {{"k_n", -1}}}}, "contact.k_n: expected a number > 0, got -1"));
}

TEST(SceneJsonErrors, OtherRanges) {
  EXPECT_TRUE(fails_with({{"plates", {{"spacing", 2.5}}}}, "plates.spacing: expected a number in (0, 2], got 2.5"));
  EXPECT_TRUE(
      fails_with({{"plates", {{"roughness", -0.1}}}}, "plates.roughness: expected a number in [0, 1], got -0.1"));
  EXPECT_TRUE(fails_with({{"integration", {{"skin", 0}}}}, "integration.skin: expected a number in (0, 1], got 0"));
  EXPECT_TRUE(
      fails_with({{"output", {{"series_interval", 0}}}}, "output.series_interval: expected a number > 0, got 0"));
  EXPECT_TRUE(fails_with({{"prepare", {{"phi_initial", 0.35}}}},
                         "prepare.phi_initial: expected a number in (0, 0.3], got 0.35"));
}

TEST(SceneJsonErrors, InitialPhiMustBeBelowTarget) {
  EXPECT_TRUE(fails_with({{"system", {{"phi", 0.05}}}},
                         "prepare.phi_initial: expected a number < system.phi = 0.05, got 0.1 (default)"));
}

TEST(SceneJsonErrors, PlatesNeedRoom) {
  EXPECT_TRUE(fails_with({{"system", {{"box", {16, 16, 1.5}}}}},
                         "system.box[2]: expected a number >= 2 with plates enabled, got 1.5"));
  const json no_plates = {{"system", {{"box", {16, 16, 1.5}}}}, {"plates", {{"enabled", false}}}};
  EXPECT_EQ(scene_from_json(no_plates).system.box[2], 1.5);
}

TEST(SceneJsonErrors, PeriodicEdgesSpanTwoInteractionRanges) {
  // Default skin 0.2: l_x, l_y >= 2 (1 + 0.2) = 2.4, with or without plates.
  const json narrow = {{"system", {{"box", {16, 2.2, 8}}}}, {"plates", false}};
  EXPECT_TRUE(fails_with(narrow, "system.box[1]: expected a number >= 2.4 (2 (D + integration.skin)"));
  const json wider_skin = {{"system", {{"box", {3, 3, 8}}}}, {"integration", {{"skin", 0.6}}}};
  EXPECT_TRUE(fails_with(wider_skin, "system.box[0]: expected a number >= 3.2"));
}

TEST(SceneJson, NullOrFalsePlatesMeanNoPlates) {
  EXPECT_FALSE(scene_from_json({{"plates", nullptr}}).plates.enabled);
  EXPECT_FALSE(scene_from_json({{"plates", false}}).plates.enabled);
  EXPECT_TRUE(fails_with({{"plates", true}}, "plates: expected an object, null or false, got true"));
}

// ---- Protocols --------------------------------------------------------------------

TEST(SceneJsonErrors, CycleNeedsPeakAndRate) {
  EXPECT_TRUE(fails_with({{"protocol", {{"type", "cycle"}}}},
                         "protocol.sigma_max: expected a number > 0 for protocol.type \"cycle\", "
                         "got 0 (default)"));
  EXPECT_TRUE(fails_with({{"protocol", {{"type", "cycle"}, {"sigma_max", 5e-4}}}},
                         "protocol.rate: expected a number > 0 for protocol.type \"cycle\""));
}

TEST(SceneJsonErrors, RotateNeedsAmplitudeAndPeriod) {
  EXPECT_TRUE(fails_with({{"protocol", {{"type", "rotate"}, {"sigma", 0.01}}}},
                         "protocol.delta_sigma: expected a number > 0 for protocol.type \"rotate\", "
                         "got 0 (default)"));
  EXPECT_TRUE(fails_with({{"protocol", {{"type", "rotate"}, {"delta_sigma", 1e-4}}}},
                         "protocol.period: expected a number > 0 for protocol.type \"rotate\""));
  EXPECT_TRUE(fails_with({{"protocol", {{"type", "rotate"}, {"delta_sigma", 1e-4}, {"period", 10}, {"t_settle", 5},
                                        {"t_ramp", 2}, {"t_hold", 6}}}},
                         "protocol.t_hold: expected a number >= protocol.t_settle + protocol.t_ramp = 7"));
}

// protocol.settle: rotate only, `until` one of its names, the latest end not before
// t_settle, and a run long enough for the settle (the loop moves its end with it).
TEST(SceneJsonErrors, SettleIsCheckedByField) {
  const json rotate = {{"type", "rotate"}, {"delta_sigma", 1e-4}, {"period", 10}, {"t_settle", 5}, {"t_hold", 5}};
  auto with = [&](const json& settle) {
    json p = rotate;
    p["settle"] = settle;
    return json{{"protocol", p}, {"stop", {{"t_max", 20}}}};
  };
  EXPECT_TRUE(fails_with(with({{"until", "jammed"}}),
                         "protocol.settle.until: expected one of \"time\", \"arrested\", got \"jammed\""));
  EXPECT_TRUE(fails_with(with({{"until", "arrested"}}),
                         "protocol.settle.max: expected a number >= protocol.t_settle = 5 (the latest end of the settle), got 0"));
  EXPECT_TRUE(fails_with(with({{"until", "arrested"}, {"max", 50}, {"displacement", 0}}),
                         "protocol.settle.displacement: expected a number > 0, got 0"));
  EXPECT_TRUE(fails_with(with({{"until", "arrested"}, {"max", 50}, {"wait", 1}}),
                         "protocol.settle.wait: unknown key (expected one of until, max, displacement, duration)"));
  EXPECT_TRUE(fails_with(with("arrested"), "protocol.settle: expected an object, got \"arrested\""));
  json short_run = with({{"until", "arrested"}, {"max", 50}});
  short_run["stop"]["t_max"] = 4;
  EXPECT_TRUE(fails_with(short_run, "stop.t_max: expected a number >= protocol.t_settle = 5"));
  EXPECT_TRUE(fails_with({{"protocol", {{"type", "constant"}, {"settle", {{"until", "arrested"}}}}}},
                         "protocol.settle: expected no settle for protocol.type \"constant\" (only \"rotate\" settles)"));
  // A good one reads, and the effective scene lists the settle of every rotate scene.
  const Scene good = scene_from_json(with({{"until", "arrested"}, {"max", 50}, {"displacement", 1e-4}, {"duration", 20}}));
  const SettleSpec& st = std::get<RotatingStress>(good.protocol).settle;
  EXPECT_EQ(st.until, SettleUntil::arrested);
  EXPECT_EQ(st.max, 50);
  EXPECT_EQ(st.displacement, 1e-4);
  EXPECT_EQ(st.duration, 20);
  EXPECT_EQ(scene_to_json(good)["protocol"]["settle"]["until"], "arrested");
  EXPECT_EQ(scene_to_json(scene_from_json({{"protocol", rotate}}))["protocol"]["settle"],
            (json{{"until", "time"}, {"max", 0.0}, {"displacement", 1e-2}, {"duration", 10.0}}));
}

TEST(SceneJsonErrors, RampNeedsPositiveStress) {
  EXPECT_TRUE(fails_with({{"protocol", {{"type", "ramp"}, {"sigma", -1}, {"rate", 1}}}},
                         "protocol.sigma: expected a number > 0 for protocol.type \"ramp\", got -1"));
}

TEST(SceneJson, ProtocolIgnoresNumbersItDoesNotUse) {
  const json j = {{"protocol", {{"type", "constant"}, {"sigma", 0.1}, {"rate", -5}}}};
  const Scene s = scene_from_json(j);
  EXPECT_EQ(std::get<ConstantStress>(s.protocol).sigma, 0.1);
  // Not the constant protocol's: unchecked, unused, but echoed by the effective scene.
  EXPECT_EQ(scene_to_json(s)["protocol"]["rate"], -5);
  const json complete = {{"protocol", {{"type", "rotate"}, {"sigma", 0.01}, {"delta_sigma", 1e-4}, {"period", 50}}}};
  EXPECT_EQ(std::get<RotatingStress>(scene_from_json(complete).protocol).period, 50);
}

// Every protocol number is in every effective scene (run files have always listed
// them all; jamana reads protocol.sigma of any run), at its default where the scene's
// protocol has no such number.
TEST(SceneJson, EffectiveSceneListsEveryProtocolNumber) {
  const json cycle = scene_to_json(scene_from_json({{"protocol", {{"type", "cycle"}, {"sigma_max", 1}, {"rate", 2}}}}));
  const json expected = {{"type", "cycle"}, {"sigma", 0.5}, {"sigma_max", 1.0}, {"rate", 2.0},
                         {"delta_sigma", 0.0}, {"t_settle", 0.0}, {"t_ramp", 0.0}, {"t_hold", 0.0},
                         {"period", 0.0}, {"turns", 1.0}};
  EXPECT_EQ(cycle["protocol"], expected);
}

// ---- Time step --------------------------------------------------------------------

// A duration must be a step count the run can hold: beyond 2^53 steps the counter is not
// exact (and ~9.2e18 overflows it: such a run used to record 0 steps and exit 0), under
// half a step there is no step at all (issue 19).
TEST(SceneJsonErrors, DurationsThatAreNoStepCount) {
  std::string m = error_of({{"stop", {{"t_max", 1e16}, {"early", true}}}});
  EXPECT_TRUE(message_starts_with(m, "stop.t_max: expected at most 2^53")) << m;
  EXPECT_TRUE(contains(m, "give a finite t_max with stop.early")) << m;
  EXPECT_TRUE(message_starts_with(error_of({{"stop", {{"t_max", 1e30}}}}), "stop.t_max: expected at most 2^53"));
  // A stiffness that makes the step tiny: the default t_max is then too many steps.
  m = error_of({{"fidelity", "paper"}, {"contact", {{"k_n", 1e300}}}});
  EXPECT_TRUE(message_starts_with(m, "stop.t_max: expected at most 2^53")) << m;
  m = error_of({{"stop", {{"t_max", 1e-6}}}});
  EXPECT_TRUE(message_starts_with(m, "stop.t_max: expected >= half a step")) << m;
  m = error_of({{"output", {{"series_interval", 1e25}}}});
  EXPECT_TRUE(message_starts_with(m, "output.series_interval: expected at most 2^53")) << m;
  // An interval under a step still means every step, as before.
  EXPECT_NO_THROW(scene_from_json({{"output", {{"series_interval", 1e-9}}}}));
  EXPECT_NO_THROW(scene_from_json({{"stop", {{"t_max", 9e11}}}}));
}

// Bound 2/(sqrt(12) omega_0), omega_0 = sqrt(2 k_n) = 632.456 at k_n = 2e5 (docs/physics.md §2).
TEST(SceneJsonErrors, DtAboveStabilityBound) {
  const std::string message = error_of({{"integration", {{"dt", 0.001}}}});
  EXPECT_TRUE(message_starts_with(message, "integration.dt: expected <= 9.129e-04"));
  EXPECT_TRUE(contains(message, "contact.k_n = 2e+05")) << message;
  EXPECT_TRUE(message.ends_with("got 0.001")) << message;
  // Just below the bound is accepted.
  EXPECT_NO_THROW(scene_from_json({{"integration", {{"dt", 9.12e-4}}}}));
}

TEST(SceneJsonErrors, DtBoundFollowsStiffness) {
  // Ten times softer springs: bound sqrt(10) times larger, 2.887e-03.
  const std::string message = error_of({{"contact", {{"k_n", 2e4}}}, {"integration", {{"dt", 0.003}}}});
  EXPECT_TRUE(message_starts_with(message, "integration.dt: expected <= 2.887e-03"));
}

// With t_c = 4.9712e-3 (docs/physics.md §2) the largest stable ratio is 9.1287e-4 / t_c = 0.1836.
TEST(SceneJsonErrors, DtOverTcAboveStabilityBound) {
  const std::string message = error_of({{"integration", {{"dt_over_tc", 0.5}}}});
  EXPECT_TRUE(message_starts_with(message, "integration.dt_over_tc: expected <= 1.836e-01"));
  EXPECT_TRUE(contains(message, "9.129e-04")) << message;
  EXPECT_TRUE(contains(message, "4.971e-03")) << message;
  EXPECT_NO_THROW(scene_from_json({{"integration", {{"dt_over_tc", 0.18}}}}));
}

TEST(SceneJsonErrors, DtOverTcNeedsACollisionTime) {
  // gamma_n > sqrt(8 k_n) = 1265 overdamps the contact: t_c does not exist.
  EXPECT_TRUE(fails_with({{"fidelity", "paper"}, {"contact", {{"gamma_n", 2000}}}},
                         "integration.dt_over_tc: expected 0 (no collision time"));
  const std::string message = error_of({{"fidelity", "paper"}, {"contact", {{"gamma_n", 2000}}}});
  EXPECT_TRUE(message.ends_with("got 0.02 (from fidelity \"paper\")")) << message;
}

// ---- Explicit particles -----------------------------------------------------------

json two_grains(double x0, double z1) {
  return {{"system",
           {{"box", {10, 10, 10}},
            {"particles", {{{"position", {x0, 5, 5}}, {"velocity", {0.5, 0, 0}}}, {{"position", {6, 5, z1}}}}}}},
          {"plates", {{"enabled", false}}}};
}

TEST(SceneJson, ParticlesWithOptionalVelocities) {
  const Scene s = scene_from_json(two_grains(4, 10));
  ASSERT_EQ(s.system.particles.size(), 2u);
  EXPECT_EQ(s.system.particles[0].velocity, (std::array<double, 3>{0.5, 0, 0}));
  EXPECT_EQ(s.system.particles[1].velocity, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(s.system.particles[1].angular_velocity, (std::array<double, 3>{0, 0, 0}));
}

TEST(SceneJson, PhiIsIgnoredWithParticles) {
  json j = two_grains(4, 5);
  j["system"]["phi"] = 0.9;
  EXPECT_EQ(scene_from_json(j).system.phi, 0.9);
}

TEST(SceneJsonErrors, ParticlesOutsideBox) {
  // x is periodic: x = l_x is the next image's x = 0, so it is outside.
  EXPECT_TRUE(fails_with(two_grains(10, 5),
                         "system.particles[0].position[0]: expected a number in [0, 10) (inside "
                         "system.box), got 10"));
  EXPECT_TRUE(fails_with(two_grains(-0.5, 5), "system.particles[0].position[0]: expected"));
  // z is bounded by the plate surfaces: l_z itself is allowed, beyond it is not.
  EXPECT_TRUE(fails_with(two_grains(4, 10.5),
                         "system.particles[1].position[2]: expected a number in [0, 10] (inside "
                         "system.box), got 10.5"));
}

TEST(SceneJsonErrors, ParticleNeedsPosition) {
  EXPECT_TRUE(fails_with({{"system", {{"particles", {{{"velocity", {1, 0, 0}}}}}}}},
                         "system.particles[0].position: expected an array of 3 numbers, got nothing"));
  EXPECT_TRUE(
      fails_with({{"system", {{"particles", 3}}}}, "system.particles: expected an array of particle objects, got 3"));
}

// ---- Files ------------------------------------------------------------------------

TEST(SceneFile, LoadsAValidFile) {
  const std::string path = write_temp_file("scene_ok.json", R"({"stop": {"t_max": 2}})");
  EXPECT_EQ(load_scene(path).stop.t_max, 2);
  std::remove(path.c_str());
}

TEST(SceneFile, InvalidJson) {
  const std::string path = write_temp_file("scene_bad.json", "{\n  \"system\": {\"phi\": 0.6,}\n}\n");
  const std::string message = load_error_of(path);
  EXPECT_TRUE(message_starts_with(message, path + ": invalid JSON: parse error at line 2"));
  std::remove(path.c_str());
}

TEST(SceneFile, NumberOverflowIsInvalidJson) {
  const std::string path = write_temp_file("scene_overflow.json", R"({"stop": {"t_max": 1e999}})");
  const std::string message = load_error_of(path);
  EXPECT_TRUE(message_starts_with(message, path + ": invalid JSON: number overflow"));
  std::remove(path.c_str());
}

TEST(SceneFile, MissingFile) {
  const std::string path = testing::TempDir() + "no_such_scene.json";
  EXPECT_EQ(load_error_of(path), path + ": cannot open");
}

TEST(SceneFile, ValidationErrorsPassThrough) {
  const std::string path = write_temp_file("scene_range.json", R"({"contact": {"k_n": 0}})");
  EXPECT_TRUE(message_starts_with(load_error_of(path), "contact.k_n: expected a number > 0, got 0"));
  std::remove(path.c_str());
}

#ifdef JAMMAP_SOURCE_DIR
TEST(SceneExamples, CollisionExample) {
  const Scene s = load_scene(std::string(JAMMAP_SOURCE_DIR) + "/examples/collision.json");
  ASSERT_EQ(s.system.particles.size(), 2u);
  EXPECT_FALSE(s.plates.enabled);
  EXPECT_EQ(s.contact.mu, 0);
  EXPECT_TRUE(std::holds_alternative<NoStress>(s.protocol));
  const auto& a = s.system.particles[0];
  const auto& b = s.system.particles[1];
  EXPECT_DOUBLE_EQ(a.velocity[0] - b.velocity[0], 1.0);  // head-on at relative speed 1
  EXPECT_EQ(s.integration.dt, 1e-4);
  EXPECT_EQ(s.integration.dt_over_tc, 0);
}

TEST(SceneExamples, ShearExample) {
  const Scene s = load_scene(std::string(JAMMAP_SOURCE_DIR) + "/examples/shear.json");
  EXPECT_EQ(s.system.box, (std::array<double, 3>{16, 16, 8}));
  EXPECT_EQ(s.system.phi, 0.62);
  EXPECT_TRUE(s.plates.enabled);
  EXPECT_EQ(std::get<ConstantStress>(s.protocol).sigma, 0.5);
  EXPECT_NEAR(s.stop.t_max / s.integration.dt, 5000, 1e-9);
}
#endif

}  // namespace
}  // namespace jammap
