/* ----------------------------------------------------------------------
   sandswim - the names of what both engines report, one table each, and
   the one phase numbering every output uses:
     phase 1, 2, 3, 4 = A, B, C, D;  0 before the stroke clock starts.
   (Code counts phases 0..3 internally; phase_number() is the only bridge.)

   - STROKE_COLUMNS: the per-stroke file's columns (stroke_file.h), the
     keys of the EDMD binding's Engine.strokes() and of the Python reader.
   - SWIMMER_OUTPUTS: fix swimmer's global vector, f_ID[n] = entry n-1; the
     EDMD binding's Engine.swimmer() reports the entries it has under the
     same names.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_OUTPUTS_H
#define SANDSWIM_MODEL_OUTPUTS_H

namespace sandswim {

static constexpr int NPHASE = 4;
static constexpr int PHASE_BEFORE_START = 0;

// phase index 0..3 (A..D), or -1 before the clock starts -> reported number
inline constexpr int phase_number(int phase_index)
{
  return phase_index < 0 ? PHASE_BEFORE_START : phase_index + 1;
}

inline constexpr char phase_letter(int phase_index)
{
  return "ABCD"[phase_index];
}

/* ----------------------------------------------------------------------
   the per-stroke file's columns
------------------------------------------------------------------------- */

enum StrokeColumn {
  COL_STROKE = 0,                  // 1-based index of the completed stroke
  COL_TIME,                        // simulation time at the end of the stroke
  COL_DX,                          // midpoint displacement along the swimming direction
  COL_W,                           // net work of both disks on the surroundings
  COL_V,                           // dx / 4T
  COL_E,                           // S dx / W  (0 when W = 0)
  COL_F,                           // D+ / 4T
  COL_WA_A,                        // anterior's work in phase A .. D
  COL_WP_A = COL_WA_A + NPHASE,    // posterior's
  COL_W_ACTUATOR = COL_WP_A + NPHASE,
  NCOLUMN
};

static constexpr const char *STROKE_COLUMNS[NCOLUMN] = {
    "stroke", "time", "dx",   "W",    "V",    "E",    "F",    "WA_A",
    "WA_B",   "WA_C", "WA_D", "WP_A", "WP_B", "WP_C", "WP_D", "W_actuator"};

/* ----------------------------------------------------------------------
   the swimmer's global outputs (fix swimmer: f_ID[n] is entry n - 1)
------------------------------------------------------------------------- */

enum SwimmerOutput {
  OUT_STROKE = 0,                      // completed strokes
  OUT_PHASE,                           // phase_number(): 1..4 = A..D, 0 before the start
  OUT_L,                               // bond length L
  OUT_L0,                              // natural length L0(t)
  OUT_DA,                              // anterior diameter D_A(t)
  OUT_DP,                              // posterior diameter D_P(t)
  OUT_VA,                              // anterior velocity (3)
  OUT_VP = OUT_VA + 3,                 // posterior velocity (3)
  OUT_PA = OUT_VP + 3,                 // anterior power on the surroundings
  OUT_PP,                              // posterior power
  OUT_WORK_A,                          // anterior's work in phases A..D since the clock start (4)
  OUT_WORK_P = OUT_WORK_A + NPHASE,    // posterior's (4)
  OUT_DX = OUT_WORK_P + NPHASE,        // the last completed stroke: dx ...
  OUT_W,                               // ... W
  OUT_V,                               // ... V
  OUT_E,                               // ... E
  OUT_F,                               // F = D+/4T
  OUT_W_ACTUATOR,                      // actuator work since the clock start
  OUT_E_MASS,                          // kinetic energy change from mass following area
  OUT_E_BOND,                          // bond energy now
  OUT_E_CONTACT,                       // contact energy of the swimmer's contacts now
  OUT_CONTACTS,                        // number of the swimmer's contacts now
  OUT_W_TRANSLATE,                     // translation work of both disks, cumulative
  OUT_W_INFLATE,                       // inflation work of both disks, cumulative
  OUT_W_ACTUATOR_LAST,                 // actuator work of the last completed stroke
  OUT_TENSION,                         // bond tension K (L - L0)
  OUT_LAST_WORK_A,                     // the last completed stroke's WA_A..WA_D (4)
  OUT_LAST_WORK_P = OUT_LAST_WORK_A + NPHASE,    // ... WP_A..WP_D (4)
  OUT_TIME_SPENT = OUT_LAST_WORK_P + NPHASE,     // wall time in the swimmer's code, this rank
  NSWIMMER_OUTPUT
};

static constexpr const char *SWIMMER_OUTPUTS[NSWIMMER_OUTPUT] = {
    "stroke",      "phase",      "L",          "L0",
    "D_A",         "D_P",        "vA_x",       "vA_y",
    "vA_z",        "vP_x",       "vP_y",       "vP_z",
    "P_A",         "P_P",        "WA_A_total", "WA_B_total",
    "WA_C_total",  "WA_D_total", "WP_A_total", "WP_B_total",
    "WP_C_total",  "WP_D_total", "dx",         "W",
    "V",           "E",          "F",          "W_actuator_total",
    "E_mass",      "E_bond",     "E_contact",  "contacts",
    "W_translate", "W_inflate",  "W_actuator", "tension",
    "WA_A",        "WA_B",       "WA_C",       "WA_D",
    "WP_A",        "WP_B",       "WP_C",       "WP_D",
    "time_spent"};

}    // namespace sandswim

#endif
