/* ----------------------------------------------------------------------
   sandswim - the event-driven (EDMD) reference engine for hard disks

   The paper's own method: smooth hard disks with exact flights between
   events, gravity, restitution per pair class, the TC model, a periodic
   x, a floor, an optional heavy lid and the Pushme-Pullyou swimmer whose
   disks grow and shrink at the stroke's rates (src/model/stroke.h).
   docs/edmd.md is the reference: units, algorithms, estimators, files.

     sandswim::edmd::Engine e(scene, data);
     e.run(100.0);              // with the scene's dumps and strokes
     auto E = e.energy();       // E.residual closes to round-off
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_EDMD_H
#define SANDSWIM_EDMD_EDMD_H

#include "data_file.h"
#include "scene.h"
#include "stroke_file.h"

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sandswim {
namespace edmd {

  struct State;

  // energy terms at the current time (gravitational energies from the box ylo)
  struct EnergyTerms {
    double kinetic = 0.0;      // disks, swimmer included
    double potential = 0.0;    // m g y of the disks
    double lid_kinetic = 0.0;
    double lid_potential = 0.0;
    double bond = 0.0;              // K/2 (L - L0)^2
    double dissipated = 0.0;        // lost in inelastic collisions
    double work_inflation = 0.0;    // actuator: sum of J d(sigma)/dt at swimmer contacts
    double work_bond = 0.0;         // actuator: bond kicks' energy + bond energy change
    double mass_change = 0.0;       // energy created by the mass following the area
    double work_driven = 0.0;       // the drive's work on the grains (driven disk)
    double momentum_sink = 0.0;     // kinetic energy the momentum sink took (momentum_every)
    double initial = 0.0;           // total at the start
    // (kinetic + potential + lid + bond + dissipated + momentum_sink)
    //   - (initial + swimmer work + work_driven);
    // the driven disk itself is in none of the terms
    double residual = 0.0;

    double total() const { return kinetic + potential + lid_kinetic + lid_potential + bond; }
    double swimmer_work() const { return work_inflation + work_bond + mass_change; }
  };

  struct Counters {
    uint64_t events = 0;                 // all popped events
    uint64_t collisions = 0;             // disk-disk collisions
    uint64_t wall = 0;                   // floor collisions
    uint64_t lid = 0;                    // lid collisions
    uint64_t rebuilds = 0;               // neighbour-list rebuilds (shell exits)
    uint64_t stale = 0;                  // events invalidated by a partner's collision
    uint64_t clock = 0;                  // swimmer clock (rate changes and kicks)
    uint64_t kicks = 0;                  // bond kicks
    uint64_t tc_elastic = 0;             // collisions made elastic by the TC model
    uint64_t slow_elastic = 0;           // ... by the slow-impact rule (elastic_below)
    uint64_t null = 0;                   // predicted contacts found separating (round-off)
    uint64_t swimmer = 0;                // collisions involving a swimmer disk
    uint64_t driven = 0;                 // grain collisions with the driven disk (not in collisions)
    double max_contact_overlap = 0.0;    // largest (sigma - |dr|)/sigma at a collision
  };

  // the driven disk (scene keys driven, driven_vx, driven_vy): its state and
  // what the grains gave it since t = 0; the mean force on it over a window
  // is the change of impulse over the window's length
  struct DrivenInfo {
    bool on = false;
    long id = -1;
    double position[2] = {0.0, 0.0};     // in the box
    double unwrapped[2] = {0.0, 0.0};    // with the periodic images crossed
    double velocity[2] = {0.0, 0.0};
    double diameter = 0.0;
    double impulse[2] = {0.0, 0.0};    // momentum the grains gave the disk
    double work = 0.0;                 // the drive's work on the grains (= -impulse.velocity)
    uint64_t collisions = 0;
    double sink_momentum = 0.0;    // x momentum the momentum sink took from the grains
  };

  // swimmer bookkeeping beyond the per-stroke rows
  struct SwimmerInfo {
    bool on = false;
    int phase = 0;       // phase_number() (outputs.h): 1..4 = A..D, 0 before the clock starts
    long strokes = 0;    // completed strokes
    double bond_dt = 0.0;
    double length = 0.0, l0 = 0.0, da = 0.0, dp = 0.0;
    double va[2] = {0.0, 0.0}, vp[2] = {0.0, 0.0};    // anterior, posterior velocity
    double tension = 0.0;                             // K (L - L0)
    double bond_energy = 0.0;                         // K/2 (L - L0)^2
    double work[2] = {0.0, 0.0};           // on the surroundings since the start, per disk
    double translation[2] = {0.0, 0.0};    // its translation part
    double inflation[2] = {0.0, 0.0};      // its inflation part
    double work_phase[2][4] = {{0.0}};     // per disk and phase since the clock start (ledger)
    StrokeRecord last;                     // the last completed stroke (ledger)
  };

  // pressures over the virial window (since reset_virial()); NaN where there
  // is no such wall (floor: periodic y; lid: none; virial: a free surface)
  struct Pressures {
    double window = 0.0;    // length of the window in time units
    double floor = NAN;     // momentum given by the floor per unit time and length
    double lid = NAN;       // momentum given by the lid per unit time and length
    // normal collision-virial pressure (KE + sum sigma J n_y^2 / dt) / (Lx h),
    // h = Ly (periodic) or lid - floor - mean diameter (the centres' room):
    // floor and lid equal it in a steady state at g = 0 (exact for one size)
    double virial = NAN;
  };

  struct OverlapReport {
    double worst = 0.0;    // largest (sigma - |dr|) / sigma, <= 0 when none overlap
    long id_a = -1, id_b = -1;
    long pairs = 0;    // pairs overlapping beyond the tolerance
  };

  class Engine {
   public:
    Engine(const Scene &scene, const DataFile &data);
    ~Engine();
    Engine(Engine &&) noexcept;
    Engine &operator=(Engine &&) noexcept;

    // the scene file and the data file it names
    static Engine from_scene_file(const std::string &path);
    // every load-time check of Engine(scene, data) (the bed info, the scene's
    // problem(), setup's checks of the data against the scene), without opening
    // an output file or running: what `python -m sandswim.scene check` runs
    static void check(const Scene &scene, const DataFile &data);
    static Engine load_checkpoint(const std::string &path);

    // advance to absolute time t processing events only (no output)
    void run_until(double t);
    // advance by `duration` with the scene's dumps, thermo and checkpoints
    void run(double duration);
    // advance to the scene's run_time with its outputs
    void run_scene();

    double time() const;
    int size() const;
    const Scene &scene() const;
    double box_width() const;

    // per-disk arrays at the current time, in the data file's order and coordinates
    std::vector<long> ids() const;
    std::vector<int> types() const;
    std::vector<double> positions() const;    // x0 y0 x1 y1 ...
    std::vector<double> unwrapped() const;    // with periodic images added
    std::vector<double> velocities() const;
    std::vector<double> radii() const;
    std::vector<double> masses() const;

    EnergyTerms energy() const;
    Counters counters() const;
    SwimmerInfo swimmer() const;
    DrivenInfo driven() const;
    const std::vector<StrokeRecord> &strokes() const;
    StrokeParams stroke_params() const;
    double lid_height() const;
    double lid_velocity() const;

    // collision-virial pressure over the window since reset_virial():
    // P = (N T + sum sigma J / (2 dt)) / A with T = KE/N (2D, k_B = 1)
    double virial_sum() const;
    double virial_window() const;
    void reset_virial();
    double compressibility() const;    // Z = P A / (N T)
    // floor, lid and normal virial pressures over the same window
    Pressures pressures() const;

    OverlapReport check_overlaps(double tolerance = 0.0) const;
    // calendar order and neighbour-list symmetry (tests)
    std::string check_invariants() const;

    void write_dump(const std::string &path, bool append) const;
    void save_checkpoint(const std::string &path) const;
    // close the output files, checking each (IOError names the file); the
    // destructor closes them too, but cannot report a failure
    void finish();
    std::string log() const;

    // the event loop has only the effects the scene uses (gravity, walls,
    // swimmer, dissipation); kernel() names them, e.g. "flat" or
    // "gravity walls swimmer dissipation".  The general kernel has walls,
    // swimmer and dissipation compiled in and switched at run time: it takes
    // the same trajectory bit for bit, and exists for benchmarks (what the
    // specialisation saves) and tests
    std::string kernel() const;
    void use_general_kernel(bool on);
    // the gravity kernel even when g = 0 (benchmarks: what gravity arithmetic costs)
    void use_gravity_kernel(bool on);

   private:
    Engine();
    void setup(const DataFile &data);
    void open_outputs(bool append);
    void thermo_line(bool header);
    std::unique_ptr<State> s_;
  };

}    // namespace edmd
}    // namespace sandswim

#endif
