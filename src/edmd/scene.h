/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the scene (what to simulate)

   A scene file is "key value" text, one pair a line, '#' starts a comment.
   Every key is listed in docs/edmd.md; Scene::set() is the one parser, used
   by the scene file, the CLI's --set and the Python binding alike.  The
   keys are one table in scene.cpp (KEYS): each key's parser, its line in
   to_text(), its place in keys() and what problem() checks of it follow
   from its row, so a key is spelled once.
   Features are off unless the scene asks: gravity 0, no lid, no swimmer.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_SCENE_H
#define SANDSWIM_EDMD_SCENE_H

#include "stroke.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sandswim {
namespace edmd {

  // any bad input: the message names the file, line, key or value
  class InputError : public std::runtime_error {
   public:
    using std::runtime_error::runtime_error;
  };

  // an output file could not be written, flushed or closed: the message
  // names the file (the CLI exits 1, as for bad input)
  class IOError : public std::runtime_error {
   public:
    using std::runtime_error::runtime_error;
  };

  // the collapse / Zeno watchdog fired
  class WatchdogError : public std::runtime_error {
   public:
    using std::runtime_error::runtime_error;
  };

  struct Scene {
    // input
    std::string data_file;    // LAMMPS data file (atom_style sphere), relative to the scene
    // the data file's density column: VOLUME, m = rho pi d^3/6 (LAMMPS
    // read_data); AREA, m = rho pi d^2/4 (model: stroke.h)
    DataDensity mass_rule = DataDensity::VOLUME;
    // the bed tool's info file (data.X.lmp): lid_height, lid_density,
    // anterior, posterior and dplus from it unless the scene sets them
    std::string bed_info;
    std::string bed_info_origin;    // "file:line" of the bed_info key, for messages

    // box: periodic in x always; in y periodic or a floor (optionally a lid)
    bool periodic_y = false;
    double wall_bottom = 0.0;    // floor height; default: the data file's ylo
    bool wall_bottom_set = false;

    // physics
    double gravity = 0.0;
    double restitution_grain = PaperDefaults::SAND_RESTITUTION;
    double restitution_swimmer = PaperDefaults::SWIMMER_RESTITUTION;
    double restitution_wall = 1.0;
    double lid_restitution = 1.0;     // key lid_restitution (alias restitution_lid)
    double tc = PaperDefaults::TC;    // TC model window; 0 switches it off
    // the slow-impact rule, another cure of inelastic collapse: a collision
    // whose normal approach speed is below this is elastic (0: off)
    double elastic_below = 0.0;

    // heavy lid
    bool lid = false;
    double lid_density = PaperDefaults::LID_LINE_DENSITY;    // mass per unit width
    double lid_height = 0.0;                                 // default: touching the highest disk
    bool lid_height_set = false;
    double lid_velocity = 0.0;

    // swimmer (atom IDs of the data file)
    bool swimmer = false;
    long anterior = -1;
    long posterior = -1;
    StrokeParams stroke;    // dplus and period required; others default to the paper's
    bool dminus_set = false, lminus_set = false, lplus_set = false;
    double bond_k = PaperDefaults::BOND_K;
    double swimmer_density = PaperDefaults::SWIMMER_DENSITY;
    SwimmerMass swimmer_mass = SwimmerMass::AREA;    // the model's rule (stroke.h)
    double bond_dt = 0.0;    // kick interval; 0 = automatic (2 pi / omega / 64)
    double start = 0.0;      // time the stroke clock starts (key start, alias swimmer_start)

    // the driven disk (atom ID of the data file): it moves at (driven_vx,
    // driven_vy) whatever hits it, without gravity (docs/edmd.md)
    long driven = -1;
    double driven_vx = 0.0, driven_vy = 0.0;
    double driven_shell = 0.0;    // 0 = automatic
    // every momentum_every time units the grains' mean x velocity is
    // removed (0 = never): holds a bed that the driven disk would otherwise
    // drag along (the DEM's fix momentum N linear 1 0 0)
    double momentum_every = 0.0;

    // numerics
    double shell = 0.0;            // neighbour-list shell of grains; 0 = automatic
    double swimmer_shell = 0.0;    // 0 = automatic
    double lid_shell = 0.0;        // 0 = automatic
    double watchdog_window = 1.0e-6;
    long watchdog_events = 1000;
    // global runaway watchdog: every watchdog_block events (0 = 20 per slot,
    // at least 1e5) the block's event rate may exceed the running average
    // rate by watchdog_rate at most, and the time must advance by more than
    // watchdog_stall
    long watchdog_block = 0;
    double watchdog_rate = 1.0e4;
    double watchdog_stall = 1.0e-9;
    std::string initial_overlap = "error";    // error | shrink | relax (move apart, then shrink)
    double overlap_tolerance = 1.0e-10;       // relative to the contact distance

    // initial velocities: temperature < 0 keeps the data file's
    double temperature = -1.0;
    uint64_t seed = 20240611;

    // run and output (times are absolute; intervals 0 = off)
    double run_time = 0.0;
    double dump_every = 0.0;
    std::string dump_file;
    std::string strokes_file;
    double thermo_every = 0.0;
    std::string thermo_file;    // empty: standard output
    double checkpoint_every = 0.0;
    std::string checkpoint_file;

    std::string base_dir;    // directory of the scene file; relative paths resolve here

    // the canonical keys set so far (set(), from any entry point)
    std::vector<std::string> given;
    bool has(const std::string &key) const;

    // set one key from text; throws InputError naming key and value
    void set(const std::string &key, const std::string &value);
    // fill what the scene does not set from bed_info (resolved like data);
    // a missing file or a bad line is an InputError naming file:line
    void apply_bed_info();
    // the swimmer's stroke with paper defaults filled in
    StrokeParams stroke_params() const;
    // empty when consistent, else a message
    std::string problem() const;
    // "key value" lines that reproduce this scene (checkpoints store it)
    std::string to_text() const;
    // the keys whose to_text() value differs from other's, but those in
    // ignore: "key V (OTHER_NAME: W)" joined by "; ", empty when none
    std::string differences(const Scene &other, const std::string &other_name,
                            const std::vector<std::string> &ignore = {}) const;
    std::string resolve(const std::string &path) const;

    static Scene from_text(const std::string &text, const std::string &name = "scene");
    static Scene from_file(const std::string &path);
    static std::vector<std::string> keys();
    // the canonical name of a key: an alias's (swimmer_start -> start,
    // restitution_lid -> lid_restitution), else the key itself
    static std::string canonical(const std::string &key);
  };

}    // namespace edmd
}    // namespace sandswim

#endif
