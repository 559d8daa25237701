/* ----------------------------------------------------------------------
   sandswim._model - the model of src/model/ (header-only) for Python.
   The Python package takes every paper constant, derivation, mass rule,
   contact formula, output name and the stroke-file writer from here, so
   it computes nothing the engines compute differently.
------------------------------------------------------------------------- */

#include "bed_info.h"
#include "contact.h"
#include "ledger.h"
#include "output_bounds.h"
#include "outputs.h"
#include "paper.h"
#include "presets.h"
#include "stroke.h"
#include "stroke_file.h"
#include "text.h"

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace sandswim;

namespace {

// an error message of the model (empty = fine) as OSError
void raise_os_error(const std::string &why)
{
  if (why.empty()) return;
  PyErr_SetString(PyExc_OSError, why.c_str());
  throw py::error_already_set();
}

void check_phase(int phase)
{
  if (phase < 0 || phase >= NPHASE)
    throw py::index_error("phase index " + std::to_string(phase) + " must be 0..3 (A..D)");
}

void check_disk(int disk)
{
  if (disk < 0 || disk >= StrokeLedger::NDISK)
    throw py::index_error("disk " + std::to_string(disk) +
                          " must be 0 (anterior) or 1 (posterior)");
}

double nan_if_none(const std::optional<double> &v)
{
  return v ? *v : std::numeric_limits<double>::quiet_NaN();
}

py::dict params_dict(const StrokeParams &p)
{
  py::dict d;
  d["dplus"] = p.dplus;
  d["dminus"] = p.dminus;
  d["lminus"] = p.lminus;
  d["lplus"] = p.lplus;
  d["period"] = p.period;
  d["deflate"] = p.deflate;
  return d;
}

py::dict state_dict(const StrokeState &s)
{
  py::dict d;
  d["stroke"] = s.stroke;
  d["phase"] = phase_number(s.phase);
  d["tphase"] = s.tphase;
  d["L0"] = s.l0;
  d["D_A"] = s.da;
  d["D_P"] = s.dp;
  d["L0_rate"] = s.l0_rate;
  d["D_A_rate"] = s.da_rate;
  d["D_P_rate"] = s.dp_rate;
  return d;
}

py::tuple names(const char *const *first, int n)
{
  py::tuple t(n);
  for (int i = 0; i < n; ++i) t[i] = py::str(first[i]);
  return t;
}

std::vector<std::vector<double>> work_rows(const double (&w)[2][4])
{
  return {{w[0][0], w[0][1], w[0][2], w[0][3]}, {w[1][0], w[1][1], w[1][2], w[1][3]}};
}

void set_work_rows(double (&w)[2][4], const std::vector<std::vector<double>> &rows)
{
  if (rows.size() != 2 || rows[0].size() != 4 || rows[1].size() != 4)
    throw py::value_error("work_disk must be 2 rows (anterior, posterior) of 4 phases (A..D)");
  for (int d = 0; d < 2; ++d)
    for (int p = 0; p < 4; ++p) w[d][p] = rows[d][p];
}

// StrokeLedger::visit as a flat list of Python values, and back
struct FieldReader {
  py::list out;
  void operator()(bool &b) { out.append(py::bool_(b)); }
  void operator()(long &l) { out.append(py::int_(l)); }
  void operator()(double &x) { out.append(py::float_(x)); }
};

struct FieldWriter {
  const py::sequence &in;
  std::size_t i = 0;
  void operator()(bool &b) { b = in[i++].cast<bool>(); }
  void operator()(long &l) { l = in[i++].cast<long>(); }
  void operator()(double &x) { x = in[i++].cast<double>(); }
};

/* ----------------------------------------------------------------------
   paper.h
------------------------------------------------------------------------- */

// a model rule (an enum with a name and a parser): the enum, NAME_name() and
// parse_NAME() that raises ValueError naming the scene key and its choices
template <typename Rule>
void bind_rule(py::module &m, const char *type, const char *doc,
               std::initializer_list<std::pair<const char *, Rule>> values, const std::string &name,
               const char *(*text)(Rule), bool (*parse)(const std::string &, Rule &),
               const std::string &key, const std::string &choices)
{
  py::enum_<Rule> e(m, type, doc);
  for (const auto &v : values) e.value(v.first, v.second);
  m.def((name + "_name").c_str(), text, py::arg("rule"));
  m.def(
      ("parse_" + name).c_str(),
      [parse, key, choices](const std::string &word) {
        Rule rule;
        if (!parse(word, rule))
          throw py::value_error(key + " '" + word + "' must be " + choices);
        return rule;
      },
      py::arg("word"));
}

void export_Paper(py::module &m)
{
  py::dict paper;
  paper["DIAMETER_RATIO"] = PaperDefaults::DIAMETER_RATIO;
  paper["LENGTH_RATIO"] = PaperDefaults::LENGTH_RATIO;
  paper["LMINUS_PER_DMINUS"] = PaperDefaults::LMINUS_PER_DMINUS;
  paper["BOND_K"] = PaperDefaults::BOND_K;
  paper["SWIMMER_DENSITY"] = PaperDefaults::SWIMMER_DENSITY;
  paper["SAND_DENSITY"] = PaperDefaults::SAND_DENSITY;
  paper["SAND_RESTITUTION"] = PaperDefaults::SAND_RESTITUTION;
  paper["SWIMMER_RESTITUTION"] = PaperDefaults::SWIMMER_RESTITUTION;
  paper["TC"] = PaperDefaults::TC;
  paper["LID_LINE_DENSITY"] = PaperDefaults::LID_LINE_DENSITY;
  paper["GRAIN_DIAMETER"] = PaperDefaults::GRAIN_DIAMETER;
  paper["GRAIN_POLYDISPERSITY"] = PaperDefaults::GRAIN_POLYDISPERSITY;
  paper["GRAVITY"] = PaperDefaults::GRAVITY;
  paper["NO_SLIP_VELOCITY_PER_F"] = PaperDefaults::NO_SLIP_VELOCITY_PER_F;
  m.attr("PAPER") = paper;
}

/* ----------------------------------------------------------------------
   text.h
------------------------------------------------------------------------- */

void export_Text(py::module &m)
{
  m.def("number_text", &number_text, py::arg("value"),
        "The shortest text that reads back as the same double (as in the engines' messages).");
}

/* ----------------------------------------------------------------------
   stroke.h
------------------------------------------------------------------------- */

void export_Stroke(py::module &m)
{
  py::class_<StrokeParams>(m, "StrokeParams",
                           "Geometry and timing of one swimmer's stroke (stroke.h).")
      .def(py::init<>())
      .def_static(
          "derive",
          [](double dplus, double period, std::optional<double> dminus,
             std::optional<double> lminus, std::optional<double> lplus, double deflate) {
            StrokeParams::Overrides o;
            o.dminus = nan_if_none(dminus);
            o.lminus = nan_if_none(lminus);
            o.lplus = nan_if_none(lplus);
            o.deflate = deflate;
            return StrokeParams::derive(dplus, period, o);
          },
          py::arg("dplus"), py::arg("period"), py::kw_only(), py::arg("dminus") = py::none(),
          py::arg("lminus") = py::none(), py::arg("lplus") = py::none(), py::arg("deflate") = 1.0,
          "THE derivation from D+ and T: an override left None (or NaN) takes the paper's "
          "proportion D- = D+/2, L0- = 2.5 D-, L0+ = 2 L0-, each from the value it derives from.")
      .def_static("paper", &StrokeParams::paper, py::arg("dplus"), py::arg("period"),
                  "The paper's proportions from D+ and T alone.")
      .def_readwrite("dplus", &StrokeParams::dplus)
      .def_readwrite("dminus", &StrokeParams::dminus)
      .def_readwrite("lminus", &StrokeParams::lminus)
      .def_readwrite("lplus", &StrokeParams::lplus)
      .def_readwrite("period", &StrokeParams::period)
      .def_readwrite("deflate", &StrokeParams::deflate)
      .def("problem", &StrokeParams::problem, "'' when valid, else a message naming the value.")
      .def("stroke_time", &StrokeParams::stroke_time)
      .def("frequency", &StrokeParams::frequency)
      .def("max_area", &StrokeParams::max_area)
      .def("as_dict", &params_dict)
      .def("__repr__", [](const StrokeParams &p) {
        return "StrokeParams(dplus=" + number_text(p.dplus) + ", dminus=" + number_text(p.dminus) +
            ", lminus=" + number_text(p.lminus) + ", lplus=" + number_text(p.lplus) +
            ", period=" + number_text(p.period) + ", deflate=" + number_text(p.deflate) + ")";
      });

  py::class_<Stroke>(m, "Stroke", "The stroke schedule (raises ValueError on bad parameters).")
      .def(py::init<const StrokeParams &>(), py::arg("params"))
      .def_property_readonly("params", &Stroke::params)
      .def(
          "at",
          [](const Stroke &s, double t) {
            return state_dict(s.at(t));
          },
          py::arg("t"),
          "State at time t since the clock start: stroke, phase (phase_number: 1..4 = A..D), "
          "tphase, L0, D_A, D_P and their rates L0_rate, D_A_rate, D_P_rate.")
      .def("phase_start", &Stroke::phase_start, py::arg("iphase"));

  m.def(
      "phase_segment_count",
      [](const StrokeParams &p, int phase) {
        check_phase(phase);
        return phase_segment_count(p, phase);
      },
      py::arg("params"), py::arg("phase"), "Rate segments of phase index 0..3 (A..D): 1 or 2.");
  m.def(
      "phase_segment",
      [](const StrokeParams &p, int phase, int sub) {
        check_phase(phase);
        if (sub < 0 || sub >= phase_segment_count(p, phase))
          throw py::index_error("phase " + std::string(1, phase_letter(phase)) + " has " +
                                std::to_string(phase_segment_count(p, phase)) +
                                " segment(s), not " + std::to_string(sub + 1));
        const PhaseSegment s = phase_segment(p, phase, sub);
        return py::make_tuple(s.begin, s.end);
      },
      py::arg("params"), py::arg("phase"), py::arg("sub"),
      "(begin, end) offsets within phase index 0..3 (A..D) of its segment sub.");
  m.def(
      "phase_segments",
      [](const StrokeParams &p, int phase) {
        check_phase(phase);
        py::list out;
        for (int sub = 0; sub < phase_segment_count(p, phase); ++sub) {
          const PhaseSegment s = phase_segment(p, phase, sub);
          out.append(py::make_tuple(s.begin, s.end));
        }
        return out;
      },
      py::arg("params"), py::arg("phase"), "Every (begin, end) segment of phase index 0..3.");

  m.def("disk_mass", &disk_mass, py::arg("density"), py::arg("diameter"), py::arg("dimension"),
        "Mass of a disk: area (2D) or volume (3D) times density.");

  bind_rule<SwimmerMass>(m, "SwimmerMass", "The swimmer's mass rule.",
                         {{"AREA", SwimmerMass::AREA}, {"FIXED", SwimmerMass::FIXED}},
                         "swimmer_mass", &swimmer_mass_name, &parse_swimmer_mass,
                         "swimmer_mass", "area or fixed");
  m.def("swimmer_disk_mass", &swimmer_disk_mass, py::arg("rule"), py::arg("density"),
        py::arg("params"), py::arg("disk"), py::arg("diameter"), py::arg("dimension"),
        "Mass of swimmer disk 0 (anterior) / 1 (posterior) at diameter d under the rule "
        "(FIXED: the start shape, anterior at D-, posterior at D+).");

  bind_rule<DataDensity>(m, "DataDensity", "What a data file's density column means.",
                         {{"VOLUME", DataDensity::VOLUME}, {"AREA", DataDensity::AREA}},
                         "data_density", &data_density_name, &parse_data_density, "mass_rule",
                         "volume or area");
  m.def("data_file_mass", &data_file_mass, py::arg("rule"), py::arg("density"), py::arg("diameter"),
        "Mass of an atom of a data file under the rule.");
  m.def("data_density_for_area", &data_density_for_area, py::arg("rho_area"), py::arg("diameter"),
        "The density column 1.5 rho/d that gives area density rho its area mass under "
        "read_data's volume rule.");
  m.def("stroke_start_problem", &stroke_start_problem, py::arg("start"), py::arg("now"));
  m.def(
      "stroke_observables",
      [](const StrokeParams &p, double dx, double work) {
        const StrokeObservables o = stroke_observables(p, dx, work);
        py::dict d;
        d["dx"] = o.dx;
        d["W"] = o.work;
        d["V"] = o.velocity;
        d["E"] = o.efficiency;
        d["F"] = o.frequency;
        return d;
      },
      py::arg("params"), py::arg("dx"), py::arg("work"), "V = dx/4T, E = S dx/W, F = D+/4T.");
}

/* ----------------------------------------------------------------------
   contact.h
------------------------------------------------------------------------- */

void export_Contact(py::module &m)
{
  m.def("restitution_problem", &restitution_problem, py::arg("name"), py::arg("e"),
        "'' when e is in (0, 1], else the message.");
  m.def("hooke_eta_for_restitution", &hooke_eta_for_restitution, py::arg("e"));
  m.def("hooke_restitution_for_eta", &hooke_restitution_for_eta, py::arg("eta"));
  m.def("tsuji_polynomial", &tsuji_polynomial, py::arg("c"));
  m.def("tsuji_input_for_restitution", &tsuji_input_for_restitution, py::arg("e"));
  m.def("effective_mass", &effective_mass, py::arg("mi"), py::arg("mj"));
  py::class_<HookeContact>(m, "HookeContact", "One Hooke contact (kn, eta).")
      .def(py::init([](double kn, double eta) {
             return HookeContact{kn, eta};
           }),
           py::arg("kn"), py::arg("eta") = 0.0)
      .def_static("with_restitution", &HookeContact::with_restitution, py::arg("kn"), py::arg("e"))
      .def_readwrite("kn", &HookeContact::kn)
      .def_readwrite("eta", &HookeContact::eta)
      .def("force", &HookeContact::force, py::arg("delta"), py::arg("vn"), py::arg("meff"))
      .def("energy", &HookeContact::energy, py::arg("delta"))
      .def("contact_time", &HookeContact::contact_time, py::arg("meff"));
}

/* ----------------------------------------------------------------------
   presets.h
------------------------------------------------------------------------- */

void export_Presets(py::module &m)
{
  m.def("grain_diameter_min", &grain_diameter_min, "Smallest grain diameter (1 - 0.15).");
  m.def("grain_diameter_max", &grain_diameter_max, "Largest grain diameter (1 + 0.15).");
  m.def("grain_pair_effective_mass", &grain_pair_effective_mass, py::arg("diameter"));
  m.def("grain_contact", &grain_contact, py::arg("kn"));
  m.def("grain_contact_time", &grain_contact_time, py::arg("kn"), py::arg("diameter"));
  m.def("grain_tsuji_input", &grain_tsuji_input);
}

/* ----------------------------------------------------------------------
   outputs.h
------------------------------------------------------------------------- */

void export_Outputs(py::module &m)
{
  m.attr("NPHASE") = NPHASE;
  m.attr("PHASE_BEFORE_START") = PHASE_BEFORE_START;
  m.def("phase_number", &phase_number, py::arg("phase_index"),
        "Phase index 0..3 (A..D), or -1 before the clock -> the reported 1..4, or 0.");
  m.def(
      "phase_letter",
      [](int phase) {
        check_phase(phase);
        return std::string(1, phase_letter(phase));
      },
      py::arg("phase_index"));
  m.attr("STROKE_COLUMNS") = names(STROKE_COLUMNS, NCOLUMN);
  m.attr("SWIMMER_OUTPUTS") = names(SWIMMER_OUTPUTS, NSWIMMER_OUTPUT);
}

/* ----------------------------------------------------------------------
   stroke_file.h
------------------------------------------------------------------------- */

void export_StrokeFile(py::module &m)
{
  m.attr("STROKE_FILE_MAGIC") = STROKE_FILE_MAGIC;
  m.def("stroke_file_columns", &stroke_file_columns);
  m.def(
      "stroke_file_header",
      [](const std::string &engine, const StrokeParams &p) {
        return stroke_file_header(engine.c_str(), p);
      },
      py::arg("engine"), py::arg("params"));
  m.def("stroke_file_restart_marker", &stroke_file_restart_marker, py::arg("completed"));

  py::class_<StrokeRecord>(m, "StrokeRecord", "One completed stroke (a row of the stroke file).")
      .def(py::init([](long stroke, double time, double dx,
                       const std::vector<std::vector<double>> &work_disk, double work_actuator) {
             StrokeRecord r;
             r.stroke = stroke;
             r.time = time;
             r.dx = dx;
             set_work_rows(r.work_disk, work_disk);
             r.work_actuator = work_actuator;
             return r;
           }),
           py::arg("stroke") = 0, py::arg("time") = 0.0, py::arg("dx") = 0.0,
           py::arg("work_disk") = std::vector<std::vector<double>>{{0, 0, 0, 0}, {0, 0, 0, 0}},
           py::arg("work_actuator") = 0.0)
      .def_readwrite("stroke", &StrokeRecord::stroke)
      .def_readwrite("time", &StrokeRecord::time)
      .def_readwrite("dx", &StrokeRecord::dx)
      .def_property(
          "work_disk",
          [](const StrokeRecord &r) {
            return work_rows(r.work_disk);
          },
          [](StrokeRecord &r, const std::vector<std::vector<double>> &w) {
            set_work_rows(r.work_disk, w);
          })
      .def_readwrite("work_actuator", &StrokeRecord::work_actuator)
      .def("work", &StrokeRecord::work);
  m.def("stroke_file_row", &stroke_file_row, py::arg("params"), py::arg("record"));

  py::class_<StrokeFileWriter>(m, "StrokeFileWriter",
                               "The stroke-file writer of both engines; errors raise OSError.")
      .def(py::init<>())
      .def_property_readonly("is_open", &StrokeFileWriter::is_open)
      .def_property_readonly("path", &StrokeFileWriter::path)
      .def(
          "open",
          [](StrokeFileWriter &w, const std::string &path, const std::string &engine,
             const StrokeParams &p) {
            raise_os_error(w.open(path, engine.c_str(), p));
          },
          py::arg("path"), py::arg("engine"), py::arg("params"), "Start a fresh file.")
      .def(
          "resume",
          [](StrokeFileWriter &w, const std::string &path, const std::string &engine,
             const StrokeParams &p, long completed) {
            raise_os_error(w.resume(path, engine.c_str(), p, completed));
          },
          py::arg("path"), py::arg("engine"), py::arg("params"), py::arg("completed"),
          "Continue the file of a run restarted after `completed` strokes: cut a torn last line "
          "and every row of a later stroke, then write '# restart after stroke K'.")
      .def(
          "write",
          [](StrokeFileWriter &w, const StrokeRecord &r) {
            raise_os_error(w.write(r));
          },
          py::arg("record"))
      .def("close",
           [](StrokeFileWriter &w) {
             raise_os_error(w.close());
           })
      .def(
          "__enter__",
          [](StrokeFileWriter &w) -> StrokeFileWriter & {
            return w;
          },
          py::return_value_policy::reference)
      .def("__exit__",
           [](StrokeFileWriter &w, py::object, py::object, py::object) {
             raise_os_error(w.close());
             return false;
           })
      .def_static(
          "resume_keep",
          [](const std::string &text, long completed) -> py::object {
            const size_t keep = StrokeFileWriter::resume_keep(text, completed);
            if (keep == std::string::npos) return py::none();
            return py::int_(keep);
          },
          py::arg("text"), py::arg("completed"),
          "Bytes of `text` a resume keeps (None: not a stroke file).");
}

/* ----------------------------------------------------------------------
   ledger.h
------------------------------------------------------------------------- */

void export_Ledger(py::module &m)
{
  py::class_<StrokeLedger>(m, "StrokeLedger", "What both engines book about the strokes.")
      .def(py::init<>())
      .def_property_readonly("started", &StrokeLedger::started)
      .def_property_readonly("open_stroke", &StrokeLedger::open_stroke)
      .def_property_readonly("completed", &StrokeLedger::completed)
      .def_property_readonly("direction",
                             [](const StrokeLedger &l) {
                               const double *d = l.direction();
                               return py::make_tuple(d[0], d[1], d[2]);
                             })
      .def_property_readonly("last", &StrokeLedger::last)
      .def(
          "start",
          [](StrokeLedger &l, std::array<double, 3> axis, std::array<double, 3> mid,
             long stroke_index) {
            return l.start(axis.data(), mid.data(), stroke_index);
          },
          py::arg("axis"), py::arg("mid"), py::arg("stroke_index") = 0)
      .def(
          "add_work",
          [](StrokeLedger &l, int disk, int phase, double w) {
            check_disk(disk);
            check_phase(phase);
            l.add_work(disk, phase, w);
          },
          py::arg("disk"), py::arg("phase"), py::arg("w"))
      .def("add_actuator", &StrokeLedger::add_actuator, py::arg("w"))
      .def(
          "close",
          [](StrokeLedger &l, double time, std::array<double, 3> mid) {
            return l.close(time, mid.data());
          },
          py::arg("time"), py::arg("mid"))
      .def(
          "work_total",
          [](const StrokeLedger &l, int disk, int phase) {
            check_disk(disk);
            check_phase(phase);
            return l.work_total(disk, phase);
          },
          py::arg("disk"), py::arg("phase"))
      .def("actuator_total", &StrokeLedger::actuator_total)
      .def(
          "fields",
          [](StrokeLedger &l) {
            FieldReader r;
            l.visit(r);
            return r.out;
          },
          "Every stored field in visit() order (restart files, checkpoints).")
      .def(
          "set_fields",
          [](StrokeLedger &l, const py::sequence &values) {
            if (static_cast<int>(py::len(values)) != StrokeLedger::NFIELD)
              throw py::value_error("a ledger has " + std::to_string(StrokeLedger::NFIELD) +
                                    " fields, got " + std::to_string(py::len(values)));
            FieldWriter w{values};
            l.visit(w);
          },
          py::arg("values"));
  m.attr("LEDGER_NFIELD") = StrokeLedger::NFIELD;
}

/* ----------------------------------------------------------------------
   the bed tool's info file FILE.lmp (bed_info.h, the one reader; the EDMD
   scene's bed_info reads it too): a file that cannot be opened is an
   OSError, a bad line a ValueError with the reader's message
------------------------------------------------------------------------- */

BedInfo bed_info_at(const py::object &path_like)
{
  const std::string path = py::module_::import("os").attr("fspath")(path_like).cast<std::string>();
  errno = 0;
  std::ifstream in(path);
  if (!in) {
    if (errno != 0)
      PyErr_SetFromErrnoWithFilename(PyExc_OSError, path.c_str());
    else
      PyErr_SetString(PyExc_OSError, ("cannot open bed info file '" + path + "'").c_str());
    throw py::error_already_set();
  }
  try {
    return parse_bed_info(in, path);
  } catch (const BedInfoError &e) {
    throw py::value_error(e.what());
  }
}

void export_BedInfo(py::module &m)
{
  m.def(
      "read_bed_info",
      [](const py::object &path) {
        py::dict out;
        for (const BedInfoVariable &v : bed_info_at(path).variables)
          if (!v.is_string) out[py::str(v.name)] = v.number;
        return out;
      },
      py::arg("path"),
      R"(The numbers (equal variables) of a bed's info file FILE.lmp: {name: value}, in the file's order.

String variables (``variable bed_preset string medium``) are read, not refused, and returned by
read_bed_info_strings. Raises ValueError naming file:line, the variable and the value for a
malformed line, a style other than equal or string, a value that is not a finite number or a
name given twice; OSError if the file cannot be opened.

Example:
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "data.bed.lmp"
    >>> _ = p.write_text("# a bed\nvariable bed_preset string medium\nvariable bed_lid_height equal 21.5\n")
    >>> read_bed_info(p), read_bed_info_strings(p)
    ({'bed_lid_height': 21.5}, {'bed_preset': 'medium'})
)");
  m.def(
      "read_bed_info_strings",
      [](const py::object &path) {
        py::dict out;
        for (const BedInfoVariable &v : bed_info_at(path).variables)
          if (v.is_string) out[py::str(v.name)] = v.text;
        return out;
      },
      py::arg("path"),
      "The string variables of a bed's info file: {name: text}, in the file's order (as "
      "read_bed_info checks the file).");
  py::dict keys;
  py::list atom_ids;
  for (const BedInfoSceneKey &k : BED_INFO_SCENE_KEYS) {
    keys[py::str(k.variable)] = k.scene_key;
    if (k.atom_id) atom_ids.append(k.variable);
  }
  m.attr("BED_INFO_SCENE_KEYS") = keys;                 // bed variable -> scene key (= fix keyword)
  m.attr("BED_INFO_ATOM_IDS") = py::tuple(atom_ids);    // of those, the atom IDs
}

/* ----------------------------------------------------------------------
   the bounds on what a run may write or count (output_bounds.h)
------------------------------------------------------------------------- */

OutputKind output_kind(const std::string &name)
{
  for (OutputKind k : {OutputKind::RECORDS, OutputKind::FILES, OutputKind::EVENTS})
    if (name == output_kind_name(k)) return k;
  throw py::value_error("output kind '" + name + "' is records, files or events");
}

void export_OutputBounds(py::module &m)
{
  py::dict bounds;
  for (OutputKind k : {OutputKind::RECORDS, OutputKind::FILES, OutputKind::EVENTS})
    bounds[output_kind_name(k)] = output_bound(k);
  m.attr("OUTPUT_BOUNDS") = bounds;    // kind -> the most outputs of that kind a run may make
  m.def("output_count", &output_count, py::arg("interval"), py::arg("span"),
        "How many outputs an interval makes over a span (one at each whole multiple).");
  m.def(
      "output_interval_problem",
      [](const std::string &key, const std::string &value, double interval, double span,
         const std::string &kind, const std::string &what, const std::string &span_text,
         double scale) {
        return output_interval_problem(key, value, interval, span, output_kind(kind), what,
                                       span_text, scale);
      },
      py::arg("key"), py::arg("value"), py::arg("interval"), py::arg("span"), py::arg("kind"),
      py::arg("what"), py::arg("span_text"), py::arg("scale") = 1.0,
      "'' if the interval's count over the span is within its kind's bound, else the message.");
}

}    // namespace

/* ---------------------------------------------------------------------- */

PYBIND11_MODULE(_model, m)
{
  m.doc() = R"(The sandswim model (src/model/*.h) for Python: the paper's constants, the stroke,
the mass rules, the contact law, the output names, the stroke ledger and the stroke-file writer.

Example:
    >>> from sandswim import _model
    >>> p = _model.StrokeParams.derive(8.0, 16.0, deflate=0.5)
    >>> p
    StrokeParams(dplus=8, dminus=4, lminus=10, lplus=20, period=16, deflate=0.5)
    >>> state = _model.Stroke(p).at(20.0)
    >>> state["phase"], state["D_A"], state["D_P"]
    (2, 5.0, 6.0)
    >>> _model.phase_segments(p, 1)
    [(0.0, 8.0), (8.0, 16.0)]
    >>> _model.STROKE_COLUMNS[:4]
    ('stroke', 'time', 'dx', 'W')
)";

  export_Paper(m);
  export_Text(m);
  export_Stroke(m);
  export_Contact(m);
  export_Presets(m);
  export_Outputs(m);
  export_StrokeFile(m);
  export_Ledger(m);
  export_BedInfo(m);
  export_OutputBounds(m);
}
