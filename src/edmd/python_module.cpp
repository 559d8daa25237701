/* ----------------------------------------------------------------------
   sandswim - the pybind11 binding of the event-driven engine: sandswim._edmd

   Thin, HOOMD-style: one export_X(pybind11::module &) per exported type,
   no logic beyond converting arrays and dictionaries.  The friendly layer
   is src/python/sandswim/edmd.py.
------------------------------------------------------------------------- */

#include "builders.h"
#include "edmd.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

namespace py = pybind11;
using namespace sandswim;
using namespace sandswim::edmd;

namespace {

/* ---------------------------------------------------------------------- */

std::string as_scene_value(const py::handle &v)
{
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "on" : "off";
  if (py::isinstance<py::float_>(v)) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.17g", v.cast<double>());
    return buf;
  }
  return py::str(v).cast<std::string>();
}

Scene scene_from_dict(const py::dict &d)
{
  Scene sc;
  for (const auto &kv : d) sc.set(py::str(kv.first).cast<std::string>(), as_scene_value(kv.second));
  return sc;
}

py::array_t<double> pairs(const std::vector<double> &v)
{
  const py::ssize_t n = static_cast<py::ssize_t>(v.size() / 2);
  py::array_t<double> a({n, py::ssize_t(2)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

template <class T> py::array_t<T> flat(const std::vector<T> &v)
{
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/* ----------------------------------------------------------------------
   a system from arrays: positions (N, 2), diameters (N), densities (N)
------------------------------------------------------------------------- */

Engine engine_from_arrays(py::array_t<double, py::array::c_style | py::array::forcecast> positions,
                          py::array_t<double, py::array::c_style | py::array::forcecast> diameters,
                          py::array_t<double, py::array::c_style | py::array::forcecast> densities,
                          std::vector<double> box, py::object velocities, py::object ids,
                          py::object types, const py::dict &scene)
{
  if (positions.ndim() != 2 || positions.shape(1) != 2)
    throw InputError("positions must have shape (N, 2)");
  const py::ssize_t n = positions.shape(0);
  if (diameters.ndim() != 1 || diameters.shape(0) != n)
    throw InputError("diameters must have shape (N,)");
  if (densities.ndim() != 1 || densities.shape(0) != n)
    throw InputError("densities must have shape (N,)");
  if (box.size() != 4) throw InputError("box is (xlo, xhi, ylo, yhi)");
  DataFile d;
  d.xlo = box[0];
  d.xhi = box[1];
  d.ylo = box[2];
  d.yhi = box[3];
  if (!(d.xhi > d.xlo) || !(d.yhi > d.ylo)) throw InputError("box: need xhi > xlo and yhi > ylo");
  const double *p = positions.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    d.id.push_back(static_cast<long>(i + 1));
    d.type.push_back(1);
    d.x.push_back(p[2 * i]);
    d.y.push_back(p[2 * i + 1]);
    d.diameter.push_back(diameters.data()[i]);
    d.density.push_back(densities.data()[i]);
    if (!(d.diameter.back() > 0.0)) throw InputError("diameters must be positive");
    if (!(d.density.back() > 0.0)) throw InputError("densities must be positive");
  }
  d.vx.assign(n, 0.0);
  d.vy.assign(n, 0.0);
  if (!velocities.is_none()) {
    auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(velocities);
    if (!v || v.ndim() != 2 || v.shape(0) != n || v.shape(1) != 2)
      throw InputError("velocities must have shape (N, 2)");
    for (py::ssize_t i = 0; i < n; ++i) {
      d.vx[i] = v.data()[2 * i];
      d.vy[i] = v.data()[2 * i + 1];
    }
    d.has_velocities = true;
  }
  if (!ids.is_none()) {
    auto v = ids.cast<std::vector<long>>();
    if (static_cast<py::ssize_t>(v.size()) != n) throw InputError("ids must have length N");
    d.id = v;
  }
  if (!types.is_none()) {
    auto v = types.cast<std::vector<int>>();
    if (static_cast<py::ssize_t>(v.size()) != n) throw InputError("types must have length N");
    d.type = v;
  }
  return Engine(scene_from_dict(scene), d);
}

Engine engine_from_data(const std::string &data_path, const py::dict &scene)
{
  Scene sc = scene_from_dict(scene);
  sc.data_file = data_path;
  return Engine(sc, DataFile::read(data_path));
}

Engine engine_from_scene(const std::string &scene_path, const py::dict &overrides)
{
  Scene sc = Scene::from_file(scene_path);
  for (const auto &kv : overrides)
    sc.set(py::str(kv.first).cast<std::string>(), as_scene_value(kv.second));
  if (sc.data_file.empty()) throw InputError(scene_path + ": no data file: set 'data FILE'");
  return Engine(sc, DataFile::read(sc.resolve(sc.data_file)));
}

py::dict energy_dict(const Engine &e)
{
  const EnergyTerms E = e.energy();
  py::dict d;
  d["kinetic"] = E.kinetic;
  d["potential"] = E.potential;
  d["lid_kinetic"] = E.lid_kinetic;
  d["lid_potential"] = E.lid_potential;
  d["bond"] = E.bond;
  d["dissipated"] = E.dissipated;
  d["work_inflation"] = E.work_inflation;
  d["work_bond"] = E.work_bond;
  d["mass_change"] = E.mass_change;
  d["work_driven"] = E.work_driven;
  d["momentum_sink"] = E.momentum_sink;
  d["initial"] = E.initial;
  d["total"] = E.total();
  d["swimmer_work"] = E.swimmer_work();
  d["residual"] = E.residual;
  return d;
}

py::dict counters_dict(const Engine &e)
{
  const Counters c = e.counters();
  py::dict d;
  d["events"] = c.events;
  d["collisions"] = c.collisions;
  d["wall"] = c.wall;
  d["lid"] = c.lid;
  d["rebuilds"] = c.rebuilds;
  d["stale"] = c.stale;
  d["clock"] = c.clock;
  d["kicks"] = c.kicks;
  d["tc_elastic"] = c.tc_elastic;
  d["slow_elastic"] = c.slow_elastic;
  d["null"] = c.null;
  d["swimmer"] = c.swimmer;
  d["driven"] = c.driven;
  d["max_contact_overlap"] = c.max_contact_overlap;
  return d;
}

// the swimmer's quantities under fix swimmer's output names (SWIMMER_OUTPUTS
// of outputs.h) where the engine has them; on, bond_dt and the per-disk
// tuples work, translation, inflation are the engine's own
py::dict swimmer_dict(const Engine &e)
{
  const SwimmerInfo s = e.swimmer();
  py::dict d;
  auto out = [&](int entry, py::object v) {
    d[SWIMMER_OUTPUTS[entry]] = v;
  };
  d["on"] = s.on;
  out(OUT_STROKE, py::int_(s.strokes));
  out(OUT_PHASE, py::int_(s.phase));
  out(OUT_L, py::float_(s.length));
  out(OUT_L0, py::float_(s.l0));
  out(OUT_DA, py::float_(s.da));
  out(OUT_DP, py::float_(s.dp));
  for (int c = 0; c < 3; ++c) {
    out(OUT_VA + c, py::float_(c < 2 ? s.va[c] : 0.0));
    out(OUT_VP + c, py::float_(c < 2 ? s.vp[c] : 0.0));
  }
  for (int ph = 0; ph < NPHASE; ++ph) {
    out(OUT_WORK_A + ph, py::float_(s.work_phase[0][ph]));
    out(OUT_WORK_P + ph, py::float_(s.work_phase[1][ph]));
    out(OUT_LAST_WORK_A + ph, py::float_(s.last.work_disk[0][ph]));
    out(OUT_LAST_WORK_P + ph, py::float_(s.last.work_disk[1][ph]));
  }
  if (s.on) {
    const StrokeObservables o = stroke_observables(e.stroke_params(), s.last.dx, s.last.work());
    out(OUT_DX, py::float_(o.dx));
    out(OUT_W, py::float_(o.work));
    out(OUT_V, py::float_(o.velocity));
    out(OUT_E, py::float_(o.efficiency));
    out(OUT_F, py::float_(o.frequency));
  }
  out(OUT_E_BOND, py::float_(s.bond_energy));
  out(OUT_W_TRANSLATE, py::float_(s.translation[0] + s.translation[1]));
  out(OUT_W_INFLATE, py::float_(s.inflation[0] + s.inflation[1]));
  out(OUT_W_ACTUATOR_LAST, py::float_(s.last.work_actuator));
  out(OUT_TENSION, py::float_(s.tension));
  d["bond_dt"] = s.bond_dt;
  d["work"] = py::make_tuple(s.work[0], s.work[1]);
  d["translation"] = py::make_tuple(s.translation[0], s.translation[1]);
  d["inflation"] = py::make_tuple(s.inflation[0], s.inflation[1]);
  return d;
}

// the driven disk (docs/edmd.md, The driven disk): on, id, position,
// unwrapped, velocity, diameter, impulse (the momentum the grains gave it
// since t = 0), work (the drive's work on the grains), collisions, time
py::dict driven_dict(const Engine &e)
{
  const DrivenInfo s = e.driven();
  py::dict d;
  d["on"] = s.on;
  d["id"] = s.id;
  d["position"] = py::make_tuple(s.position[0], s.position[1]);
  d["unwrapped"] = py::make_tuple(s.unwrapped[0], s.unwrapped[1]);
  d["velocity"] = py::make_tuple(s.velocity[0], s.velocity[1]);
  d["diameter"] = s.diameter;
  d["impulse"] = py::make_tuple(s.impulse[0], s.impulse[1]);
  d["work"] = s.work;
  d["collisions"] = s.collisions;
  d["sink_momentum"] = s.sink_momentum;
  d["time"] = e.time();
  return d;
}

// the per-stroke rows, column by column, keyed by the stroke file's
// columns (STROKE_COLUMNS of outputs.h)
py::dict strokes_dict(const Engine &e)
{
  const auto &rows = e.strokes();
  const StrokeParams p = e.stroke_params();
  const std::size_t n = rows.size();
  std::vector<double> col[NCOLUMN];
  for (auto &c : col) c.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const StrokeObservables o = stroke_observables(p, rows[i].dx, rows[i].work());
    col[COL_STROKE][i] = static_cast<double>(rows[i].stroke);
    col[COL_TIME][i] = rows[i].time;
    col[COL_DX][i] = o.dx;
    col[COL_W][i] = o.work;
    col[COL_V][i] = o.velocity;
    col[COL_E][i] = o.efficiency;
    col[COL_F][i] = o.frequency;
    for (int ph = 0; ph < NPHASE; ++ph) {
      col[COL_WA_A + ph][i] = rows[i].work_disk[0][ph];
      col[COL_WP_A + ph][i] = rows[i].work_disk[1][ph];
    }
    col[COL_W_ACTUATOR][i] = rows[i].work_actuator;
  }
  py::dict d;
  for (int c = 0; c < NCOLUMN; ++c) d[STROKE_COLUMNS[c]] = flat(col[c]);
  return d;
}

py::dict data_dict(const DataFile &d)
{
  std::vector<double> xy(2 * d.size()), v(2 * d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    xy[2 * i] = d.x[i];
    xy[2 * i + 1] = d.y[i];
    v[2 * i] = d.vx[i];
    v[2 * i + 1] = d.vy[i];
  }
  py::dict out;
  out["positions"] = pairs(xy);
  out["velocities"] = pairs(v);
  out["diameters"] = flat(d.diameter);
  out["densities"] = flat(d.density);
  out["ids"] = flat(d.id);
  out["types"] = flat(d.type);
  out["box"] = py::make_tuple(d.xlo, d.xhi, d.ylo, d.yhi);
  return out;
}

}    // namespace

/* ---------------------------------------------------------------------- */

void export_Builders(py::module &m)
{
  m.def(
      "hex_lattice",
      [](int nx, int ny, double phi, double polydispersity, uint64_t seed, double density) {
        return data_dict(hex_lattice(nx, ny, phi, polydispersity, seed, density));
      },
      py::arg("nx"), py::arg("ny"), py::arg("phi"), py::arg("polydispersity") = 0.0,
      py::arg("seed") = 1, py::arg("density") = 1.0,
      "Triangular lattice in a box periodic in x and y at area fraction phi.");
  m.def(
      "lattice_bed",
      [](int columns, int layers, double spacing, double polydispersity, uint64_t seed,
         bool swimmer, double dplus) {
        BedSpec b;
        b.columns = columns;
        b.layers = layers;
        b.spacing = spacing;
        b.polydispersity = polydispersity;
        b.seed = seed;
        b.swimmer = swimmer;
        b.dplus = dplus;
        return data_dict(lattice_bed(b));
      },
      py::arg("columns") = 40, py::arg("layers") = 20, py::arg("spacing") = 1.2,
      py::arg("polydispersity") = 0.15, py::arg("seed") = 1, py::arg("swimmer") = false,
      py::arg("dplus") = 6.0,
      "A lattice bed on a floor at y = 0 (periodic x); with swimmer=True, atoms 1 and 2 are the "
      "anterior and posterior disks in the initial shape (L0-, D-, D+).");
  m.def(
      "read_data_file",
      [](const std::string &path) {
        return data_dict(DataFile::read(path));
      },
      py::arg("path"), "A LAMMPS data file (atom_style sphere) as arrays.");
  m.def(
      "write_data_file",
      [](const std::string &path,
         py::array_t<double, py::array::c_style | py::array::forcecast> positions,
         std::vector<double> diameters, std::vector<double> densities, std::vector<double> box,
         py::object velocities, py::object ids, py::object types, const std::string &title) {
        const py::ssize_t n = positions.shape(0);
        if (positions.ndim() != 2 || positions.shape(1) != 2)
          throw InputError("positions must have shape (N, 2)");
        if (static_cast<py::ssize_t>(diameters.size()) != n ||
            static_cast<py::ssize_t>(densities.size()) != n || box.size() != 4)
          throw InputError("need N diameters, N densities and box (xlo, xhi, ylo, yhi)");
        DataFile d;
        d.xlo = box[0];
        d.xhi = box[1];
        d.ylo = box[2];
        d.yhi = box[3];
        d.diameter = diameters;
        d.density = densities;
        for (py::ssize_t i = 0; i < n; ++i) {
          d.x.push_back(positions.data()[2 * i]);
          d.y.push_back(positions.data()[2 * i + 1]);
          d.id.push_back(static_cast<long>(i + 1));
          d.type.push_back(1);
        }
        d.vx.assign(n, 0.0);
        d.vy.assign(n, 0.0);
        if (!velocities.is_none()) {
          auto v =
              py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(velocities);
          if (!v || v.ndim() != 2 || v.shape(0) != n) throw InputError("velocities must be (N, 2)");
          for (py::ssize_t i = 0; i < n; ++i) {
            d.vx[i] = v.data()[2 * i];
            d.vy[i] = v.data()[2 * i + 1];
          }
        }
        if (!ids.is_none()) d.id = ids.cast<std::vector<long>>();
        if (!types.is_none()) d.type = types.cast<std::vector<int>>();
        d.write(path, title);
      },
      py::arg("path"), py::arg("positions"), py::arg("diameters"), py::arg("densities"),
      py::arg("box"), py::arg("velocities") = py::none(), py::arg("ids") = py::none(),
      py::arg("types") = py::none(), py::arg("title") = "sandswim data file",
      "Write disks as a LAMMPS data file (atom_style sphere) that both engines read.");
}

void export_Scene(py::module &m)
{
  m.def("scene_keys", &Scene::keys, "All keys a scene file (or scene dict) may set.");
  m.def(
      "scene_text",
      [](const py::dict &d) {
        return scene_from_dict(d).to_text();
      },
      "The full scene (defaults filled in) that a dict of keys describes, as scene-file text.");
  m.def(
      "check_scene",
      [](const py::dict &d, const std::string &base_dir) {
        Scene sc = scene_from_dict(d);
        sc.base_dir = base_dir;
        if (sc.data_file.empty()) throw InputError("no data file: set 'data FILE'");
        Engine::check(sc, DataFile::read(sc.resolve(sc.data_file)));
      },
      py::arg("scene"), py::arg("base_dir"),
      "Every check the engine runs loading a scene (a dict of keys, relative paths in "
      "base_dir) and its data file, up to the run: no output file is opened.");
}

void export_Engine(py::module &m)
{
  py::class_<Engine>(m, "Engine", "The event-driven hard-disk engine (docs/edmd.md).")
      .def_static("from_arrays", &engine_from_arrays, py::arg("positions"), py::arg("diameters"),
                  py::arg("densities"), py::arg("box"), py::arg("velocities") = py::none(),
                  py::arg("ids") = py::none(), py::arg("types") = py::none(),
                  py::arg("scene") = py::dict())
      .def_static("from_data_file", &engine_from_data, py::arg("path"),
                  py::arg("scene") = py::dict())
      .def_static("from_scene_file", &engine_from_scene, py::arg("path"),
                  py::arg("overrides") = py::dict())
      .def_static("load_checkpoint", &Engine::load_checkpoint, py::arg("path"))
      .def("run", &Engine::run, py::arg("duration"), py::call_guard<py::gil_scoped_release>())
      .def("run_until", &Engine::run_until, py::arg("time"),
           py::call_guard<py::gil_scoped_release>())
      .def("run_scene", &Engine::run_scene, py::call_guard<py::gil_scoped_release>())
      .def("finish", &Engine::finish,
           "Close the output files, checking each (OutputError names the file)")
      .def_property_readonly("time", &Engine::time)
      .def_property_readonly("size", &Engine::size)
      .def_property_readonly("box_width", &Engine::box_width)
      .def_property_readonly("lid_height", &Engine::lid_height)
      .def_property_readonly("lid_velocity", &Engine::lid_velocity)
      .def_property_readonly("log", &Engine::log)
      .def("positions",
           [](const Engine &e) {
             return pairs(e.positions());
           })
      .def("unwrapped",
           [](const Engine &e) {
             return pairs(e.unwrapped());
           })
      .def("velocities",
           [](const Engine &e) {
             return pairs(e.velocities());
           })
      .def("radii",
           [](const Engine &e) {
             return flat(e.radii());
           })
      .def("masses",
           [](const Engine &e) {
             return flat(e.masses());
           })
      .def("ids",
           [](const Engine &e) {
             return flat(e.ids());
           })
      .def("types",
           [](const Engine &e) {
             return flat(e.types());
           })
      .def("energy", &energy_dict)
      .def("counters", &counters_dict)
      .def("swimmer", &swimmer_dict)
      .def("driven", &driven_dict,
           "The driven disk: on, id, position, unwrapped, velocity, diameter, impulse (the "
           "momentum the grains gave it since t = 0: the mean force over a window is its change "
           "over the window's length), work (the drive's work on the grains), collisions, time.")
      .def("strokes", &strokes_dict)
      .def("compressibility", &Engine::compressibility)
      .def("reset_virial", &Engine::reset_virial)
      .def(
          "pressures",
          [](const Engine &e) {
            const Pressures p = e.pressures();
            py::dict d;
            d["window"] = p.window;
            d["floor"] = p.floor;
            d["lid"] = p.lid;
            d["virial"] = p.virial;
            return d;
          },
          "Floor and lid pressures (momentum per unit time and length) and the normal "
          "collision-virial pressure over the window since reset_virial(); NaN where there is "
          "no such wall (docs/edmd.md, Estimators).")
      .def_property_readonly("virial_sum", &Engine::virial_sum)
      .def_property_readonly("virial_window", &Engine::virial_window)
      .def(
          "check_overlaps",
          [](const Engine &e, double tol) {
            const OverlapReport r = e.check_overlaps(tol);
            py::dict d;
            d["worst"] = r.worst;
            d["id_a"] = r.id_a;
            d["id_b"] = r.id_b;
            d["pairs"] = r.pairs;
            return d;
          },
          py::arg("tolerance") = 0.0)
      .def("check_invariants", &Engine::check_invariants)
      .def("write_dump", &Engine::write_dump, py::arg("path"), py::arg("append") = false)
      .def("save_checkpoint", &Engine::save_checkpoint, py::arg("path"))
      .def("use_general_kernel", &Engine::use_general_kernel, py::arg("on"))
      .def_property_readonly("kernel", &Engine::kernel)
      .def_property_readonly("scene_text", [](const Engine &e) {
        return e.scene().to_text();
      });
}

PYBIND11_MODULE(_edmd, m)
{
  m.doc() = "sandswim's event-driven hard-disk engine (C++ core; see sandswim.edmd)";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<WatchdogError> watchdog_error(m, "WatchdogError", PyExc_RuntimeError);
  static py::exception<IOError> io_error(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError &e) {
      input_error(e.what());
    } catch (const WatchdogError &e) {
      watchdog_error(e.what());
    } catch (const IOError &e) {
      io_error(e.what());
    }
  });
  export_Scene(m);
  export_Builders(m);
  export_Engine(m);
}
