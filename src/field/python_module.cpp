/* ----------------------------------------------------------------------
   sandswim._field - the packing-fraction field of src/field for Python
   (sandswim.packing reads the dumps of both engines and calls this), so
   that compute packing/grid and the offline analysis are one code.
------------------------------------------------------------------------- */

#include "packing_field.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

namespace py = pybind11;
using sandswim::field::Disk;
using sandswim::field::Measures;
using sandswim::field::PackingField;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> grid_copy(const PackingField &f, const double *data, double scale)
{
  py::array_t<double> a({f.ny(), f.nx()});
  auto m = a.mutable_unchecked<2>();
  for (int j = 0; j < f.ny(); j++)
    for (int i = 0; i < f.nx(); i++) m(j, i) = data[static_cast<size_t>(j) * f.nx() + i] * scale;
  return a;
}

void raise_if(const std::string &why)
{
  if (!why.empty()) throw std::invalid_argument(why);
}

}    // namespace

PYBIND11_MODULE(_field, m)
{
  m.doc() = "The packing-fraction field (src/field): exact disk deposit, FFT Gaussian smoothing, "
            "void measures around the swimmer. 2d only.";
  m.attr("DEFAULT_MAX_BYTES") = PackingField::DEFAULT_MAX_BYTES;
  m.def("disk_rect_area", &sandswim::field::disk_rect_area, py::arg("r"), py::arg("x0"),
        py::arg("x1"), py::arg("y0"), py::arg("y1"),
        "area of the disk of radius r at the origin inside [x0, x1] x [y0, y1]");
  m.def("bytes_needed", &PackingField::bytes_needed, py::arg("nx"), py::arg("ny"),
        py::arg("yperiodic") = false);

  py::class_<PackingField>(m, "PackingField")
      .def(py::init<int, int, double, double, bool>(), py::arg("nx"), py::arg("ny"),
           py::arg("sigma"), py::arg("max_bytes") = PackingField::DEFAULT_MAX_BYTES,
           py::arg("yperiodic") = false)
      .def(
          "set_box",
          [](PackingField &f, double xlo, double xhi, double ylo, double yhi) {
            raise_if(f.set_box(xlo, xhi, ylo, yhi));
          },
          py::arg("xlo"), py::arg("xhi"), py::arg("ylo"), py::arg("yhi"))
      .def("clear", &PackingField::clear)
      .def(
          "deposit",
          [](PackingField &f, Array x, Array y, Array r) {
            if (x.ndim() != 1 || y.ndim() != 1 || r.ndim() != 1 || x.shape(0) != y.shape(0) ||
                x.shape(0) != r.shape(0))
              throw std::invalid_argument("deposit: x, y, r must be 1d arrays of one length");
            if (!(f.hx() > 0.0)) throw std::invalid_argument("deposit: call set_box first");
            auto xa = x.unchecked<1>(), ya = y.unchecked<1>(), ra = r.unchecked<1>();
            for (py::ssize_t k = 0; k < x.shape(0); k++) f.deposit(xa(k), ya(k), ra(k));
          },
          py::arg("x"), py::arg("y"), py::arg("r"), "add the disks' areas to the raw field")
      .def("smooth",
           [](PackingField &f) {
             if (!(f.hx() > 0.0)) throw std::invalid_argument("smooth: call set_box first");
             f.smooth();
           })
      .def_property_readonly(
          "raw_area",
          [](const PackingField &f) {
            return grid_copy(f, f.raw(), 1.0);
          },
          "deposited area per cell, shape (ny, nx)")
      .def_property_readonly(
          "raw_phi",
          [](const PackingField &f) {
            return grid_copy(f, f.raw(), 1.0 / (f.hx() * f.hy()));
          },
          "deposited area / cell area, shape (ny, nx)")
      .def_property_readonly(
          "phi",
          [](const PackingField &f) {
            return grid_copy(f, f.smoothed(), 1.0);
          },
          "the smoothed packing fraction, shape (ny, nx) (after smooth())")
      .def("set_raw_area",
           [](PackingField &f, Array a) {
             if (a.ndim() != 2 || a.shape(0) != f.ny() || a.shape(1) != f.nx())
               throw std::invalid_argument("set_raw_area: shape must be (ny, nx)");
             auto v = a.unchecked<2>();
             for (int j = 0; j < f.ny(); j++)
               for (int i = 0; i < f.nx(); i++)
                 f.raw()[static_cast<size_t>(j) * f.nx() + i] = v(j, i);
           })
      .def_property_readonly("outside", &PackingField::outside)
      .def_property_readonly("deposited", &PackingField::deposited)
      .def_property_readonly("nx", &PackingField::nx)
      .def_property_readonly("ny", &PackingField::ny)
      .def_property_readonly("sigma", &PackingField::sigma)
      .def_property_readonly("hx", &PackingField::hx)
      .def_property_readonly("hy", &PackingField::hy)
      .def_property_readonly("xlo", &PackingField::xlo)
      .def_property_readonly("ylo", &PackingField::ylo)
      .def_property_readonly("yperiodic", &PackingField::yperiodic)
      .def_property_readonly("bytes", &PackingField::bytes)
      .def(
          "measure",
          [](const PackingField &f, std::vector<std::vector<double>> disks, double threshold,
             double radius, int nshell, int nprofile) {
            if (disks.size() != 2 || disks[0].size() != 3 || disks[1].size() != 3)
              throw std::invalid_argument(
                  "measure: disks must be [(x, y, r) anterior, (x, y, r) posterior]");
            const Disk d[2] = {{disks[0][0], disks[0][1], disks[0][2]},
                               {disks[1][0], disks[1][1], disks[1][2]}};
            const Measures ms = f.measure(d, threshold, radius, nshell, nprofile);
            py::dict out;
            out["void_area"] = ms.void_area;
            out["region_area"] = ms.region_area;
            out["shells"] = ms.shells;
            out["profile_start"] = ms.profile_start;
            out["profile_step"] = ms.profile_step;
            out["profile"] = ms.profile;
            return out;
          },
          py::arg("disks"), py::arg("threshold"), py::arg("radius"), py::arg("nshell") = 1,
          py::arg("nprofile") = 64);
}
