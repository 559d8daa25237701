// The packing-fraction field (src/field): the exact deposit conserves area,
// the smoothing is the analytic convolution Gaussian * disk, a hexagonal
// lattice of touching disks gives pi / (2 sqrt 3), the walls are mirrors,
// the void measures count what they say, and bad input is refused.

#include "packing_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using sandswim::field::Disk;
using sandswim::field::disk_rect_area;
using sandswim::field::PackingField;

namespace {

constexpr double PI = 3.14159265358979323846;

// the deposit's integral by brute force: the chord of the disk inside
// [y0, y1] at abscissa x = r sin(t), integrated over t by the midpoint rule
// with n points (the integrand is continuous with kinks: error O(1/n^2))
double rect_area_brute(double r, double x0, double x1, double y0, double y1, int n)
{
  const double t0 = std::asin(std::max(-1.0, std::min(1.0, x0 / r)));
  const double t1 = std::asin(std::max(-1.0, std::min(1.0, x1 / r)));
  double a = 0.0;
  const double h = (t1 - t0) / n;
  for (int k = 0; k < n; k++) {
    const double t = t0 + (k + 0.5) * h;
    const double c = r * std::cos(t);
    const double len = std::min(y1, c) - std::max(y0, -c);
    if (len > 0) a += len * r * std::cos(t) * h;
  }
  return a;
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n)
void gauss_legendre(int n, std::vector<double> &x, std::vector<double> &w)
{
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; i++) {
    double z = std::cos(PI * (i + 0.75) / (n + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; it++) {
      double p0 = 1.0, p1 = 0.0;
      for (int k = 1; k <= n; k++) {
        const double p2 = p1;
        p1 = p0;
        p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
      }
      dp = n * (z * p0 - p1) / (z * z - 1.0);
      const double dz = p0 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

// (G_sigma * 1_disk(a))(rho), the analytic convolution in polar form:
// int_0^a s/sigma^2 exp(-(rho^2 + s^2) / (2 sigma^2)) I0(rho s / sigma^2) ds,
// by composite Gauss-Legendre (16 panels of 16 points: the integrand is
// analytic on [0, a] and varies on the scale sigma >> a/16, the result is
// exact to round-off)
double disk_convolution(double rho, double a, double sigma)
{
  static std::vector<double> gx, gw;
  if (gx.empty()) gauss_legendre(16, gx, gw);
  const double s2 = sigma * sigma;
  const int panels = 16;
  double sum = 0.0;
  for (int p = 0; p < panels; p++) {
    const double lo = a * p / panels, hi = a * (p + 1) / panels;
    for (size_t k = 0; k < gx.size(); k++) {
      const double s = 0.5 * (lo + hi) + 0.5 * (hi - lo) * gx[k];
      const double z = rho * s / s2;
      // exp(-(rho - s)^2 / 2 s2) * exp(-z) I0(z): no overflow
      const double i0e = z < 600 ? std::exp(-z) * std::cyl_bessel_i(0.0, z)
                                 : 1.0 / std::sqrt(2 * PI * z) * (1 + 1 / (8 * z));
      sum += 0.5 * (hi - lo) * gw[k] * s / s2 * std::exp(-0.5 * (rho - s) * (rho - s) / s2) * i0e;
    }
  }
  return sum;
}

double disk_area_sum(const std::vector<Disk> &d)
{
  double a = 0.0;
  for (const auto &k : d) a += PI * k.r * k.r;
  return a;
}

}    // namespace

// reference: the closed form against brute-force integration of the same
// chord (2e5 midpoints in the angle: error O(1/n^2) ~ 1e-10, tolerance 1e-9)
TEST(PackingField, RectAreaMatchesBruteForce)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  for (int t = 0; t < 100; t++) {
    double x0 = u(rng), x1 = u(rng), y0 = u(rng), y1 = u(rng);
    if (x1 < x0) std::swap(x0, x1);
    if (y1 < y0) std::swap(y0, y1);
    EXPECT_NEAR(disk_rect_area(1.1, x0, x1, y0, y1), rect_area_brute(1.1, x0, x1, y0, y1, 200000),
                1e-9)
        << x0 << " " << x1 << " " << y0 << " " << y1;
  }
  // exact cases: a quarter, a half, the whole disk, a cell inside, nothing
  EXPECT_NEAR(disk_rect_area(2.0, 0, 5, 0, 5), PI, 1e-15);
  EXPECT_NEAR(disk_rect_area(2.0, -5, 5, -5, 0), 2 * PI, 1e-15);
  EXPECT_NEAR(disk_rect_area(2.0, -2, 2, -2, 2), 4 * PI, 1e-14);
  EXPECT_EQ(disk_rect_area(2.0, -0.5, 0.5, -1, 0.25), 1.25);
  EXPECT_EQ(disk_rect_area(2.0, 2, 3, -1, 1), 0.0);
}

// reference: conservation of area.  Every disk's area lands on the grid
// (periodic x, periodic y) or, with walls, on the grid or beyond a wall
// (outside()): the sum equals the disks' areas to 1e-12 relative, for random
// disks crossing the periodic boundaries, disks centred on grid nodes and
// touching cell edges and corners (r a multiple of the cell size), and disks
// larger than the cells.  The tolerance: each of the ~1e4 partial cells is
// exact to a few ulps of r^2.
TEST(PackingField, DepositConservesAreaExactly)
{
  for (bool yper : {false, true}) {
    PackingField f(64, 40, 0.5, PackingField::DEFAULT_MAX_BYTES, yper);
    ASSERT_EQ(f.set_box(-3.0, 13.0, 1.0, 11.0), "");    // cells 0.25 x 0.25
    std::vector<Disk> disks;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> ux(-3.0, 13.0), uy(1.0, 11.0), ur(0.05, 1.7);
    for (int k = 0; k < 300; k++) disks.push_back({ux(rng), uy(rng), ur(rng)});
    disks.push_back({-3.0, 5.0, 0.5});         // on the periodic boundary, on a grid node
    disks.push_back({12.9, 6.0, 1.0});         // crossing it
    disks.push_back({2.0, 4.0, 0.25});         // centre on a node, r = one cell: touches edges
    disks.push_back({2.125, 4.125, 0.125});    // inscribed in one cell: touches its four edges
    disks.push_back({5.0, 6.0, std::sqrt(2.0) * 0.25});    // through four cell corners
    disks.push_back({4.0, 1.0, 0.75});    // on the bottom edge (a wall, or periodic)
    disks.push_back({7.0, 10.8, 2.0});    // crossing the top edge
    disks.push_back({0.0, 6.0, 6.0});     // larger than most of the box
    f.clear();
    for (const auto &d : disks) f.deposit(d.x, d.y, d.r);
    const double want = disk_area_sum(disks);
    EXPECT_NEAR((f.deposited() + f.outside()) / want, 1.0, 1e-12) << "yperiodic " << yper;
    if (yper)
      EXPECT_EQ(f.outside(), 0.0);
    else
      EXPECT_GT(f.outside(), 0.0);
    // and the smoothing conserves it (the kernel sums to 1; FFT round-off)
    f.smooth();
    double s = 0.0;
    for (int k = 0; k < f.nx() * f.ny(); k++) s += f.smoothed()[k] * f.hx() * f.hy();
    EXPECT_NEAR(s / f.deposited(), 1.0, 1e-12);
  }
}

// reference: the analytic convolution of a disk (radius a) with the
// Gaussian, by quadrature (disk_convolution).  The field samples the
// convolution of the cell averages with the Gaussian sampled at the cell
// offsets: a midpoint rule in both variables, error O((h / sigma)^2): a
// midpoint rule's error is h^2/24 |f''| per direction, and |f''| of the
// disk's blurred edge is at most e^(-1/2) / (sqrt(2 pi) sigma^2) = 0.242 /
// sigma^2, so 2 x 0.242 / 24 = 0.020 (h/sigma)^2; tolerance 1.5 x that,
// 0.03 (h/sigma)^2 (measured 0.0128 (h/sigma)^2 at h/sigma = 1/2, 1/4, 1/8).
// The test also checks the second order: halving h cuts the error by > 3.
TEST(PackingField, SmoothedDiskMatchesAnalyticConvolution)
{
  const double sigma = 0.5, a = 2.0, L = 16.0, cx = 8.0, cy = 8.0;
  double err_prev = 0.0;
  for (int n : {64, 128, 256}) {
    const double h = L / n;
    PackingField f(n, n, sigma);
    ASSERT_EQ(f.set_box(0.0, L, 0.0, L), "");
    f.clear();
    f.deposit(cx, cy, a);
    f.smooth();
    // 3000 cells drawn at random within a + 6 sigma of the centre (beyond,
    // both are < 1e-7), and the cells on the row through the centre
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> cell(0, n - 1);
    double err = 0.0;
    int checked = 0;
    auto check = [&](int i, int j) {
      const double x = (i + 0.5) * h - cx, y = (j + 0.5) * h - cy;
      const double rho = std::sqrt(x * x + y * y);
      if (rho > a + 6 * sigma) return false;
      err = std::max(err, std::fabs(f.smoothed()[j * n + i] - disk_convolution(rho, a, sigma)));
      return true;
    };
    while (checked < 3000)
      if (check(cell(rng), cell(rng))) checked++;
    for (int i = 0; i < n; i++) check(i, n / 2);
    std::printf("n %d h/sigma %g: max |phi - analytic| %.3g\n", n, h / sigma, err);
    EXPECT_LT(err, 0.03 * (h / sigma) * (h / sigma)) << "n " << n;
    if (err_prev > 0) EXPECT_GT(err_prev / err, 3.0) << "n " << n;
    err_prev = err;
  }
  // the quadrature reference itself: inside a large disk phi -> 1, far out -> 0
  EXPECT_NEAR(disk_convolution(0.0, 10.0, 0.5), 1.0, 1e-14);
  EXPECT_LT(disk_convolution(20.0, 1.0, 0.5), 1e-100);
}

// reference: the hexagonal packing of touching disks has phi = pi/(2 sqrt 3).
// Grid commensurate with the lattice (8 cells per diameter, 8 per row
// spacing), periodic in both directions: every aliased lattice harmonic lies
// on the reciprocal lattice, |G| >= 4 pi / (sqrt 3 d), damped by
// exp(-sigma^2 G^2 / 2) = exp(-26.3) = 4e-12 at sigma = d: phi is uniform
// to 1e-10 (tolerance: that bound x the harmonics' sum < 10, plus round-off).
TEST(PackingField, HexagonalLatticeGivesItsPackingFraction)
{
  const double d = 1.0, row = std::sqrt(3.0) / 2.0;
  const int ncol = 16, nrow = 16;
  PackingField f(ncol * 8, nrow * 8, 1.0 * d, PackingField::DEFAULT_MAX_BYTES, true);
  ASSERT_EQ(f.set_box(0.0, ncol * d, 0.0, nrow * row), "");
  f.clear();
  for (int r = 0; r < nrow; r++)
    for (int c = 0; c < ncol; c++) f.deposit((c + 0.5 * (r % 2)) * d, (r + 0.5) * row, 0.5 * d);
  f.smooth();
  const double want = PI / (2.0 * std::sqrt(3.0));
  double worst = 0.0;
  for (int k = 0; k < f.nx() * f.ny(); k++)
    worst = std::max(worst, std::fabs(f.smoothed()[k] - want));
  EXPECT_LT(worst, 1e-10);
  // the raw field is far from uniform (the test is not trivially passed)
  double raw_min = 1.0;
  for (int k = 0; k < f.nx() * f.ny(); k++)
    raw_min = std::min(raw_min, f.raw()[k] / (f.hx() * f.hy()));
  EXPECT_LT(raw_min, 0.5);
}

// reference: reflecting walls.  A uniform field stays uniform up to the
// walls (zero padding would halve it there), to round-off; a disk at a wall
// keeps its area in the smoothed field (none leaks beyond the wall).
TEST(PackingField, WallsAreMirrors)
{
  PackingField f(32, 24, 0.6);
  ASSERT_EQ(f.set_box(0.0, 8.0, 0.0, 6.0), "");
  for (int k = 0; k < 32 * 24; k++) f.raw()[k] = 0.8 * f.hx() * f.hy();
  f.smooth();
  for (int k = 0; k < 32 * 24; k++) ASSERT_NEAR(f.smoothed()[k], 0.8, 1e-13) << k;
  f.clear();
  f.deposit(4.0, 0.5, 0.5);    // touching the bottom wall
  f.smooth();
  double s = 0.0, bottom = 0.0, top = 0.0;
  for (int k = 0; k < 32 * 24; k++) s += f.smoothed()[k] * f.hx() * f.hy();
  EXPECT_NEAR(s, PI * 0.25, 1e-13);
  for (int i = 0; i < 32; i++) {
    bottom += f.smoothed()[i];
    top += f.smoothed()[23 * 32 + i];
  }
  EXPECT_GT(bottom, 0.1);    // the disk's field is at the bottom wall
  EXPECT_LT(top, 1e-12);     // and does not wrap round to the top one
}

// reference: the definitions of docs/packing.md.  An empty bed: every
// region cell is void and the region is the two annuli r < dist <= r + R
// (to the cells-by-centre discretisation: perimeter x h); a full bed: no
// void, every shell mean and profile point 1.
TEST(PackingField, VoidMeasuresCountTheRegion)
{
  PackingField f(400, 200, 0.1);
  ASSERT_EQ(f.set_box(0.0, 40.0, 0.0, 20.0), "");    // h = 0.1
  const Disk disks[2] = {{30.0, 10.0, 1.5}, {10.0, 10.0, 3.0}};
  const double R = 2.0;
  f.clear();
  f.smooth();
  auto m = f.measure(disks, 0.5, R, 4, 33);
  const double annuli = PI * ((1.5 + R) * (1.5 + R) - 1.5 * 1.5) + PI * ((3 + R) * (3 + R) - 9);
  EXPECT_NEAR(m.region_area, annuli, 2 * PI * (3.5 + 5 + 1.5 + 3) * 0.1 * 0.5);
  EXPECT_EQ(m.void_area, m.region_area);
  for (double s : m.shells) EXPECT_EQ(s, 0.0);
  EXPECT_DOUBLE_EQ(m.profile_start, -(3.0 + R));
  EXPECT_DOUBLE_EQ(m.profile_start + 32 * m.profile_step, 20.0 + 1.5 + R);
  for (int k = 0; k < f.nx() * f.ny(); k++) f.raw()[k] = f.hx() * f.hy();
  f.smooth();
  m = f.measure(disks, 0.5, R, 4, 33);
  EXPECT_EQ(m.void_area, 0.0);
  for (double s : m.shells) EXPECT_NEAR(s, 1.0, 1e-12);
  for (double p : m.profile) EXPECT_NEAR(p, 1.0, 1e-12);
  // across the periodic boundary: the same region, shifted
  const Disk across[2] = {{39.5, 10.0, 1.5}, {19.5, 10.0, 3.0}};
  f.clear();
  f.smooth();
  EXPECT_NEAR(f.measure(across, 0.5, R, 4, 33).region_area, annuli, 2 * PI * 13 * 0.05);
}

TEST(PackingField, BadInputIsRefusedWithItsValue)
{
  auto msg = [](int nx, int ny, double s, double mb) {
    return PackingField::check(nx, ny, s, mb);
  };
  EXPECT_EQ(msg(512, 256, 0.5, PackingField::DEFAULT_MAX_BYTES), "");
  EXPECT_NE(msg(0, 256, 0.5, 1e9).find("nx 0 must be >= 1"), std::string::npos);
  EXPECT_NE(msg(512, -3, 0.5, 1e9).find("ny -3 must be >= 1"), std::string::npos);
  EXPECT_NE(msg(512, 256, -1.0, 1e9).find("sigma -1 must be > 0"), std::string::npos);
  EXPECT_NE(msg(512, 256, 0.0, 1e9).find("sigma 0 must be > 0"), std::string::npos);
  const std::string big = msg(100000, 100000, 0.5, PackingField::DEFAULT_MAX_BYTES);
  EXPECT_NE(big.find("grid 100000 x 100000 needs 5.600048e+11 bytes (560005 MB)"),
            std::string::npos)
      << big;
  EXPECT_NE(big.find("above the limit of 1073741824 bytes"), std::string::npos) << big;
  EXPECT_THROW(PackingField(100000, 100000, 0.5), std::invalid_argument);
  EXPECT_THROW(PackingField(10, 10, -0.5), std::invalid_argument);
  // 512 x 256 with walls: 56 bytes a cell (raw, smoothed, mirrored FFT arrays)
  EXPECT_NEAR(PackingField::bytes_needed(512, 256) / (512.0 * 256.0), 56.0, 0.2);

  PackingField f(16, 8, 0.5);
  const std::string coarse = f.set_box(0.0, 16.0, 0.0, 8.0);    // cells 1 x 1
  EXPECT_NE(coarse.find("wider than sigma 0.5"), std::string::npos) << coarse;
  EXPECT_NE(coarse.find("need nx >= 32, ny >= 16"), std::string::npos) << coarse;
  EXPECT_NE(f.set_box(1.0, 1.0, 0.0, 1.0).find("x range 1 1 is empty"), std::string::npos);
  EXPECT_EQ(f.set_box(0.0, 8.0, 0.0, 4.0), "");
  const Disk disks[2] = {{1, 1, 0.5}, {3, 1, 0.5}};
  EXPECT_THROW(f.measure(disks, 0.5, -1.0, 1, 8), std::invalid_argument);
  EXPECT_NE(PackingField::check_measure(0.5, -1.0, 1, 8).find("radius -1 must be > 0"),
            std::string::npos);
  EXPECT_NE(PackingField::check_measure(0.5, 1.0, 0, 8).find("shells 0"), std::string::npos);
}

// reference: the per-cell closed form (disk_rect_area, itself checked against
// brute force above).  The deposit computes the same areas column by column
// (one antiderivative per cell edge instead of per cell): every cell agrees
// to 1e-14 r^2 (round-off of differences of column areas ~ r h).
TEST(PackingField, DepositEqualsThePerCellClosedForm)
{
  PackingField f(48, 40, 0.5);
  ASSERT_EQ(f.set_box(-3.0, 9.0, 0.0, 10.0), "");    // cells 0.25 x 0.25
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-3.0, 9.0), uy(-0.5, 10.5), ur(0.05, 2.5);
  std::vector<Disk> disks;
  for (int k = 0; k < 60; k++) disks.push_back({ux(rng), uy(rng), ur(rng)});
  disks.push_back({0.0, 5.0, 1.0});          // on grid nodes, through cell edges
  disks.push_back({0.125, 5.125, 0.125});    // inscribed in one cell
  for (const auto &d : disks) {
    f.clear();
    f.deposit(d.x, d.y, d.r);
    for (int j = 0; j < f.ny(); j++)
      for (int i = 0; i < f.nx(); i++) {
        // the cell's area from every periodic image of the disk in x
        double want = 0.0;
        for (int m = -1; m <= 1; m++) {
          const double cx = d.x + m * 12.0;
          want += disk_rect_area(d.r, -3.0 + i * 0.25 - cx, -3.0 + (i + 1) * 0.25 - cx,
                                 j * 0.25 - d.y, (j + 1) * 0.25 - d.y);
        }
        ASSERT_NEAR(f.raw()[j * f.nx() + i], want, 1e-14 * d.r * d.r)
            << "disk " << d.x << " " << d.y << " " << d.r << " cell " << i << " " << j;
      }
  }
}
