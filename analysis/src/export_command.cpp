// jamana export RUN.h5 -o OUT.xyz [--snapshot K]
//
// A run file's snapshots as extended XYZ (the format OVITO, VMD through its molfile
// plugin, and ASE read), for looking at a run. One frame per snapshot, every particle
// of it: the grains, then the bottom-plate and top-plate spheres, then the fixed
// grains, in the run file's id order. Columns (docs/analysis.md, "export"):
//   species X (ASE's dummy element, so readers that insist on elements accept it),
//   pos, radius, velo, forces, omega, id, kind (grain | bottom | top | fixed).
// The forces are the contact forces of the snapshot summed per particle (action on i,
// reaction on j), which is what the engine integrated at that step, the applied stress
// on the top plate and the preparation's drag excepted.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.h"
#include "commands.h"
#include "run_file_reader.h"

namespace jammap::analysis {

namespace {

// Shortest text that reads back to the same double (%.17g is always exact).
void put(std::ostringstream& out, double x) {
  char text[32];
  std::snprintf(text, sizeof text, " %.17g", x);
  out << text;
}

void put3(std::ostringstream& out, const Triple& v) {
  for (double x : v) put(out, x);
}

// pbc: x and y always periodic; z when the scene's box is (system.periodic_z).
void write_frame(std::ostringstream& out, const Snapshot& snap, bool periodic_z) {
  const StateRecord& s = snap.network.state;
  const std::size_t n = s.position.size(), nb = s.bottom_plate.size(), nt = s.top_plate_reference.size();
  const std::size_t nf = s.fixed_grains.size();
  const std::size_t total = n + nb + nt + nf;

  std::vector<Triple> force(total, Triple{0, 0, 0});
  for (const ContactRecord& c : snap.network.contacts) {
    const auto i = static_cast<std::size_t>(c.pair[0]), j = static_cast<std::size_t>(c.pair[1]);
    for (int a = 0; a < 3; ++a) {
      const double f = c.normal_force[a] + c.tangential_force[a];
      force[i][a] += f;
      force[j][a] -= f;
    }
  }

  out << total << '\n';
  char lattice[128];
  std::snprintf(lattice, sizeof lattice, "Lattice=\"%.17g 0 0 0 %.17g 0 0 0 %.17g\"", s.box[0], s.box[1], s.box[2]);
  out << lattice;
  out << " Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:forces:R:3:omega:R:3:id:I:1:kind:S:1";
  char head[96];
  std::snprintf(head, sizeof head, " Time=%.17g Step=%lld", s.time, static_cast<long long>(s.step));
  out << head << " pbc=\"T T " << (periodic_z ? 'T' : 'F') << "\"\n";

  const Triple zero{0, 0, 0};
  auto line = [&](std::size_t id, const Triple& pos, double radius, const Triple& v, const Triple& w,
                  const char* kind) {
    out << 'X';
    put3(out, pos);
    put(out, radius);
    put3(out, v);
    put3(out, force[id]);
    put3(out, w);
    out << ' ' << id << ' ' << kind << '\n';
  };
  for (std::size_t i = 0; i < n; ++i)
    line(i, s.position[i], 0.5 * snap.grain_diameters[i], s.velocity[i], s.angular_velocity[i], "grain");
  // Plate spheres have diameter D (plates.h).
  for (std::size_t k = 0; k < nb; ++k) line(n + k, s.bottom_plate[k], 0.5, zero, zero, "bottom");
  const Triple plate_velocity{s.top.velocity[0], s.top.velocity[1], 0};
  for (std::size_t k = 0; k < nt; ++k) {
    Triple p = s.top_plate_reference[k];
    for (int a = 0; a < 2; ++a) {
      p[a] += s.top.frac[a];
      p[a] -= s.box[a] * std::floor(p[a] / s.box[a]);  // into the box, as the engine places it
    }
    line(n + nb + k, p, 0.5, plate_velocity, zero, "top");
  }
  // Fixed grains: their own diameters when the file has them (sized scenes), else D.
  for (std::size_t k = 0; k < nf; ++k)
    line(n + nb + nt + k, s.fixed_grains[k], s.fixed_diameter.empty() ? 0.5 : 0.5 * s.fixed_diameter[k], zero, zero,
         "fixed");
}

}  // namespace

int export_command(const CommandArgs& args) {
  const CommandLine cli(args, {{"snapshot", NAN}});
  if (cli.positional().size() != 1) {
    throw UsageError("export: expected one run file, got " + std::to_string(cli.positional().size()));
  }
  if (cli.output_path().empty()) throw UsageError("export: expected -o OUT.xyz (the export is not JSON)");
  if (cli.human()) throw UsageError("export: --human has nothing to summarise (the export goes to -o)");
  const double k = cli.number("snapshot");
  if (!std::isnan(k) && k != std::floor(k)) throw UsageError("--snapshot: expected an integer, got " + std::to_string(k));

  const std::string& path = cli.positional()[0];
  const RunFileReader in(path);
  const bool periodic_z = in.scene().system.periodic_z;
  std::ostringstream out;
  if (std::isnan(k)) {
    const long frames = static_cast<long>(in.snapshot_count());
    for (long f = 0; f < frames; ++f) write_frame(out, in.snapshot(f), periodic_z);
  } else {
    write_frame(out, in.snapshot(static_cast<long>(k)), periodic_z);
  }
  write_file_atomically(cli.output_path(), out.str());
  return 0;
}

}  // namespace jammap::analysis
