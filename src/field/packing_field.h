/* ----------------------------------------------------------------------
   sandswim - the packing-fraction field phi(x, y) of a 2d bed of disks
   (src/field: no LAMMPS dependency; used by compute packing/grid and by
   the Python module sandswim._field).  See docs/packing.md.

   - deposit: each disk's area is clipped exactly against every cell it
     covers (the circle-rectangle intersection area in closed form),
     periodic in x; in y the grid ends at walls (or is periodic);
   - smoothing: a Gaussian of width sigma, convolved by FFT (FFTW r2c/c2r
     transforms; the plans are made once and reused for every frame);
     at walls the field is mirrored (reflecting walls: a uniform field stays
     uniform up to the wall);
   - measures around the swimmer: the void area, shell means, the profile
     along the swimmer's axis.
   2d only: the grid has no z.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_FIELD_PACKING_FIELD_H
#define SANDSWIM_FIELD_PACKING_FIELD_H

#include <cstddef>
#include <string>
#include <vector>

namespace sandswim {
namespace field {

  // Area of the disk of radius r centred at the origin clipped to the
  // rectangle [x0, x1] x [y0, y1] (exact: the integral of the disk's chord
  // clipped to [y0, y1], in closed form between the chord's breakpoints).
  double disk_rect_area(double r, double x0, double x1, double y0, double y1);

  // The area of the disk of radius r on one side of a line at signed distance
  // a from its centre (the part beyond the line): the circular segment.
  double disk_segment_area(double r, double a);

  // one swimmer disk: centre and radius
  struct Disk {
    double x, y, r;
  };

  // the void measures around the swimmer (docs/packing.md, "void measures")
  struct Measures {
    double void_area = 0.0;      // area of the region's cells with phi < threshold
    double region_area = 0.0;    // area of the region's cells
    int nshell = 0;
    std::vector<double> shells;    // mean phi, disk d, shell k at [d * nshell + k]; NaN: no cell
    double profile_start =
        0.0;    // s of the first profile point (from disk 1's centre, along 1 -> 0)
    double profile_step = 0.0;      // spacing of the profile points
    std::vector<double> profile;    // phi at s = start + k step on the axis (bilinear)
  };

  class PackingField {
   public:
    static constexpr double DEFAULT_MAX_BYTES = 1024.0 * 1024.0 * 1024.0;    // 1 GiB

    // the memory the field of nx x ny cells allocates (every buffer and the
    // FFT arrays), as a double so that a huge grid does not overflow
    static double bytes_needed(int nx, int ny, bool yperiodic = false);
    // "" if the arguments are valid, else a message naming the bad one
    static std::string check(int nx, int ny, double sigma, double max_bytes,
                             bool yperiodic = false);

    // throws std::invalid_argument with check()'s message
    PackingField(int nx, int ny, double sigma, double max_bytes = DEFAULT_MAX_BYTES,
                 bool yperiodic = false);
    ~PackingField();
    PackingField(const PackingField &) = delete;
    PackingField &operator=(const PackingField &) = delete;

    // the grid's extent: x periodic over [xlo, xhi); y from ylo to yhi (walls,
    // or periodic if made so).  "" if fine, else why not (the field is then
    // unchanged).  Recomputes the kernel's transform when the cell size changes.
    std::string set_box(double xlo, double xhi, double ylo, double yhi);

    // raw field: the deposited area per cell, row-major [j * nx + i] (j = y)
    void clear();
    void deposit(double x, double y, double r);
    double *raw() { return raw_.data(); }
    const double *raw() const { return raw_.data(); }
    // area of the deposited disks that lies outside the grid's y range (walls)
    double outside() const { return outside_; }
    void add_outside(double a) { outside_ += a; }
    double deposited() const;    // sum of raw (compensated)

    // phi = raw / cell area, smoothed; row-major [j * nx + i]
    void smooth();
    const double *smoothed() const { return smooth_.data(); }
    double *smoothed_data() { return smooth_.data(); }

    // from the smoothed field: disk 0 is the anterior, disk 1 the posterior;
    // the region is the cells (by centre) outside both disks and within
    // `radius` of either disk's surface; nshell shells of width radius/nshell
    // per disk; nprofile points on the axis from radius behind disk 1's
    // surface to radius beyond disk 0's
    Measures measure(const Disk disks[2], double threshold, double radius, int nshell,
                     int nprofile) const;
    // "" if the measure arguments are valid
    static std::string check_measure(double threshold, double radius, int nshell, int nprofile);

    int nx() const { return nx_; }
    int ny() const { return ny_; }
    double sigma() const { return sigma_; }
    double xlo() const { return xlo_; }
    double ylo() const { return ylo_; }
    double hx() const { return hx_; }
    double hy() const { return hy_; }
    bool yperiodic() const { return yperiodic_; }
    double bytes() const { return bytes_needed(nx_, ny_, yperiodic_); }

   private:
    int nx_, ny_, nyext_;    // nyext = 2 ny with walls (the mirrored field), ny if periodic
    double sigma_;
    bool yperiodic_;
    double xlo_ = 0.0, xhi_ = 0.0, ylo_ = 0.0, yhi_ = 0.0, hx_ = 0.0, hy_ = 0.0;
    double outside_ = 0.0;
    std::vector<double> raw_, smooth_;
    double *in_ = nullptr;        // fftw real array nyext x nx
    void *out_ = nullptr;         // fftw_complex nyext x (nx/2+1)
    std::vector<double> khat_;    // the kernel's transform (real: the kernel is even)
    std::vector<double> edge_y_, edge_xs_, edge_s_;    // deposit scratch: a disk's row edges
    void *forward_ = nullptr, *backward_ = nullptr;    // fftw_plan
    void make_kernel();
    double sample(double x, double y) const;    // bilinear in the smoothed field
  };

}    // namespace field
}    // namespace sandswim

#endif
